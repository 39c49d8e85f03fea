// The MPI transport of a Work_job. Rank 0's main thread is the coordinator and
// the only thread of the process that calls MPI (MPI_THREAD_FUNNELED); units
// run on worker threads, `slots` per rank (the rank's thread count), each
// unit with one thread. Blocking waits poll with short sleeps, so an idle rank
// (or the coordinator while it waits) costs no CPU: OpenMPI's blocking calls
// spin, which would steal a core from the units on a small machine.
#include "study/mpi/mpi_runner.h"

#include <omp.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "core/error.h"
#include "core/io/atomic_file.h"
#include "core/io/folder_lock.h"

#ifdef SILO_HAVE_MPI
#include <mpi.h>
#endif

namespace silo::study::mpi {

namespace {

int env_count(const char* name) {
  const char* v = std::getenv(name);
  if (!v || !*v) return -1;
  char* end = nullptr;
  const long x = std::strtol(v, &end, 10);
  return *end == 0 && x > 0 && x < (1L << 30) ? static_cast<int>(x) : -1;
}

}  // namespace

bool available() {
#ifdef SILO_HAVE_MPI
  return true;
#else
  return false;
#endif
}

int launched_processes() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"})
    if (const int n = env_count(name); n > 0) return n;
  // srun: a job step (not the batch script itself, which also sees SLURM_NTASKS).
  if (std::getenv("SLURM_STEP_ID"))
    if (const int n = env_count("SLURM_STEP_NUM_TASKS"); n > 0) return n;
  if (std::getenv("PMIX_RANK")) return 1;  // PMIx without a size in the environment
  return 0;
}

void require_mpi_if_launched(const std::string& what) {
  const int n = launched_processes();
  if (!available() && n > 1)
    throw Error(what + ": started as one of " + std::to_string(n) +
                " processes (mpirun or srun), but this silo was built without MPI; install libopenmpi-dev "
                "and openmpi-bin (scripts/install-deps.sh) and rebuild, or run it without mpirun");
}

bool launched_by_mpi() { return available() && launched_processes() > 0; }

#ifndef SILO_HAVE_MPI

bool run_job_under_mpi(const std::function<Work_job()>&, const Run_control&) {
  throw Error("this silo was built without MPI (cmake did not find it); install libopenmpi-dev and rebuild");
}

#else

