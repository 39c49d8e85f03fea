// Faults and misuse, end to end through build/bin/silo (docs/reliability.md):
// outputs that are not plain files, work without bound, inputs every reader
// checks alike, folders that two runs or stale inputs could corrupt, Ctrl-C in
// the discharge phase, and user errors that must not look like internal ones.
// Every command runs under `timeout`, so a regression to a hang fails instead
// of stalling the suite.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/format.h"
#include "core/io/folder_lock.h"
#include "core/io/packing_io.h"
#include "support/test_util.h"

namespace silo {
namespace {

namespace fs = std::filesystem;
using testing::HasSubstr;
using testing::Not;

const std::string tiny = std::string(SILO_SOURCE_DIR) + "/data/scenes/tiny.toml";

// `silo ARGS` under a 60 s limit (a hang ends as exit 137).
test::Run_result silo(const std::string& args) { return test::run_silo_limited(args, 60); }

void write_text(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

// A packing file from rows "x,y,r" (no supports), width W, aperture D.
fs::path packing_file(const fs::path& p, double W, double D, const std::vector<std::string>& rows) {
  std::string t =
      "# silo-packing 1\n# width=" + format_double(W) + " aperture=" + format_double(D) + "\nid,x,y,r,s1,s2\n";
  for (std::size_t i = 0; i < rows.size(); ++i) t += std::to_string(i) + "," + rows[i] + ",,\n";
  write_text(p, t);
  return p;
}

std::string host() {
  char buf[256] = {};
  ::gethostname(buf, sizeof buf - 1);
  return buf;
}

pid_t finished_process() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  int status = 0;
  ::waitpid(child, &status, 0);
  return child;
}

class Reliability : public ::testing::Test {
 protected:
  void SetUp() override { dir = test::temp_dir("reliab"); }
  void TearDown() override { fs::remove_all(dir); }
  fs::path deposit(const std::string& name, int seed = 1) {
    const fs::path p = dir / name;
    const auto r = silo("deposit --n 30 --width 6 --seed " + std::to_string(seed) + " --quiet --out " + p.string());
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return p;
  }
  fs::path dir;
};

// ---- Class 1: outputs that are not plain files ---------------------------------

TEST_F(Reliability, FifoOutputIsRefusedAndStaysAFifo) {
  const fs::path fifo = dir / "pipe.csv";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  const auto r = silo("deposit --n 10 --width 4 --quiet --out " + fifo.string());
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr(fifo.string() + ": is a FIFO, not a regular file"));
  EXPECT_TRUE(fs::is_fifo(fifo));
}

TEST_F(Reliability, SymlinkOutputIsWrittenThrough) {
  fs::create_directories(dir / "store");
  fs::create_symlink(dir / "store" / "real.csv", dir / "link.csv");
  const auto r = silo("deposit --n 10 --width 4 --quiet --out " + (dir / "link.csv").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::is_symlink(dir / "link.csv"));
  EXPECT_EQ(io::read_packing(dir / "store" / "real.csv").size(), 10u);
}

// ---- Class 3: work without bound -----------------------------------------------

TEST_F(Reliability, AnalyzeRefusesARhoThatWouldBuildBillionsOfCells) {
  const fs::path d = deposit("d.csv");
  for (const char* family : {"rings", "cone-rings", "column --aperture 2"}) {
    const auto r = silo(std::string("analyze --family ") + family + " --rho 1e-9 --out " + (dir / "x.csv").string() +
                        " " + d.string());
    EXPECT_EQ(r.exit_code, 1) << family << ": " << r.err;
    EXPECT_THAT(r.err, HasSubstr("--rho: 1e-09 gives")) << family;
    EXPECT_THAT(r.err, HasSubstr("(at most 100000)")) << family;
    EXPECT_FALSE(fs::exists(dir / "x.csv"));
  }
}

// ---- Class 4: the same input checks in every command ---------------------------

TEST_F(Reliability, EveryReaderRefusesADiskFarOutsideTheContainer) {
  const fs::path far = packing_file(dir / "far.csv", 6, 0, {"0.5,0.5,0.5", "1e308,0.5,0.5"});
  const std::string f = far.string(), o = (dir / "o").string();
  for (const std::string& cmd :
       {"analyze --family rings --out " + o + ".csv " + f, "arches --in " + f, "export --in " + f + " --out " + o,
        "plot-packing --in " + f + " --out " + o + ".png", "view " + f + " --out " + o + ".html",
        "tap --in " + f + " --amplitude 1.5 --taps 1 --quiet --out " + o + ".csv",
        "ensemble --in " + f + " --amplitude 1.5 --equilibration 1 --production 2 --save-every 1 --quiet --out " + o}) {
    const auto r = silo(cmd);
    EXPECT_EQ(r.exit_code, 1) << cmd << "\n" << r.err;
    EXPECT_THAT(r.err, HasSubstr(f + ": disk 1")) << cmd;
    EXPECT_LT(r.err.size(), 300u) << cmd;
    EXPECT_FALSE(fs::exists(o + ".csv") || fs::exists(o + ".png") || fs::exists(o + ".html") || fs::exists(o + ".dump"))
        << cmd;
  }
}

TEST_F(Reliability, EnsembleRefusesADiskThroughAWall) {
  const fs::path bad = packing_file(dir / "wall.csv", 6, 0, {"0.5,0.5,0.5", "5.9,0.5,0.5"});
  const auto r =
      silo("ensemble --in " + bad.string() +
           " --amplitude 1.5 --equilibration 1 --production 2 --save-every 1 --quiet --out " + (dir / "e").string());
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr("disk 1 crosses the right wall by 0.4"));
  EXPECT_FALSE(fs::exists(dir / "e" / "manifest.csv"));
}

