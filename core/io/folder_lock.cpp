#include "core/io/folder_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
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

Folder_lock::Folder_lock(const fs::path& dir) {
  create_folder(dir);
  const fs::path file = dir / file_name;
  fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (fd_ < 0) throw Error(file.string() + ": cannot open the folder's lock file: " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int why = errno;
    char holder[128] = {};
    const ssize_t n = ::pread(fd_, holder, sizeof holder - 1, 0);
    std::string who = n > 0 ? std::string(holder, static_cast<std::size_t>(n)) : std::string();
    while (!who.empty() && (who.back() == '\n' || who.back() == ' ')) who.pop_back();
    ::close(fd_);
    fd_ = -1;
    if (why == EWOULDBLOCK)
      throw Error(dir.string() + ": in use by another silo process" + (who.empty() ? "" : " (" + who + ")") +
                  "; wait until it ends or choose another --out");
    throw Error(file.string() + ": cannot lock: " + std::strerror(why));
  }
  // Who holds it, for the message of a refused second run.
  char host[256] = {};
  ::gethostname(host, sizeof host - 1);
  const std::string who = "pid " + std::to_string(::getpid()) + " on " + host + "\n";
  if (::ftruncate(fd_, 0) == 0) {
    [[maybe_unused]] const ssize_t w = ::pwrite(fd_, who.data(), who.size(), 0);
  }
}

Folder_lock::~Folder_lock() {
  if (fd_ < 0) return;
  // An empty lock file after a normal end, so finished folders compare equal;
  // the file itself stays (removing it would race with a process opening it).
  [[maybe_unused]] const int t = ::ftruncate(fd_, 0);
  ::close(fd_);  // closing drops the flock
}

}  // namespace silo::io
