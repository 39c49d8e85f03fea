#include "study/job_runner.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>

#include "core/error.h"
#include "core/error_text.h"
#include "core/format.h"
#include "core/io/atomic_file.h"

namespace silo::study {

int job_slots(const Work_job& job, const Run_control& control) {
  if (job.threads > 0) return job.threads;
  return control.threads > 0 ? control.threads : omp_get_max_threads();
}

void Wakeup::notify() {
  {
    std::lock_guard lock(mutex_);
    pending_ = true;
  }
  cv_.notify_all();
}

void Wakeup::wait(std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  cv_.wait_for(lock, timeout, [this] { return pending_; });
  pending_ = false;
}

Unit_slot::Unit_slot(const Work_job& job, Wakeup* wakeup, io::Background_writer* writer)
    : job_(job), wakeup_(wakeup) {
  control_.threads = 1;
  control_.stop = &stop_;
  control_.writer = writer;
  control_.progress = [this](const Progress_event& e) {
    if (counts_.empty() || e.unit != counts_ || e.kind != Progress_event::Kind::advance) return;
    total_ = e.total;
    done_ = e.done;
  };
}

Unit_slot::~Unit_slot() {
  if (thread_.joinable()) {
    stop_ = true;
    thread_.join();
  }
}

void Unit_slot::start(std::size_t unit, const std::string& counts) {
  finished_ = false;
  counts_ = counts;
  done_ = 0;
  total_ = 0;
  thread_ = std::thread([this, unit] {
    const double cpu0 = thread_cpu_seconds();
    outcome_ = {unit, Unit_outcome::Status::done, "", 0};
    try {
      job_.run_unit(unit, control_);
      if (control_.writer) outcome_.files_queued = control_.writer->queued();
    } catch (const Stopped& e) {
      outcome_ = {unit, Unit_outcome::Status::stopped, e.what(), 0};
    } catch (const Interrupted&) {  // a loop that polls the process's stop flag (core/stop.h)
      outcome_ = {unit, Unit_outcome::Status::stopped, "", 0};
    } catch (const std::exception& e) {
      outcome_ = {unit, Unit_outcome::Status::failed, describe(e), 0};
    } catch (...) {
      outcome_ = {unit, Unit_outcome::Status::failed, "unknown error", 0};
    }
    outcome_.cpu_s = thread_cpu_seconds() - cpu0;
    finished_ = true;
    if (wakeup_) wakeup_->notify();
  });
}

std::optional<Unit_outcome> Unit_slot::poll() {
  if (!thread_.joinable() || !finished_.load()) return std::nullopt;
  thread_.join();
  return outcome_;
}

Job_coordinator::Job_coordinator(const std::function<Work_job()>& make_job, const Run_control& control,
                                 Remote_workers remote)
    : control_(control), remote_(std::move(remote)) {
  heard_.assign(static_cast<std::size_t>(std::max(1, remote_.ranks)), false);
  heard_[0] = true;
  try {
    job_ = make_job();
    if (!job_->lock_folder.empty()) lock_.emplace(job_->lock_folder);
    job_->prepare();
  } catch (const Stopped& e) {
    stop_note_ = e.what();
  } catch (const std::exception& e) {
    record_error(e);
  }
  const bool started = error_.empty() && stop_note_.empty();
  scheduler_.emplace(started ? job_->needs : std::vector<std::vector<std::size_t>>{});
  times_.resize(scheduler_->size());
  if (!started) {
    aborting_ = true;
    return;
  }
  writer_ = std::make_unique<io::Background_writer>();
  for (int s = 0; s < job_slots(*job_, control_); ++s) {
    local_.push_back(std::make_unique<Unit_slot>(*job_, &wakeup_, writer_.get()));
    workers_.push_back({0, s});
  }
  const std::vector<Work_job::Unit_progress>& p = job_->progress;
  if (remote_.assign || p.size() != job_->units.size()) {
    bar_ = std::make_unique<Progress_task>(control_, "units", "units", static_cast<double>(scheduler_->size()));
    return;
  }
  for (std::size_t u = 0; u < p.size(); ++u) {
    std::size_t t = 0;
    while (t < tasks_.size() && tasks_[t].name != p[u].task) ++t;
    if (t == tasks_.size()) {
      tasks_.emplace_back();
      tasks_.back().name = p[u].task;
      tasks_.back().counts = p[u].counts;
    }
    tasks_[t].total += p[u].amount;
    ++tasks_[t].left;
    task_of_.push_back(t);
  }
}

void Job_coordinator::unit_started(std::size_t unit) {
  if (tasks_.empty()) return;
  Task& t = tasks_[task_of_[unit]];
  if (!t.bar) t.bar = std::make_unique<Progress_task>(control_, t.name, t.counts, t.total);
}

void Job_coordinator::unit_done(std::size_t unit) {
  if (tasks_.empty()) return;
  Task& t = tasks_[task_of_[unit]];
  t.done += job_->progress[unit].amount;
  if (--t.left == 0 && t.bar) {
    t.bar->advance(t.total);
    t.bar->finish();
  }
}

Job_coordinator::~Job_coordinator() = default;

double Job_coordinator::seconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
}

