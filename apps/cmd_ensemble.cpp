// silo ensemble: steady-state ensembles by tapping (docs/protocol.md section 3), one chain
// per amplitude and replica, resumable; folder layout in docs/tapping.md.
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>

#include "apps/cli_util.h"
#include "apps/commands.h"
#include "apps/progress.h"
#include "apps/stop_signal.h"
#include "core/error.h"
#include "core/format.h"
#include "core/io/atomic_file.h"
#include "core/io/folder_lock.h"
#include "core/io/packing_checks.h"
#include "core/io/packing_io.h"
#include "core/size_distributions.h"
#include "core/validate.h"
#include "study/ensemble_folder.h"
#include "study/mpi/mpi_runner.h"
#include "study/work_job.h"

namespace silo::app {
namespace {

struct Ensemble_args {
  std::string in;
  long long n = 0;
  double width = 24.78;
  double radius = 0.5;
  double fill_fraction = 0.3;
  bool periodic = false;
  std::vector<double> amplitudes;
  long long equilibration = 1000, production = 5000, save_every = 10, checkpoint_every = 0;
  long long replicas = 1;
  long long mc_sweeps = 20;
  std::uint64_t seed = 1;
  long long threads = 0;
  double bulk_margin = 2.0;
  std::string out;
  bool quiet = false;
  long long stop_after_taps = -1;
  Engine_flags engine;
};

study::Ensemble_folder_options folder_options(const Ensemble_args& a) {
  if (a.in.empty() == (a.n == 0)) throw Error("give either --in PACKING or --n N (with --width)");
  Filling_spec filling;  // the random start of --n
  filling.n = static_cast<std::size_t>(std::max<long long>(0, a.n));
  filling.width = a.width;
  filling.radius = a.radius;
  filling.fill_fraction = a.fill_fraction;
  filling.periodic = a.periodic;
  if (a.in.empty()) {
    require_disk_count(a.n, "--n");
    Filling_names names;
    names.n = "--n", names.width = "--width", names.radius = "--radius", names.fill_fraction = "--fill-fraction";
    validate_filling(filling, names);
  }
  for (double A : a.amplitudes) require_amplitude(A, "--amplitude");
  require_non_negative_count(a.equilibration, "--equilibration");
  require_stored_deposits(a.production, a.save_every, "--production", "--save-every");
  require_non_negative_count(a.checkpoint_every, "--checkpoint-every");
  require_replicas(a.replicas, "--replicas");
  require_non_negative_count(a.mc_sweeps, "--mc-sweeps");
  require_thread_count(a.threads, "--threads");
  require_non_negative(a.bulk_margin, "--bulk-margin");

  study::Ensemble_folder_options o;
  o.out = a.out;
  o.amplitudes = a.amplitudes;
  o.replicas = static_cast<int>(a.replicas);
  o.protocol.mc_sweeps = static_cast<int>(a.mc_sweeps);
  o.protocol.deposition = a.engine.options(a.seed);
  o.protocol.equilibration_taps = a.equilibration;
  o.protocol.production_taps = a.production;
  o.protocol.save_every = a.save_every;
  o.protocol.checkpoint_every = a.checkpoint_every;
  o.protocol.bulk_margin = a.bulk_margin;
  o.protocol.seed = a.seed;
  if (!a.in.empty()) {
    const std::string text = io::read_file(a.in);
    Packing p = io::parse_packing(text, a.in);
    if (p.size() == 0) throw Error(a.in + ": has no disks");
    io::require_inside_and_disjoint(p, a.in);  // the chains move these disks: the strict tolerance
    if (p.container.aperture > 0)
      throw Error(a.in + ": has aperture " + format_double(p.container.aperture) + "; tapping needs a closed base");
    o.start_description = "file fnv1a=" + io::content_hash(text);
    o.start.packing = std::move(p);
  } else {
    o.start.n = filling.n;
    o.start.container.width = filling.width;
    o.start.container.periodic = filling.periodic;
    o.start.radius = filling.radius;
    o.start.fill_fraction = filling.fill_fraction;
    o.start_description = "random filling";
  }
  o.stop_after_taps = a.stop_after_taps;
  return o;
}

void run(const Ensemble_args& a) {
  study::mpi::require_mpi_if_launched("silo ensemble");
  install_stop_on_sigint();
  study::Run_control control;
  control.threads = static_cast<int>(a.threads);
  control.stop = &stop_flag();
  control.progress = progress_printer(a.quiet);
  study::Ensemble_folder_result r;
  if (study::mpi::launched_by_mpi()) {  // rank 0 locks the folder (docs/cluster.md)
    const bool coordinator = study::mpi::run_job_under_mpi(
        [&] {
          study::Work_job job = study::ensemble_work_job(folder_options(a), &r);
          return job;
        },
        control);
    if (!coordinator) return;  // the result is printed once, by rank 0
  } else {
    const study::Ensemble_folder_options o = folder_options(a);
    const io::Folder_lock lock(a.out);  // one writer per folder
    r = study::run_ensemble_folder(o, control);
  }
  if (!r.complete)
    throw study::Stopped("stopped after " + std::to_string(r.taps_this_run) + " taps; checkpoints written in " + a.out +
                         "; run the same command again to continue");
  nlohmann::json j;
  j["out"] = a.out;
  j["taps_this_run"] = r.taps_this_run;
  j["chains"] = nlohmann::json::array();
  for (const study::Chain_summary& c : r.chains)
    j["chains"].push_back({{"amplitude", c.chain.amplitude},
                           {"replica", c.chain.replica},
                           {"deposits", c.deposits},
                           {"phi_bulk_mean", c.phi_bulk_mean},
                           {"phi_bulk_sem", c.phi_bulk_sem},
                           {"phi_global_mean", c.phi_global_mean},
                           {"phi_global_sem", c.phi_global_sem}});
  std::cout << j.dump() << std::endl;
}

void setup(CLI::App& cmd) {
  auto a = std::make_shared<Ensemble_args>();
  cmd.add_option("--in", a->in, "start every chain from this deposit");
  cmd.add_option("--n", a->n, "start every chain from its own random filling of N disks");
  cmd.add_option("--width", a->width, "container width for --n, in diameters")->capture_default_str();
  cmd.add_option("--radius", a->radius, "disk radius for --n")->capture_default_str();
  cmd.add_option("--fill-fraction", a->fill_fraction, "packing fraction of the random filling for --n")
      ->capture_default_str();
  cmd.add_flag("--periodic", a->periodic, "periodic lateral boundaries for --n");
  cmd.add_option("--amplitude", a->amplitudes, "tap amplitude A > 1 (repeat, or list, for several chains)")->required();
  cmd.add_option("--equilibration", a->equilibration, "taps to reach the steady state")->required();
  cmd.add_option("--production", a->production, "production taps")->required();
  cmd.add_option("--save-every", a->save_every, "store every K-th production deposit")->required();
  cmd.add_option("--checkpoint-every", a->checkpoint_every,
                 "taps between checkpoints during equilibration (0 = --save-every)")
      ->capture_default_str();
  cmd.add_option("--replicas", a->replicas, "independent chains per amplitude")->capture_default_str();
  cmd.add_option("--mc-sweeps", a->mc_sweeps, "Monte Carlo sweeps per tap")->capture_default_str();
  cmd.add_option("--seed", a->seed, "random seed")->capture_default_str();
  cmd.add_option("--threads", a->threads, "chains run in parallel (0 = OpenMP default)")->capture_default_str();
  cmd.add_option("--bulk-margin", a->bulk_margin, "bulk window margin from base, walls and surface (diameters)")
      ->capture_default_str();
  cmd.add_option("--out", a->out, "ensemble folder (created, or resumed if it exists)")->required();
  cmd.add_flag("--quiet", a->quiet, "no progress on stderr");
  cmd.add_option("--stop-after-taps", a->stop_after_taps, "test hook: stop each chain after N taps")->group("");
  a->engine.add_to(cmd);
  cmd.callback([a] { run(*a); });
}

Command_registration reg{"ensemble", "Steady-state ensembles by tapping: equilibration, production, stored deposits",
                         25, setup};

}  // namespace
}  // namespace silo::app
