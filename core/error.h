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

}  // namespace silo
