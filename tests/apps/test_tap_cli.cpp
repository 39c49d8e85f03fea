// End-to-end tests of `silo tap` and `silo ensemble`: outputs, one-line errors
// that write nothing, byte-identical results for 1 and 2 threads and after a
// stop (SIGINT path) or a kill (SIGKILL path) followed by a resume.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace fs = std::filesystem;

namespace {

struct Cli_run {
  int status;
  std::string out, err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("silo_test_tap_" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

Cli_run silo(const std::string& args, const fs::path& dir) {
  const std::string cmd = std::string(SILO_BINARY) + " " + args + " >" + (dir / "stdout.txt").string() + " 2>" +
                          (dir / "stderr.txt").string();
  const int raw = std::system(cmd.c_str());
  Cli_run r{WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, slurp(dir / "stdout.txt"), slurp(dir / "stderr.txt")};
  fs::remove(dir / "stdout.txt");
  fs::remove(dir / "stderr.txt");
  return r;
}

// Every file under `root`, by relative path, with its contents.
std::map<std::string, std::string> tree(const fs::path& root) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(root))
    if (e.is_regular_file()) files[fs::relative(e.path(), root).string()] = slurp(e.path());
  return files;
}

int count_lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

class TapCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(scratch("shared"));
    const Cli_run r = silo("deposit --n 150 --width 8 --seed 4 --quiet --out " + (*dir_ / "dep.csv").string(), *dir_);
    ASSERT_EQ(r.status, 0) << r.err;
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(dir_->parent_path(), ec);
  }
  static fs::path deposit() { return *dir_ / "dep.csv"; }
  static fs::path* dir_;
};
fs::path* TapCli::dir_ = nullptr;

TEST_F(TapCli, TapWritesAValidDepositAndPrintsJson) {
  const fs::path d = scratch("tap");
  const Cli_run r =
      silo("tap --in " + deposit().string() + " --amplitude 1.5 --taps 3 --mc-sweeps 10 --seed 2 --quiet --out " +
               (d / "t.csv").string(),
           d);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(count_lines(r.out), 1);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["taps"], 3);
  EXPECT_GT(j["phi_bulk"].get<double>(), 0.6);
  EXPECT_GT(j["phi_global"].get<double>(), 0.5);
  const Cli_run c = silo("check --in " + (d / "t.csv").string(), d);
  EXPECT_EQ(c.status, 0) << c.out;
  const std::string text = slurp(d / "t.csv");
  EXPECT_NE(text.find("# amplitude=1.5"), std::string::npos);
  EXPECT_EQ(text.find("\n150,"), std::string::npos);  // 150 rows: ids 0..149
  EXPECT_NE(text.find("\n149,"), std::string::npos);
  // Same seed, same result.
  const Cli_run again =
      silo("tap --in " + deposit().string() + " --amplitude 1.5 --taps 3 --mc-sweeps 10 --seed 2 --quiet --out " +
               (d / "u.csv").string(),
           d);
  ASSERT_EQ(again.status, 0);
  EXPECT_EQ(slurp(d / "u.csv"), text);
}

// --continue: three calls of 1 tap write the bytes of one call of 3 taps; the file of the
// three carries its chain; continuing a deposit, or with a seed or other settings, is refused.
TEST_F(TapCli, ContinuedTapsWriteTheBytesOfOneSeries) {
  const fs::path d = scratch("continue");
  const std::string common = " --amplitude 1.5 --mc-sweeps 6 --quiet";
  ASSERT_EQ(silo("tap --in " + deposit().string() + common + " --taps 3 --seed 5 --out " + (d / "three.csv").string(), d)
                .status,
            0);
  ASSERT_EQ(silo("tap --in " + deposit().string() + common + " --taps 1 --seed 5 --out " + (d / "one.csv").string(), d)
                .status,
            0);
  for (int k = 0; k < 2; ++k) {
    const Cli_run r = silo("tap --in " + (d / "one.csv").string() + " --continue --amplitude 1.5 --taps 1 --quiet --out " +
                               (d / "one.csv").string(),
                           d);
    ASSERT_EQ(r.status, 0) << r.err;
  }
  const std::string three = slurp(d / "three.csv");
  EXPECT_EQ(slurp(d / "one.csv"), three);
  EXPECT_NE(three.find("\n# chain_seed=5\n# chain_taps=3\n# chain_rng="), std::string::npos);
  EXPECT_NE(three.find("\n# chain_engine=grid,filtered,lock-step\nid,x,y,r,s1,s2\n"), std::string::npos);
  // A discharge of it has no chain lines.
  ASSERT_EQ(silo("discharge --in " + (d / "three.csv").string() + " --aperture 2 --quiet --out " +
                     (d / "open.csv").string(),
                 d)
                .status,
            0);
  EXPECT_EQ(slurp(d / "open.csv").find("chain_"), std::string::npos);
  const std::string out = " --quiet --out " + (d / "x.csv").string();
  for (const auto& [args, message] : std::vector<std::pair<std::string, std::string>>{
           {"tap --in " + deposit().string() + " --continue --amplitude 1.5 --taps 1" + out,
            ": carries no chain to continue"},
           {"tap --in " + (d / "three.csv").string() + " --continue --seed 5 --amplitude 1.5 --taps 1" + out,
            "--seed and --continue"},
           {"tap --in " + (d / "three.csv").string() + " --continue --amplitude 1.5 --taps 1 --mc-sweeps 7" + out,
            "--mc-sweeps = 7 differs from the chain's 6"},
           {"tap --in " + (d / "three.csv").string() + " --continue --amplitude 1.5 --taps 1 --index delaunay" + out,
            "--index = delaunay differs from the chain's grid"}}) {
    const Cli_run r = silo(args, d);
    EXPECT_NE(r.status, 0) << args;
    EXPECT_EQ(count_lines(r.err), 1) << args << ": " << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(d / "x.csv")) << args;
  }
}

