// A tapping ensemble killed right after a given tap (before its files: the helper
// program kill_after_taps ends the process from the progress callback), twice, with
// different thread counts, then resumed, ends with the files of an uninterrupted run,
// byte for byte.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <string>

#include "helpers/kill_ensemble.h"
#include "support/test_util.h"

namespace silo::study {
namespace {

namespace fs = std::filesystem;

int kill_after_taps(const fs::path& out, int threads, int taps) {
  const std::string cmd = std::string(SILO_KILL_AFTER_TAPS) + " " + out.string() + " " + std::to_string(threads) +
                          " " + std::to_string(taps) + " >/dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(KillResumeExact, KilledTwiceAfterATapThenResumedEqualsUninterrupted) {
  const fs::path dir = test::temp_dir("kill_exact");
  Run_control one;
  one.threads = 1;
  ASSERT_TRUE(run_ensemble_folder(test::kill_test_ensemble(dir / "whole"), one).complete);
  const auto reference = test::folder_files(dir / "whole");
  ASSERT_EQ(test::count_lines(reference.at("manifest.csv")), 1 + 4 * 3);  // 4 chains x 3 stored deposits

  // 36 taps in all: killed after 7 taps of the first run and 11 of the second.
  const fs::path killed = dir / "killed";
  ASSERT_EQ(kill_after_taps(killed, 2, 7), 137);
  EXPECT_FALSE(fs::exists(killed / "manifest.csv"));
  EXPECT_TRUE(fs::exists(killed / "ensemble.json"));
  ASSERT_EQ(kill_after_taps(killed, 1, 11), 137);
  EXPECT_FALSE(fs::exists(killed / "manifest.csv"));
  EXPECT_NE(test::folder_files(killed), reference);
  Run_control two;
  two.threads = 2;
  const Ensemble_folder_result resumed = run_ensemble_folder(test::kill_test_ensemble(killed), two);
  ASSERT_TRUE(resumed.complete);
  EXPECT_GT(resumed.taps_this_run, 0);  // the kills came mid-run: taps were left to do
  EXPECT_LE(resumed.taps_this_run, 36);
  EXPECT_EQ(test::folder_files(killed), reference);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace silo::study
