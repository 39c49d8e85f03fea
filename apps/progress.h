// Progress reporting on stderr for long runs: a bar with rate and time left when
// stderr is a terminal, plain lines (at most one every few seconds) otherwise.
#pragma once
#include <chrono>
#include <string>

#include "study/run_control.h"

namespace silo::app {

class Progress {
 public:
  // `unit` names what is counted ("taps", "deposits"); `total` may be 0 (unknown).
  Progress(std::string label, std::string unit, double total, bool quiet = false);
  ~Progress();
  void update(double done, const std::string& note = "");
  void finish(const std::string& note = "");

 private:
  std::string label_, unit_;
  double total_;
  bool quiet_, tty_, finished_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

// A progress callback for the study layer (study/run_control.h) that draws one
// Progress bar per task; nothing when `quiet`.
study::Progress_callback progress_printer(bool quiet);

}  // namespace silo::app