std::string Job_coordinator::stop_message() const {
  const std::string where =
      job_ && !job_->lock_folder.empty() ? job_->lock_folder.string() : std::string("the output folder");
  return "stopped; finished work is kept in " + where + " (run the same command again to resume)";
}

void Job_coordinator::abort_all() {
  aborting_ = true;
  for (auto& w : workers_)
    if (w.state == Worker::State::busy && !w.stop_sent) {
      w.stop_sent = true;
      if (w.rank == 0)
        local_[static_cast<std::size_t>(w.slot)]->request_stop();
      else
        remote_.stop(w.rank, w.slot);
    }
}

// Rank `rank` has sent its first report (slots or failure); counted once.
void Job_coordinator::mark_heard(int rank) {
  if (rank > 0 && static_cast<std::size_t>(rank) < heard_.size() && !heard_[static_cast<std::size_t>(rank)]) {
    heard_[static_cast<std::size_t>(rank)] = true;
    ++ranks_heard_;
  }
}

void Job_coordinator::add_remote_slots(int rank, std::int64_t count) {
  mark_heard(rank);
  for (std::int64_t s = 0; s < count; ++s) workers_.push_back({rank, s});
}

void Job_coordinator::remote_failed_to_start(int rank, const std::string& message) {
  mark_heard(rank);
  if (error_.empty()) error_ = "rank " + std::to_string(rank) + ": " + message;
  abort_all();
}

void Job_coordinator::remote_outcome(int rank, std::int64_t slot, const Unit_outcome& outcome) {
  handle(rank, slot, outcome);
}

void Job_coordinator::handle(int rank, std::int64_t slot, const Unit_outcome& o) {
  Worker* w = nullptr;
  for (auto& x : workers_)
    if (x.rank == rank && x.slot == slot) w = &x;
  if (!w || w->state != Worker::State::busy || w->unit != static_cast<std::int64_t>(o.unit))
    throw Error("rank " + std::to_string(rank) + " reported unit " + std::to_string(o.unit) + " on slot " +
                std::to_string(slot) + ", which was not running it");
  w->state = Worker::State::idle;
  w->unit = -1;
  w->stop_sent = false;
  const std::string name = job_->units.at(o.unit);
  const std::string where = remote_.assign ? "rank " + std::to_string(rank) + ", " + name : name;
  switch (o.status) {
    case Unit_outcome::Status::done:
      times_.at(o.unit).end = seconds();
      times_.at(o.unit).cpu = o.cpu_s;
      if (rank == 0 && writer_ && o.files_queued > writer_->written()) {
        writing_.push_back({o.unit, o.files_queued});  // done once its files are in place
        break;
      }
      scheduler_->done(o.unit);
      unit_done(o.unit);
      break;
    case Unit_outcome::Status::failed:
      if (error_.empty()) error_ = where + ": " + o.message;
      abort_all();
      break;
    case Unit_outcome::Status::stopped:  // an Interrupted unit carries no message of its own
      if (stop_note_.empty()) stop_note_ = o.message.empty() ? stop_message() : o.message;
      abort_all();
      break;
  }
}

