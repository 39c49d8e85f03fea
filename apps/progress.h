// Progress reporting on stderr for long runs: a bar with rate and time left when
// stderr is a terminal, plain lines (at most one every few seconds) otherwise.
#pragma once
#include <chrono>
#include <cstdio>
#include <string>

#include "study/run_control.h"

namespace silo::app {

class Progress {
 public:
  // `unit` names what is counted ("taps", "deposits"); `total` may be 0 (unknown).
  Progress(std::string label, std::string unit, double total, bool quiet = false);
  // The same on `out`, drawn as a bar if `tty` (for tests).
  Progress(std::string label, std::string unit, double total, std::FILE* out, bool tty);
  ~Progress();
  void update(double done, const std::string& note = "");
  void finish(const std::string& note = "");

 private:
  std::string label_, unit_;
  double total_;
  std::FILE* out_;
  bool quiet_, tty_, finished_ = false, drawn_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

// A progress callback for the study layer (study/run_control.h) that draws one
// Progress bar per task; nothing when `quiet`. Tasks can overlap (the threaded
// run starts the discharges while chains still tap): on a terminal, where all
// bars share one line, only the latest task still running draws its bar (the
// others' bars would overwrite it in turn); each task still prints its
// "done" line. Plain lines (not a terminal) come from every task.
study::Progress_callback progress_printer(bool quiet);
// The same on `out`, as if it were a terminal when `tty` (for tests).
study::Progress_callback progress_printer(std::FILE* out, bool tty);

}  // namespace silo::app
