// Ownership of files and resume integrity (docs/reliability.md, "Ownership of files" and "Resume
// integrity"), end to end through build/bin/silo: a study folder's record (OUT/.silo.files) decides
// what silo may replace or remove, and every file a resume reads is compared with its recorded
// digest.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/format.h"
#include "core/io/atomic_file.h"
#include "support/test_util.h"

namespace silo {
namespace {

namespace fs = std::filesystem;
using testing::HasSubstr;
using testing::Not;

test::Run_result silo(const std::string& args) { return test::run_silo_limited(args, 120); }

void put(const fs::path& p, const std::string& text) {
  std::ofstream f(p, std::ios::binary);
  f << text;
}

std::string host() {
  char buf[256] = {};
  ::gethostname(buf, sizeof buf - 1);
  return buf;
}

// Replaces field `k` (0-based, comma-separated) of line `line` (0-based) of `file` by its value plus `delta`.
void shift_field(const fs::path& file, std::size_t line, std::size_t k, double delta) {
  std::vector<std::string> lines;
  {
    std::istringstream in(test::slurp(file));
    for (std::string l; std::getline(in, l);) lines.push_back(l);
  }
  ASSERT_LT(line, lines.size());
  std::vector<std::string> f;
  std::stringstream s(lines[line]);
  for (std::string x; std::getline(s, x, ',');) f.push_back(x);
  ASSERT_LT(k, f.size());
  f[k] = format_double(std::stod(f[k]) + delta);
  std::string joined;
  for (std::size_t i = 0; i < f.size(); ++i) joined += (i ? "," : "") + f[i];
  lines[line] = joined;
  std::string text;
  for (const auto& l : lines) text += l + "\n";
  put(file, text);
}

// The first data line (not a comment) of a packing file, 0-based.
std::size_t first_disk_line(const fs::path& file) {
  std::istringstream in(test::slurp(file));
  std::size_t n = 0;
  for (std::string l; std::getline(in, l); ++n)
    if (!l.empty() && l[0] != '#' && l.find("id,") != 0) return n;
  return n;
}

class Ownership : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = test::temp_dir("ownership");
    std::string text = test::slurp(std::string(SILO_SOURCE_DIR) + "/data/scenes/tiny.toml");
    text.replace(text.find("enabled = true"), 14, "enabled = false");  // no figures: seconds saved
    scene = dir / "tiny.toml";
    put(scene, text);
    out = dir / "study";
  }
  void TearDown() override { fs::remove_all(dir); }
  test::Run_result run() { return silo("run " + scene.string() + " --out " + out.string() + " --quiet --threads 1"); }
  void finished_study() {
    const auto r = run();
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  fs::path dir, scene, out;
};

// ---- Ownership ---------------------------------------------------------------------

TEST_F(Ownership, RecordListsEveryFileTheStudyWroteWithItsDigest) {
  finished_study();
  const std::string record = test::slurp(out / ".silo.files");
  ASSERT_EQ(record.rfind("silo-files 1\n", 0), 0u) << record;
  std::size_t files = 0;
  for (const auto& [name, bytes] : test::folder_files(out)) {
    if (name == ".silo.files" || name == ".silo.lock") continue;
    ++files;
    EXPECT_THAT(record, HasSubstr("F " + io::content_hash(bytes) + " " + std::to_string(bytes.size()) + " " + name + "\n"))
        << name;
  }
  EXPECT_EQ(test::count_lines(record), static_cast<int>(files) + 1);  // the header and one line per file
}

TEST_F(Ownership, AUsersFileInTheAnalysisFolderSurvivesTheEndOfTheRun) {
  finished_study();
  fs::create_directories(out / "analysis");
  put(out / "analysis" / "notes.txt", "mine\n");
  finished_study();  // the rerun reaches the end, which removes the analysis caches
  EXPECT_EQ(test::slurp(out / "analysis" / "notes.txt"), "mine\n");
}

TEST_F(Ownership, AFileNamedLikeATemporaryIsNotRemovedForItsName) {
  finished_study();
  // The pattern of a dead process's temporary file (pid 4194303 is above Linux's pid_max default).
  const fs::path user = out / "ensembles" / (".notes.tmp." + host() + ".4194303.0");
  put(user, "mine\n");
  finished_study();
  EXPECT_EQ(test::slurp(user), "mine\n");
}

TEST_F(Ownership, NothingIsWrittenThroughALinkThatLeavesTheFolder) {
  finished_study();
  const fs::path outside = dir / "elsewhere.json";
  put(outside, "mine\n");
  fs::remove(out / "summary.json");
  fs::create_symlink(outside, out / "summary.json");
  const auto r = run();
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr("summary.json: leads out of the folder"));
  EXPECT_EQ(test::slurp(outside), "mine\n");
}

TEST_F(Ownership, ANonEmptyFolderThatIsNoStudyIsRefusedNamingWhatIsInTheWay) {
  fs::create_directories(out / "analysis");
  put(out / "analysis" / "notes.txt", "mine\n");
  put(out / "plan.md", "mine\n");
  const auto r = run();
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr("holds files silo did not write (analysis, plan.md)"));
  EXPECT_FALSE(fs::exists(out / "scene.toml"));
  EXPECT_FALSE(fs::exists(out / ".silo.files"));
  EXPECT_EQ(test::slurp(out / "analysis" / "notes.txt"), "mine\n");
}

