// silo discharge: open a centered aperture under a stored deposit and let it
// drain until every remaining disk is stable (docs/protocol.md section 4). JSON on stdout.
#include <chrono>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>

#include "apps/cli_util.h"
#include "apps/commands.h"
#include "apps/progress.h"
#include "core/io/packing_checks.h"
#include "core/io/packing_io.h"
#include "study/command_json.h"
#include "study/commands.h"

namespace silo::app {
namespace {

struct Discharge_args {
  std::string in, out;
  double aperture = 2.5;
  double aperture_x = std::numeric_limits<double>::quiet_NaN();
  std::uint64_t seed = 1;
  bool quiet = false;
  Engine_flags engine;
};

void run_discharge(const Discharge_args& a) {
  Deposition_options o = a.engine.options(a.seed);
  Packing p = io::read_admissible_packing(a.in);
  const std::size_t initial = p.size();
  Progress bar("discharge", "disks stable", static_cast<double>(initial), a.quiet);
  o.progress = [&](const Deposition_progress& pr) {
    bar.update(static_cast<double>(pr.total - pr.unstable),
               std::to_string(initial - pr.total) + " removed, " + std::to_string(pr.sweeps) + " sweeps");
  };
  const auto t0 = std::chrono::steady_clock::now();
  const Discharge_result res = study::discharge_deposit(p, a.aperture, o, a.in, Parameter_style::flag, a.aperture_x);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  bar.finish("(" + std::to_string(res.avalanche()) + " removed, " + std::to_string(res.stats.total_moves()) +
             " moves, " + std::to_string(secs) + " s)");
  io::write_packing(a.out, p);
  nlohmann::json j = study::discharge_json(res, secs);
  j["in"] = a.in;
  j["out"] = a.out;
  std::cout << j.dump() << "\n";
}

void setup(CLI::App& cmd) {
  auto a = std::make_shared<Discharge_args>();
  cmd.add_option("--in", a->in, "stored deposit (packing file)")->required();
  cmd.add_option("--aperture", a->aperture,
                 "width D of the opening, in diameters (0 < D < width; within the hopper's bottom)")
      ->required();
  cmd.add_option("--aperture-x", a->aperture_x,
                 "centre of the opening (default: the packing's aperture_x= header, else width / 2)");
  cmd.add_option("--seed", a->seed, "random seed (side of a disk exactly above its support)")->capture_default_str();
  cmd.add_option("--out", a->out, "packing file to write (the final arrangement)")->required();
  cmd.add_flag("--quiet", a->quiet, "no progress on stderr");
  a->engine.add_to(cmd);
  cmd.callback([a] { run_discharge(*a); });
}

Command_registration reg{"discharge",
                         "Open an aperture under a deposit and drain it; JSON with removed, clogged on stdout",
                         30, setup};

}  // namespace
}  // namespace silo::app
