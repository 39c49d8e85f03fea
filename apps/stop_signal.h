// Cooperative stop on SIGINT for long runs: the first SIGINT sets a flag that
// the run polls between taps (it then writes a checkpoint and exits with status
// 130); a second SIGINT exits at once with status 130, unless it comes within
// 0.25 s of the first (the same interrupt forwarded twice, as `timeout` does).
#pragma once
#include <atomic>

namespace silo::app {

// Installs the SIGINT handler (idempotent).
void install_stop_on_sigint();

// The flag the handler sets.
std::atomic<bool>& stop_flag();

}  // namespace silo::app
