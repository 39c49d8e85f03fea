// silo::Error: the one exception type for bad input and impossible requests.
// Its message is a single line that names the offending file, line, key or value;
// the command-line front end prints it and exits non-zero.
#pragma once
#include <stdexcept>
#include <string>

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

}  // namespace silo
