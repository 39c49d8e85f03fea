// Runs a Work_job (study/work_job.h) inside one process: T worker threads
// take units from one Unit_scheduler (one thread per unit, so the OpenMP
// regions inside a unit stay serial), and the calling thread prepares,
// coordinates and then runs `finish` with all T threads. The coordinator
// (Job_coordinator) is also the one of the MPI transport
// (study/mpi/mpi_runner.h), which adds the slots of other processes to it:
// one scheduling loop, one failure and stop policy, one unit log.
//
// Guarantees (docs/performance.md, "The threaded run"):
//  - The folder a job leaves is the one of a run on any other number of
//    threads or processes, byte for byte: units write their own files, and
//    `finish` reads them back with the single-process code.
//  - The job's folder (Work_job::lock_folder) is locked (io::Folder_lock)
//    before `prepare` and until `finish` returned.
//  - A stop request (Run_control::stop) reaches every running unit at its next
//    safe point; finished units are on disk and a rerun skips them. The call
//    then throws Stopped (status 130).
//  - A unit that throws stops the others at their next safe point and the call
//    throws silo::Error "UNIT: MESSAGE" (the first failure), without `finish`.
//  - The front end's progress callback is only ever called on the calling
//    thread: one task per name of Work_job::progress (e.g. "ensemble" in taps,
//    live while the chains run; "discharge A1.1 D=2.5"), each finished once its
//    last unit ended, with "units K/N" in the note; without those names (and
//    under MPI) one task "units". Then the progress of `finish`.
//  - SILO_UNIT_LOG=FILE writes one CSV row per unit (docs/cluster.md) after a
//    successful job.
#pragma once
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "core/io/background_writer.h"
#include "core/io/folder_lock.h"
#include "study/run_control.h"
#include "study/work_job.h"

namespace silo::study {

// Runs `job` on its threads (Work_job::threads, else control.threads, else all
// cores) in this process: lock, prepare, units, finish.
void run_job(const Work_job& job, const Run_control& control);

// How long a waiting coordinator sleeps between polls of other processes.
inline constexpr std::chrono::milliseconds job_poll_interval{2};

// The units a process runs at once: job.threads if > 0, else control.threads
// if > 0, else all cores (OpenMP's default team).
int job_slots(const Work_job& job, const Run_control& control);

// How a unit ended.
struct Unit_outcome {
  enum class Status { done, failed, stopped };
  std::size_t unit = 0;
  Status status = Status::done;
  std::string message;  // the exception's message (failed, stopped)
  double cpu_s = 0;     // CPU time of the unit's thread
  // With a writer (Run_control::writer): the unit's files are in place once the
  // writer's written() count reaches this.
  std::uint64_t files_queued = 0;
};

// What a waiting coordinator sleeps on: a slot whose unit ended wakes it at
// once (a discharge unit is tens of milliseconds: polling would idle the slots).
class Wakeup {
 public:
  void notify();
  // Returns once notified since the last wait, or after `timeout`.
  void wait(std::chrono::milliseconds timeout);

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  bool pending_ = false;
};

// One unit at a time on its own thread, with one OpenMP thread and its own
// stop flag (sticky: once a job aborts, every later unit stops at once).
// Notifies `wakeup` (if any) when a unit ended. The unit's progress events
// never reach the front end: the slot keeps the last count of the task that
// counts `counts` (a chain's "taps") for the coordinator's progress.
class Unit_slot {
 public:
  explicit Unit_slot(const Work_job& job, Wakeup* wakeup = nullptr, io::Background_writer* writer = nullptr);
  Unit_slot(const Unit_slot&) = delete;
  Unit_slot& operator=(const Unit_slot&) = delete;
  ~Unit_slot();  // stops and joins a running unit

  void start(std::size_t unit, const std::string& counts = "");
  bool busy() const { return thread_.joinable(); }
  // The outcome once the unit ended (the thread is then joined), else nullopt.
  std::optional<Unit_outcome> poll();
  void request_stop() { stop_ = true; }
  // The running unit's last report in `counts`: done and total (0, 0 before any).
  double reported_done() const { return done_.load(); }
  double reported_total() const { return total_.load(); }

