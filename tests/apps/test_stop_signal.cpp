// The SIGINT handler of the tool: a first interrupt asks for a stop at the next safe point, a
// second one quits at once, and a repeat within 0.25 s is the same interrupt delivered twice
// (`timeout` forwards one SIGINT to the child and to its process group).
#include <gtest/gtest.h>
#include <unistd.h>

#include <csignal>

#include "apps/stop_signal.h"

namespace silo::app {
namespace {

TEST(StopSignal, FirstInterruptSetsTheFlagAndExplains) {
  EXPECT_EXIT(
      {
        install_stop_on_sigint();
        if (stop_flag().load()) _exit(1);
        std::raise(SIGINT);
        _exit(stop_flag().load() ? 7 : 1);
      },
      ::testing::ExitedWithCode(7), "interrupt: stopping at the next safe point");
}

TEST(StopSignal, ARepeatWithinAQuarterSecondIsTheSameInterrupt) {
  EXPECT_EXIT(
      {
        install_stop_on_sigint();
        std::raise(SIGINT);
        std::raise(SIGINT);  // forwarded twice: must not quit
        _exit(stop_flag().load() ? 7 : 1);
      },
      ::testing::ExitedWithCode(7), "");
}

TEST(StopSignal, ASecondInterruptLaterQuitsAtOnce) {
  EXPECT_EXIT(
      {
        install_stop_on_sigint();
        std::raise(SIGINT);
        usleep(400'000);
        std::raise(SIGINT);
        _exit(7);
      },
      ::testing::ExitedWithCode(130), "");
}

}  // namespace
}  // namespace silo::app
