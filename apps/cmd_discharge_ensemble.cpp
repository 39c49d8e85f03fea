// silo discharge-ensemble: discharge every stored deposit of an ensemble once,
// in parallel and resumably (study/discharge_folder.h); writes the outputs and a
// manifest CSV into --out, prints the ensemble statistics as JSON on stdout.
#include <iostream>
#include <nlohmann/json.hpp>

#include "analysis/discharge_stats.h"
#include "apps/cli_util.h"
#include "apps/commands.h"
#include "apps/progress.h"
#include "apps/stop_signal.h"
#include "core/error.h"
#include "core/io/atomic_file.h"
#include "core/io/folder_lock.h"
#include "core/validate.h"
#include "study/command_json.h"
#include "study/discharge_folder.h"
#include "study/mpi/mpi_runner.h"
#include "study/work_job.h"

namespace silo::app {
namespace {

struct Ensemble_args {
  std::string manifest;
  std::vector<std::string> in;
  double aperture = 2.5;
  std::uint64_t seed = 1;
  long long threads = 0;
  std::size_t bin_width = 1;
  std::string out;
  bool quiet = false;
  Engine_flags engine;
};

nlohmann::json to_json(const Avalanche_statistics& s) {
  return {{"runs", s.runs},
          {"mean", study::number_or_null(s.mean)},
          {"sem", study::number_or_null(s.sem)},
          {"min", s.min},
          {"max", s.max},
          {"bin_width", s.bin_width},
          {"histogram", s.histogram}};
}

struct Discharge_inputs {
  std::vector<std::filesystem::path> deposits;
  study::Ensemble_discharge_options options;
};

Discharge_inputs inputs(const Ensemble_args& a) {
  if (a.manifest.empty() == a.in.empty()) throw Error("give exactly one of --manifest or --in");
  require_thread_count(a.threads, "--threads");
  require_count(static_cast<std::int64_t>(a.bin_width), "--bin-width");
  require_positive(a.aperture, "--aperture");
  std::vector<std::filesystem::path> deposits;
  if (!a.manifest.empty())
    deposits = study::read_deposit_list(a.manifest);
  else
    deposits.assign(a.in.begin(), a.in.end());
  study::Ensemble_discharge_options o;
  o.aperture = a.aperture;
  o.engine = a.engine.options(a.seed);
  o.seed = a.seed;
  return {std::move(deposits), o};
}

void run_ensemble(const Ensemble_args& a) {
  study::mpi::require_mpi_if_launched("silo discharge-ensemble");
  study::Run_control control;
  control.threads = static_cast<int>(a.threads);
  install_stop_on_sigint();
  control.stop = &stop_flag();
  control.progress = progress_printer(a.quiet);
  std::vector<study::Discharge_record> records;
  if (study::mpi::launched_by_mpi()) {  // rank 0 locks the folder (docs/cluster.md)
    const bool coordinator = study::mpi::run_job_under_mpi(
        [&] {
          const Discharge_inputs in = inputs(a);
          study::Work_job job = study::discharge_work_job(in.deposits, a.out, in.options, &records);
          return job;
        },
        control);
    if (!coordinator) return;  // the statistics are printed once, by rank 0
  } else {
    const Discharge_inputs in = inputs(a);
    const io::Folder_lock lock(a.out);  // one writer per folder
    records = study::discharge_ensemble(in.deposits, a.out, in.options, control);
  }
  std::size_t resumed = 0;
  std::vector<Discharge_outcome> outcomes;
  for (const auto& r : records) {
    outcomes.push_back({r.removed, r.clogged});
    resumed += r.resumed;
  }
  const Discharge_statistics st = discharge_statistics(outcomes, a.bin_width);
  nlohmann::json j;
  j["aperture"] = a.aperture;
  j["manifest"] = (std::filesystem::path(a.out) / study::discharge_manifest_name(a.aperture)).string();
  j["runs"] = st.runs;
  j["resumed"] = resumed;
  j["clogged"] = st.clogged;
  j["clogging_fraction"] = study::number_or_null(st.clogging_fraction);
  j["avalanche"] = to_json(st.all);
  j["avalanche_clogged"] = to_json(st.clogged_runs);
  std::cout << j.dump() << "\n";
}

void setup(CLI::App& cmd) {
  auto a = std::make_shared<Ensemble_args>();
  cmd.add_option("--manifest", a->manifest,
                 "CSV listing the deposits (column deposit_file, file, packing or path; relative to its folder)");
  cmd.add_option("--in", a->in, "deposit packing files");
  cmd.add_option("--aperture", a->aperture, "width D of the centered opening, in diameters")->required();
  cmd.add_option("--seed", a->seed, "random seed; discharge k uses its own stream of (seed, k)")->capture_default_str();
  cmd.add_option("--threads", a->threads, "OpenMP threads (0: default)")->capture_default_str();
  cmd.add_option("--bin-width", a->bin_width, "avalanche-size histogram bin width, in disks")->capture_default_str();
  cmd.add_option("--out", a->out, "output folder (discharged packings and the manifest CSV)")->required();
  cmd.add_flag("--quiet", a->quiet, "no progress on stderr");
  a->engine.add_to(cmd);
  cmd.callback([a] { run_ensemble(*a); });
}

Command_registration reg{"discharge-ensemble",
                         "Discharge every deposit of an ensemble once (parallel, resumable); manifest CSV and "
                         "statistics",
                         31, setup};

}  // namespace
}  // namespace silo::app
