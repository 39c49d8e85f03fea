// The progress printer of the command-line tools (apps/progress.h): tasks that
// overlap on a terminal do not overwrite each other's bar in turn.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <string>
#include <thread>

#include "apps/progress.h"

namespace silo {
namespace {

using testing::HasSubstr;
using testing::Not;

std::string contents(std::FILE* f) {
  std::fflush(f);
  std::rewind(f);
  std::string s;
  for (int c; (c = std::fgetc(f)) != EOF;) s.push_back(static_cast<char>(c));
  std::rewind(f);
  return s;
}

study::Progress_event event(study::Progress_event::Kind kind, const std::string& task, double done = 0) {
  study::Progress_event e;
  e.kind = kind;
  e.task = task;
  e.unit = "taps";
  e.done = done;
  e.total = 10;
  return e;
}

// A bar draws at most every 0.2 s on a terminal.
void wait_for_redraw() { std::this_thread::sleep_for(std::chrono::milliseconds(250)); }

TEST(Progress, OnATerminalOnlyTheLatestRunningTaskDrawsItsBar) {
  using Kind = study::Progress_event::Kind;
  std::FILE* out = std::tmpfile();
  ASSERT_NE(out, nullptr);
  const auto print = app::progress_printer(out, true);
  print(event(Kind::start, "ensemble"));
  print(event(Kind::start, "discharge A2 D=2.5"));
  wait_for_redraw();
  print(event(Kind::advance, "ensemble", 3));
  print(event(Kind::advance, "discharge A2 D=2.5", 4));
  std::string s = contents(out);
  EXPECT_THAT(s, HasSubstr("discharge A2 D=2.5 ["));
  EXPECT_THAT(s, Not(HasSubstr("ensemble [")));

  // When the line's owner ends, the task started before it draws again.
  print(event(Kind::finish, "discharge A2 D=2.5"));
  wait_for_redraw();
  print(event(Kind::advance, "ensemble", 5));
  s = contents(out);
  EXPECT_THAT(s, HasSubstr("discharge A2 D=2.5: done in"));
  EXPECT_THAT(s, HasSubstr("ensemble [###############...............] 5/10 taps"));

  // A cancelled task that never drew leaves no empty line.
  print(event(Kind::start, "analysis"));
  print(event(Kind::cancel, "analysis"));
  print(event(Kind::finish, "ensemble"));
  s = contents(out);
  EXPECT_THAT(s, HasSubstr("ensemble: done in"));
  EXPECT_THAT(s, Not(HasSubstr("\n\n")));
  std::fclose(out);
}

TEST(Progress, PlainLinesComeFromEveryTask) {
  using Kind = study::Progress_event::Kind;
  std::FILE* out = std::tmpfile();
  ASSERT_NE(out, nullptr);
  const auto print = app::progress_printer(out, false);
  print(event(Kind::start, "ensemble"));
  print(event(Kind::start, "discharge A2 D=2.5"));
  print(event(Kind::finish, "ensemble"));
  print(event(Kind::finish, "discharge A2 D=2.5"));
  const std::string s = contents(out);
  EXPECT_THAT(s, HasSubstr("ensemble: done in"));
  EXPECT_THAT(s, HasSubstr("discharge A2 D=2.5: done in"));
  EXPECT_THAT(s, Not(HasSubstr("\r")));
  std::fclose(out);
}

}  // namespace
}  // namespace silo
