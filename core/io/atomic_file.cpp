#include "core/io/atomic_file.h"

#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <utility>
#include <vector>

#include "core/error.h"
#include "core/io/folder_record.h"

namespace silo::io {

namespace fs = std::filesystem;

namespace {

std::atomic<unsigned> temp_counter{0};

// The errno is kept, so the Python module raises the matching OSError.
[[noreturn]] void fail_to_write(const fs::path& path, int error) {
  throw File_error(path.string() + ": cannot write: " + std::strerror(error) +
                       (error == EFBIG ? " (beyond the file size limit: ulimit -f)" : ""),
                   error);
}

const std::string& host_name() {
  static const std::string name = [] {
    char buf[256] = {};
    if (::gethostname(buf, sizeof buf - 1) != 0) return std::string("localhost");
    std::string h(buf);
    for (char& c : h)
      if (c == '/' || static_cast<unsigned char>(c) < 0x20) c = '_';
    if (h.size() > 64) h.resize(64);
    return h.empty() ? std::string("localhost") : h;
  }();
  return name;
}

const char* kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "folder";
  if (S_ISCHR(mode)) return "character device";
  if (S_ISBLK(mode)) return "block device";
  if (S_ISFIFO(mode)) return "FIFO";
  if (S_ISSOCK(mode)) return "socket";
  return "special file";
}

// The temporary file next to `target`; its name stays within NAME_MAX even for
// a target name near the limit (the target's own name is shortened, not the suffix).
fs::path temp_path_for(const fs::path& target) {
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  const std::string suffix =
      ".tmp." + host_name() + "." + std::to_string(::getpid()) + "." + std::to_string(temp_counter++);
  std::string name = target.filename().string();
  const std::size_t room = 255 - 1 - suffix.size();
  if (name.size() > room) name.resize(room);
  return dir / ("." + name + suffix);
}

bool all_digits(std::string_view s) {
  if (s.empty()) return false;
  for (const char c : s)
    if (c < '0' || c > '9') return false;
  return true;
}

// True for ".NAME.tmp.HOST.PID.K" (or the older ".NAME.tmp.PID.K") of a
// process of this host that no longer runs.
bool is_stale_temporary(const std::string& name) {
  if (name.size() < 2 || name[0] != '.') return false;
  const auto t = name.rfind(".tmp.");
  if (t == std::string::npos || t == 0) return false;
  const std::string rest = name.substr(t + 5);
  const auto last = rest.rfind('.');
  if (last == std::string::npos) return false;
  const auto before = last == 0 ? std::string::npos : rest.rfind('.', last - 1);
  const std::string k = rest.substr(last + 1);
  const std::string pid_text =
      before == std::string::npos ? rest.substr(0, last) : rest.substr(before + 1, last - before - 1);
  const std::string host = before == std::string::npos ? "" : rest.substr(0, before);
  if (!all_digits(k) || !all_digits(pid_text) || pid_text.size() > 9) return false;
  if (!host.empty() && host != host_name()) return false;
  const long pid = std::stol(pid_text);
  if (pid <= 0 || pid == ::getpid()) return false;
  return ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
}

}  // namespace

bool record_detail::is_stale_temporary_name(const std::string& name) { return is_stale_temporary(name); }

fs::path output_target(const fs::path& path) {
  fs::path p = path;
  for (int hops = 0;; ++hops) {
    struct stat st {};
    if (::lstat(p.c_str(), &st) != 0) {
      // A new file (or a path whose folder is missing: the write reports that).
      if (errno == ENOENT || errno == ENOTDIR) return p;
      throw Error(path.string() + ": cannot write: " + std::strerror(errno));
    }
    if (S_ISREG(st.st_mode)) return p;
    if (!S_ISLNK(st.st_mode))
      throw Error(path.string() + (p == path ? "" : " (link to " + p.string() + ")") + ": is a " + kind_of(st.st_mode) +
                  ", not a regular file; refusing to replace it (write to a regular file or a new path)");
    if (hops >= 40) throw Error(path.string() + ": cannot write: too many levels of symbolic links");
    std::error_code ec;
    const fs::path to = fs::read_symlink(p, ec);
    if (ec) throw Error(path.string() + ": cannot write: " + ec.message());
    p = to.is_absolute() ? to : p.parent_path() / to;
  }
}

