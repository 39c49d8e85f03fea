// silo avalanches: a sequence of avalanches from one deposit (docs/clogging.md):
// open the outlet, flow until a clog, unclog (tap | local), flow, ... until K
// clogs or the silo empties. Writes DIR/avalanches.csv, DIR/sequence.json and,
// with --save-states, the bed after every clog; the JSON summary on stdout.
#include <chrono>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "apps/cli_util.h"
#include "apps/commands.h"
#include "apps/progress.h"
#include "apps/stop_signal.h"
#include "core/error.h"
#include "core/format.h"
#include "core/io/packing_checks.h"
#include "core/io/packing_io.h"
#include "core/unclog.h"
#include "core/validate.h"
#include "study/avalanche_files.h"

namespace silo::app {
namespace {

namespace fs = std::filesystem;

struct Avalanches_args {
  study::Avalanche_settings settings;
  double radius = 0;
  std::string in, out;
  bool save_states = false, quiet = false;
  Engine_flags engine;
};

void run_avalanches(Avalanches_args a, bool radius_given) {
  if (radius_given) a.settings.radius = a.radius;
  Packing p = io::read_admissible_packing(a.in);
  study::Avalanche_run run;
  run.options = study::checked_sequence_options(a.settings, p, a.engine.options(a.settings.seed), Parameter_style::flag);
  run.source = a.in;
  run.save_states = a.save_states;
  const fs::path dir = a.out;
  study::require_fresh_sequence_folder(dir, "--out");

  install_stop_on_sigint();
  run.options.deposition.stop = &stop_flag();
  Progress bar("avalanches", "clogs", static_cast<double>(run.options.max_clogs), a.quiet);
  const auto t0 = std::chrono::steady_clock::now();
  study::Avalanche_sequence seq;
  try {
    seq = study::run_avalanche_folder(p, run, dir, [&](const study::Avalanche_row& row) {
      bar.update(static_cast<double>(row.clogs), std::to_string(row.avalanche.index) + " avalanches, " +
                                                   std::to_string(row.avalanche.remaining) + " disks left");
    });
  } catch (const Interrupted&) {
    throw study::Stopped("interrupted; the states written so far are complete, avalanches.csv was not written");
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  bar.finish("(" + std::to_string(seq.rows.size()) + " avalanches, end " + to_string(seq.end) + ")");
  nlohmann::json j = study::sequence_json(seq, run);
  j["out"] = a.out;
  j["seconds"] = secs;
  std::cout << j.dump() << std::endl;
}

void setup(CLI::App& cmd) {
  auto a = std::make_shared<Avalanches_args>();
  cmd.add_option("--in", a->in, "stored deposit (packing file)")->required();
  cmd.add_option("--aperture", a->settings.aperture, "width D of the centered outlet, in diameters (0 < D < width)")
      ->required();
  cmd.add_option("--unclog", a->settings.unclog, "unclogging protocol: tap (the whole bed) or local (near the outlet)")
      ->required();
  cmd.add_option("--unclog-amplitude", a->settings.amplitude, "shake amplitude A > 1 (expansion by A, Monte Carlo steps up to A - 1)")
      ->required();
  auto* radius = cmd.add_option("--unclog-radius", a->radius,
                                "local: shake the disks within R of the outlet's centre (default D + 1)");
  cmd.add_option("--unclog-sweeps", a->settings.sweeps, "Monte Carlo sweeps per unclogging attempt")->capture_default_str();
  cmd.add_option("--max-avalanches", a->settings.max_avalanches, "stop at the K-th clog")->capture_default_str();
  cmd.add_option("--max-attempts", a->settings.max_attempts, "unclogging attempts without a disk out before giving up")
      ->capture_default_str();
  cmd.add_option("--seed", a->settings.seed, "random seed (shakes and flows)")->capture_default_str();
  cmd.add_flag("--save-states", a->save_states, "write DIR/state_0001.packing, ... after every clog");
  cmd.add_option("--out", a->out, "output folder (new or without an earlier sequence)")->required();
  cmd.add_flag("--quiet", a->quiet, "no progress on stderr");
  a->engine.add_to(cmd);
  cmd.callback([a, radius] { run_avalanches(*a, radius->count() > 0); });
}

Command_registration reg{"avalanches",
                         "Avalanches from one deposit: flow, clog, unclog (tap|local), ... ; avalanches.csv and JSON",
                         32, setup};

}  // namespace
}  // namespace silo::app