// The units whose queued files are now in place are done; a failed write fails
// the unit that was waiting for it.
void Job_coordinator::mark_written() {
  if (writing_.empty()) return;
  if (const std::exception_ptr failure = writer_->failure()) {
    if (error_.empty()) {
      try {
        std::rethrow_exception(failure);
      } catch (const std::exception& e) {
        error_ = job_->units.at(writing_.front().unit) + ": " + describe(e);
      }
    }
    writing_.clear();
    abort_all();
    return;
  }
  const std::uint64_t written = writer_->written();
  std::size_t kept = 0;
  for (const Written& w : writing_) {
    if (w.files_queued > written) {
      writing_[kept++] = w;
      continue;
    }
    times_.at(w.unit).end = seconds();
    scheduler_->done(w.unit);
    unit_done(w.unit);
  }
  writing_.resize(kept);
}

bool Job_coordinator::step() {
  bool active = false;
  for (std::size_t s = 0; s < local_.size(); ++s)
    if (auto o = local_[s]->poll()) {
      handle(0, static_cast<std::int64_t>(s), *o);
      active = true;
    }
  if (!writing_.empty()) {
    const std::size_t before = writing_.size();
    mark_written();
    active = active || writing_.size() != before;
  }
  if (control_.stop_requested() && !aborting_) {
    if (stop_note_.empty()) stop_note_ = stop_message();
    abort_all();
  }
  for (auto& w : workers_) {
    if (w.state != Worker::State::idle) continue;
    std::optional<std::size_t> u;
    if (!aborting_) u = scheduler_->next();
    if (u) {
      times_[*u] = {w.rank, w.slot, seconds(), 0, 0};
      w.state = Worker::State::busy;
      w.unit = static_cast<std::int64_t>(*u);
      unit_started(*u);
      if (w.rank == 0)
        local_[static_cast<std::size_t>(w.slot)]->start(*u, tasks_.empty() ? "" : tasks_[task_of_[*u]].counts);
      else
        remote_.assign(w.rank, w.slot, *u);
      active = true;
    } else if (aborting_ || scheduler_->all_done()) {
      w.state = Worker::State::closed;
      if (w.rank != 0) remote_.close(w.rank, w.slot);
    }
  }
  show_progress(active);
  return active;
}

void Job_coordinator::show_progress(bool force) {
  const auto now = std::chrono::steady_clock::now();
  if (!force && now - shown_at_ < std::chrono::milliseconds(200)) return;
  shown_at_ = now;
  if (bar_) {
    bar_->advance(static_cast<double>(scheduler_->finished()));
    return;
  }
  // Per task: its finished units, and what its running units reported (a resumed
  // chain reports the taps left: the ones it did before count as done).
  std::vector<double> done(tasks_.size());
  for (std::size_t t = 0; t < tasks_.size(); ++t) done[t] = tasks_[t].done;
  for (const auto& w : workers_)
    if (w.state == Worker::State::busy && w.rank == 0) {
      const auto u = static_cast<std::size_t>(w.unit);
      const Unit_slot& slot = *local_[static_cast<std::size_t>(w.slot)];
      if (slot.reported_total() > 0)
        done[task_of_[u]] += job_->progress[u].amount - slot.reported_total() + slot.reported_done();
    }
  const std::string note =
      "(units " + std::to_string(scheduler_->finished()) + "/" + std::to_string(scheduler_->size()) + ")";
  for (std::size_t t = 0; t < tasks_.size(); ++t) {
    Task& task = tasks_[t];
    if (!task.bar || task.left == 0 || !(done[t] > task.shown)) continue;  // counts only grow
    task.shown = done[t];
    task.bar->advance(done[t], note);
  }
}