Atomic_file_writer::Atomic_file_writer(const fs::path& path)
    : path_(path), target_(output_target(path)), claim_(record_detail::claim_output(path, target_)) {
  temp_ = temp_path_for(target_);
  record_detail::announce_temporary(claim_, temp_);  // before it exists: a kill leaves it recorded
  fd_ = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  // A leftover of a killed process whose id this process now has: take the next name.
  for (int tries = 0; fd_ < 0 && errno == EEXIST && tries < 100; ++tries) {
    record_detail::forget_temporary(claim_, temp_);
    temp_ = temp_path_for(target_);
    record_detail::announce_temporary(claim_, temp_);
    fd_ = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  }
  if (fd_ < 0) fail_to_write(path_, errno);
}

Atomic_file_writer::~Atomic_file_writer() {
  if (fd_ >= 0) ::close(fd_);
  if (!temp_.empty()) {
    ::unlink(temp_.c_str());
    record_detail::forget_temporary(claim_, temp_);
  }
}

void Atomic_file_writer::fail(int error) {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  ::unlink(temp_.c_str());
  record_detail::forget_temporary(claim_, temp_);
  temp_.clear();
  fail_to_write(path_, error);
}

void Atomic_file_writer::write_all(std::string_view data) {
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::write(fd_, data.data() + done, data.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail(errno);
    }
    done += static_cast<std::size_t>(n);
  }
}

void Atomic_file_writer::write(std::string_view piece) {
  if (fd_ < 0) throw Error(path_.string() + ": write after commit");
  digest_ = record_detail::fnv1a(digest_, piece.data(), piece.size());
  size_ += piece.size();
  constexpr std::size_t chunk = 1 << 16;
  if (buffer_.size() + piece.size() > chunk) {
    write_all(buffer_);
    buffer_.clear();
    if (piece.size() >= chunk) return write_all(piece);  // large pieces go out at once, not copied
  }
  buffer_ += piece;
}

void Atomic_file_writer::commit() {
  if (fd_ < 0) throw Error(path_.string() + ": committed twice");
  write_all(buffer_);
  buffer_.clear();
  if (::fsync(fd_) != 0) fail(errno);
  const int fd = std::exchange(fd_, -1);  // closed below whatever happens
  if (::close(fd) != 0) fail(errno);
  // Recorded before the rename: after a kill in between, the record's previous digest is the file's.
  if (claim_.state) record_detail::record_written(claim_, record_detail::hex16(digest_), size_);
  if (::rename(temp_.c_str(), target_.c_str()) != 0) fail(errno);
  record_detail::forget_temporary(claim_, temp_);
  temp_.clear();
}

void write_file_atomically(const fs::path& path, std::string_view content) {
  Atomic_file_writer out(path);
  out.write(content);
  out.commit();
}

std::string read_file(const fs::path& path) {
  // O_NONBLOCK: opening a FIFO without a writer must not wait for one (it is refused below);
  // it changes nothing for a regular file.
  errno = 0;
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) throw File_error(path.string() + ": cannot open file", errno);
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int error = errno;
    ::close(fd);
    throw File_error(path.string() + ": cannot read file", error);
  }
  // Only regular files have an end: /dev/zero, /dev/urandom or a FIFO would be read without limit
  // (or wait for a writer forever). An input from a pipe goes through a file first.
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    if (S_ISDIR(st.st_mode)) throw File_error(path.string() + ": is a folder, not a file", EISDIR);
    throw File_error(path.string() + ": is a " + kind_of(st.st_mode) +
                         ", not a regular file; refusing to read it (give a regular file)",
                     EINVAL);
  }
  // Read straight into the string (through a stream buffer it was copied twice: about
  // 0.4 M instructions per packing file, read tens of thousands of times by `silo run`).
  std::string text;
  if (st.st_size > 0) text.reserve(static_cast<std::size_t>(st.st_size));
  char chunk[1 << 16];
  while (true) {
    const ssize_t got = ::read(fd, chunk, sizeof chunk);
    if (got < 0) {
      if (errno == EINTR) continue;
      const int error = errno;
      ::close(fd);
      throw File_error(path.string() + ": cannot read file", error);
    }
    if (got == 0) break;
    text.append(chunk, static_cast<std::size_t>(got));
  }
  ::close(fd);
  record_detail::check_read(path, text, static_cast<unsigned long long>(st.st_dev),
                            static_cast<unsigned long long>(st.st_ino));
  return text;
}

std::string content_hash(std::string_view text) {
  return record_detail::hex16(record_detail::fnv1a(record_detail::fnv1a_start, text.data(), text.size()));
}

}  // namespace silo::io
