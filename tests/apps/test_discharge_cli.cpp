// End-to-end tests of `silo discharge` and `silo discharge-ensemble`
// (docs/formats.md): JSON on stdout, output header, one-line errors with no output
// file, thread-count independence and resumption of the ensemble.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "core/io/atomic_file.h"
#include "core/io/packing_io.h"
#include "study/discharge_folder.h"

namespace fs = std::filesystem;

namespace {

struct Cli_run {
  int code;
  std::string out, err;
};

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("silo_discharge_cli_" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

Cli_run silo(const std::string& args, const fs::path& dir) {
  const fs::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string cmd = std::string(SILO_BINARY) + " " + args + " >" + out.string() + " 2>" + err.string();
  const int status = std::system(cmd.c_str());
  Cli_run r{WIFEXITED(status) ? WEXITSTATUS(status) : -1, silo::io::read_file(out), silo::io::read_file(err)};
  return r;
}

// A small stored deposit, made once per test binary run.
fs::path deposit_file(int n, int seed) {
  static const fs::path dir = scratch("deposits");
  const fs::path file = dir / ("deposit_n" + std::to_string(n) + "_s" + std::to_string(seed) + ".packing");
  if (!fs::exists(file)) {
    const Cli_run r = silo("deposit --n " + std::to_string(n) + " --width 24.78 --seed " + std::to_string(seed) +
                               " --quiet --out " + file.string(),
                           dir);
    EXPECT_EQ(r.code, 0) << r.err;
  }
  return file;
}

std::size_t line_count(const std::string& s) {
  std::size_t n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

TEST(DischargeCli, PrintsJsonAndWritesTheFinalArrangement) {
  const fs::path dir = scratch("single");
  const fs::path in = deposit_file(300, 1), out = dir / "after.packing";
  const Cli_run r =
      silo("discharge --in " + in.string() + " --aperture 2.5 --seed 3 --quiet --out " + out.string(), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j["removed"].is_number_integer());
  ASSERT_TRUE(j["clogged"].is_boolean());
  ASSERT_TRUE(j["over_aperture"].is_array());
  const auto removed = j["removed"].get<std::size_t>(), remaining = j["remaining"].get<std::size_t>();
  EXPECT_EQ(removed + remaining, 300u);
  EXPECT_EQ(j["clogged"].get<bool>(), !j["over_aperture"].empty());
  const silo::Packing p = silo::io::read_packing(out);
  EXPECT_EQ(p.size(), remaining);
  EXPECT_EQ(p.container.aperture, 2.5);
  EXPECT_EQ(p.meta("removed"), std::to_string(removed));
  EXPECT_EQ(p.meta("clogged"), j["clogged"].get<bool>() ? "1" : "0");
  for (const int id : j["over_aperture"]) EXPECT_TRUE(p.container.is_over_aperture(p.x[id]));
  const Cli_run check = silo("check --in " + out.string(), dir);
  EXPECT_EQ(check.code, 0) << check.out << check.err;
}

TEST(DischargeCli, BadInputGivesOneLineErrorAndNoOutput) {
  const fs::path dir = scratch("bad");
  const fs::path in = deposit_file(300, 1), out = dir / "never.packing";
  for (const std::string d : {"0", "-1", "24.78", "30", "nan", "inf"}) {
    const Cli_run r = silo("discharge --in " + in.string() + " --aperture " + d + " --out " + out.string(), dir);
    EXPECT_NE(r.code, 0) << d;
    EXPECT_EQ(line_count(r.err), 1u) << r.err;
    EXPECT_NE(r.err.find("--aperture"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out)) << d;
  }
  const fs::path bad = dir / "malformed.packing";
  std::ofstream(bad) << "# silo-packing 1\n# width=10 aperture=0\nid,x,y,r,s1,s2\n0,5,0.5,zero,base,\n";
  const Cli_run r = silo("discharge --in " + bad.string() + " --aperture 2 --out " + out.string(), dir);
  EXPECT_NE(r.code, 0);
  EXPECT_EQ(line_count(r.err), 1u) << r.err;
  EXPECT_NE(r.err.find("malformed.packing:4"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  const Cli_run missing =
      silo("discharge --in " + (dir / "nothing.packing").string() + " --aperture 2 --out " + out.string(), dir);
  EXPECT_NE(missing.code, 0);
  EXPECT_EQ(line_count(missing.err), 1u) << missing.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(DischargeEnsembleCli, SameBytesForAnyThreadCountAndResumes) {
  const fs::path dir = scratch("ensemble");
  std::string inputs;
  for (int s = 1; s <= 4; ++s) inputs += " " + deposit_file(300, s).string();
  const Cli_run one = silo(
      "discharge-ensemble --in" + inputs + " --aperture 2.5 --threads 1 --quiet --out " + (dir / "t1").string(), dir);
  ASSERT_EQ(one.code, 0) << one.err;
  const Cli_run two = silo(
      "discharge-ensemble --in" + inputs + " --aperture 2.5 --threads 2 --quiet --out " + (dir / "t2").string(), dir);
  ASSERT_EQ(two.code, 0) << two.err;
  const std::string manifest = "discharge-D2.5.csv";
  EXPECT_EQ(silo::io::read_file(dir / "t1" / manifest), silo::io::read_file(dir / "t2" / manifest));
  const auto rows = silo::study::read_discharge_manifest(dir / "t1" / manifest);
  ASSERT_EQ(rows.size(), 4u);
  std::size_t clogged = 0;
  for (const auto& row : rows) {
    EXPECT_EQ(silo::io::read_file(dir / "t1" / row.output_file), silo::io::read_file(dir / "t2" / row.output_file));
    EXPECT_EQ(row.removed + row.remaining, 300u);
    EXPECT_EQ(row.aperture, 2.5);
    clogged += row.clogged;
  }
  const auto summary = nlohmann::json::parse(one.out);
  EXPECT_EQ(summary["runs"], 4);
  EXPECT_EQ(summary["clogged"], clogged);
  EXPECT_EQ(summary["resumed"], 0);

  // Resume: one output lost; it is redone identically, the others are read back.
  const std::string lost = silo::io::read_file(dir / "t1" / rows[2].output_file);
  fs::remove(dir / "t1" / rows[2].output_file);
  const Cli_run again = silo(
      "discharge-ensemble --in" + inputs + " --aperture 2.5 --threads 2 --quiet --out " + (dir / "t1").string(), dir);
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_EQ(nlohmann::json::parse(again.out)["resumed"], 3);
  EXPECT_EQ(silo::io::read_file(dir / "t1" / rows[2].output_file), lost);
  EXPECT_EQ(silo::io::read_file(dir / "t1" / manifest), silo::io::read_file(dir / "t2" / manifest));
}

TEST(DischargeEnsembleCli, ReadsAManifestOfDeposits) {
  const fs::path dir = scratch("from_manifest");
  fs::copy_file(deposit_file(300, 1), dir / "a.packing");
  fs::copy_file(deposit_file(300, 2), dir / "b.packing");
  std::ofstream(dir / "deposits.csv") << "tap,file\n10,a.packing\n20,b.packing\n";
  const Cli_run r = silo("discharge-ensemble --manifest " + (dir / "deposits.csv").string() +
                             " --aperture 4 --quiet --out " + (dir / "out").string(),
                         dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir / "out" / "a.discharge-D4.packing"));
  EXPECT_TRUE(fs::exists(dir / "out" / "b.discharge-D4.packing"));
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["runs"], 2);
  EXPECT_TRUE(j["avalanche"]["histogram"].is_array());

  // Bad aperture for an ensemble: error, no outputs.
  const Cli_run bad =
      silo("discharge-ensemble --in " + (dir / "a.packing").string() + " --aperture 30 --out " + (dir / "bad").string(),
           dir);
  EXPECT_NE(bad.code, 0);
  EXPECT_EQ(line_count(bad.err), 1u) << bad.err;
  EXPECT_FALSE(fs::exists(dir / "bad" / "a.discharge-D30.packing"));
}

}  // namespace
