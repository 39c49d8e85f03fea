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

// Thrown by a computation that honoured a stop request (Deposition_options::stop)
// before it finished; its partial state is meant to be thrown away. Not a
// silo::Error, so no handler mistakes it for bad input.
class Interrupted : public std::runtime_error {
 public:
  Interrupted() : std::runtime_error("interrupted on request") {}
};

}  // namespace silo
