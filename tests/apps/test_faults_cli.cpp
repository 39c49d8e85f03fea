// Faults of round three (docs/reliability.md, "Faults, round three"), end to end through
// build/bin/silo: inputs that have no end, resource limits (ulimit), values the engine cannot
// finish, and the smaller misuses. Every command runs under `timeout -s KILL`, so a regression to
// a hang fails (exit 137) instead of stalling the suite.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "support/test_util.h"

namespace silo {
namespace {

namespace fs = std::filesystem;
using testing::HasSubstr;

const std::string tiny = std::string(SILO_SOURCE_DIR) + "/data/scenes/tiny.toml";

// `silo ARGS` killed after `seconds` (a hang ends as exit 137).
test::Run_result silo(const std::string& args, int seconds = 60) { return test::run_silo_limited(args, seconds); }

class Faults : public ::testing::Test {
 protected:
  void SetUp() override { dir = test::temp_dir("faults"); }
  void TearDown() override { fs::remove_all(dir); }
  fs::path deposit(const std::string& name) {
    const fs::path p = dir / name;
    const auto r = silo("deposit --n 30 --width 6 --seed 1 --quiet --out " + p.string());
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return p;
  }
  fs::path dir;
};

// ---- Inputs without an end: devices and FIFOs ------------------------------------

// Every command that reads a file, with INPUT where the file goes. A FIFO without a writer used
// to block the open forever; /dev/zero and /dev/urandom were read without limit (1.2 GB in 6 s).
std::vector<std::string> reading_commands(const fs::path& dir) {
  const std::string out = (dir / "out").string();
  const fs::path series = dir / "series.csv";
  {  // long enough for silo stats (at least 10 values), so that the deposits are read
    std::ofstream f(series);
    f << "tap,phi\n";
    for (int t = 0; t < 12; ++t) f << t << "," << (t % 2 ? "0.81" : "0.8") << "\n";
  }
  return {
      "check --in INPUT",
      "run INPUT --out " + out,
      "view INPUT --out " + out + ".html",
      "stats --in INPUT --column phi",
      "stats --in " + series.string() + " --column phi --deposits INPUT",
      "discharge-ensemble --manifest INPUT --aperture 2 --out " + out,
      "analyze --family rings --rho 1 --out " + out + ".csv INPUT",
      "arches --in INPUT",
      "tap --in INPUT --amplitude 1.5 --taps 1 --out " + out + ".csv",
  };
}

std::string with_input(std::string command, const std::string& input) {
  return command.replace(command.find("INPUT"), 5, input);
}

TEST_F(Faults, EveryReaderRefusesAFifoAtOnceNamingIt) {
  const fs::path fifo = dir / "pipe.csv";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  for (const auto& command : reading_commands(dir)) {
    const auto r = silo(with_input(command, fifo.string()), 10);
    EXPECT_EQ(r.exit_code, 1) << command << ": " << r.err;
    EXPECT_EQ(r.err, "silo: " + fifo.string() + ": is a FIFO, not a regular file; refusing to read it (give a regular file)\n")
        << command;
    EXPECT_TRUE(fs::is_fifo(fifo));
    EXPECT_FALSE(fs::exists(dir / "out")) << command;
  }
}

TEST_F(Faults, EveryReaderRefusesEndlessDevicesNamingThem) {
  for (const std::string device : {"/dev/zero", "/dev/urandom"})
    for (const auto& command : reading_commands(dir)) {
      const auto r = silo(with_input(command, device), 10);
      EXPECT_EQ(r.exit_code, 1) << command << ": " << r.err;
      EXPECT_EQ(r.err, "silo: " + device + ": is a character device, not a regular file; refusing to read it (give a regular file)\n")
          << command;
      EXPECT_FALSE(fs::exists(dir / "out")) << command;
    }
}


// ---- Resource limits: ulimit -f, ulimit -v ---------------------------------------

// `silo ARGS` under `ulimit LIMIT` (dash: -f counts 512-byte blocks, -v KiB).
test::Run_result limited(const std::string& limit, const std::string& args) {
  return test::run_silo_with_prefix("timeout -s KILL 120 sh -c 'ulimit " + limit + "; exec \"$0\" \"$@\"' ", args);
}

// Temporary files of the atomic writes (".NAME.tmp.HOST.PID.K") anywhere under `dir`.
std::vector<std::string> temporaries(const fs::path& dir) {
  std::vector<std::string> found;
  if (!fs::exists(dir)) return found;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename().string().find(".tmp.") != std::string::npos) found.push_back(e.path().string());
  return found;
}

// The lines of `err` that are not warnings.
std::vector<std::string> error_lines(const std::string& err) {
  std::vector<std::string> lines;
  std::size_t from = 0;
  for (std::size_t end; (end = err.find('\n', from)) != std::string::npos; from = end + 1) {
    const std::string line = err.substr(from, end - from);
    if (line.find(": warning: ") == std::string::npos) lines.push_back(line);
  }
  return lines;
}

// Beyond the file size limit the kernel sent SIGXFSZ, which ended the tool without a word and
// left its temporary file; now the write fails with EFBIG, named, and the temporary is removed.
TEST_F(Faults, FileSizeLimitIsReportedNamingTheFileAndLeavesNoTemporary) {
  const fs::path out = dir / "big.csv";
  const auto r = limited("-f 2", "deposit --n 500 --width 10 --quiet --out " + out.string());
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(r.err, "silo: " + out.string() + ": cannot write: File too large (beyond the file size limit: ulimit -f)\n");
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(temporaries(dir), std::vector<std::string>{});
  // A study under the limit fails in one line naming a file, and leaves no temporary either.
  const fs::path study = dir / "study";
  const auto s = limited("-f 16", "run " + tiny + " --quiet --out " + study.string());
  EXPECT_EQ(s.exit_code, 1) << s.err;
  ASSERT_EQ(error_lines(s.err).size(), 1u) << s.err;
  EXPECT_THAT(s.err, HasSubstr(": cannot write: File too large (beyond the file size limit: ulimit -f)"));
  EXPECT_THAT(s.err, HasSubstr(study.string() + "/"));
  EXPECT_EQ(temporaries(study), std::vector<std::string>{});
}

// Under ulimit -v every stage that runs out of address space ends in one line (a thread that
// cannot start, an allocation, a figure), never a signal: the figures used to die in fontconfig
// with SIGSEGV between about 50 and 70 MB.
TEST_F(Faults, AddressSpaceLimitsEndEveryStageInOneLine) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer reserves terabytes of address space: no build under it starts below ulimit -v";
#endif
  int failed = 0, finished = 0;
  for (int mb = 40; mb <= 200; mb += 8) {
    const fs::path study = dir / ("v" + std::to_string(mb));
    const auto r = limited("-v " + std::to_string(mb * 1024), "run " + tiny + " --quiet --out " + study.string());
    ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 1) << mb << " MB: exit " << r.exit_code << ": " << r.err;
    if (r.exit_code == 0) {
      ++finished;
      continue;
    }
    ++failed;
    const auto lines = error_lines(r.err);
    ASSERT_EQ(lines.size(), 1u) << mb << " MB: " << r.err;
    EXPECT_EQ(lines[0].rfind("silo: ", 0), 0u) << mb << " MB";
    EXPECT_TRUE(lines[0].find("out of memory") != std::string::npos ||
                lines[0].find("cannot start a thread") != std::string::npos)
        << mb << " MB: " << lines[0];
    EXPECT_EQ(temporaries(study), std::vector<std::string>{}) << mb << " MB";
  }
  EXPECT_GT(failed, 0);  // the sweep reaches the limits it is about
  EXPECT_GT(finished, 0);
  // A request larger than the limit ends at the allocation, in one line.
  const auto big = limited("-v 200000", "deposit --n 10000000 --width 3000 --quiet --out " + (dir / "d.csv").string());
  EXPECT_EQ(big.exit_code, 1) << big.err;
  EXPECT_EQ(big.err.rfind("silo: out of memory (", 0), 0u) << big.err;
  EXPECT_EQ(test::count_lines(big.err), 1);
}

