// The engine settings (--delta, --numeric, --index) reach the engine in every
// command that deposits: bad values are refused naming the flag, and a changed
// step changes the result while the index backend does not (docs/model.md).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "support/test_util.h"

namespace silo {
namespace {

namespace fs = std::filesystem;
using test::run_silo;
using test::slurp;

struct Bed {
  fs::path dir, deposit;
};

const Bed& bed() {
  static const Bed b = [] {
    Bed x;
    x.dir = test::temp_dir("engine-flags");
    x.deposit = x.dir / "dep.csv";
    const auto r = run_silo("deposit --n 80 --width 6 --seed 3 --quiet --out " + x.deposit.string());
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return x;
  }();
  return b;
}

std::string command_prefix(const std::string& cmd, const fs::path& out) {
  if (cmd == "deposit") return "deposit --n 80 --width 6 --seed 3 --quiet --out " + out.string();
  if (cmd == "tap")
    return "tap --in " + bed().deposit.string() + " --amplitude 1.5 --taps 1 --quiet --out " + out.string();
  return "discharge --in " + bed().deposit.string() + " --aperture 2 --quiet --out " + out.string();
}

class Engine_flags_cli : public ::testing::TestWithParam<std::string> {};

TEST_P(Engine_flags_cli, BadValuesAreRefusedNamingTheFlag) {
  const fs::path out = bed().dir / (GetParam() + "-bad.csv");
  for (const std::string flag : {"--numeric bogus", "--index kdtree", "--delta 0", "--delta nan"}) {
    const auto r = run_silo(command_prefix(GetParam(), out) + " " + flag);
    EXPECT_NE(r.exit_code, 0) << GetParam() << " " << flag;
    EXPECT_NE(r.err.find(flag.substr(0, flag.find(' '))), std::string::npos) << GetParam() << ": " << r.err;
    EXPECT_FALSE(fs::exists(out)) << GetParam() << " " << flag;
  }
}

TEST_P(Engine_flags_cli, StepChangesTheResultAndTheIndexDoesNot) {
  const fs::path base = bed().dir / (GetParam() + "-default.csv");
  const fs::path coarse = bed().dir / (GetParam() + "-coarse.csv");
  const fs::path delaunay = bed().dir / (GetParam() + "-delaunay.csv");
  const fs::path exact = bed().dir / (GetParam() + "-extended.csv");
  ASSERT_EQ(run_silo(command_prefix(GetParam(), base)).exit_code, 0);
  ASSERT_EQ(run_silo(command_prefix(GetParam(), coarse) + " --delta 0.05").exit_code, 0);
  ASSERT_EQ(run_silo(command_prefix(GetParam(), delaunay) + " --index delaunay").exit_code, 0);
  ASSERT_EQ(run_silo(command_prefix(GetParam(), exact) + " --numeric extended").exit_code, 0);
  EXPECT_NE(slurp(base), slurp(coarse));
  // The backends give identical packings; a tapped one records its chain's index (chain_engine=).
  auto without_chain_engine = [](std::string text) {
    const std::size_t at = text.find("# chain_engine=");
    if (at != std::string::npos) text.erase(at, text.find('\n', at) + 1 - at);
    return text;
  };
  EXPECT_EQ(without_chain_engine(slurp(base)), without_chain_engine(slurp(delaunay)));
  EXPECT_EQ(slurp(base) == slurp(delaunay), GetParam() != "tap");
  EXPECT_FALSE(slurp(exact).empty());
}

INSTANTIATE_TEST_SUITE_P(Commands, Engine_flags_cli, ::testing::Values("deposit", "tap", "discharge"));

}  // namespace
}  // namespace silo