namespace {

enum Tag : int { tag_report = 1, tag_assign = 2, tag_stop = 3, tag_final = 4 };
enum Status : std::int64_t { ready = 0, done = 1, failed = 2, stopped = 3 };
constexpr auto poll_interval = std::chrono::milliseconds(2);

struct Report {
  int rank = 0;
  std::int64_t slot = 0, unit = -1, status = ready;
  std::string message;
  std::int64_t cpu_us = 0;  // CPU time of the unit's thread, microseconds
};
constexpr std::size_t head_bytes = 4 * sizeof(std::int64_t);

double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

void send_report(const Report& r) {
  std::vector<char> buf(head_bytes + r.message.size());
  const std::int64_t head[4] = {r.slot, r.unit, r.status, r.cpu_us};
  std::memcpy(buf.data(), head, sizeof head);
  std::memcpy(buf.data() + head_bytes, r.message.data(), r.message.size());
  MPI_Send(buf.data(), static_cast<int>(buf.size()), MPI_BYTE, 0, tag_report, MPI_COMM_WORLD);
}

bool poll_report(Report& r) {
  int flag = 0;
  MPI_Status s;
  MPI_Iprobe(MPI_ANY_SOURCE, tag_report, MPI_COMM_WORLD, &flag, &s);
  if (!flag) return false;
  int n = 0;
  MPI_Get_count(&s, MPI_BYTE, &n);
  std::vector<char> buf(static_cast<std::size_t>(n));
  MPI_Recv(buf.data(), n, MPI_BYTE, s.MPI_SOURCE, tag_report, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  std::int64_t head[4];
  std::memcpy(head, buf.data(), sizeof head);
  r.rank = s.MPI_SOURCE;
  r.slot = head[0];
  r.unit = head[1];
  r.status = head[2];
  r.cpu_us = head[3];
  r.message.assign(buf.data() + head_bytes, buf.size() - head_bytes);
  return true;
}

void send_pair(std::int64_t a, std::int64_t b, int dest, int tag) {
  const std::int64_t v[2] = {a, b};
  MPI_Send(v, 2, MPI_INT64_T, dest, tag, MPI_COMM_WORLD);
}

bool poll_pair(int tag, std::int64_t& a, std::int64_t& b) {
  int flag = 0;
  MPI_Iprobe(0, tag, MPI_COMM_WORLD, &flag, MPI_STATUS_IGNORE);
  if (!flag) return false;
  std::int64_t v[2];
  MPI_Recv(v, 2, MPI_INT64_T, 0, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  a = v[0];
  b = v[1];
  return true;
}

// One unit at a time on its own thread, with one OpenMP thread and its own
// stop flag (sticky: once a job aborts, every later unit stops at once).
class Unit_slot {
 public:
  explicit Unit_slot(const Work_job& job) : job_(job) {
    control_.threads = 1;
    control_.stop = &stop_;
  }
  Unit_slot(const Unit_slot&) = delete;
  Unit_slot& operator=(const Unit_slot&) = delete;
  ~Unit_slot() {
    if (thread_.joinable()) {
      stop_ = true;
      thread_.join();
    }
  }

  void start(std::size_t unit) {
    finished_ = false;
    thread_ = std::thread([this, unit] {
      const double cpu0 = thread_cpu_seconds();
      try {
        job_.run_unit(unit, control_);
        outcome_ = {0, 0, static_cast<std::int64_t>(unit), done, ""};
      } catch (const Stopped& e) {
        outcome_ = {0, 0, static_cast<std::int64_t>(unit), stopped, e.what()};
      } catch (const std::exception& e) {
        outcome_ = {0, 0, static_cast<std::int64_t>(unit), failed, e.what()};
      } catch (...) {
        outcome_ = {0, 0, static_cast<std::int64_t>(unit), failed, "unknown error"};
      }
      outcome_.cpu_us = std::llround(1e6 * (thread_cpu_seconds() - cpu0));
      finished_ = true;
    });
  }
  bool busy() const { return thread_.joinable(); }
  // The outcome once the unit ended (the thread is joined).
  std::optional<Report> poll() {
    if (!thread_.joinable() || !finished_.load()) return std::nullopt;
    thread_.join();
    return outcome_;
  }
  void request_stop() { stop_ = true; }

 private:
  const Work_job& job_;
  Run_control control_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> finished_{false};
  std::thread thread_;
  Report outcome_;
};

int slots_of(const Work_job& job, const Run_control& control) {
  if (job.threads > 0) return job.threads;
  return control.threads > 0 ? control.threads : omp_get_max_threads();
}

void sleep_a_little() { std::this_thread::sleep_for(poll_interval); }

struct Mpi_session {
  int rank = 0, size = 1;
  Mpi_session() {
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
  }
  ~Mpi_session() { MPI_Finalize(); }
};

// The ranks other than 0: build the job, report `ready` with the number of
// slots, run the units assigned, wait for the final status, return.
void work(const Mpi_session& mpi, const std::function<Work_job()>& make_job, const Run_control& control) {
  std::optional<Work_job> job;
  try {
    job = make_job();
  } catch (const std::exception& e) {
    send_report({mpi.rank, 0, -1, failed, e.what()});
  }
  std::vector<std::unique_ptr<Unit_slot> > slots;
  if (job) {
    for (int s = 0; s < slots_of(*job, control); ++s) slots.push_back(std::make_unique<Unit_slot>(*job));
    send_report({mpi.rank, static_cast<std::int64_t>(slots.size()), -1, ready, ""});  // slot = how many
  }
  std::int64_t final_status = -1, ignored = 0;
  std::size_t closed = 0;  // slots told that no unit is left
  while (true) {
    bool active = false;
    std::int64_t slot = 0, unit = 0;
    while (poll_pair(tag_assign, slot, unit)) {
      active = true;
      if (unit < 0)
        ++closed;
      else
        slots.at(static_cast<std::size_t>(slot))->start(static_cast<std::size_t>(unit));
    }
    while (poll_pair(tag_stop, slot, ignored))
      if (slot >= 0 && static_cast<std::size_t>(slot) < slots.size())
        slots[static_cast<std::size_t>(slot)]->request_stop();
    bool any_busy = false;
    for (std::size_t s = 0; s < slots.size(); ++s) {
      if (control.stop_requested()) slots[s]->request_stop();
      if (auto r = slots[s]->poll()) {
        r->rank = mpi.rank;
        r->slot = static_cast<std::int64_t>(s);
        send_report(*r);
        active = true;
      }
      any_busy = any_busy || slots[s]->busy();
    }
    if (closed == slots.size() && !any_busy && poll_pair(tag_final, final_status, ignored)) break;
    if (!active) sleep_a_little();
  }
  while (poll_pair(tag_stop, ignored, ignored)) {
  }
  // The job's status is rank 0's: a non-zero exit here would make the launcher
  // kill rank 0 before it printed the message.
}

// SILO_UNIT_LOG=FILE (docs/cluster.md): one CSV row per unit and one for rank 0's final
// step: seconds since the first unit was handed out, and the CPU seconds of its thread.
template <class Times>
void write_unit_log(const std::string& file, const std::vector<std::string>& names, const Times& times,
                    double finish_start, double finish_end, double finish_cpu) {
  std::ofstream out(file);
  out << "unit,rank,slot,start_s,end_s,cpu_s\n";
  const auto field = [](double v) { return io::format_double(std::round(v * 1e4) / 1e4); };
  for (std::size_t u = 0; u < names.size(); ++u)
    out << names[u] << "," << times[u].rank << "," << times[u].slot << "," << field(times[u].start) << ","
        << field(times[u].end) << "," << field(times[u].cpu) << "\n";
  out << "finish,0,-1," << field(finish_start) << "," << field(finish_end) << "," << field(finish_cpu) << "\n";
  if (!out) throw Error(file + ": cannot write the unit log (SILO_UNIT_LOG)");
}

// Rank 0: prepare, hand the units out (its own slots included), finish.
void coordinate(const Mpi_session& mpi, const std::function<Work_job()>& make_job, const Run_control& control) {
  std::string error;      // the first failure, as the message rank 0 throws
  std::string stop_note;  // a stop request's message
  std::optional<Work_job> job;
  std::optional<io::Folder_lock> lock;  // held until every rank is told the final status
  try {
    job = make_job();
    if (!job->lock_folder.empty()) lock.emplace(job->lock_folder);
    job->prepare();
  } catch (const Stopped& e) {
    stop_note = e.what();
  } catch (const std::exception& e) {
    error = e.what();
  }
  const bool started = error.empty() && stop_note.empty();
  Unit_scheduler scheduler(started ? job->needs : std::vector<std::vector<std::size_t> >{});

  struct Worker {
    int rank = 0;
    std::int64_t slot = 0;
    enum class State { idle, busy, done } state = State::idle;
    std::int64_t unit = -1;
    bool stop_sent = false;
  };
  std::vector<Worker> workers;  // rank 0's slots first, then the others' as they report ready
  std::vector<std::unique_ptr<Unit_slot> > local;
  if (started)
    for (int s = 0; s < slots_of(*job, control); ++s) {
      local.push_back(std::make_unique<Unit_slot>(*job));
      workers.push_back({0, s});
    }
  int ranks_heard = 1;  // ranks that sent their first report (rank 0 itself)
  std::vector<bool> heard(static_cast<std::size_t>(mpi.size), false);
  heard[0] = true;
  bool aborting = !started;

  auto abort_all = [&] {
    aborting = true;
    for (auto& w : workers)
      if (w.state == Worker::State::busy && !w.stop_sent) {
        w.stop_sent = true;
        if (w.rank == 0)
          local[static_cast<std::size_t>(w.slot)]->request_stop();
        else
          send_pair(w.slot, 0, w.rank, tag_stop);
      }
  };
  auto find = [&](int rank, std::int64_t slot) -> Worker& {
    for (auto& w : workers)
      if (w.rank == rank && w.slot == slot) return w;
    throw Error("rank " + std::to_string(rank) + " reported on slot " + std::to_string(slot) + ", which it lacks");
  };

  // Per unit: when it was handed out and reported, where, and its CPU time (SILO_UNIT_LOG).
  struct Unit_time {
    int rank = -1;
    std::int64_t slot = -1;
    double start = 0, end = 0, cpu = 0;
  };
  std::vector<Unit_time> times(scheduler.size());
  const auto t0 = std::chrono::steady_clock::now();
  const auto now = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };

  Progress_task bar(control, "units", "units", static_cast<double>(scheduler.size()));
  auto handle = [&](const Report& r) {
    if (!heard[static_cast<std::size_t>(r.rank)]) {
      heard[static_cast<std::size_t>(r.rank)] = true;
      ++ranks_heard;
    }
    if (r.unit < 0) {
      if (r.status == ready) {  // the rank's first report: how many slots it has
        for (std::int64_t s = 0; s < r.slot; ++s) workers.push_back({r.rank, s});
      } else {  // the job could not be built on that rank
        if (error.empty()) error = "rank " + std::to_string(r.rank) + ": " + r.message;
        abort_all();
      }
      return;
    }
    Worker& w = find(r.rank, r.slot);
    w.state = Worker::State::idle;
    w.unit = -1;
    w.stop_sent = false;
    const std::string where =
        r.unit >= 0 ? "rank " + std::to_string(r.rank) + ", " + job->units.at(static_cast<std::size_t>(r.unit)) : "";
    if (r.status == done) {
      Unit_time& t = times.at(static_cast<std::size_t>(r.unit));
      t.end = now();
      t.cpu = 1e-6 * static_cast<double>(r.cpu_us);
      scheduler.done(static_cast<std::size_t>(r.unit));
      bar.advance(static_cast<double>(scheduler.finished()));
    } else if (r.status == failed) {
      if (error.empty()) error = where + ": " + r.message;
      abort_all();
    } else if (r.status == stopped) {
      if (stop_note.empty()) stop_note = r.message;
      abort_all();
    }
  };

  while (true) {
    bool active = false;
    Report r;
    while (poll_report(r)) {
      handle(r);
      active = true;
    }
    for (std::size_t s = 0; s < local.size(); ++s)
      if (auto o = local[s]->poll()) {
        o->rank = 0;
        o->slot = static_cast<std::int64_t>(s);
        handle(*o);
        active = true;
      }
    if (control.stop_requested() && !aborting) {
      stop_note = "stopped";
      abort_all();
    }
    for (auto& w : workers) {
      if (w.state != Worker::State::idle) continue;
      std::optional<std::size_t> u;
      if (!aborting) u = scheduler.next();
      if (u) {
        times[*u] = {w.rank, w.slot, now(), 0, 0};
        w.state = Worker::State::busy;
        w.unit = static_cast<std::int64_t>(*u);
        if (w.rank == 0)
          local[static_cast<std::size_t>(w.slot)]->start(*u);
        else
          send_pair(w.slot, w.unit, w.rank, tag_assign);
        active = true;
      } else if (aborting || scheduler.all_done()) {
        w.state = Worker::State::done;
        if (w.rank != 0) send_pair(w.slot, -1, w.rank, tag_assign);
      }
    }
    bool all_done = ranks_heard == mpi.size;
    for (const auto& w : workers) all_done = all_done && w.state == Worker::State::done;
    if (all_done) break;
    if (!active) sleep_a_little();
  }
  int status = !error.empty() ? 1 : !stop_note.empty() ? 130 : 0;
  if (status == 0) {
    bar.finish();
    const double finish_start = now(), finish_cpu = thread_cpu_seconds();
    try {
      job->finish(control);
      if (const char* log = std::getenv("SILO_UNIT_LOG"); log && *log)
        write_unit_log(log, job->units, times, finish_start, now(), thread_cpu_seconds() - finish_cpu);
    } catch (const Stopped& e) {
      stop_note = e.what();
      status = e.status();
    } catch (const std::exception& e) {
      error = e.what();
      status = 1;
    }
  } else {
    bar.finish("(stopped)");
  }
  for (int rank = 1; rank < mpi.size; ++rank) send_pair(status, 0, rank, tag_final);
  if (!error.empty()) throw Error(error);
  if (status != 0) {
    if (stop_note == "stopped" || stop_note.empty())
      stop_note = "stopped; finished work is kept in the output folder (run the same command again to resume)";
    throw Stopped(stop_note, status);
  }
}

}  // namespace

bool run_job_under_mpi(const std::function<Work_job()>& make_job, const Run_control& control) {
  Mpi_session mpi;
  if (mpi.rank == 0)
    coordinate(mpi, make_job, control);
  else
    work(mpi, make_job, control);
  return mpi.rank == 0;
}

#endif

}  // namespace silo::study::mpi