// ---- Values the engine cannot finish ----------------------------------------------

// Each used to hang (a step below the rounding of the coordinates, a sampler that never accepts)
// or to write a packing the other commands refuse; each is refused at once, naming the flag.
TEST_F(Faults, ValuesTheEngineCannotFinishAreRefusedNamingTheFlag) {
  const std::string out = " --quiet --out " + (dir / "d.csv").string();
  const std::string gaussian = "deposit --n 30 --width 6 --distribution gaussian --radius-min 0.4 --radius-max 0.6 ";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"deposit --n 30 --width 6 --delta 1e-17", "--delta = 1e-17 must be >= 1e-06 (the work of a deposit grows as 1/delta"},
      {"deposit --n 30 --width 6 --delta 1e-300", "--delta = 1e-300 must be >= 1e-06"},
      {"tap --in " + deposit("p.csv").string() + " --amplitude 1.5 --taps 1 --delta 1e-17",
       "--delta = 1e-17 must be >= 1e-06"},
      {gaussian + "--radius 0.5 --sigma 1e-300", "--sigma = 1e-300 must be >= 1e-10"},
      {gaussian + "--radius 1e300 --sigma 0.05",
       "--radius = 1e+300 must lie within 1000 --sigma = 50 of [0.4, 0.6] (further out nearly every radius drawn is rejected"},
      {"deposit --n 30 --width 6 --fill-fraction 1e-308", "--fill-fraction = 1e-308 must be >= 2.3"},
      {"deposit --n 30 --width 6 --distribution bidisperse --radius2 1e-308 --fraction2 0.5",
       "--radius2 = 1e-308 must be >= 1e-06 (four orders above the contact band"},
      {"deposit --n 30 --width 2e15", "--width = 2e+15 must be <= 1745144855606.0671 (2^48 delta"},
  };
  for (const auto& [command, message] : cases) {
    const auto r = silo(command + out, 20);
    EXPECT_EQ(r.exit_code, 1) << command << ": " << r.err;
    EXPECT_THAT(r.err, HasSubstr(message)) << command;
    EXPECT_EQ(test::count_lines(r.err), 1) << command;
    EXPECT_FALSE(fs::exists(dir / "d.csv")) << command;
  }
  // The same bounds in a scene, with the scene's keys, before anything is written.
  std::string scene = test::slurp(tiny);
  scene.replace(scene.find("delta = 0.01"), 12, "delta = 1e-17");
  std::ofstream(dir / "s.toml") << scene;
  const auto r = silo("run " + (dir / "s.toml").string() + " --out " + (dir / "o").string(), 20);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr("s.toml: deposition.delta = 1e-17 must be >= 1e-06"));
  EXPECT_FALSE(fs::exists(dir / "o"));
}