bool Job_coordinator::all_closed() const {
  if (ranks_heard_ < remote_.ranks) return false;
  for (const auto& w : workers_)
    if (w.state != Worker::State::closed) return false;
  return true;
}

namespace {

// SILO_UNIT_LOG=FILE (docs/cluster.md): one CSV row per unit and one for the final
// step: seconds since the first unit was handed out, and the CPU seconds of its thread.
template <class Times>
void write_unit_log(const std::string& file, const std::vector<std::string>& names, const Times& times,
                    double finish_start, double finish_end, double finish_cpu) {
  std::ofstream out(file);
  out << "unit,rank,slot,start_s,end_s,cpu_s\n";
  const auto field = [](double v) { return format_double(std::round(v * 1e4) / 1e4); };
  for (std::size_t u = 0; u < names.size(); ++u)
    out << names[u] << "," << times[u].rank << "," << times[u].slot << "," << field(times[u].start) << ","
        << field(times[u].end) << "," << field(times[u].cpu) << "\n";
  out << "finish,0,-1," << field(finish_start) << "," << field(finish_end) << "," << field(finish_cpu) << "\n";
  if (!out) throw Error(file + ": cannot write the unit log (SILO_UNIT_LOG)");
}

}  // namespace

int Job_coordinator::conclude() {
  local_.clear();  // every slot is closed: nothing runs there any more
  if (writer_) {  // the files of the units that ended (all of them unless a unit failed or stopped)
    try {
      writer_->flush();
    } catch (const std::exception& e) {
      if (error_.empty()) record_error(e);
    }
  }
  status_ = !error_.empty() ? 1 : !stop_note_.empty() ? 130 : 0;
  if (status_ == 0 && control_.stop_requested()) {  // after the last unit, before the final step
    stop_note_ = stop_message();
    status_ = 130;
  }
  if (status_ == 0) {
    if (bar_) bar_->finish();
    for (auto& t : tasks_)
      if (t.bar) t.bar->finish();  // every unit ended: finished already
    const double finish_start = seconds(), finish_cpu = thread_cpu_seconds();
    try {
      job_->finish(control_);
      if (const char* log = std::getenv("SILO_UNIT_LOG"); log && *log)
        write_unit_log(log, job_->units, times_, finish_start, seconds(), thread_cpu_seconds() - finish_cpu);
    } catch (const Stopped& e) {
      stop_note_ = e.what();
      status_ = e.status();
    } catch (const std::exception& e) {
      record_error(e);
      status_ = 1;
    }
    // A Ctrl-C during the final step (the summary and the page) still ends the run non-zero,
    // as one before it does: the files are complete, but the user asked to stop.
    if (status_ == 0 && control_.stop_requested()) {
      stop_note_ = stop_message();
      status_ = 130;
    }
  } else {
    if (bar_) bar_->finish("(stopped)");
    for (auto& t : tasks_)
      if (t.bar) t.bar->finish("(stopped)");  // no effect on the tasks that finished
  }
  return status_;
}

void Job_coordinator::record_error(const std::exception& e) {
  error_ = describe(e);
  const auto* file = dynamic_cast<const File_error*>(&e);
  error_number_ = file ? file->error_number() : 0;
}

void Job_coordinator::throw_outcome() const {
  if (!error_.empty() && error_number_ != 0) throw File_error(error_, error_number_);  // an OSError in Python
  if (!error_.empty()) throw Error(error_);
  if (status_ != 0) throw Stopped(stop_note_.empty() ? stop_message() : stop_note_, status_);
}

void run_job(const Work_job& job, const Run_control& control) {
  Job_coordinator coordinator([&job] { return job; }, control);
  while (!coordinator.all_closed())
    if (!coordinator.step()) coordinator.wait(job_poll_interval);
  coordinator.conclude();
  coordinator.throw_outcome();
}

}  // namespace silo::study