TEST_F(Ownership, AFileSiloDidNotWriteIsNotReplaced) {
  finished_study();
  // summary.json taken out of the record: a file of someone else's at a name the study writes.
  std::string record = test::slurp(out / ".silo.files");
  const auto at = record.find(" summary.json\n");
  ASSERT_NE(at, std::string::npos);
  const auto start = record.rfind('\n', at) + 1;
  record.erase(start, at + 14 - start);
  put(out / ".silo.files", record);
  put(out / "summary.json", "mine\n");
  const auto r = run();
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr("summary.json: a file silo did not write"));
  EXPECT_EQ(test::slurp(out / "summary.json"), "mine\n");
}

TEST_F(Ownership, AStudyOfAnEarlierVersionIsAdoptedAndAnotherScenesIsRefusedUntouched) {
  finished_study();
  const auto before = test::folder_files(out);
  fs::remove(out / ".silo.files");  // as an earlier version left it
  fs::create_directories(out / "analysis");
  put(out / "analysis" / "notes.txt", "mine\n");
  finished_study();
  auto after = test::folder_files(out);
  EXPECT_EQ(after.at("analysis/notes.txt"), "mine\n");
  EXPECT_THAT(after.at(".silo.files"), HasSubstr("\nA\n"));
  after.erase(".silo.files");
  after.erase("analysis/notes.txt");
  auto expected = before;
  expected.erase(".silo.files");
  EXPECT_EQ(after, expected);  // the same study, byte for byte

  // Another scene in that folder: refused, and its scene.toml is not rewritten.
  std::string other = test::slurp(scene);
  other.replace(other.find("seed = 7"), 8, "seed = 8");
  put(scene, other);
  const std::string toml = test::slurp(out / "scene.toml");
  const auto r = run();
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr("holds a run of another scene"));
  EXPECT_EQ(test::slurp(out / "scene.toml"), toml);
}

TEST_F(Ownership, ACommandRefusesAnOutputThatIsOneOfItsInputs) {
  const fs::path p = dir / "p.csv";
  ASSERT_EQ(silo("deposit --n 20 --width 6 --seed 1 --quiet --out " + p.string()).exit_code, 0);
  const std::string bytes = test::slurp(p);
  fs::create_hard_link(p, dir / "q.csv");
  fs::create_symlink(p, dir / "link.csv");
  for (const std::string& args :
       {"view " + p.string() + " --out " + p.string(), "view " + p.string() + " --out " + (dir / "q.csv").string(),
        "view " + p.string() + " --out " + (dir / "link.csv").string(),
        "tap --in " + p.string() + " --amplitude 1.5 --taps 1 --quiet --out " + p.string(),
        "discharge --in " + p.string() + " --aperture 2 --quiet --out " + (dir / "q.csv").string()}) {
    const auto r = silo(args);
    EXPECT_EQ(r.exit_code, 1) << args << ": " << r.err;
    EXPECT_THAT(r.err, HasSubstr("is the input " + p.string() + " of this command")) << args;
    EXPECT_EQ(test::slurp(p), bytes) << args;
  }
}

// ---- Resume integrity --------------------------------------------------------------

class ResumeIntegrity : public Ownership {
 protected:
  // Changes a file of the finished study, then resumes: refused in one line naming the file.
  void expect_refused(const fs::path& file, const std::function<void()>& change) {
    finished_study();
    const std::string before = test::slurp(file);
    change();
    ASSERT_NE(test::slurp(file), before) << "the change changed nothing";
    const auto r = run();
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_THAT(r.err, HasSubstr(file.string() + ": changed since silo wrote it")) << r.err;
    EXPECT_EQ(test::count_lines(r.err), 1) << r.err;
  }
};

TEST_F(ResumeIntegrity, ACheckpointWithAnotherRngIsRefused) {
  const fs::path f = out / "ensembles" / "A1.5_r0" / "checkpoint.csv";
  expect_refused(f, [&] {
    std::string t = test::slurp(f);
    const auto at = t.find("# rng=") + 6;
    t[at] = t[at] == '0' ? '1' : '0';
    put(f, t);
  });
}

TEST_F(ResumeIntegrity, ACheckpointWithAnotherTapCountIsRefused) {
  const fs::path f = out / "ensembles" / "A1.5_r0" / "checkpoint.csv";
  expect_refused(f, [&] {
    std::string t = test::slurp(f);
    const auto at = t.find("# taps_done=6");
    ASSERT_NE(at, std::string::npos) << t.substr(0, 400);
    t.replace(at, 13, "# taps_done=5");
    put(f, t);
  });
}

TEST_F(ResumeIntegrity, ACheckpointWithADiskMovedIsRefused) {
  const fs::path f = out / "ensembles" / "A1.5_r0" / "checkpoint.csv";
  expect_refused(f, [&] { shift_field(f, first_disk_line(f) + 3, 1, 1e-3); });
}

TEST_F(ResumeIntegrity, AChangedValueInAChainsPhiHistoryIsRefused) {
  const fs::path f = out / "ensembles" / "A1.5_r0" / "phi_vs_tap.csv";
  expect_refused(f, [&] { shift_field(f, 3, 1, 1e-4); });
}

TEST_F(ResumeIntegrity, ADiskMovedBy1e7InADischargedPackingIsRefused) {
  const fs::path f = out / "discharges" / "A1.5" / "deposit_000004.discharge-D2.5.packing";
  expect_refused(f, [&] { shift_field(f, first_disk_line(f) + 5, 1, 1e-7); });
}

TEST_F(ResumeIntegrity, AnUnchangedFolderResumesToTheSameBytes) {
  finished_study();
  const auto before = test::folder_files(out);
  finished_study();
  EXPECT_EQ(test::folder_files(out), before);
}

}  // namespace
}  // namespace silo
