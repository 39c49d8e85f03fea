// The MPI transport of a Work_job. Rank 0's main thread runs the coordinator of
// study/job_runner.h and is the only thread of the process that calls MPI
// (MPI_THREAD_FUNNELED); units run on Unit_slots, `slots` per rank (the rank's
// thread count), each unit with one thread. Blocking waits poll with short sleeps, so an idle rank
// (or the coordinator while it waits) costs no CPU: OpenMPI's blocking calls
// spin, which would steal a core from the units on a small machine.
#include "study/mpi/mpi_runner.h"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/io/folder_record.h"
#include "study/job_runner.h"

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
// A report's status: a rank's first report (`ready`, with its slot count), or how a unit ended.
enum Status : std::int64_t { ready = 0, done = 1, failed = 2, stopped = 3 };

struct Report {
  int rank = 0;
  std::int64_t slot = 0, unit = -1, status = ready;
  std::string message;
  std::int64_t cpu_us = 0;  // CPU time of the unit's thread, microseconds
};
constexpr std::size_t head_bytes = 4 * sizeof(std::int64_t);

Report report_of(const Unit_outcome& o, int rank, std::int64_t slot) {
  const Status status = o.status == Unit_outcome::Status::done ? done
                        : o.status == Unit_outcome::Status::failed ? failed
                                                                   : stopped;
  return {rank, slot, static_cast<std::int64_t>(o.unit), status, o.message, std::llround(1e6 * o.cpu_s)};
}

Unit_outcome outcome_of(const Report& r) {
  const Unit_outcome::Status status = r.status == done ? Unit_outcome::Status::done
                                      : r.status == failed ? Unit_outcome::Status::failed
                                                           : Unit_outcome::Status::stopped;
  return {static_cast<std::size_t>(r.unit), status, r.message, 1e-6 * static_cast<double>(r.cpu_us)};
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
  // The files this rank writes into rank 0's folder go into its record too.
  std::optional<io::Folder_record> record;
  if (job && !job->lock_folder.empty()) record.emplace(job->lock_folder, io::Folder_record::Mode::join);
  Wakeup wakeup;
  std::vector<std::unique_ptr<Unit_slot> > slots;
  if (job) {
    for (int s = 0; s < job_slots(*job, control); ++s) slots.push_back(std::make_unique<Unit_slot>(*job, &wakeup));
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
      if (auto o = slots[s]->poll()) {
        send_report(report_of(*o, mpi.rank, static_cast<std::int64_t>(s)));
        active = true;
      }
      any_busy = any_busy || slots[s]->busy();
    }
    if (closed == slots.size() && !any_busy && poll_pair(tag_final, final_status, ignored)) break;
    if (!active) wakeup.wait(job_poll_interval);
  }
  while (poll_pair(tag_stop, ignored, ignored)) {
  }
  // The job's status is rank 0's: a non-zero exit here would make the launcher
  // kill rank 0 before it printed the message.
}

// Rank 0: the coordinator of study/job_runner.h (prepare, hand-out, finish), its
// own slots included, with the other ranks' slots reached over MPI.
void coordinate(const Mpi_session& mpi, const std::function<Work_job()>& make_job, const Run_control& control) {
  Remote_workers remote;
  remote.ranks = mpi.size;
  remote.assign = [](int rank, std::int64_t slot, std::size_t unit) {
    send_pair(slot, static_cast<std::int64_t>(unit), rank, tag_assign);
  };
  remote.stop = [](int rank, std::int64_t slot) { send_pair(slot, 0, rank, tag_stop); };
  remote.close = [](int rank, std::int64_t slot) { send_pair(slot, -1, rank, tag_assign); };
  Job_coordinator coordinator(make_job, control, remote);
  while (!coordinator.all_closed()) {
    bool active = false;
    Report r;
    while (poll_report(r)) {
      active = true;
      if (r.unit >= 0)
        coordinator.remote_outcome(r.rank, r.slot, outcome_of(r));
      else if (r.status == ready)  // the rank's first report: how many slots it has
        coordinator.add_remote_slots(r.rank, r.slot);
      else  // the job could not be built on that rank
        coordinator.remote_failed_to_start(r.rank, r.message);
    }
    if (coordinator.step()) active = true;
    if (!active) coordinator.wait(job_poll_interval);
  }
  const int status = coordinator.conclude();
  for (int rank = 1; rank < mpi.size; ++rank) send_pair(status, 0, rank, tag_final);
  coordinator.throw_outcome();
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
