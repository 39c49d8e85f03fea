#include "core/io/folder_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <optional>
#include <string>

#include "core/error.h"

namespace silo::io {

namespace fs = std::filesystem;

void create_folder(const fs::path& dir) {
  std::error_code ec;
  if (fs::is_directory(dir, ec)) return;
  // The deepest part that exists must be a folder.
  for (fs::path p = dir; !p.empty(); p = p.parent_path()) {
    const auto st = fs::symlink_status(p, ec);
    if (!ec && fs::exists(st)) {
      if (!fs::is_directory(fs::status(p, ec)))
        throw File_error(dir.string() + ": cannot create folder: " + p.string() + " exists and is not a folder",
                         ENOTDIR);
      break;
    }
    if (p == p.parent_path()) break;
  }
  fs::create_directories(dir, ec);
  if (ec) throw File_error(dir.string() + ": cannot create folder: " + ec.message(), ec.value());
}

namespace {

// Who holds the lock of `fd` (what the holder wrote into its lock file), or "".
std::string holder_of(int fd) {
  char holder[128] = {};
  const ssize_t n = ::pread(fd, holder, sizeof holder - 1, 0);
  std::string who = n > 0 ? std::string(holder, static_cast<std::size_t>(n)) : std::string();
  while (!who.empty() && (who.back() == '\n' || who.back() == ' ')) who.pop_back();
  return who;
}

// If the lock file `file` (of another folder) is held by some process, what it wrote there
// (at least "a silo process"); empty when nobody holds it or there is no such file.
std::optional<std::string> held_lock(const fs::path& file) {
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK);
  if (fd < 0) return std::nullopt;
  std::optional<std::string> held;
  if (::flock(fd, LOCK_SH | LOCK_NB) != 0) {
    if (errno == EWOULDBLOCK) held = holder_of(fd);
  } else {
    ::flock(fd, LOCK_UN);
  }
  ::close(fd);
  return held;
}

// A folder above or below `dir` that a running silo process writes: a study's subfolder must not
// get a second writer (`silo ensemble --out STUDY/ensembles` while STUDY runs), nor a study a
// folder in which another command is writing. Throws naming that folder and its holder.
void refuse_nested_writers(const fs::path& dir) {
  std::error_code ec;
  const fs::path here = fs::weakly_canonical(fs::absolute(dir, ec), ec);
  if (ec) return;
  const auto refuse = [&](const fs::path& other, const std::string& who, const char* where) {
    throw Error(dir.string() + ": " + where + " " + other.string() + ", in use by another silo process" +
                (who.empty() ? "" : " (" + who + ")") + "; wait until it ends or choose another --out");
  };
  for (fs::path p = here.parent_path(); !p.empty(); p = p.parent_path()) {
    if (const auto who = held_lock(p / Folder_lock::file_name)) refuse(p, *who, "lies inside");
    if (p == p.parent_path()) break;
  }
  for (auto it = fs::recursive_directory_iterator(here, fs::directory_options::skip_permission_denied, ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {  // links are not followed
    if (it->path().filename() == Folder_lock::file_name && it->path().parent_path() != here)
      if (const auto who = held_lock(it->path())) refuse(it->path().parent_path(), *who, "holds");
  }
}

}  // namespace

Folder_lock::Folder_lock(const fs::path& dir) : dir_(dir) {
  std::error_code ec;
  const bool existed = fs::exists(fs::symlink_status(dir, ec));
  create_folder(dir);
  created_ = !existed;
  const fs::path file = dir / file_name;
  const bool lock_existed = fs::exists(fs::symlink_status(file, ec));
  fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (fd_ < 0) throw Error(file.string() + ": cannot open the folder's lock file: " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int why = errno;
    const std::string who = holder_of(fd_);
    ::close(fd_);
    fd_ = -1;
    if (why == EWOULDBLOCK)
      throw Error(dir.string() + ": in use by another silo process" + (who.empty() ? "" : " (" + who + ")") +
                  "; wait until it ends or choose another --out");
    throw Error(file.string() + ": cannot lock: " + std::strerror(why));
  }
  try {
    refuse_nested_writers(dir);
  } catch (...) {
    release();
    throw;
  }
  try {
    record_ = std::make_unique<Folder_record>(dir, Folder_record::Mode::own);
  } catch (...) {
    // A folder of someone else's files: not even the lock file is left in it.
    if (!lock_existed) ::unlink(file.c_str());
    release();
    throw;
  }
  // Who holds it, for the message of a refused second run.
  char host[256] = {};
  ::gethostname(host, sizeof host - 1);
  const std::string who = "pid " + std::to_string(::getpid()) + " on " + host + "\n";
  if (::ftruncate(fd_, 0) == 0) {
    [[maybe_unused]] const ssize_t w = ::pwrite(fd_, who.data(), who.size(), 0);
  }
}

Folder_lock::~Folder_lock() { release(); }

void Folder_lock::release() {
  if (fd_ < 0) return;
  record_.reset();  // compacted while the lock is held
  // An empty lock file after a normal end, so finished folders compare equal;
  // the file itself stays (removing it would race with a process opening it).
  [[maybe_unused]] const int t = ::ftruncate(fd_, 0);
  // But a folder this lock created, in which nothing else was written (the command was refused
  // after it took the lock), is removed with its lock file: a refusal leaves nothing behind.
  // A process that opened the lock file meanwhile keeps the folder non-empty (its own lock file
  // after the unlink), and rmdir then leaves it.
  std::error_code ec;
  try {  // called from the destructor: out of memory here leaves the folder, not a terminate
    if (created_ && fs::is_directory(dir_, ec)) {
      bool only_the_lock = true;
      for (const auto& e : fs::directory_iterator(dir_, ec))
        if (e.path().filename() != file_name && e.path().filename() != Folder_record::file_name) only_the_lock = false;
      if (!ec && only_the_lock) {
        ::unlink((dir_ / Folder_record::file_name).c_str());
        ::unlink((dir_ / file_name).c_str());
        ::rmdir(dir_.c_str());
      }
    }
  } catch (...) {
  }
  ::close(fd_);  // closing drops the flock
  fd_ = -1;
}

}  // namespace silo::io
