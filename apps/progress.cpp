#include "apps/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <vector>

namespace silo::app {

namespace {
std::string format_seconds(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  char buf[32];
  const long t = std::lround(s);
  if (t >= 3600)
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", t / 3600, (t / 60) % 60);
  else if (t >= 60)
    std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
  else
    std::snprintf(buf, sizeof buf, "%lds", t);
  return buf;
}
}  // namespace

Progress::Progress(std::string label, std::string unit, double total, bool quiet)
    : Progress(std::move(label), std::move(unit), total, stderr, ::isatty(2) != 0) {
  quiet_ = quiet;
}

Progress::Progress(std::string label, std::string unit, double total, std::FILE* out, bool tty)
    : label_(std::move(label)),
      unit_(std::move(unit)),
      total_(total),
      out_(out),
      quiet_(false),
      tty_(tty),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

Progress::~Progress() {
  if (!finished_ && tty_ && !quiet_ && drawn_) std::fputc('\n', out_);
}

void Progress::update(double done, const std::string& note) {
  if (quiet_) return;
  const auto now = std::chrono::steady_clock::now();
  const double since_last = std::chrono::duration<double>(now - last_).count();
  if (since_last < (tty_ ? 0.2 : 5.0)) return;
  last_ = now;
  drawn_ = true;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double rate = elapsed > 0 ? done / elapsed : 0;
  const double left = (total_ > 0 && rate > 0) ? (total_ - done) / rate : NAN;
  if (tty_) {
    const int width = 30;
    const double frac = total_ > 0 ? std::min(1.0, done / total_) : 0;
    std::string bar(static_cast<std::size_t>(frac * width), '#');
    bar.resize(width, '.');
    std::fprintf(out_, "\r%s [%s] %.0f/%.0f %s  %.1f %s/s  %s left %s\033[K", label_.c_str(), bar.c_str(), done, total_,
                 unit_.c_str(), rate, unit_.c_str(), format_seconds(left).c_str(), note.c_str());
  } else {
    std::fprintf(out_, "%s: %.0f/%.0f %s, %.1f %s/s, %s left %s\n", label_.c_str(), done, total_, unit_.c_str(), rate,
                 unit_.c_str(), format_seconds(left).c_str(), note.c_str());
  }
  std::fflush(out_);
}

void Progress::finish(const std::string& note) {
  if (quiet_ || finished_) return;
  finished_ = true;
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::fprintf(out_, "%s%s: done in %s %s\n", tty_ ? "\r\033[K" : "", label_.c_str(), format_seconds(elapsed).c_str(),
               note.c_str());
}

study::Progress_callback progress_printer(bool quiet) {
  if (quiet) return {};
  return progress_printer(stderr, ::isatty(2) != 0);
}

study::Progress_callback progress_printer(std::FILE* out, bool tty) {
  struct Bars {
    std::map<std::string, std::unique_ptr<Progress>> by_task;
    std::vector<std::string> running;  // in order of start; the last one owns a terminal's line
    void end(const std::string& task) {
      by_task.erase(task);
      running.erase(std::remove(running.begin(), running.end(), task), running.end());
    }
  };
  auto bars = std::make_shared<Bars>();
  return [bars, out, tty](const study::Progress_event& e) {
    switch (e.kind) {
      case study::Progress_event::Kind::start:
        bars->end(e.task);
        bars->by_task[e.task] = std::make_unique<Progress>(e.task, e.unit, e.total, out, tty);
        bars->running.push_back(e.task);
        break;
      case study::Progress_event::Kind::advance:
        if (auto it = bars->by_task.find(e.task); it != bars->by_task.end())
          if (!tty || bars->running.back() == e.task) it->second->update(e.done, e.note);
        break;
      case study::Progress_event::Kind::finish:
        if (auto it = bars->by_task.find(e.task); it != bars->by_task.end()) it->second->finish(e.note);
        bars->end(e.task);
        break;
      case study::Progress_event::Kind::cancel: bars->end(e.task); break;
    }
  };
}

}  // namespace silo::app
