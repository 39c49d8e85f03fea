#include "apps/stop_signal.h"

#include <time.h>
#include <unistd.h>

#include <csignal>
#include <cstdint>

#include "core/stop.h"

namespace silo::app {

namespace {
std::atomic<bool> stop_requested{false};
// CLOCK_MONOTONIC time of the first SIGINT, in nanoseconds.
std::atomic<std::int64_t> first_sigint_ns{0};
static_assert(std::atomic<std::int64_t>::is_always_lock_free, "used in a signal handler");

// A repeat within this time is the same interrupt delivered twice, not a second ^C: `timeout`
// (and any supervisor that signals both the process and its process group) forwards one SIGINT
// as two, microseconds apart. No person presses ^C twice within a quarter of a second.
constexpr std::int64_t same_interrupt_ns = 250'000'000;

std::int64_t now_ns() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);  // async-signal-safe
  return static_cast<std::int64_t>(t.tv_sec) * 1'000'000'000 + t.tv_nsec;
}

extern "C" void on_sigint(int) {
  const std::int64_t now = now_ns();
  if (stop_requested.exchange(true)) {
    if (now - first_sigint_ns.load() < same_interrupt_ns) return;
    _exit(130);
  }
  first_sigint_ns.store(now);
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
    set_process_stop_flag(&stop_requested);  // the loops without a Run_control poll it too
    return true;
  }();
  (void)installed;
}

std::atomic<bool>& stop_flag() { return stop_requested; }

}  // namespace silo::app
