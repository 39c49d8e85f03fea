// Crash-safe output: content is written to a temporary file in the same folder,
// flushed to disk, then renamed over the target, so a reader (or a resumed run)
// sees either the previous file or the complete new one, never a partial one.
//
// Output targets (docs/reliability.md): only a regular file or a new path is
// written. A symbolic link is written through: the file it points to (after
// every link in the chain) is replaced atomically and the link stays. A device,
// a FIFO, a socket or a folder is refused, never replaced.
#pragma once
#include <filesystem>
#include <string>
#include <string_view>

#include "core/io/folder_record.h"

namespace silo::io {

// Writes `content` to `path` atomically; throws silo::Error naming the path on failure.
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

// The same crash-safe write for content produced piece by piece (a large report need
// not be held in memory): the pieces go to the temporary file as they come (buffered),
// commit() flushes and renames it over the target. Destroyed without commit() (an
// exception on the way), the temporary file is removed and the target left as it was.
class Atomic_file_writer {
 public:
  explicit Atomic_file_writer(const std::filesystem::path& path);
  Atomic_file_writer(const Atomic_file_writer&) = delete;
  Atomic_file_writer& operator=(const Atomic_file_writer&) = delete;
  ~Atomic_file_writer();

  void write(std::string_view piece);
  Atomic_file_writer& operator<<(std::string_view piece) {
    write(piece);
    return *this;
  }
  void commit();

 private:
  void write_all(std::string_view data);
  [[noreturn]] void fail(int error);

  std::filesystem::path path_, target_;
  record_detail::Claim claim_;  // the open folder holding the target (core/io/folder_record.h)
  std::filesystem::path temp_;
  int fd_ = -1;
  unsigned long long digest_ = record_detail::fnv1a_start, size_ = 0;
  std::string buffer_;
};

// The file write_file_atomically(path) replaces: `path` itself, or the end of
// its chain of symbolic links. Throws silo::Error naming `path` if that is an
// existing device, FIFO, socket or folder, or the chain does not end.
std::filesystem::path output_target(const std::filesystem::path& path);

// Temporary files of write_file_atomically are named ".NAME.tmp.HOST.PID.K".
// Removes those under `dir` (recursively) that the record of an open folder
// announced (core/io/folder_record.h) and that a process of this host which no
// longer runs left behind (a kill -9); the temporary files of a live process, or
// of another host sharing the folder, are kept, and so is any file the record does
// not name, whatever its name. Returns how many were removed.
std::size_t remove_stale_temporaries(const std::filesystem::path& dir);

// Reads a whole file; throws silo::Error naming the path if it cannot be read.
std::string read_file(const std::filesystem::path& path);

// 64-bit FNV-1a hash of a text, as 16 hex digits: identifies an input file's content.
std::string content_hash(std::string_view text);

}  // namespace silo::io
