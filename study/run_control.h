// How a front end (the command line, Python, an MPI coordinator) drives a long
// computation of the study layer: how many threads, where progress goes, and a
// flag that asks the computation to stop at the next safe point.
//
// Guarantees:
//  - Results never depend on `threads` (every chain and discharge has its own
//    random stream).
//  - A stop request is honoured between units of work (a tap, a discharge, a
//    deposit): what is finished is on disk, a checkpoint is written, and the
//    call throws Stopped. Calling it again on the same folder resumes.
//  - The progress callback is never called concurrently (Progress_task holds a
//    lock), so a front end may print from it without locking.
#pragma once
#include <time.h>

#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>

namespace silo::io {
class Background_writer;
}

namespace silo::study {

struct Progress_event {
  // cancel: the task ended without finishing (an error is on its way up).
  enum class Kind { start, advance, finish, cancel };
  Kind kind = Kind::advance;
  std::string task;  // what runs, e.g. "ensemble", "discharge A1.5 D=2.5", "deposits"
  std::string unit;  // what is counted: "taps", "discharges", "deposits"
  double done = 0;
  double total = 0;  // 0 when unknown
  std::string note;  // free text, e.g. "(stopped)", "(3 already done)"
};

using Progress_callback = std::function<void(const Progress_event&)>;

struct Run_control {
  int threads = 0;                          // OpenMP threads; 0 = the default (the scene's, then all cores)
  const std::atomic<bool>* stop = nullptr;  // set to true (e.g. from a SIGINT handler) to stop early
  Progress_callback progress;               // may be empty
  // Set by Job_coordinator for the units of its own slots: a unit may queue its output
  // there (a discharge does) instead of waiting for the disk; the unit counts as done
  // once its files are in place.
  io::Background_writer* writer = nullptr;

  bool stop_requested() const { return stop && stop->load(); }
};

// Thrown when a computation stopped early on request; its message says where
// the finished work is and how to resume. `status()` is the exit status a
// command-line front end uses (130, as after SIGINT).
class Stopped : public std::runtime_error {
 public:
  explicit Stopped(const std::string& message, int status = 130) : std::runtime_error(message), status_(status) {}
  int status() const { return status_; }

 private:
  int status_;
};

// One reported task: sends `start` on construction, `advance` on advance()
// (safe to call from several threads), `finish` on finish(), and `cancel` on
// destruction without finish() (an exception left the task).
class Progress_task {
 public:
  Progress_task(const Run_control& control, std::string task, std::string unit, double total)
      : callback_(control.progress) {
    event_.task = std::move(task);
    event_.unit = std::move(unit);
    event_.total = total;
    send(Progress_event::Kind::start, 0, "");
  }
  Progress_task(const Progress_task&) = delete;
  Progress_task& operator=(const Progress_task&) = delete;
  ~Progress_task() {
    if (!finished_.exchange(true)) send(Progress_event::Kind::cancel, -1, "");
  }

  void advance(double done, const std::string& note = "") { send(Progress_event::Kind::advance, done, note); }
  void finish(const std::string& note = "") {
    if (!finished_.exchange(true)) send(Progress_event::Kind::finish, -1, note);
  }

 private:
  // done < 0 keeps the last count.
  void send(Progress_event::Kind kind, double done, const std::string& note) {
    if (!callback_) return;
    std::lock_guard lock(mutex_);
    event_.kind = kind;
    if (done >= 0) event_.done = done;
    event_.note = note;
    callback_(event_);
  }

  Progress_callback callback_;
  Progress_event event_;
  std::mutex mutex_;
  std::atomic<bool> finished_{false};
};

// CPU time of the calling thread, seconds: the cost of a unit of work (a chain,
// a unit of a job), independent of what else runs on a shared machine.
inline double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace silo::study
