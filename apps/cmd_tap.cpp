// silo tap: K taps (SPEC section 3) applied to a deposit; writes the final
// deposit and prints its packing fractions as one JSON line.
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>

#include "apps/cli_util.h"
#include "apps/commands.h"
#include "apps/progress.h"
#include "apps/stop_signal.h"
#include "core/error.h"
#include "core/io/atomic_file.h"
#include "core/io/packing_checks.h"
#include "core/io/packing_io.h"
#include "core/tapping.h"
#include "core/validate.h"
#include "study/ensemble.h"

namespace silo::app {
namespace {

struct Tap_args {
  std::string in, out;
  double amplitude = NAN;
  long long taps = 0;
  long long mc_sweeps = 20;
  std::uint64_t seed = 1;
  double bulk_margin = 2.0;
  bool quiet = false;
  Engine_flags engine;
};

void run_tap(const Tap_args& a) {
  Tap_options options;
  options.amplitude = a.amplitude;
  options.mc_sweeps = static_cast<int>(a.mc_sweeps);
  require_amplitude(a.amplitude, "--amplitude");
  require_non_negative_count(a.mc_sweeps, "--mc-sweeps");
  require_non_negative_count(a.taps, "--taps");
  require_non_negative(a.bulk_margin, "--bulk-margin");
  options.deposition = a.engine.options(a.seed);
  Packing p = io::read_admissible_packing(a.in);
  if (p.size() == 0) throw Error(a.in + ": has no disks");
  if (p.container.aperture > 0)
    throw Error(a.in + ": has aperture " + io::format_double(p.container.aperture) + "; tapping needs a closed base");

  install_stop_on_sigint();
  options.deposition.stop = &stop_flag();  // a long tap (many MC sweeps, many disks) stops within a sweep
  Rng rng(a.seed, 0);
  Progress bar("tap", "taps", static_cast<double>(a.taps), a.quiet);
  std::int64_t trials = 0, accepted = 0;
  for (long long k = 0; k < a.taps; ++k) {
    if (stop_flag().load())
      throw study::Stopped("interrupted after " + std::to_string(k) + " of " + std::to_string(a.taps) +
                           " taps; nothing written");
    Tap_stats s;
    try {
      s = tap(p, options, rng);
    } catch (const Interrupted&) {
      throw study::Stopped("interrupted during tap " + std::to_string(k + 1) + " of " + std::to_string(a.taps) +
                           "; nothing written");
    }
    trials += s.mc_trials;
    accepted += s.mc_accepted;
    bar.update(static_cast<double>(k + 1));
  }
  bar.finish();
  const std::string previous = p.meta("taps", "0");
  long long before = 0;
  try {
    before = std::stoll(previous);
  } catch (...) {
    before = 0;
  }
  p.set_meta("amplitude", io::format_double(a.amplitude));
  p.set_meta("taps", std::to_string(before + a.taps));
  p.set_meta("mc_sweeps", std::to_string(a.mc_sweeps));
  p.set_meta("seed", std::to_string(a.seed));
  p.set_meta("delta", io::format_double(options.deposition.delta));
  const study::Tap_record rec = study::measure_deposit(p, a.taps, a.bulk_margin);
  io::write_packing(a.out, p);
  nlohmann::json j;
  j["taps"] = a.taps;
  j["amplitude"] = a.amplitude;
  j["n"] = p.size();
  j["phi_bulk"] = rec.phi_bulk;
  j["phi_global"] = rec.phi_global;
  j["mc_acceptance"] = trials > 0 ? static_cast<double>(accepted) / static_cast<double>(trials) : 0.0;
  j["out"] = a.out;
  std::cout << j.dump() << std::endl;
}

void setup(CLI::App& cmd) {
  auto a = std::make_shared<Tap_args>();
  cmd.add_option("--in", a->in, "packing file to tap (a deposit)")->required();
  cmd.add_option("--amplitude", a->amplitude, "tap amplitude A > 1 (y multiplied by A)")->required();
  cmd.add_option("--taps", a->taps, "number of taps K")->required();
  cmd.add_option("--mc-sweeps", a->mc_sweeps, "Monte Carlo sweeps per tap")->capture_default_str();
  cmd.add_option("--seed", a->seed, "random seed")->capture_default_str();
  cmd.add_option("--out", a->out, "packing file to write (the final deposit)")->required();
  cmd.add_option("--bulk-margin", a->bulk_margin, "bulk window margin from base, walls and surface (diameters)")
      ->capture_default_str();
  cmd.add_flag("--quiet", a->quiet, "no progress on stderr");
  a->engine.add_to(cmd);
  cmd.callback([a] { run_tap(*a); });
}

Command_registration reg{"tap", "Tap a deposit K times: expand by A, Monte Carlo shake, redeposit", 20, setup};

}  // namespace
}  // namespace silo::app