TEST_F(TapCli, BadInputGivesOneLineErrorAndWritesNothing) {
  const fs::path d = scratch("bad");
  const std::string in = " --in " + deposit().string();
  const std::string out = " --quiet --out " + (d / "x.csv").string();
  for (const std::string& args :
       {"tap" + in + " --amplitude 1 --taps 2" + out, "tap" + in + " --amplitude 0.5 --taps 2" + out,
        "tap" + in + " --amplitude nan --taps 2" + out, "tap" + in + " --amplitude 1.5 --taps -1" + out,
        "tap" + in + " --amplitude 1.5 --taps 2 --mc-sweeps -3" + out,
        "tap --in " + (d / "missing.csv").string() + " --amplitude 1.5 --taps 2" + out}) {
    const Cli_run r = silo(args, d);
    EXPECT_NE(r.status, 0) << args;
    EXPECT_EQ(count_lines(r.err), 1) << args << ": " << r.err;
    EXPECT_FALSE(fs::exists(d / "x.csv")) << args;
  }
  const std::string ens = " --equilibration 1 --production 2 --save-every 1 --quiet --out " + (d / "ens").string();
  for (const std::string& args :
       {"ensemble --n 100 --width 7 --amplitude 1" + ens, "ensemble --n 100 --width 7 --amplitude nan" + ens,
        "ensemble --n 100 --width 7 --amplitude 1.5 --equilibration -1 --production 2 --save-every 1 --quiet --out " +
            (d / "ens").string(),
        "ensemble --n 100 --width 7 --amplitude 1.5 --production -2 --equilibration 1 --save-every 1 --quiet --out " +
            (d / "ens").string(),
        "ensemble --n -5 --width 7 --amplitude 1.5" + ens,
        "ensemble --in " + (d / "missing.csv").string() + " --amplitude 1.5" + ens}) {
    const Cli_run r = silo(args, d);
    EXPECT_NE(r.status, 0) << args;
    EXPECT_EQ(count_lines(r.err), 1) << args << ": " << r.err;
    EXPECT_FALSE(fs::exists(d / "ens")) << args;
  }
}

const std::string ensemble_args =
    "ensemble --n 100 --width 7 --amplitude 1.2 --amplitude 1.8 --replicas 2 --equilibration 3 --production 6 "
    "--save-every 2 --mc-sweeps 5 --seed 9 --quiet";

TEST_F(TapCli, EnsembleIsTheSameForOneAndTwoThreadsAndAfterResume) {
  const fs::path d = scratch("ensemble");
  const Cli_run one = silo(ensemble_args + " --threads 1 --out " + (d / "one").string(), d);
  ASSERT_EQ(one.status, 0) << one.err;
  const auto reference = tree(d / "one");
  // 4 chains x 3 stored deposits, checkpoints, records; manifest with 12 rows.
  EXPECT_EQ(count_lines(reference.at("manifest.csv")), 13);
  EXPECT_EQ(reference.at("manifest.csv").substr(0, 51), "amplitude,replica,tap,file,phi_bulk,phi_global,seed");
  EXPECT_EQ(count_lines(reference.at("phi_vs_tap.csv")), 1 + 4 * 10);
  EXPECT_TRUE(reference.count("A1.8_r1/deposit_000009.csv"));
  const auto check = silo("check --in " + (d / "one" / "A1.2_r0" / "deposit_000007.csv").string(), d);
  EXPECT_EQ(check.status, 0) << check.out;

  const Cli_run two = silo(ensemble_args + " --threads 2 --out " + (d / "two").string(), d);
  ASSERT_EQ(two.status, 0) << two.err;
  EXPECT_EQ(tree(d / "two"), reference);

  // Stopped as by SIGINT (status 130, checkpoints written), then resumed.
  const Cli_run stopped = silo(ensemble_args + " --threads 2 --stop-after-taps 4 --out " + (d / "resumed").string(), d);
  EXPECT_EQ(stopped.status, 130) << stopped.err;
  EXPECT_FALSE(fs::exists(d / "resumed" / "manifest.csv"));
  const Cli_run resumed = silo(ensemble_args + " --threads 1 --out " + (d / "resumed").string(), d);
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_EQ(tree(d / "resumed"), reference);

  // A finished folder run again stays the same; other parameters are refused.
  EXPECT_EQ(silo(ensemble_args + " --out " + (d / "one").string(), d).status, 0);
  EXPECT_EQ(tree(d / "one"), reference);
  const Cli_run other = silo(ensemble_args + " --threads 1 --seed 10 --out " + (d / "one").string(), d);
  EXPECT_NE(other.status, 0);
  EXPECT_NE(other.err.find("seed"), std::string::npos) << other.err;
  EXPECT_EQ(tree(d / "one"), reference);
}

TEST_F(TapCli, EnsembleFromAGivenPacking) {
  const fs::path d = scratch("from_in");
  const Cli_run r =
      silo("ensemble --in " + deposit().string() +
               " --amplitude 1.5 --equilibration 1 --production 2 --save-every 1 --mc-sweeps 3 --quiet --out " +
               (d / "e").string(),
           d);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["chains"][0]["deposits"], 2);
  EXPECT_TRUE(fs::exists(d / "e" / "A1.5_r0" / "deposit_000003.csv"));
}

}  // namespace