TEST_F(Reliability, SmallDemOverlapsAreAnalysedButNotMoved) {
  const fs::path dem = packing_file(dir / "dem.csv", 6, 0, {"1,0.5,0.5", "1.995,0.5,0.5", "3,0.5,0.5"});
  auto r = silo("analyze --family rings --out " + (dir / "dem_rings.csv").string() + " " + dem.string());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  r = silo("tap --in " + dem.string() + " --amplitude 1.5 --taps 1 --quiet --out " + (dir / "t.csv").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("disks 0 and 1 overlap by 0.005 (tolerance 1e-09)"));
}

TEST_F(Reliability, AnalyzeRefusesPackingsOfDifferentApertures) {
  const fs::path a = packing_file(dir / "a.csv", 6, 2, {"0.5,0.5,0.5"});
  const fs::path b = packing_file(dir / "b.csv", 6, 3, {"0.5,0.5,0.5"});
  const auto r =
      silo("analyze --family column --out " + (dir / "c.csv").string() + " " + a.string() + " " + b.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr(b.string() + ": aperture 3 differs from 2 of " + a.string()));
  EXPECT_FALSE(fs::exists(dir / "c.csv"));
}

TEST_F(Reliability, EnsembleThatWouldStoreNothingIsRefused) {
  const auto r = silo(
      "ensemble --n 20 --width 5 --amplitude 1.5 --equilibration 1 --production 2 --save-every 3 "
      "--quiet --out " +
      (dir / "e").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("save-every"));
  EXPECT_THAT(r.err, HasSubstr("3"));
  EXPECT_FALSE(fs::exists(dir / "e" / "ensemble.json"));
}

// ---- Class 5: folders that two runs or stale inputs could corrupt ---------------

