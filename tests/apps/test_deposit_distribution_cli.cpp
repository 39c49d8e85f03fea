// End to end: silo deposit with size distributions and periodic boundaries.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "support/check_cli.h"
#include "support/test_util.h"

namespace silo {
namespace {

using test::run_silo;

using test::expect_valid;

TEST(DepositCli, EveryDistributionDepositsAndChecks) {
  const auto dir = test::temp_dir("deposit-dist");
  const auto out = dir / "p.csv";
  for (const std::string args :
       {"--distribution mono", "--distribution bidisperse --radius2 0.7 --fraction2 0.3",
        "--fraction2 0.3 --radius2 0.7", "--distribution uniform --radius-min 0.4 --radius-max 0.6",
        "--distribution gaussian --radius 0.5 --sigma 0.05 --radius-min 0.4 --radius-max 0.6"}) {
    const auto r = run_silo("deposit --n 120 --width 8 --quiet " + args + " --out " + out.string());
    ASSERT_EQ(r.exit_code, 0) << args << ": " << r.err;
    expect_valid(out);
  }
  std::filesystem::remove_all(dir);
}

TEST(DepositCli, PeriodicDepositIsTheSameOnBothIndexes) {
  const auto dir = test::temp_dir("deposit-periodic");
  const auto a = dir / "grid.csv", b = dir / "delaunay.csv";
  auto r = run_silo("deposit --n 200 --width 6 --periodic --quiet --index grid --out " + a.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run_silo("deposit --n 200 --width 6 --periodic --quiet --index delaunay --out " + b.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expect_valid(a);
  EXPECT_EQ(test::slurp(a), test::slurp(b));
  EXPECT_NE(test::slurp(a).find("periodic=1"), std::string::npos) << test::slurp(a).substr(0, 200);
  std::filesystem::remove_all(dir);
}

TEST(DepositCli, BadDistributionFlagsGiveOneLineErrorsNamingTheFlag) {
  const auto dir = test::temp_dir("deposit-dist-bad");
  const auto out = dir / "p.csv";
  const std::pair<const char*, const char*> cases[] = {
      {"--distribution lognormal", "--distribution"},
      {"--distribution uniform --radius-min 0.4", "--radius-max"},
      {"--distribution uniform --radius-max 0.6", "--radius-min"},
      {"--distribution uniform --radius-min 0.6 --radius-max 0.4", "--radius-max"},
      {"--distribution gaussian --radius-min 0.4 --radius-max 0.6", "--sigma"},
      {"--distribution gaussian --sigma -1 --radius-min 0.4 --radius-max 0.6", "--sigma"},
      {"--distribution bidisperse", "--radius2"},
      {"--distribution mono --fraction2 0.5 --radius2 0.7", "--fraction2"},
      {"--sigma 0.1", "--sigma"},
      {"--radius-min 0.3 --radius-max 0.4", "--radius-min"},
      {"--fraction2 1.5 --radius2 0.7", "--fraction2"},
  };
  for (const auto& [args, flag] : cases) {
    const auto r = run_silo(std::string("deposit --n 10 --width 10 --quiet ") + args + " --out " + out.string());
    EXPECT_NE(r.exit_code, 0) << args;
    EXPECT_EQ(test::count_lines(r.err), 1) << args << ": " << r.err;
    EXPECT_NE(r.err.find(flag), std::string::npos) << args << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << args;
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace silo
