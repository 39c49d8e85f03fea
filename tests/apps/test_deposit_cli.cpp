// End to end: silo deposit and silo check, good and bad input.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "support/test_util.h"

namespace silo {
namespace {

using test::run_silo;

TEST(DepositCli, WritesAPackingThatChecks) {
  const auto dir = test::temp_dir("deposit");
  const auto out = dir / "p.csv";
  auto r = run_silo("deposit --n 200 --width 10 --seed 3 --quiet --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_TRUE(std::filesystem::exists(out));
  const std::string text = test::slurp(out);
  int rows = 0;
  for (std::size_t pos = 0; pos < text.size(); pos = text.find('\n', pos) + 1) rows += text[pos] != '#';
  EXPECT_EQ(rows, 200 + 1);  // column header + one row per disk
  r = run_silo("check --in " + out.string());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["valid"].get<bool>());
  EXPECT_LE(j["max_overlap"].get<double>(), 1e-9);
  EXPECT_LE(j["max_support_gap"].get<double>(), 1e-9);
  EXPECT_EQ(j["unstable"].get<int>(), 0);
  std::filesystem::remove_all(dir);
}

TEST(DepositCli, BadValuesGiveOneLineErrorsAndNoFile) {
  const auto dir = test::temp_dir("deposit-bad");
  const auto out = dir / "p.csv";
  for (const std::string& args : std::vector<std::string>{"--n 0 --width 10", "--n 10 --width -1", "--n 10 --width 10 --delta nan",
                                 "--n 10 --width 10 --delta -0.1", "--n 10 --width 0.9",
                                 "--n 10 --width 10 --index kdtree", "--n 100000 --width 10 --fill-fraction 0.9"}) {
    const auto r = run_silo("deposit " + args + " --quiet --out " + out.string());
    EXPECT_NE(r.exit_code, 0) << args;
    EXPECT_EQ(test::count_lines(r.err), 1) << args << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << args;
  }
  std::filesystem::remove_all(dir);
}

TEST(CheckCli, RejectsOverlapsAndUnstableDisks) {
  const auto dir = test::temp_dir("check");
  const auto f = dir / "bad.csv";
  std::ofstream(f) << "# silo-packing 1\n# width=5 aperture=0\nid,x,y,r,s1,s2\n0,2,0.5,0.5,base,\n1,2.9,0.5,0.5,base,\n";
  auto r = run_silo("check --in " + f.string());
  EXPECT_NE(r.exit_code, 0);
  auto j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j["valid"].get<bool>());
  EXPECT_NEAR(j["max_overlap"].get<double>(), 0.1, 1e-12);
  std::ofstream(f) << "# silo-packing 1\n# width=5 aperture=0\nid,x,y,r,s1,s2\n0,2,0.5,0.5,base,\n1,2,1.5,0.5,,\n";
  r = run_silo("check --in " + f.string());
  EXPECT_NE(r.exit_code, 0);
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["unstable"].get<int>(), 1);
  std::filesystem::remove_all(dir);
}

TEST(CheckCli, MalformedFileNamesTheLine) {
  const auto dir = test::temp_dir("check-bad");
  const auto f = dir / "bad.csv";
  std::ofstream(f) << "# silo-packing 1\n# width=5\nid,x,y,r,s1,s2\n0,2,0.5,0.5,base,\n1,abc,0.5,0.5,,\n";
  auto r = run_silo("check --in " + f.string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("bad.csv:5:"), std::string::npos) << r.err;
  EXPECT_EQ(test::count_lines(r.err), 1);
  r = run_silo("check --in " + (dir / "missing.csv").string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("missing.csv"), std::string::npos);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace silo

namespace silo {
namespace {

TEST(EngineInput, TapAndDischargeRefuseImpossiblePackings) {
  const auto dir = test::temp_dir("admissible");
  const auto f = dir / "overlap.csv";
  // Two base disks overlapping by 0.1 d, and a disk crossing the right wall.
  std::ofstream(f) << "# silo-packing 1\n# width=5 aperture=0\nid,x,y,r,s1,s2\n0,2,0.5,0.5,base,\n1,2.9,0.5,0.5,base,\n";
  for (const std::string& cmd : std::vector<std::string>{"tap --in " + f.string() + " --amplitude 1.5 --taps 1 --out " + (dir / "o.csv").string(),
                                "discharge --in " + f.string() + " --aperture 1.5 --out " + (dir / "o.csv").string()}) {
    const auto r = test::run_silo(cmd);
    EXPECT_NE(r.exit_code, 0) << cmd;
    EXPECT_EQ(test::count_lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("overlap.csv"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "o.csv"));
  }
  std::ofstream(f) << "# silo-packing 1\n# width=5 aperture=0\nid,x,y,r,s1,s2\n0,4.8,0.5,0.5,base,\n";
  const auto r = test::run_silo("tap --in " + f.string() + " --amplitude 1.5 --taps 1 --out " + (dir / "o.csv").string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_FALSE(std::filesystem::exists(dir / "o.csv"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace silo
