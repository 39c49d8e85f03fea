// silo run SCENE.toml: the whole study of a scene (study/pipeline.h).
#include <chrono>
#include <cstdio>
#include <string>

#include "apps/commands.h"
#include "apps/progress.h"
#include "apps/stop_signal.h"
#include "core/validate.h"
#include "study/mpi/mpi_runner.h"
#include "study/pipeline.h"
#include "study/scene_io.h"
#include "study/scene_schema.h"
#include "study/sweep.h"
#include "study/work_job.h"

namespace silo::app {
namespace {

struct Run_args {
  std::string scene;
  std::string out;
  long long threads = 0;
  bool quiet = false;
  bool list_keys = false;
};

study::Study load(const Run_args& a) {
  study::Study st;
  st.scene = study::load_scene(a.scene);
  st.out = a.out.empty() ? std::filesystem::path("out") / st.scene.run.name : std::filesystem::path(a.out);
  return st;
}

void run(const Run_args& a) {
  require_thread_count(a.threads, "--threads");
  study::mpi::require_mpi_if_launched("silo run");
  install_stop_on_sigint();
  study::Run_control control;
  control.threads = static_cast<int>(a.threads);
  control.stop = &stop_flag();
  control.progress = progress_printer(a.quiet);
  const auto t0 = std::chrono::steady_clock::now();
  study::Study st;
  bool coordinator = true;
  // A scene with [[sweep]] tables: every point a study in OUT/points/ (study/sweep.h).
  if (const auto sweep = study::load_sweep(a.scene)) {
    const std::filesystem::path out = a.out.empty() ? std::filesystem::path("out") / sweep->name : std::filesystem::path(a.out);
    std::vector<study::Study> points;
    if (study::mpi::launched_by_mpi()) {
      coordinator = study::mpi::run_job_under_mpi(
          [&] {
            study::Work_job job = study::sweep_work_job(*sweep, out, &points);
            study::Study first;
            first.scene = sweep->points.front().scene;
            job.threads = study::study_threads(first, control);
            return job;
          },
          control);
    } else {
      study::run_sweep(*sweep, out, control, &points);
    }
    if (!coordinator) return;
    for (const auto& point : points)
      for (const auto& w : study::study_warnings(point))
        std::fprintf(stderr, "silo run: warning: %s: %s\n", point.scene.run.name.c_str(), w.c_str());
    if (!a.quiet)
      std::fprintf(stderr, "silo run: sweep %s (%zu points) done in %.1f s; report %s\n", sweep->name.c_str(),
                   points.size(), std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
                   (out / "index.html").c_str());
    return;
  }
  if (study::mpi::launched_by_mpi()) {
    // Each rank loads the scene; rank 0 reports any rank's error (docs/cluster.md).
    coordinator = study::mpi::run_job_under_mpi(
        [&] {
          st = load(a);
          study::Work_job job = study::study_work_job(st, &st);  // st: the finished study, on rank 0
          job.threads = study::study_threads(st, control);
          return job;
        },
        control);
  } else {
    st = load(a);
    study::run_study(st, control);
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!coordinator) return;  // rank 0 reports
  // One line per amplitude whose chains drift, freeze or say too little (also with --quiet):
  // its most serious warning; the others are in the report.
  for (const auto& amp : st.amplitudes) {
    const auto& w = amp.statistics.warnings;
    if (w.empty()) continue;
    std::string more;
    if (w.size() > 1)
      more = " (" + std::to_string(w.size() - 1) + " more warning" + (w.size() > 2 ? "s" : "") + " in " +
             (st.out / "index.html").string() + ")";
    std::fprintf(stderr, "silo run: warning: %s%s\n", w.front().c_str(), more.c_str());
  }
  if (!a.quiet)
    std::fprintf(stderr, "silo run: %s done in %.1f s; report %s\n", st.scene.run.name.c_str(), secs,
                 (st.out / "index.html").c_str());
}

void setup(CLI::App& cmd) {
  auto a = std::make_shared<Run_args>();
  cmd.add_option("scene", a->scene, "scene file (TOML)");
  cmd.add_option("--out", a->out, "output folder (default out/<scene name>)");
  cmd.add_option("--threads", a->threads, "threads (default: the scene's run.threads; 0 = all cores)");
  cmd.add_flag("--quiet", a->quiet, "no progress on stderr");
  cmd.add_flag("--list-keys", a->list_keys, "print the table of scene keys (Markdown, as in docs/run.md) and exit");
  cmd.callback([a] {
    if (a->list_keys) {
      std::fputs(study::scene_keys_markdown().c_str(), stdout);
      return;
    }
    if (a->scene.empty()) throw CLI::RequiredError("scene");
    run(*a);
  });
}

Command_registration reg{"run", "Run the whole study of a scene: tapping, discharges, arches, density maps, figures", 5,
                         setup};

}  // namespace
}  // namespace silo::app
