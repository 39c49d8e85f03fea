// A tapping ensemble killed with a real SIGKILL at several moments leaves only
// complete files (every packing file present parses), and resuming after the
// kills ends with exactly the files of an uninterrupted run.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>

#include "core/io/packing_io.h"
#include "support/test_util.h"

namespace silo {
namespace {

namespace fs = std::filesystem;

const std::string args =
    "ensemble --n 400 --width 12 --amplitude 1.5 --amplitude 2 --equilibration 10 --production 60 --save-every 5 "
    "--checkpoint-every 2 --seed 5 --threads 2 --quiet --out ";

std::map<std::string, std::string> packing_files(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    const std::string name = e.path().filename().string();
    if (name.rfind('.', 0) == 0) continue;  // a temporary file of an interrupted write
    files[fs::relative(e.path(), dir).string()] = test::slurp(e.path());
  }
  return files;
}

TEST(KillResume, SigkillAtSeveralMomentsLeavesCompleteFilesAndResumesExactly) {
  const auto dir = test::temp_dir("kill");
  const fs::path whole = dir / "whole", killed = dir / "killed";
  const auto start = std::chrono::steady_clock::now();
  ASSERT_EQ(test::run_silo(args + whole.string()).exit_code, 0);
  const double whole_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // Kill moments as fractions of the uninterrupted run (each run resumes the
  // last: together they stay below it), so a faster engine or machine still
  // sees the kills land mid-run.
  int interrupted = 0;
  for (const double fraction : {0.15, 0.2, 0.25, 0.3}) {
    char after[32];
    std::snprintf(after, sizeof after, "%.3f", std::max(0.05, fraction * whole_s));
    const std::string cmd = "timeout -s KILL " + std::string(after) + " " + std::string(SILO_BINARY) + " " + args +
                            killed.string() + " >/dev/null 2>&1";
    const int status = std::system(cmd.c_str());
    // Killed (timeout reports 137) or, late enough, finished (0).
    if (WIFEXITED(status) && WEXITSTATUS(status) == 137) ++interrupted;
    if (!fs::exists(killed)) continue;
    for (const auto& [name, text] : packing_files(killed)) {
      if (name.size() < 4 || name.substr(name.size() - 4) != ".csv" || name.find("deposit_") == std::string::npos)
        continue;
      EXPECT_NO_THROW(io::parse_packing(text, name)) << "incomplete file after a kill at " << after << " s: " << name;
    }
  }
  EXPECT_GE(interrupted, 2) << "the kills came too late to interrupt anything";
  ASSERT_EQ(test::run_silo(args + killed.string()).exit_code, 0);
  const auto a = packing_files(whole), b = packing_files(killed);
  EXPECT_EQ(a.size(), b.size());
  for (const auto& [name, text] : a) {
    ASSERT_TRUE(b.count(name)) << name;
    EXPECT_EQ(text, b.at(name)) << name;
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace silo
