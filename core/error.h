// silo::Error: the one exception type for bad input and impossible requests.
// Its message is a single line that names the offending file, line, key or value;
// the command-line front end prints it and exits non-zero.
#pragma once
#include <cerrno>
#include <new>
#include <stdexcept>
#include <string>
#include <system_error>

namespace silo {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

// A file that cannot be opened, read or written (the Python module raises
// OSError for it, ValueError for every other Error). `error_number` is the
// errno of the failure, 0 if unknown.
class File_error : public Error {
 public:
  File_error(const std::string& message, int error_number) : Error(message), error_number_(error_number) {}
  int error_number() const { return error_number_; }

 private:
  int error_number_;
};

// Thrown by a computation that honoured a stop request (Deposition_options::stop)
// before it finished; its partial state is meant to be thrown away. Not a
// silo::Error, so no handler mistakes it for bad input.
class Interrupted : public std::runtime_error {
 public:
  Interrupted() : std::runtime_error("interrupted on request") {}
};

// The one line a user reads for an exception: its message, but for the standard library's
// resource failures, whose what() ("std::bad_alloc", "Resource temporarily unavailable") does not
// say what ran out. Every front end and the runner of units report failures through it.
inline std::string describe(const std::exception& e) {
  if (dynamic_cast<const std::bad_alloc*>(&e))
    return "out of memory (the input asks for more than this machine, or its limit ulimit -v, allows)";
  if (const auto* s = dynamic_cast<const std::system_error*>(&e); s && s->code() == std::errc::resource_unavailable_try_again)
    return std::string("cannot start a thread: ") + e.what() +
           " (out of memory, or the limits on address space and processes: ulimit -v, ulimit -u)";
  return e.what();
}

}  // namespace silo
