// Cooperative stop on SIGINT for long runs: the first SIGINT sets a flag that
// the run polls between taps (it then writes a checkpoint and exits with status
// 130); a second SIGINT exits at once with status 130.
#pragma once
#include <atomic>
#include <stdexcept>
#include <string>

namespace silo::app {

// Installs the SIGINT handler (idempotent).
void install_stop_on_sigint();

// The flag the handler sets.
std::atomic<bool>& stop_flag();

// Thrown by a command that stopped early on request; main() prints the message
// on stderr and exits with `status`.
class Interrupted : public std::runtime_error {
 public:
  explicit Interrupted(const std::string& message, int status = 130) : std::runtime_error(message), status_(status) {}
  int status() const { return status_; }

 private:
  int status_;
};

}  // namespace silo::app
