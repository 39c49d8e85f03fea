// End-to-end test of `silo study-accuracy` on a tiny ensemble: the report and the
// CSV are written with one row per setting, a hand-written conclusion survives a
// rerun, and bad flags are refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include "support/test_util.h"

namespace silo {
namespace {

namespace fs = std::filesystem;

TEST(StudyAccuracyCli, WritesReportAndCsvAndKeepsTheConclusion) {
  const fs::path dir = test::temp_dir("study-accuracy");
  const fs::path md = dir / "report.md", csv = dir / "report.csv";
  const std::string args =
      "study-accuracy --n 40 --width 5 --deposits 2 --taps 2 --skip-taps 1 --aperture 2 --quiet --out " + md.string() +
      " --csv " + csv.string();
  auto r = test::run_silo(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string table = test::slurp(csv);
  EXPECT_EQ(std::count(table.begin(), table.end(), '\n'), 13);  // header + 12 settings
  EXPECT_NE(table.find("reference,0.001,extended,grid"), std::string::npos);
  std::string report = test::slurp(md);
  EXPECT_NE(report.find("| delta=0.0062 filtered grid (default) |"), std::string::npos);
  EXPECT_NE(report.find("Command (Release build): `silo study-accuracy --n 40"), std::string::npos);

  std::ofstream(md, std::ios::app) << "\n## Conclusion\n\nHand-written.\n";
  // Never replaced by default: the existing report is refused, untouched.
  const std::string before = test::slurp(md);
  r = test::run_silo(args);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find(md.string() + ": exists; give --update"), std::string::npos) << r.err;
  EXPECT_EQ(test::slurp(md), before);
  r = test::run_silo(args + " --update");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  report = test::slurp(md);
  EXPECT_NE(report.find("\n## Conclusion\n\nHand-written.\n"), std::string::npos);
  EXPECT_EQ(report.find("## Conclusion"), report.rfind("## Conclusion"));

  r = test::run_silo("study-accuracy --n 40 --width 5 --aperture 7 --out " + (dir / "bad.md").string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("--aperture"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "bad.md"));
  // No default output path: nothing is written relative to the current folder.
  r = test::run_silo("study-accuracy --n 40 --width 5 --deposits 2 --taps 2 --skip-taps 1 --aperture 2 --quiet");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--out"), std::string::npos) << r.err;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace silo