 private:
  const Work_job& job_;
  Wakeup* wakeup_;
  Run_control control_;
  std::string counts_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> finished_{false};
  std::atomic<double> done_{0}, total_{0};
  std::thread thread_;
  Unit_outcome outcome_;
};

// The slots of other processes (the MPI ranks) as a Job_coordinator reaches
// them; empty for a one-process run.
struct Remote_workers {
  std::function<void(int rank, std::int64_t slot, std::size_t unit)> assign;
  std::function<void(int rank, std::int64_t slot)> stop;   // ask its running unit to stop
  std::function<void(int rank, std::int64_t slot)> close;  // no unit is left for it
  int ranks = 1;                                           // processes in all, this one included
};

// Coordinates a job: builds it, locks its folder, prepares it, hands its units
// out to slots (the local Unit_slots and those of other processes,
// Remote_workers) in the scheduler's order, stops everything on the first failure
// or a stop request, runs `finish`, writes the unit log. The caller drives it:
//   Job_coordinator c(make_job, control);
//   while (!c.all_closed()) if (!c.step()) c.wait(job_poll_interval);
//   const int status = c.conclude();  // then c.throw_outcome()
class Job_coordinator {
 public:
  // Errors of make_job, the lock or prepare are kept: nothing is handed out,
  // and conclude() reports them.
  Job_coordinator(const std::function<Work_job()>& make_job, const Run_control& control, Remote_workers remote = {});
  ~Job_coordinator();
  Job_coordinator(const Job_coordinator&) = delete;
  Job_coordinator& operator=(const Job_coordinator&) = delete;

  // Reports of other processes: their slots once the job is built there, the
  // failure to build it, and the outcome of a unit handed to them.
  void add_remote_slots(int rank, std::int64_t count);
  void remote_failed_to_start(int rank, const std::string& message);
  void remote_outcome(int rank, std::int64_t slot, const Unit_outcome& outcome);

  // Collects the local slots' outcomes, passes a stop request on, hands out
  // ready units to idle slots. True if anything happened (else sleep a little).
  bool step();
  // Sleeps until a local unit ends or `timeout` passed.
  void wait(std::chrono::milliseconds timeout) { wakeup_.wait(timeout); }
  // True once every slot of every process was told no unit is left.
  bool all_closed() const;
  // After the loop: runs `finish` (and writes the unit log) unless a unit
  // failed or stopped; returns the job's status: 0, 1 (failure), or a
  // Stopped status (130).
  int conclude();
  // Throws what conclude() found: silo::Error (a failure) or Stopped.
  void throw_outcome() const;

 private:
  struct Worker {
    int rank = 0;
    std::int64_t slot = 0;
    enum class State { idle, busy, closed } state = State::idle;
    std::int64_t unit = -1;
    bool stop_sent = false;
  };
  struct Unit_time {
    int rank = -1;
    std::int64_t slot = -1;
    double start = 0, end = 0, cpu = 0;
  };
  void abort_all();
  void handle(int rank, std::int64_t slot, const Unit_outcome& outcome);
  void show_progress(bool force);
  void unit_started(std::size_t unit);
  void unit_done(std::size_t unit);
  std::string stop_message() const;
  double seconds() const;

  const Run_control& control_;
  Remote_workers remote_;
  Wakeup wakeup_;
  std::optional<Work_job> job_;
  std::optional<io::Folder_lock> lock_;
  std::optional<Unit_scheduler> scheduler_;
  std::vector<Worker> workers_;  // this process's slots first, then the others' as they report
  // The local units' queued output files (a discharge's), written while the slots go on;
  // a local unit that ended counts as done once its files are in place (`written`).
  std::unique_ptr<io::Background_writer> writer_;
  struct Written {
    std::size_t unit;
    std::uint64_t files_queued;
  };
  std::vector<Written> writing_;
  void mark_written();
  std::vector<std::unique_ptr<Unit_slot>> local_;
  void mark_heard(int rank);
  std::vector<bool> heard_;  // per rank: its first report arrived
  int ranks_heard_ = 1;
  std::vector<Unit_time> times_;
  std::string error_, stop_note_;
  int error_number_ = 0;  // errno of error_ when it came from a silo::File_error (rethrown as one)
  void record_error(const std::exception& e);
  int status_ = 0;
  bool aborting_ = false;
  // Progress: one task per Work_job::progress name (one process), else "units".
  struct Task {
    std::string name, counts;
    double total = 0, done = 0;  // done: the amounts of the finished units
    std::size_t left = 0;        // units not finished
    double shown = 0;            // the last count sent
    std::unique_ptr<Progress_task> bar;
  };
  std::vector<Task> tasks_;
  std::vector<std::size_t> task_of_;  // per unit, when tasks_ is used
  std::unique_ptr<Progress_task> bar_;
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now(), shown_at_ = t0_;
};

}  // namespace silo::study
