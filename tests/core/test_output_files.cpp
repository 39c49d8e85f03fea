// Outputs that are not plain files (docs/reliability.md): a device, a FIFO or a
// folder is refused and left as it was; a symbolic link is written through; a
// target name near the length limit still gets a temporary file; temporary
// files of a killed process are removed, those of a live one kept; one writer
// per folder; messages never echo a huge field whole; a deposition honours a
// stop request.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <string>

#include "core/deposition.h"
#include "core/error.h"
#include "core/format.h"
#include "core/io/atomic_file.h"
#include "core/io/background_writer.h"
#include "core/io/folder_lock.h"
#include "core/io/packing_checks.h"
#include "core/size_distributions.h"
#include "support/error_message.h"
#include "support/test_util.h"

namespace {

using namespace silo;
namespace fs = std::filesystem;
using silo::test::error_message;
using testing::HasSubstr;

TEST(OutputFiles, DeviceIsRefusedWithoutTouchingIt) {
  // Only the decision is asked here: nothing is ever written near /dev/null.
  EXPECT_THAT(error_message([] { io::output_target("/dev/null"); }),
              HasSubstr("/dev/null: is a character device, not a regular file; refusing to replace it"));
  struct stat st {};
  ASSERT_EQ(::stat("/dev/null", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
}

TEST(OutputFiles, FifoAndFolderAreRefusedAndStay) {
  const fs::path dir = test::temp_dir("out-fifo");
  const fs::path fifo = dir / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  EXPECT_THAT(error_message([&] { io::write_file_atomically(fifo, "x"); }), HasSubstr("is a FIFO, not a regular file"));
  EXPECT_TRUE(fs::is_fifo(fifo));
  EXPECT_THAT(error_message([&] { io::write_file_atomically(dir, "x"); }),
              HasSubstr("is a folder, not a regular file"));
  EXPECT_TRUE(fs::is_directory(dir));
  // A link to the FIFO is refused too, naming both.
  fs::create_symlink(fifo, dir / "link");
  EXPECT_THAT(error_message([&] { io::write_file_atomically(dir / "link", "x"); }),
              HasSubstr("(link to " + fifo.string() + "): is a FIFO"));
  EXPECT_EQ(io::remove_stale_temporaries(dir), 0u);
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
  fs::remove_all(dir);
}

TEST(OutputFiles, SymlinkIsWrittenThroughAndStaysALink) {
  const fs::path dir = test::temp_dir("out-link");
  fs::create_directories(dir / "real");
  std::ofstream(dir / "real" / "file.csv") << "old\n";
  fs::create_symlink("real/file.csv", dir / "link.csv");    // relative, as users make them
  fs::create_symlink(dir / "link.csv", dir / "link2.csv");  // a chain
  io::write_file_atomically(dir / "link2.csv", "new\n");
  EXPECT_TRUE(fs::is_symlink(dir / "link.csv"));
  EXPECT_TRUE(fs::is_symlink(dir / "link2.csv"));
  EXPECT_EQ(test::slurp(dir / "real" / "file.csv"), "new\n");
  // A dangling link creates the file it names.
  fs::create_symlink("real/fresh.csv", dir / "dangling.csv");
  io::write_file_atomically(dir / "dangling.csv", "fresh\n");
  EXPECT_TRUE(fs::is_symlink(dir / "dangling.csv"));
  EXPECT_EQ(test::slurp(dir / "real" / "fresh.csv"), "fresh\n");
  // A loop ends in an error, not a hang.
  fs::create_symlink("loop_b", dir / "loop_a");
  fs::create_symlink("loop_a", dir / "loop_b");
  EXPECT_THAT(error_message([&] { io::write_file_atomically(dir / "loop_a", "x"); }),
              HasSubstr("too many levels of symbolic links"));
  fs::remove_all(dir);
}

TEST(OutputFiles, NameNearTheLengthLimitGetsATemporaryFile) {
  const fs::path dir = test::temp_dir("out-long");
  const fs::path file = dir / (std::string(250, 'n') + ".csv");  // 254 characters: legal
  io::write_file_atomically(file, "ok\n");
  EXPECT_EQ(test::slurp(file), "ok\n");
  const fs::path too_long = dir / std::string(300, 'n');
  EXPECT_THAT(error_message([&] { io::write_file_atomically(too_long, "x"); }), HasSubstr("File name too long"));
  fs::remove_all(dir);
}

pid_t finished_process() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  int status = 0;
  ::waitpid(child, &status, 0);
  return child;  // reaped: no process has this id now (until it is reused)
}

std::string host() {
  char buf[256] = {};
  ::gethostname(buf, sizeof buf - 1);
  return buf;
}

TEST(OutputFiles, StaleTemporariesOfDeadProcessesOnlyAreRemoved) {
  const fs::path dir = test::temp_dir("out-stale");
  fs::create_directories(dir / "sub");
  const std::string dead = std::to_string(finished_process());
  const std::string alive = std::to_string(::getppid());
  const std::string me = std::to_string(::getpid());
  const fs::path gone1 = dir / (".a.csv.tmp." + host() + "." + dead + ".0");
  const fs::path gone2 = dir / "sub" / (".b.csv.tmp." + dead + ".3");  // the older name form
  const fs::path live = dir / (".c.csv.tmp." + host() + "." + alive + ".0");
  const fs::path mine = dir / (".d.csv.tmp." + host() + "." + me + ".0");
  const fs::path other_host = dir / (".e.csv.tmp.elsewhere.example." + dead + ".0");
  const fs::path user_file = dir / ".notes.tmp.txt";
  // A file of the pattern that the folder's record did not announce is a user's: kept.
  const fs::path unannounced = dir / (".f.csv.tmp." + host() + "." + dead + ".0");
  for (const auto& f : {gone1, gone2, live, mine, other_host, user_file, unannounced}) std::ofstream(f) << "x";
  {
    std::ofstream record(dir / io::Folder_record::file_name);
    record << "silo-files 1\n";
    for (const auto& f : {gone1, gone2, live, mine, other_host})
      record << "T " << fs::relative(f, dir).generic_string() << "\n";
  }
  EXPECT_EQ(io::remove_stale_temporaries(dir), 0u);  // no open folder: nothing is removed
  const io::Folder_lock lock(dir);
  EXPECT_EQ(io::remove_stale_temporaries(dir), 2u);
  EXPECT_FALSE(fs::exists(gone1));
  EXPECT_FALSE(fs::exists(gone2));
  for (const auto& f : {live, mine, other_host, user_file, unannounced}) EXPECT_TRUE(fs::exists(f)) << f;
  fs::remove_all(dir);
}

TEST(OutputFiles, StreamedWriterReplacesTheFileOnlyOnCommit) {
  const fs::path dir = silo::test::temp_dir("streamed_writer");
  const fs::path file = dir / "page.html";
  io::write_file_atomically(file, "old");
  const std::string big(200000, 'x');  // larger than the writer's buffer
  {
    io::Atomic_file_writer out(file);
    out << "a" << big;
    out.write("b");
    EXPECT_EQ(io::read_file(file), "old");  // nothing visible before the commit
    out.commit();
    EXPECT_THROW(out.write("late"), Error);
  }
  EXPECT_EQ(io::read_file(file), "a" + big + "b");
  {
    io::Atomic_file_writer out(file);
    out << "half of a new text" << big;  // then an error: no commit
  }
  EXPECT_EQ(io::read_file(file), "a" + big + "b");
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 1u);  // the temporary file is gone
  EXPECT_THROW(io::Atomic_file_writer(dir / "no" / "such" / "folder.txt"), Error);
  fs::remove_all(dir);
}

TEST(OutputFiles, BackgroundWriterWritesInOrderAndStopsAtAFailure) {
  const fs::path dir = silo::test::temp_dir("background_writer");
  {
    io::Background_writer w(2);  // write() waits for room beyond two queued files
    for (int k = 0; k < 20; ++k) w.write(dir / ("f" + std::to_string(k % 5)), "text " + std::to_string(k));
    w.flush();
    for (int k = 15; k < 20; ++k) EXPECT_EQ(io::read_file(dir / ("f" + std::to_string(k % 5))), "text " + std::to_string(k));
    // A file that cannot be written: nothing submitted after it is written, and the
    // failure (write_file_atomically's message) comes back from flush and later writes.
    w.write(dir / "no" / "such" / "folder.txt", "lost");
    try {
      w.write(dir / "after", "never");
    } catch (const Error&) {  // the failure may be known already
    }
    EXPECT_THAT(error_message([&] { w.flush(); }), HasSubstr("folder.txt: cannot write"));
    EXPECT_FALSE(fs::exists(dir / "after"));
    EXPECT_THROW(w.write(dir / "later", "never"), Error);
    EXPECT_FALSE(fs::exists(dir / "later"));
  }
  {
    io::Background_writer w;
    w.write(dir / "last", "kept");
  }  // the destructor waits for the queued files
  EXPECT_EQ(io::read_file(dir / "last"), "kept");
  fs::remove_all(dir);
}

TEST(FolderLock, SecondHolderIsRefusedUntilTheFirstEnds) {
  const fs::path dir = test::temp_dir("lock") / "out";
  {
    const io::Folder_lock first(dir);
    EXPECT_TRUE(fs::is_directory(dir));
    EXPECT_THAT(error_message([&] { io::Folder_lock second(dir); }),
                HasSubstr(dir.string() + ": in use by another silo process (pid " + std::to_string(::getpid())));
  }
  // The first lock created the folder and nothing else was written in it: it is gone with the
  // lock. A lock taken on a folder that holds other files (a study of an earlier version, with
  // its manifest.csv) leaves its lock file, emptied.
  EXPECT_FALSE(fs::exists(dir));
  fs::create_directories(dir);
  std::ofstream(dir / "manifest.csv") << "x";
  EXPECT_NO_THROW(io::Folder_lock again(dir));
  EXPECT_EQ(fs::file_size(dir / io::Folder_lock::file_name), 0u);  // emptied at the end
  fs::remove_all(dir.parent_path());
}

TEST(FolderLock, CreateFolderNamesWhatIsInTheWay) {
  const fs::path dir = test::temp_dir("mkdir");
  std::ofstream(dir / "file") << "x";
  EXPECT_THAT(error_message([&] { io::create_folder(dir / "file" / "sub"); }),
              HasSubstr("cannot create folder: " + (dir / "file").string() + " exists and is not a folder"));
  EXPECT_THAT(error_message([&] { io::create_folder(dir / std::string(300, 'x')); }),
              HasSubstr("cannot create folder: File name too long"));
  fs::remove_all(dir);
}

TEST(Messages, ExcerptBoundsHugeFieldsAndEscapesControls) {
  const std::string huge(5'000'000, '7');
  const std::string e = excerpt(huge);
  EXPECT_LE(e.size(), 120u);
  EXPECT_THAT(e, HasSubstr("...[5000000 characters]..."));
  EXPECT_EQ(excerpt("a\nb"), "a\\x0ab");
  EXPECT_EQ(excerpt("short"), "short");
}

TEST(PackingBounds, CoordinatesBeyondTheResolvableRangeAreRefused) {
  for (const bool periodic : {false, true}) {
    Packing p;
    p.container = {24.0, 0.0, periodic};
    p.add_disk(1e308, 0.5, 0.5);
    EXPECT_THAT(error_message([&] { io::require_inside_and_disjoint(p, "far.csv", io::analysis_tolerance); }),
                HasSubstr("far.csv: disk 0"));
  }
  Packing tall;
  tall.container = {24.0, 0.0, false};
  tall.add_disk(12.0, 1e16, 0.5);
  EXPECT_THAT(error_message([&] { io::require_inside_and_disjoint(tall, "tall.csv"); }),
              HasSubstr("lies beyond 1e+15 diameters"));
}

TEST(PackingBounds, AnalysisToleranceAcceptsDemOverlapsOnly) {
  Packing p;
  p.container = {4.0, 0.0, false};
  p.add_disk(1.0, 0.5, 0.5);
  p.add_disk(1.995, 0.5, 0.5);  // overlap 0.005 d, as a soft-disk DEM code leaves
  EXPECT_NO_THROW(io::require_inside_and_disjoint(p, "dem.csv", io::analysis_tolerance));
  EXPECT_THAT(error_message([&] { io::require_inside_and_disjoint(p, "dem.csv"); }),
              HasSubstr("disks 0 and 1 overlap by 0.005"));
  p.x[1] = 1.9;  // 0.1 d: not a packing of hard disks at all
  EXPECT_THAT(error_message([&] { io::require_inside_and_disjoint(p, "dem.csv", io::analysis_tolerance); }),
              HasSubstr("overlap by 0.1"));
}

TEST(DepositionStop, AStopRequestEndsTheRunWithInterrupted) {
  Filling_spec f;
  f.n = 200;
  f.width = 10;
  Packing p = make_filling(f);
  std::atomic<bool> stop{true};
  Deposition_options o;
  o.stop = &stop;
  EXPECT_THROW(deposit(p, o), Interrupted);
  stop = false;
  Packing q = make_filling(f);
  EXPECT_NO_THROW(deposit(q, o));
}

}  // namespace
