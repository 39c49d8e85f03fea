#include "apps/stop_signal.h"

#include <unistd.h>

#include <csignal>

namespace silo::app {

namespace {
std::atomic<bool> stop_requested{false};

extern "C" void on_sigint(int) {
  if (stop_requested.exchange(true)) _exit(130);
  constexpr char note[] =
      "\nsilo: interrupt: stopping at the next safe point (finished work is kept; ^C again to quit now)\n";
  [[maybe_unused]] const auto n = ::write(2, note, sizeof note - 1);
}
}  // namespace

void install_stop_on_sigint() {
  static const bool installed = [] {
    struct sigaction sa {};
    sa.sa_handler = on_sigint;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESTART;
    sigaction(SIGINT, &sa, nullptr);
    return true;
  }();
  (void)installed;
}

std::atomic<bool>& stop_flag() { return stop_requested; }

}  // namespace silo::app