// At the bounds the engine finishes: a step of 1e-6, a filling 1e11 diameters high, a gaussian
// whose mean lies 9 sigma beyond its range, disks of radius 1e-6.
TEST_F(Faults, ValuesAtTheBoundsFinish) {
  for (const std::string args : {"--n 5 --width 4 --delta 1e-6", "--n 30 --width 6 --fill-fraction 1e-11",
                                 "--n 30 --width 6 --distribution gaussian --radius 0.6449 --sigma 0.005 "
                                 "--radius-min 0.4 --radius-max 0.6",
                                 "--n 30 --width 6 --distribution bidisperse --radius2 1e-6 --fraction2 0.3"}) {
    const fs::path out = dir / "d.csv";
    const auto r = silo("deposit " + args + " --quiet --out " + out.string(), 120);
    EXPECT_EQ(r.exit_code, 0) << args << ": " << r.err;
    EXPECT_EQ(silo("check --in " + out.string()).exit_code, 0) << args;
    fs::remove(out);
  }
}

// Disks of radius 1e-308 on top of each other overlap by 2e-308, inside any tolerance: `check`
// called them valid. A disk whose center lies inside another is never a packing.
TEST_F(Faults, CheckRefusesADiskWhoseCenterLiesInsideAnother) {
  const fs::path p = dir / "nested.csv";
  std::ofstream(p) << "# silo-packing 1\n# width=4 aperture=0\nid,x,y,r,s1,s2\n"
                      "0,1,0.5,0.5,base,\n1,3,1e-308,1e-308,base,\n2,3,1e-308,1e-308,base,\n";
  const auto r = silo("check --in " + p.string());
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(r.err, "silo: " + p.string() +
                       ": invalid packing: the center of disk 1 lies inside disk 2 (radii 1e-308 and 1e-308) "
                       "(tolerance 1e-09)\n");
  EXPECT_THAT(r.out, HasSubstr("\"nested\":[1,2]"));
  EXPECT_THAT(r.out, HasSubstr("\"valid\":false"));
}

