// The record of a folder (core/io/folder_record.h): what the atomic writer and read_file do
// inside an open folder.
#include "core/io/folder_record.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.h"
#include "core/io/atomic_file.h"
#include "core/io/folder_lock.h"
#include "support/error_message.h"
#include "support/test_util.h"

namespace silo::io {
namespace {

namespace fs = std::filesystem;
using testing::HasSubstr;

void put(const fs::path& p, const std::string& text) {
  std::ofstream f(p, std::ios::binary);
  f << text;
}

class FolderRecord : public ::testing::Test {
 protected:
  void SetUp() override { dir = test::temp_dir("folder-record"); }
  void TearDown() override { fs::remove_all(dir); }
  fs::path dir;
};

TEST_F(FolderRecord, AFlippedBitInARecordedFileIsRefusedOnTheNextRead) {
  const fs::path out = dir / "study", cache = out / "analysis" / "A1.5.bin";
  std::string bytes(4096, '\0');
  for (std::size_t k = 0; k < bytes.size(); ++k) bytes[k] = static_cast<char>(k * 7);
  {
    const Folder_lock lock(out);
    create_folder(cache.parent_path());
    write_file_atomically(cache, bytes);
    EXPECT_EQ(read_file(cache), bytes);  // written by this process: known
  }
  {
    const Folder_lock lock(out);  // a resume: read and compared once
    EXPECT_EQ(read_file(cache), bytes);
  }
  std::string flipped = bytes;
  flipped[1234] = static_cast<char>(flipped[1234] ^ 0x10);
  put(cache, flipped);
  const Folder_lock lock(out);
  const std::string e = test::error_message([&] { read_file(cache); });
  EXPECT_THAT(e, HasSubstr(cache.string() + ": changed since silo wrote it"));
  EXPECT_THAT(e, HasSubstr(".silo.files"));
}

TEST_F(FolderRecord, OnlyRecordedFilesAreRemovedAndTheRecordFollowsARename) {
  const fs::path out = dir / "study";
  const Folder_lock lock(out);
  create_folder(out / "a" / "b");
  write_file_atomically(out / "a" / "b" / "x.csv", "1\n");
  write_file_atomically(out / "a" / "y.csv", "2\n");
  put(out / "a" / "notes.txt", "mine\n");
  EXPECT_FALSE(remove_recorded(out / "a" / "notes.txt"));
  EXPECT_TRUE(fs::exists(out / "a" / "notes.txt"));
  EXPECT_FALSE(remove_recorded_tree(out / "a", false));  // notes.txt keeps it
  EXPECT_FALSE(fs::exists(out / "a" / "b"));
  EXPECT_FALSE(fs::exists(out / "a" / "y.csv"));
  EXPECT_EQ(test::slurp(out / "a" / "notes.txt"), "mine\n");
  EXPECT_THAT(test::error_message([&] { remove_recorded_tree(out / "a", true); }),
              HasSubstr("notes.txt: a file silo did not write is in the way"));

  create_folder(out / "p.partial");
  write_file_atomically(out / "p.partial" / "z.csv", "3\n");
  rename_recorded_folder(out / "p.partial", out / "p");
  EXPECT_TRUE(remove_recorded_tree(out / "p", true));  // z.csv is recorded under its new name
  EXPECT_FALSE(fs::exists(out / "p"));
}

TEST_F(FolderRecord, OnlyAnnouncedTemporariesOfDeadProcessesAreRemoved) {
  const fs::path out = dir / "study";
  char host[256] = {};
  ::gethostname(host, sizeof host - 1);
  const std::string dead = ".x.csv.tmp." + std::string(host) + ".4194303.0";
  {
    const Folder_lock lock(out);
    write_file_atomically(out / "x.csv", "1\n");
  }
  put(out / dead, "mine\n");  // the pattern, but not announced
  {
    const Folder_lock lock(out);
    EXPECT_EQ(remove_stale_temporaries(out), 0u);
  }
  EXPECT_TRUE(fs::exists(out / dead));
  // Announced in the record (as a killed writer leaves it): removed.
  {
    std::ofstream r(out / Folder_record::file_name, std::ios::app);
    r << "T " << dead << "\n";
  }
  const Folder_lock lock(out);
  EXPECT_EQ(remove_stale_temporaries(out), 1u);
  EXPECT_FALSE(fs::exists(out / dead));
}

TEST_F(FolderRecord, AFolderOfOtherFilesIsRefusedAndAnEmptyOneLeavesNothing) {
  const fs::path out = dir / "other";
  create_folder(out);
  put(out / "plan.md", "mine\n");
  EXPECT_THAT(test::error_message([&] { Folder_lock lock(out); }),
              HasSubstr("holds files silo did not write (plan.md)"));
  EXPECT_FALSE(fs::exists(out / Folder_record::file_name));
  EXPECT_FALSE(fs::exists(out / Folder_lock::file_name));  // not even the lock file is left
  { const Folder_lock lock(dir / "new"); }
  EXPECT_FALSE(fs::exists(dir / "new"));  // nothing written: nothing left
}

}  // namespace
}  // namespace silo::io
