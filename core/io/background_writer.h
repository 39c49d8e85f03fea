// Atomic writes (io::write_file_atomically: temporary file, fsync, rename) done in
// order on a thread of their own, so that the caller computes on while the disk
// syncs. A tapping chain stores a deposit, its records and its checkpoint every
// save_every taps, each synced (about 4 ms of waiting per file on the study's VM):
// written from the chain's thread, that waiting left a core idle
// (docs/performance-tapping.md, "Decisions: around the engine").
//
// Guarantees:
//  - the files are written one at a time in the order of write(): a file is
//    renamed into place only after every file submitted before it, so the commit
//    order of a chain (deposit, records, checkpoint) holds on disk at every moment;
//  - after a failed write, no later submitted file is written (a checkpoint never
//    commits a deposit that is not on disk); the failure (silo::File_error of
//    write_file_atomically, the same message) is rethrown by the next write() or
//    by flush();
//  - flush() returns once every submitted file is in place (or rethrows the
//    failure); the destructor waits for the submitted files and drops a failure.
// At most `max_pending` files wait at once (write() blocks beyond that).
#pragma once
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <exception>
#include <filesystem>
#include <mutex>
#include <string>
#include <thread>
#include <utility>

namespace silo::io {

class Background_writer {
 public:
  explicit Background_writer(std::size_t max_pending = 16);
  Background_writer(const Background_writer&) = delete;
  Background_writer& operator=(const Background_writer&) = delete;
  ~Background_writer();

  // Queues write_file_atomically(path, content). Thread-safe.
  void write(std::filesystem::path path, std::string content);
  // Waits for every queued file; rethrows the first failure.
  void flush();
  // Files queued so far, and of those the ones in place: every file queued before
  // the queued() count read at some moment is in place once written() reaches it.
  std::uint64_t queued();
  std::uint64_t written();
  // The first failure, or null.
  std::exception_ptr failure();

 private:
  void run();

  std::size_t max_pending_;
  std::mutex mutex_;
  std::condition_variable work_, room_;
  std::deque<std::pair<std::filesystem::path, std::string>> queue_;
  bool writing_ = false, closing_ = false;
  std::uint64_t queued_ = 0, written_ = 0;
  std::exception_ptr error_;
  std::thread thread_;
};

}  // namespace silo::io