TEST_F(Reliability, SecondRunOnAFolderInUseIsRefusedBeforeItTouchesIt) {
  const fs::path out = dir / "run";
  {
    const io::Folder_lock held(out);  // as a first `silo run` holds it
    for (const std::string& cmd :
         {"run " + tiny + " --quiet --out " + out.string(),
          "ensemble --n 20 --width 5 --amplitude 1.5 --equilibration 1 --production 2 "
          "--save-every 1 --quiet --out " +
              out.string(),
          "discharge-ensemble --in " + deposit("d.csv").string() + " --aperture 2 --quiet --out " + out.string()}) {
      const auto r = silo(cmd);
      EXPECT_EQ(r.exit_code, 1) << cmd;
      EXPECT_THAT(r.err, HasSubstr(out.string() + ": in use by another silo process (pid " +
                                   std::to_string(::getpid()) + " on " + host() + ")"))
          << cmd;
    }
    EXPECT_FALSE(fs::exists(out / "scene.toml"));
    EXPECT_FALSE(fs::exists(out / "ensemble.json"));
  }
  const auto r = silo("run " + tiny + " --quiet --out " + out.string());
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

TEST_F(Reliability, RunClearsTemporariesOfKilledRunsKeepsLiveOnesNamesTheChangedKeyAndRecordsRelativePaths) {
  const fs::path out = dir / "run";
  fs::create_directories(out / "ensembles");
  fs::create_directories(out / "discharges" / "A1.5");
  const std::string dead = std::to_string(finished_process()), me = std::to_string(::getpid());
  const fs::path stale_top = out / (".summary.json.tmp." + host() + "." + dead + ".0");
  const fs::path stale_discharge = out / "discharges" / "A1.5" / (".x.packing.tmp." + host() + "." + dead + ".4");
  const fs::path live = out / "ensembles" / (".manifest.csv.tmp." + host() + "." + me + ".0");
  // A file of the same pattern that the folder's record did not announce is not silo's: kept.
  const fs::path unannounced = out / "ensembles" / (".notes.csv.tmp." + host() + "." + dead + ".0");
  for (const auto& f : {stale_top, stale_discharge, live, unannounced}) write_text(f, "partial");
  // The record as a killed run leaves it: each temporary announced before it was created.
  std::string record = "silo-files 1\n";
  for (const auto& f : {stale_top, stale_discharge, live}) record += "T " + fs::relative(f, out).generic_string() + "\n";
  write_text(out / ".silo.files", record);
  auto r = silo("run " + tiny + " --quiet --out " + out.string() + "/./");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(fs::exists(stale_top));
  EXPECT_FALSE(fs::exists(stale_discharge));
  EXPECT_TRUE(fs::exists(live)) << "a live process's temporary file was deleted";
  EXPECT_TRUE(fs::exists(unannounced)) << "a file was removed for its name";

  // Manifests name the deposits relative to their own folder, however --out was typed.
  const std::string manifest = test::slurp(out / "discharges" / "A1.5" / "discharge-D2.5.csv");
  EXPECT_THAT(manifest, HasSubstr("\n../../ensembles/A1.5_r0/deposit_000004.csv,2.5,"));
  EXPECT_THAT(manifest, Not(HasSubstr(dir.string())));

  std::string text = test::slurp(tiny);
  text.replace(text.find("seed = 7"), 8, "seed = 8");
  write_text(dir / "other.toml", text);
  r = silo("run " + (dir / "other.toml").string() + " --quiet --out " + out.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("holds a run of another scene (key 'run.seed' was 7, now 8 in "));
}

TEST_F(Reliability, DischargeEnsembleResumeChecksWhatItsResultsDependOn) {
  const fs::path d1 = deposit("d1.csv", 1), d2 = deposit("d2.csv", 2);
  const fs::path out = dir / "dis";
  const std::string in = " --in " + d1.string() + " " + d2.string() + " --aperture 2 --quiet --out " + out.string();
  auto r = silo("discharge-ensemble" + in);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string manifest = test::slurp(out / "discharge-D2.csv");
  EXPECT_THAT(manifest, HasSubstr("\n../d1.csv,2,"));
  r = silo("discharge-ensemble" + in);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("\"resumed\":2"));
  // The same files named another way: the same manifest.
  r = silo("discharge-ensemble --in " + (dir / "." / "d1.csv").string() + " " + (dir.string() + "//d2.csv") +
           " --aperture 2 --quiet --out " + out.string() + "/");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(test::slurp(out / "discharge-D2.csv"), manifest);

  r = silo("discharge-ensemble" + in + " --seed 2");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("made with other inputs: the seed was '1', now '2'"));
  r = silo("discharge-ensemble" + in + " --delta 0.02");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("delta was '0.0062', now '0.02'"));
  r = silo("discharge-ensemble --in " + d2.string() + " " + d1.string() + " --aperture 2 --quiet --out " +
           out.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("the deposit's position in the list"));
  fs::copy_file(d2, d1, fs::copy_options::overwrite_existing);
  r = silo("discharge-ensemble" + in);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("the deposit file's content (hash)"));
}

// ---- Class 6: Ctrl-C in the discharge phase --------------------------------------

