// silo tap: K taps (docs/protocol.md section 3) applied to a deposit; writes the final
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
#include "study/commands.h"
#include "study/ensemble.h"

namespace silo::app {
namespace {

struct Tap_args {
  study::Tap_parameters parameters;
  std::string in, out;
  double bulk_margin = 2.0;
  bool quiet = false;
  bool continue_chain = false;
  Engine_flags engine;
};

// --continue: the chain of the input goes on (study::continue_tap_chain); the flags
// not given are the chain's, those given must match it.
void run_tap(const Tap_args& a, const CLI::App& cmd) {
  study::Tap_parameters parameters = a.parameters;
  parameters.engine = a.engine.settings;
  auto given = [&cmd](const char* flag) { return cmd.get_option(flag)->count() > 0; };
  if (a.continue_chain && given("--seed"))
    throw Error("--seed and --continue: a continued chain keeps the seed of its header; leave out one of them");
  study::checked_tap_options(parameters, Parameter_style::flag);
  require_non_negative(a.bulk_margin, "--bulk-margin");
  Packing p = io::read_admissible_packing(a.in);
  // A chain continued in place (--in P --continue --out P) is the one input a command may replace:
  // it is read whole first, and the file advances by the taps asked (docs/reliability.md).
  if (a.continue_chain) io::forget_input(a.in);
  if (a.continue_chain)
    parameters = study::continue_tap_chain(
        p, parameters, {given("--mc-sweeps"), given("--delta"), given("--index"), given("--numeric"), given("--eager")},
        a.in, Parameter_style::flag);
  Tap_options options = study::checked_tap_options(parameters, Parameter_style::flag);

  install_stop_on_sigint();
  options.deposition.stop = &stop_flag();  // a long tap (many MC sweeps, many disks) stops within a sweep
  const auto taps = parameters.taps;
  Progress bar("tap", "taps", static_cast<double>(taps), a.quiet);
  std::int64_t finished = 0;
  study::Tap_series_stats stats;
  try {
    stats = study::tap_series(p, parameters, options, a.in, [&](std::int64_t done) {
      finished = done;
      if (stop_flag().load())
        throw study::Stopped("interrupted after " + std::to_string(done) + " of " + std::to_string(taps) +
                             " taps; nothing written");
      bar.update(static_cast<double>(done));
    });
  } catch (const Interrupted&) {
    throw study::Stopped("interrupted during tap " + std::to_string(finished + 1) + " of " + std::to_string(taps) +
                         "; nothing written");
  }
  bar.finish();
  const study::Tap_record rec = study::measure_deposit(p, taps, a.bulk_margin);
  io::write_packing(a.out, p);
  nlohmann::json j;
  j["taps"] = taps;
  j["amplitude"] = parameters.amplitude;
  j["n"] = p.size();
  j["phi_bulk"] = rec.phi_bulk;
  j["phi_global"] = rec.phi_global;
  j["mc_acceptance"] = stats.mc_acceptance();
  j["out"] = a.out;
  std::cout << j.dump() << std::endl;
}

void setup(CLI::App& cmd) {
  auto a = std::make_shared<Tap_args>();
  study::Tap_parameters& p = a->parameters;
  cmd.add_option("--in", a->in, "packing file to tap (a deposit)")->required();
  cmd.add_option("--amplitude", p.amplitude, "tap amplitude A > 1 (y multiplied by A)")->required();
  cmd.add_option("--taps", p.taps, "number of taps K")->required();
  cmd.add_option("--mc-sweeps", p.mc_sweeps, "Monte Carlo sweeps per tap")->capture_default_str();
  cmd.add_option("--seed", p.seed, "random seed")->capture_default_str();
  cmd.add_option("--out", a->out, "packing file to write (the final deposit)")->required();
  cmd.add_option("--bulk-margin", a->bulk_margin, "bulk window margin from base, walls and surface (diameters)")
      ->capture_default_str();
  cmd.add_flag("--quiet", a->quiet, "no progress on stderr");
  cmd.add_flag("--continue", a->continue_chain,
               "go on with the chain of --in (a packing written by tap): its seed, random stream and settings");
  a->engine.add_to(cmd);
  cmd.callback([a, &cmd] { run_tap(*a, cmd); });
}

Command_registration reg{"tap", "Tap a deposit K times: expand by A, Monte Carlo shake, redeposit", 20, setup};

}  // namespace
}  // namespace silo::app
