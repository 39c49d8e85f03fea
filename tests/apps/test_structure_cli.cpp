// End-to-end test of `silo structure`: the files and columns of docs/formats.md, values that
// agree with the packing (cell areas tile the region, local_phi = pi r^2 / cell_area,
// coordination equals a brute-force pair count), and one-line errors with nothing written.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "core/io/csv.h"
#include "core/io/packing_io.h"
#include "support/test_util.h"

namespace silo {
namespace {

namespace fs = std::filesystem;

struct Table {
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;
};

Table read_table(const fs::path& path) {
  std::istringstream in(test::slurp(path));
  Table t;
  std::string line;
  std::getline(in, line);
  t.header = io::split_csv_line(line);
  while (std::getline(in, line)) {
    const auto fields = io::split_csv_line(line);
    std::map<std::string, std::string> row;
    for (std::size_t k = 0; k < fields.size() && k < t.header.size(); ++k) row[t.header[k]] = fields[k];
    t.rows.push_back(std::move(row));
  }
  return t;
}

class Structure_cli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(test::temp_dir("structure-cli"));
    const auto run = test::run_silo("deposit --n 200 --width 8 --seed 4 --quiet --out " + packing().string());
    ASSERT_EQ(run.exit_code, 0) << run.err;
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
  }
  static fs::path packing() { return *dir_ / "dep.csv"; }
  static fs::path* dir_;
};
fs::path* Structure_cli::dir_ = nullptr;

TEST_F(Structure_cli, WritesTheContractFilesAndColumns) {
  const fs::path out = *dir_ / "out";
  const auto run = test::run_silo("structure --in " + packing().string() + " --out " + out.string());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const Packing p = io::read_packing(packing());

  const Table disks = read_table(out / "disks.csv");
  for (const char* column : {"id", "cell_area", "local_phi", "coordination", "psi6", "arch"})
    EXPECT_NE(std::find(disks.header.begin(), disks.header.end(), column), disks.header.end()) << column;
  ASSERT_EQ(disks.rows.size(), p.size());

  const auto json = nlohmann::json::parse(test::slurp(out / "structure.json"));
  for (const char* key : {"mean_coordination", "psi6_mean", "fabric", "region"}) EXPECT_TRUE(json.contains(key)) << key;
  const auto& ev = json["fabric"]["eigenvalues"];
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_NEAR(ev[0].get<double>() + ev[1].get<double>(), 1.0, 1e-15);
  const auto& region = json["region"];
  double top = 0;
  for (std::size_t i = 0; i < p.size(); ++i) top = std::max(top, p.y[i] + p.r[i]);
  EXPECT_EQ(region["x_lo"].get<double>(), 0.0);
  EXPECT_EQ(region["x_hi"].get<double>(), 8.0);
  EXPECT_EQ(region["y_lo"].get<double>(), 0.0);
  EXPECT_EQ(region["y_hi"].get<double>(), top);

  // Rows agree with the packing: ids in order, cells tile the region, local_phi is the ratio,
  // coordination is the brute-force count of pairs within 1e-9.
  double area_sum = 0, z_sum = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto& row = disks.rows[i];
    EXPECT_EQ(std::stoul(row.at("id")), i);
    const double area = std::stod(row.at("cell_area"));
    area_sum += area;
    EXPECT_DOUBLE_EQ(std::stod(row.at("local_phi")), std::numbers::pi * p.r[i] * p.r[i] / area);
    int z = 0;
    for (std::size_t j = 0; j < p.size(); ++j)
      if (j != i && std::hypot(p.x[j] - p.x[i], p.y[j] - p.y[i]) - p.r[i] - p.r[j] <= 1e-9) ++z;
    EXPECT_EQ(std::stoi(row.at("coordination")), z) << i;
    z_sum += z;
    const double psi6 = std::stod(row.at("psi6"));
    EXPECT_GE(psi6, 0.0);
    EXPECT_LE(psi6, 1.0 + 1e-12);
    EXPECT_GE(std::stoi(row.at("arch")), -1);
  }
  EXPECT_NEAR(area_sum / (8.0 * top), 1.0, 1e-9);
  EXPECT_NEAR(json["mean_coordination"].get<double>(), z_sum / static_cast<double>(p.size()), 1e-12);
  EXPECT_TRUE(fs::exists(out / "contacts.csv"));
  EXPECT_TRUE(fs::exists(out / "cells.csv"));
  for (const char* r : {"all", "bulk", "cone", "walls"}) EXPECT_TRUE(json["regions"].contains(r)) << r;
}

TEST_F(Structure_cli, ATallerRegionIsHonoured) {
  const fs::path out = *dir_ / "tall";
  const auto run = test::run_silo("structure --in " + packing().string() + " --y-top 40 --out " + out.string());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto json = nlohmann::json::parse(test::slurp(out / "structure.json"));
  EXPECT_EQ(json["region"]["y_hi"].get<double>(), 40.0);
  EXPECT_NEAR(json["cell_area_sum"].get<double>(), 8.0 * 40.0, 1e-9 * 320);
}

TEST_F(Structure_cli, TheViewerColoursByTheStructureFields) {
  const fs::path out = *dir_ / "for-view";
  ASSERT_EQ(test::run_silo("structure --in " + packing().string() + " --out " + out.string()).exit_code, 0);
  const fs::path page = *dir_ / "view.html";
  const auto run =
      test::run_silo("view " + packing().string() + " --fields " + out.string() + " --out " + page.string());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::string html = test::slurp(page);
  for (const char* field : {"\"local_phi\"", "\"coordination\"", "\"psi6\"", "\"cell_area\""})
    EXPECT_NE(html.find(field), std::string::npos) << field;
}

void expect_one_line_error(const std::string& args, const std::string& needle, const fs::path& out) {
  const auto run = test::run_silo(args);
  EXPECT_NE(run.exit_code, 0) << args;
  EXPECT_EQ(test::count_lines(run.err), 1) << run.err;
  EXPECT_NE(run.err.find(needle), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(out / "disks.csv")) << args;
  EXPECT_FALSE(fs::exists(out / "structure.json")) << args;
}

TEST_F(Structure_cli, BadInputIsRefusedInOneLineWithNothingWritten) {
  const fs::path out = *dir_ / "bad";
  const std::string in = " --in " + packing().string() + " --out " + out.string();
  expect_one_line_error("structure --in " + (*dir_ / "missing.csv").string() + " --out " + out.string(), "missing.csv",
                        out);
  expect_one_line_error("structure" + in + " --y-top 1", "--y-top = 1 is below the highest disk top", out);
  expect_one_line_error("structure" + in + " --psi6 hexatic", "--psi6 = hexatic", out);
  expect_one_line_error("structure" + in + " --contact-tolerance -1", "--contact-tolerance", out);
  // Overlapping disks.
  const fs::path overlap = *dir_ / "overlap.csv";
  std::ofstream(overlap) << "# silo-packing 1\n# width=4 aperture=0 periodic=0\nid,x,y,r,s1,s2\n"
                            "0,1,0.5,0.5,base,\n1,1.5,0.5,0.5,base,\n";
  expect_one_line_error("structure --in " + overlap.string() + " --out " + out.string(), "overlap.csv", out);
}

}  // namespace
}  // namespace silo
