#include "core/io/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <fstream>
#include <sstream>

#include "core/error.h"

namespace silo::io {

namespace {
std::atomic<unsigned> temp_counter{0};

[[noreturn]] void fail_to_write(const std::filesystem::path& path, int error) {
  throw File_error(path.string() + ": cannot write: " + std::strerror(error), error);
}
}  // namespace

void write_file_atomically(const std::filesystem::path& path, std::string_view content) {
  const auto dir = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  const auto temp = dir / ("." + path.filename().string() + ".tmp." + std::to_string(::getpid()) + "." +
                           std::to_string(temp_counter++));
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail_to_write(path, errno);
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int error = errno;
      ::close(fd);
      ::unlink(temp.c_str());
      fail_to_write(path, error);
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    const int error = errno;
    ::unlink(temp.c_str());
    fail_to_write(path, error);
  }
  if (::rename(temp.c_str(), path.c_str()) != 0) {
    const int error = errno;
    ::unlink(temp.c_str());
    fail_to_write(path, error);
  }
}

std::string read_file(const std::filesystem::path& path) {
  // A folder opens like a file on Linux and reads as nothing.
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw File_error(path.string() + ": cannot read: is a folder", EISDIR);
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw File_error(path.string() + ": cannot open file", errno);
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw File_error(path.string() + ": cannot read file", errno);
  return buffer.str();
}

std::string format_double(double value) {
  char buf[64];
  const auto result = std::to_chars(buf, buf + sizeof buf, value);
  return std::string(buf, result.ptr);
}

}  // namespace silo::io