// ---- Smaller ones -------------------------------------------------------------------

// An empty text is a shell's unset variable, never a choice: `--distribution ''` was mono,
// `run --out ''` the default folder, `export --out ''` wrote ".dump" and ".vtp" here.
TEST_F(Faults, EmptyTextsAreRefusedNamingTheOption) {
  const std::string p = deposit("p.csv").string();
  for (const auto& [command, name] : std::vector<std::pair<std::string, std::string>>{
           {"deposit --n 30 --width 6 --distribution '' --out " + (dir / "q.csv").string(), "--distribution"},
           {"deposit --n 30 --width 6 --out ''", "--out"},
           {"export --in " + p + " --out ''", "--out"},
           {"run " + tiny + " --out ''", "--out"},
           {"view " + p + " --out ''", "--out"}}) {
    const auto r = silo(command);
    EXPECT_EQ(r.exit_code, 1) << command << ": " << r.err;
    EXPECT_THAT(r.err, HasSubstr(name + " = '' must not be empty")) << command;
  }
  EXPECT_FALSE(fs::exists(dir / "q.csv"));
  EXPECT_FALSE(fs::exists(".dump"));
  EXPECT_FALSE(fs::exists(".vtp"));
}

// A command refused after it took its folder's lock removes the folder it created (it used to
// leave NEW/.silo.lock alone in it); a folder that existed keeps its lock file.
TEST_F(Faults, ARefusedCommandLeavesNoFolderBehind) {
  const fs::path fresh = dir / "new";
  const auto r = silo("discharge-ensemble --in " + (dir / "missing.csv").string() + " --aperture 2 --out " + fresh.string());
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_FALSE(fs::exists(fresh));
  const fs::path p = deposit("p.csv");
  const auto s = silo("discharge-ensemble --in " + p.string() + " --aperture 20 --out " + fresh.string());
  EXPECT_EQ(s.exit_code, 1) << s.err;
  EXPECT_FALSE(fs::exists(fresh));
}

// A second writer inside a running study's folder (or a study around a running writer) is
// refused at once: the lock covers the folders above and below.
TEST_F(Faults, TheFolderLockCoversSubfolders) {
  const fs::path study = dir / "study";
  fs::create_directories(study / "ensembles");
  const std::string holder = "exec 9>" + (study / ".silo.lock").string() + "; flock -x 9; ";
  // A shell holds the study's lock as a running `silo run` would.
  const std::string inside = "ensemble --n 30 --width 6 --amplitude 1.5 --equilibration 1 --production 2 "
                             "--save-every 1 --quiet --out " + (study / "ensembles").string();
  const auto r = test::run_silo_with_prefix("sh -c '" + holder + "exec \"$0\" \"$@\"' ", inside);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr((study / "ensembles").string() + ": lies inside " + fs::weakly_canonical(study).string() +
                               ", in use by another silo process"));
  EXPECT_FALSE(fs::exists(study / "ensembles" / "manifest.csv"));
  // The other way round: a writer holds a subfolder, a run on the folder around it is refused.
  const std::string sub = "exec 9>" + (study / "ensembles" / ".silo.lock").string() + "; flock -x 9; ";
  const auto s = test::run_silo_with_prefix("sh -c '" + sub + "exec \"$0\" \"$@\"' ",
                                            "run " + tiny + " --quiet --out " + study.string());
  EXPECT_EQ(s.exit_code, 1) << s.err;
  EXPECT_THAT(s.err, HasSubstr(study.string() + ": holds " + fs::weakly_canonical(study / "ensembles").string() +
                               ", in use by another silo process"));
  // Without holders both run.
  EXPECT_EQ(silo(inside).exit_code, 0);
}

}  // namespace
}  // namespace silo
