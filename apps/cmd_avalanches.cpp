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
  std::string in, out, unclog;
  double aperture = 0, amplitude = 0, radius = 0;
  std::int64_t max_avalanches = 100, sweeps = 20, max_attempts = 100;
  std::uint64_t seed = 1;
  bool save_states = false, quiet = false;
  Engine_flags engine;
};

void run_avalanches(const Avalanches_args& a, bool radius_given) {
  study::Avalanche_run run;
  run.options.deposition = a.engine.options(a.seed);
  run.options.seed = a.seed;
  run.options.unclog.kind = parse_unclog_kind(a.unclog, "--unclog");
  run.options.unclog.amplitude = a.amplitude;
  run.options.unclog.radius = a.radius;
  if (radius_given && run.options.unclog.kind != Unclog_kind::local)
    throw Error("--unclog-radius = " + format_number(a.radius) + " applies to --unclog local only");
  if (radius_given) require_positive(a.radius, "--unclog-radius");
  run.options.unclog.mc_sweeps = static_cast<int>(require_non_negative_count(a.sweeps, "--unclog-sweeps"));
  validate_unclog_options(run.options.unclog, Parameter_style::flag);
  run.options.max_clogs = require_count(a.max_avalanches, "--max-avalanches");
  run.options.max_attempts = static_cast<int>(require_count(a.max_attempts, "--max-attempts"));
  Packing p = io::read_admissible_packing(a.in);
  require_aperture(a.aperture, p.container.width, "--aperture");
  run.options.aperture = a.aperture;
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
  cmd.add_option("--aperture", a->aperture, "width D of the centered outlet, in diameters (0 < D < width)")
      ->required();
  cmd.add_option("--unclog", a->unclog, "unclogging protocol: tap (the whole bed) or local (near the outlet)")
      ->required();
  cmd.add_option("--unclog-amplitude", a->amplitude, "shake amplitude A > 1 (expansion by A, Monte Carlo steps up to A - 1)")
      ->required();
  auto* radius = cmd.add_option("--unclog-radius", a->radius,
                                "local: shake the disks within R of the outlet's centre (default D + 1)");
  cmd.add_option("--unclog-sweeps", a->sweeps, "Monte Carlo sweeps per unclogging attempt")->capture_default_str();
  cmd.add_option("--max-avalanches", a->max_avalanches, "stop at the K-th clog")->capture_default_str();
  cmd.add_option("--max-attempts", a->max_attempts, "unclogging attempts without a disk out before giving up")
      ->capture_default_str();
  cmd.add_option("--seed", a->seed, "random seed (shakes and flows)")->capture_default_str();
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
