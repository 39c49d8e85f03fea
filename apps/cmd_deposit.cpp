// silo deposit: random filling of N disks, then deposition (docs/protocol.md section 2).
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "apps/cli_util.h"
#include "apps/commands.h"
#include "apps/progress.h"
#include "core/error.h"
#include "core/io/packing_io.h"
#include "study/commands.h"

namespace silo::app {
namespace {

struct Deposit_args {
  study::Deposit_parameters parameters;
  std::vector<std::string> obstacles;  // --obstacle X,Y,R, in order
  std::string out;
  bool quiet = false;
  Engine_flags engine;
};

// "X,Y,R": three finite numbers, else one line naming the flag and its value.
Obstacle parse_obstacle(const std::string& text) {
  Obstacle o;
  double* fields[3] = {&o.x, &o.y, &o.radius};
  std::size_t at = 0;
  for (int k = 0; k < 3; ++k) {
    const std::size_t end = k < 2 ? text.find(',', at) : text.size();
    const std::string field = end == std::string::npos ? std::string() : text.substr(at, end - at);
    char* stop = nullptr;
    *fields[k] = field.empty() ? 0.0 : std::strtod(field.c_str(), &stop);
    if (field.empty() || stop != field.c_str() + field.size() || !std::isfinite(*fields[k]) ||
        (k == 2 && text.find(',', at) != std::string::npos))
      throw Error("--obstacle '" + text + "' must be X,Y,R: three finite numbers (the centre and the radius)");
    at = end + 1;
  }
  return o;
}

void run_deposit(const Deposit_args& a) {
  study::Deposit_parameters parameters = a.parameters;
  parameters.engine = a.engine.settings;
  for (const std::string& text : a.obstacles) parameters.obstacles.push_back(parse_obstacle(text));
  Progress bar("deposit", "disks stable", static_cast<double>(parameters.n), a.quiet);
  const auto t0 = std::chrono::steady_clock::now();
  const study::Deposit_outcome res =
      study::deposit_filling(parameters, Parameter_style::flag, [&](const Deposition_progress& pr) {
        bar.update(static_cast<double>(pr.total - pr.unstable), std::to_string(pr.sweeps) + " sweeps");
      });
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  bar.finish("(" + std::to_string(res.result.stats.total_moves()) + " moves, " +
             std::to_string(res.result.stats.sweeps) + " sweeps, " + std::to_string(secs) + " s)");
  io::write_packing(a.out, res.packing);
}

void setup(CLI::App& cmd) {
  auto a = std::make_shared<Deposit_args>();
  study::Deposit_parameters& p = a->parameters;
  cmd.add_option("--n", p.n, "number of disks")->required();
  cmd.add_option("--width", p.width, "container width, in diameters")->required();
  cmd.add_option("--seed", p.seed, "random seed")->capture_default_str();
  cmd.add_option("--out", a->out, "packing file to write")->required();
  cmd.add_option(
      "--distribution", p.distribution,
      "size distribution: mono, bidisperse, uniform, gaussian (default mono, or bidisperse with --fraction2)");
  cmd.add_option("--radius", p.radius, "disk radius (0.5 = monodisperse unit diameter); first species; gaussian mean")
      ->capture_default_str();
  cmd.add_option("--radius2", p.radius2, "radius of a second species (bidisperse)");
  cmd.add_option("--fraction2", p.fraction2, "number fraction of the second species")->capture_default_str();
  cmd.add_option("--radius-min", p.radius_min, "smallest radius (uniform, gaussian)");
  cmd.add_option("--radius-max", p.radius_max, "largest radius (uniform, gaussian)");
  cmd.add_option("--sigma", p.sigma, "standard deviation of the gaussian before truncation");
  cmd.add_option("--fill-fraction", p.fill_fraction, "packing fraction of the random initial filling")
      ->capture_default_str();
  cmd.add_flag("--periodic", p.periodic, "periodic lateral boundaries (x wraps with period width)");
  cmd.add_option("--wall-angle", p.wall_angle,
                 "hopper: walls at DEG in [0, 90) above the horizontal from the ends of the flat bottom (0 = the box)");
  cmd.add_option("--hopper-outlet", p.hopper_outlet,
                 "hopper: width B of the flat bottom between the walls' feet, centred on the outlet (needs --wall-angle)");
  cmd.add_option("--aperture-x", p.aperture_x, "centre of the outlet (and of the hopper's bottom); default width / 2");
  cmd.add_option("--obstacle", a->obstacles, "a fixed obstacle disk X,Y,R (centre and radius); repeatable")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd.add_flag("--quiet", a->quiet, "no progress on stderr");
  a->engine.add_to(cmd);
  cmd.callback([a] { run_deposit(*a); });
}

Command_registration reg{"deposit", "Fill a box (or a hopper, with obstacles) with N random disks and deposit them (pseudo-dynamics)", 10, setup};

}  // namespace
}  // namespace silo::app
