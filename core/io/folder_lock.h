// One writer per output folder: a run holds an exclusive lock on DIR/.silo.lock
// (flock) for as long as it writes there, so a second run on the same folder is
// refused at once with a message naming the holder, and the first finishes
// intact. The kernel drops the lock when the holder exits, however it exits
// (kill -9 included), so a stale lock file never blocks a resume.
#pragma once
#include <filesystem>
#include <memory>
#include <string>

#include "core/io/folder_record.h"

namespace silo::io {

class Folder_lock {
 public:
  // Creates `dir` if needed and takes its lock; throws silo::Error
  // "DIR: in use by another silo process (...)" if another process holds it, or holds the lock
  // of a folder above `dir` or below it ("DIR: lies inside OTHER, in use by ..."). Released, a
  // lock whose folder it created and in which nothing else was written removes the folder.
  // While held, the folder's record is open (core/io/folder_record.h): a non-empty folder that
  // silo did not write is refused here, naming what is in the way.
  explicit Folder_lock(const std::filesystem::path& dir);
  ~Folder_lock();
  Folder_lock(const Folder_lock&) = delete;
  Folder_lock& operator=(const Folder_lock&) = delete;

  static constexpr const char* file_name = ".silo.lock";

 private:
  void release();

  std::filesystem::path dir_;
  bool created_ = false;
  int fd_ = -1;
  std::unique_ptr<Folder_record> record_;
};

// Creates `dir` and its parents; throws silo::Error naming `dir` and the reason
// (an existing file in the way, no permission, a name too long) instead of a
// std::filesystem error.
void create_folder(const std::filesystem::path& dir);

}  // namespace silo::io
