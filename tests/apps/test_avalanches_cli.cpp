// End to end: `silo avalanches` (docs/clogging.md): the CSV, the JSON summary
// as the last line, saved states that pass `silo check` with the disk counts of
// the CSV, the same files for the same seed, one-line errors without output.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "core/io/packing_io.h"
#include "study/avalanche_files.h"
#include "support/test_util.h"

namespace fs = std::filesystem;
using silo::test::run_silo;

namespace {

const fs::path& work() {
  static const fs::path dir = silo::test::temp_dir("avalanches-cli");
  return dir;
}

const fs::path& deposit() {
  static const fs::path file = [] {
    const fs::path f = work() / "deposit.packing";
    const auto r = run_silo("deposit --n 400 --width 12 --seed 3 --quiet --out " + f.string());
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return f;
  }();
  return file;
}

nlohmann::json last_line_json(const std::string& out) {
  std::istringstream in(out);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return nlohmann::json::parse(last);
}

TEST(AvalanchesCli, StatesPassCheckAndCountsAddUp) {
  const fs::path dir = work() / "seq";
  const std::string args = "avalanches --in " + deposit().string() +
                           " --aperture 2.6 --unclog tap --unclog-amplitude 1.5 --max-avalanches 6 --seed 4"
                           " --save-states --quiet --out ";
  const auto r = run_silo(args + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = last_line_json(r.out);
  const auto rows = silo::study::read_avalanches_csv(dir / "avalanches.csv");
  ASSERT_EQ(j["avalanches"].get<std::size_t>(), rows.size());
  EXPECT_EQ(j["initial"].get<std::size_t>(), 400u);
  std::size_t out = 0, clogs = 0;
  for (const auto& row : rows) {
    out += row.avalanche.size;
    EXPECT_EQ(row.avalanche.remaining, 400 - out);
    if (!row.avalanche.clogged) continue;
    ++clogs;
    const fs::path state = dir / silo::study::state_file_name(clogs);
    ASSERT_TRUE(fs::exists(state)) << state;
    EXPECT_EQ(silo::io::read_packing(state).size(), 400 - out);
    const auto check = run_silo("check --in " + state.string());
    EXPECT_EQ(check.exit_code, 0) << state << ": " << check.out << check.err;
    EXPECT_GE(row.arch.disks, 2u);  // a 2.6 d outlet is blocked by an arch
    EXPECT_GT(row.arch.max_angle, 90.0);
    EXPECT_LE(row.arch.max_angle, 180.0 + 1e-9);  // equilibrium on two supports: no defect
  }
  EXPECT_EQ(j["clogs"].get<std::size_t>(), clogs);
  EXPECT_EQ(j["removed_total"].get<std::size_t>(), out);
  EXPECT_FALSE(fs::exists(dir / silo::study::state_file_name(clogs + 1)));
  EXPECT_EQ(j["end"] == "clogs", clogs == 6);

  const fs::path again = work() / "seq-again";
  const auto r2 = run_silo(args + again.string());
  ASSERT_EQ(r2.exit_code, 0) << r2.err;
  EXPECT_EQ(silo::test::folder_files(dir), silo::test::folder_files(again));
  // A folder that holds a sequence is refused.
  const auto r3 = run_silo(args + dir.string());
  EXPECT_EQ(r3.exit_code, 1);
  EXPECT_NE(r3.err.find("already holds a sequence"), std::string::npos) << r3.err;
}

// avalanche-stats over three apertures: per aperture the statistics of the
// complete avalanches (after an unclogging, ended by a clog), and both fits.
TEST(AvalanchesCli, StatisticsOverAperturesCountTheCompleteAvalanches) {
  std::string folders;
  std::vector<std::size_t> complete;
  for (const char* d : {"2.4", "2.7", "3"}) {
    const fs::path dir = work() / (std::string("stats-D") + d);
    const auto r = run_silo("avalanches --in " + deposit().string() + " --aperture " + d +
                            " --unclog tap --unclog-amplitude 1.5 --max-avalanches 8 --quiet --out " + dir.string());
    ASSERT_EQ(r.exit_code, 0) << r.err;
    std::size_t n = 0;
    for (const auto& row : silo::study::read_avalanches_csv(dir / "avalanches.csv"))
      n += row.avalanche.index >= 2 && row.avalanche.clogged;
    complete.push_back(n);
    EXPECT_EQ(last_line_json(r.out)["statistics"]["clogs"].get<std::size_t>(), n);
    folders += " " + dir.string();
  }
  const auto r = run_silo("avalanche-stats --bootstrap 99 --in" + folders);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["apertures"].size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    const auto& a = j["apertures"][k];
    EXPECT_EQ(a["sequence"]["clogs"].get<std::size_t>(), complete[k]);
    EXPECT_EQ(a["arches"]["clogs"].get<std::size_t>(), complete[k] + 1);  // the opening's clog has an arch too
    if (complete[k] >= 2) {
      EXPECT_GT(a["sequence"]["mean_size"].get<double>(), 0);
      EXPECT_GT(a["sequence"]["ks_p"].get<double>(), 0);
      EXPECT_LE(a["sequence"]["ks_p"].get<double>(), 1);
    }
  }
  EXPECT_DOUBLE_EQ(j["apertures"][0]["aperture"].get<double>(), 2.4);
  EXPECT_TRUE(j["clogging_fit"].contains("power_law"));
  EXPECT_TRUE(j["clogging_fit"].contains("exponential"));
  const auto bad = run_silo("avalanche-stats --in " + (work() / "missing").string());
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_EQ(silo::test::count_lines(bad.err), 1);
}

TEST(AvalanchesCli, BadFlagsAreOneLineErrorsWithoutOutput) {
  const std::string in = "avalanches --in " + deposit().string();
  const struct {
    std::string flags, names;
  } cases[] = {
      {" --aperture 2.6 --unclog blow --unclog-amplitude 1.5", "--unclog"},
      {" --aperture 2.6 --unclog tap --unclog-amplitude 1", "--unclog-amplitude"},
      {" --aperture 2.6 --unclog tap --unclog-amplitude 1.5 --unclog-radius 3", "--unclog-radius"},
      {" --aperture 2.6 --unclog local --unclog-amplitude 1.5 --unclog-radius 0", "--unclog-radius"},
      {" --aperture 30 --unclog tap --unclog-amplitude 1.5", "--aperture"},
      {" --aperture 2.6 --unclog tap --unclog-amplitude 1.5 --max-avalanches 0", "--max-avalanches"},
  };
  int k = 0;
  for (const auto& c : cases) {
    const fs::path dir = work() / ("bad" + std::to_string(k++));
    const auto r = run_silo(in + c.flags + " --out " + dir.string());
    EXPECT_EQ(r.exit_code, 1) << c.flags << ": " << r.err;
    EXPECT_EQ(silo::test::count_lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(c.names), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir)) << c.flags;
    EXPECT_TRUE(r.out.empty());
  }
}

}  // namespace
