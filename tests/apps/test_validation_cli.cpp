// End to end through build/bin/silo: every numeric input, from a flag or a scene,
// goes through the same bounds (core/validate.h), each error is one line naming the
// file and key (or the flag) and the value, and it comes before any output is
// written (issue #13, validation; issue #14, class 2 and "validate the whole scene").
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/test_util.h"
#include "support/replaced.h"

namespace silo {
namespace {

namespace fs = std::filesystem;
using testing::HasSubstr;
using testing::StartsWith;

const std::string tiny = std::string(SILO_SOURCE_DIR) + "/data/scenes/tiny.toml";

using test::replaced;

// A variant of tiny.toml written to DIR/NAME.
fs::path tiny_variant(const fs::path& dir, const std::string& name, const std::string& from, const std::string& to) {
  const fs::path file = dir / name;
  std::ofstream(file) << replaced(test::slurp(tiny), from, to);
  return file;
}

// The scene is refused with one line naming it and `key`, and nothing is written.
void expect_refused_before_any_output(const fs::path& scene, const std::string& key) {
  const fs::path out = scene.parent_path() / "out";
  const auto r = test::run_silo("run " + scene.string() + " --out " + out.string() + " --quiet");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_THAT(r.err, StartsWith("silo: " + scene.string() + ": " + key + " = ")) << r.err;
  EXPECT_EQ(test::count_lines(r.err), 1) << r.err;
  EXPECT_FALSE(fs::exists(out)) << "output folder written before the error";
}

TEST(ValidationCli, GaussianOfZeroWidthIsRefusedAtLoad) {
  const auto dir = test::temp_dir("sigma0");
  const auto scene = tiny_variant(dir, "sigma0.toml", "count = 40",
                                  "count = 40\ndistribution = \"gaussian\"\nsigma = 0.0\nmean = 0.5\n"
                                  "radius_min = 0.4\nradius_max = 0.6");
  expect_refused_before_any_output(scene, "particles.sigma");
  fs::remove_all(dir);
}

TEST(ValidationCli, WholeSceneIsCheckedBeforeAnyWork) {
  const auto dir = test::temp_dir("scene-bounds");
  struct Case {
    std::string from, to, key;
  };
  for (const Case& c :
       {Case{"dtheta = [10.0]", "dtheta = [7.0]", "analysis.dtheta[0]"},
        Case{"threads = 1", "threads = 100000", "run.threads"}, Case{"delta = 0.01", "delta = 5.0", "deposition.delta"},
        Case{"production_taps = 4", "production_taps = 9223372036854775807", "tapping.production_taps"},
        Case{"equilibration_taps = 2", "equilibration_taps = 9223372036854775000", "tapping.equilibration_taps"},
        Case{"seed = 7", "seed = -1", "run.seed"}}) {
    SCOPED_TRACE(c.to);
    const auto sub = dir / c.key;
    fs::create_directories(sub);
    expect_refused_before_any_output(tiny_variant(sub, "s.toml", c.from, c.to), c.key);
  }
  fs::remove_all(dir);
}

TEST(ValidationCli, FlagsGoThroughTheSameBounds) {
  const auto dir = test::temp_dir("flag-bounds");
  const std::string packing = (dir / "p.csv").string();
  ASSERT_EQ(test::run_silo("deposit --n 30 --width 6 --seed 3 --quiet --out " + packing).exit_code, 0);
  struct Case {
    std::string args, message;
  };
  const std::string out = " --out " + (dir / "x.csv").string();
  for (const Case& c : {
           Case{"check --in " + packing + " --tolerance nan", "silo: --tolerance = nan must be a finite number"},
           Case{"check --in " + packing + " --tolerance 0.5", "silo: --tolerance = 0.5 must be in [0, 0.001]"},
           Case{"tap --in " + packing + " --amplitude 1e15 --taps 1" + out, "silo: --amplitude = 1e+15 must be <= 100"},
           Case{"tap --in " + packing + " --amplitude 1.5 --taps 9223372036854775807" + out,
                "silo: --taps = 9223372036854775807 must be <= 1000000000"},
           Case{"tap --in " + packing + " --amplitude 1.5 --taps 1 --mc-sweeps 4294967316" + out,
                "silo: --mc-sweeps = 4294967316 must be <= 1000000000"},
           Case{"deposit --n 30 --width 6 --seed -1" + out, "silo: --seed = -1 must be an integer >= 0"},
           Case{"deposit --n 30 --width 6 --seed 18446744073709551616" + out, "silo: --seed = 18446744073709551616"},
           Case{"deposit --n 30 --width 6 --seed 0x10" + out, "silo: --seed = '0x10' must be an integer written in"},
           Case{"deposit --n 30 --width 6 --delta 2" + out, "silo: --delta = 2 must be <= 1"},
           Case{"deposit --n 30 --width 6 --distribution gaussian --sigma 0 --radius-min 0.4 --radius-max 0.6" + out,
                "silo: --sigma = 0 must be > 0"},
           Case{"ensemble --n 30 --width 6 --amplitude 1.5 --equilibration 1 --production 2 --save-every 3 --out " +
                    (dir / "ens").string(),
                "silo: --save-every = 3 must be <= --production = 2"},
           Case{"ensemble --n 30 --width 6 --amplitude 1.5 --equilibration 1 --production 2 --save-every 1 "
                "--threads 100000 --out " +
                    (dir / "ens").string(),
                "silo: --threads = 100000 must be an integer in [0, 1024]"},
           Case{"run " + tiny + " --threads 2000 --out " + (dir / "run").string(), "silo: --threads = 2000"},
       }) {
    SCOPED_TRACE(c.args);
    const auto r = test::run_silo(c.args + (c.args.starts_with("check") ? "" : " --quiet"));
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_THAT(r.err, StartsWith(c.message));
    EXPECT_EQ(test::count_lines(r.err), 1) << r.err;
  }
  for (const char* name : {"x.csv", "ens", "run"}) EXPECT_FALSE(fs::exists(dir / name)) << name;
  fs::remove_all(dir);
}

// "--seed 010" is ten (decimal), as in a scene, never octal eight.
TEST(ValidationCli, LeadingZerosAreDecimal) {
  const auto dir = test::temp_dir("octal");
  const std::string base = "deposit --n 30 --width 6 --quiet --out ";
  ASSERT_EQ(test::run_silo(base + (dir / "a.csv").string() + " --seed 010").exit_code, 0);
  ASSERT_EQ(test::run_silo(base + (dir / "b.csv").string() + " --seed 10").exit_code, 0);
  ASSERT_EQ(test::run_silo(base + (dir / "c.csv").string() + " --seed 8").exit_code, 0);
  EXPECT_EQ(test::slurp(dir / "a.csv"), test::slurp(dir / "b.csv"));
  EXPECT_NE(test::slurp(dir / "a.csv"), test::slurp(dir / "c.csv"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace silo