TEST_F(Reliability, CtrlCDuringTheDischargesStopsNonZeroAndResumes) {
  // One short tap, then a discharge through a wide aperture that takes seconds.
  write_text(dir / "drain.toml",
             "[container]\nwidth = 20.0\naperture = 7.0\n[particles]\ncount = 1500\n[deposition]\ndelta = 0.01\n"
             "[tapping]\namplitudes = [1.1]\nmc_sweeps = 0\nequilibration_taps = 0\nproduction_taps = 1\n"
             "save_every = 1\n[run]\nseed = 3\nthreads = 1\nname = \"drain\"\n[figures]\nenabled = false\n");
  const fs::path out = dir / "drain", err = dir / "err.txt", rc = dir / "rc.txt";
  // Progress goes to a file (not a terminal); SIGINT once the tapping is done (the discharge follows).
  const std::string script =
      "timeout -s KILL 120 " + std::string(SILO_BINARY) + " run " + (dir / "drain.toml").string() + " --out " +
      out.string() + " 2>" + err.string() + " & p=$!\nfor i in $(seq 1200); do grep -q '^ensemble: done' " +
      err.string() + " && break; sleep 0.05; done\nsleep 0.3\nkill -INT $p\nwait $p\necho $? >" + rc.string() + "\n";
  write_text(dir / "script.sh", script);
  ASSERT_EQ(std::system(("bash " + (dir / "script.sh").string()).c_str()), 0);
  const std::string log = test::slurp(err);
  ASSERT_THAT(log, HasSubstr("ensemble: done")) << log;
  EXPECT_EQ(std::stoi(test::slurp(rc)), 130) << log;
  EXPECT_THAT(log, HasSubstr("run the same command again to resume")) << log;
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  for (const auto& e : fs::recursive_directory_iterator(out / "discharges"))
    EXPECT_NE(e.path().extension(), ".packing") << "a discharge cut by the stop was written: " << e.path();
  const auto resumed = silo("run " + (dir / "drain.toml").string() + " --quiet --out " + out.string());
  EXPECT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_TRUE(fs::exists(out / "summary.json"));
}

// ---- Class 7: user errors are not internal errors --------------------------------

TEST_F(Reliability, RunOutThatCannotBeAFolderIsAUserError) {
  write_text(dir / "file", "x");
  for (const std::string& out : {(dir / "file").string(), (dir / "file" / "sub").string(),
                                 (dir / std::string(300, 'n')).string(), std::string("/proc/silo-cannot-create")}) {
    const auto r = silo("run " + tiny + " --quiet --out " + out);
    EXPECT_EQ(r.exit_code, 1) << out << ": " << r.err;
    EXPECT_THAT(r.err, HasSubstr("cannot create folder")) << out;
    EXPECT_THAT(r.err, Not(HasSubstr("internal error"))) << out;
  }
}

TEST_F(Reliability, CheckNamesTheDisksAndPrintsAmountsExactly) {
  const fs::path p = packing_file(dir / "o.csv", 6, 0, {"0.5,0.5,0.5", "1.4999999999999991,0.5,0.5"});
  auto r = silo("check --tolerance 0 --in " + p.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("invalid packing: overlap 8.881784197001252e-16 between disks 0 and 1 (tolerance 0)"));
  const fs::path far = packing_file(dir / "far.csv", 6, 0, {"0.5,0.5,0.5", "1e308,0.5,0.5"});
  r = silo("check --in " + far.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("overlap 1e+308 of disk 1 with the container"));
  EXPECT_LT(r.err.size(), 200u);
}

TEST_F(Reliability, HugeFieldsAreNotEchoedWhole) {
  const fs::path p = packing_file(dir / "huge.csv", 6, 0, {std::string(5'000'000, '7') + "x,0.5,0.5"});
  auto r = silo("check --in " + p.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("[5000001 characters]"));
  EXPECT_LT(r.err.size(), 400u);
  r = silo("deposit --n 10 --width 5 --out " + (dir / "x.csv").string() + " --index " + std::string(100'000, 'z'));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("[100002 characters]"));
  EXPECT_LT(r.err.size(), 400u) << r.err.substr(0, 400);
}

}  // namespace
}  // namespace silo
