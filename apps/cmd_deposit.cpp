// silo deposit: random filling of N disks, then deposition (SPEC section 2).
#include <chrono>
#include <cmath>
#include <iostream>

#include "apps/cli_util.h"
#include "apps/commands.h"
#include "apps/progress.h"
#include "core/error.h"
#include "core/io/atomic_file.h"
#include "core/io/packing_io.h"
#include "core/scenes.h"
#include "core/validate.h"

namespace silo::app {
namespace {

struct Deposit_args {
  long long n = 1500;
  double width = 24.78;
  double radius = 0.5;
  std::string distribution;  // empty: mono, or bidisperse if --fraction2 > 0
  double radius2 = 0;
  double fraction2 = 0;
  double radius_min = 0;
  double radius_max = 0;
  double sigma = 0;
  double fill_fraction = 0.3;
  bool periodic = false;
  std::uint64_t seed = 1;
  std::string out;
  bool quiet = false;
  Engine_flags engine;
};

void run_deposit(const Deposit_args& a) {
  Size_distribution dist = a.fraction2 > 0 ? Size_distribution::bidisperse : Size_distribution::mono;
  if (!a.distribution.empty()) dist = parse_size_distribution(a.distribution, "--distribution");
  // Flags of another distribution are an error, not silently ignored.
  const bool continuous = dist == Size_distribution::uniform || dist == Size_distribution::gaussian;
  if (dist != Size_distribution::bidisperse && (a.fraction2 != 0 || a.radius2 != 0))
    throw Error("--fraction2 and --radius2 need --distribution bidisperse");
  if (!continuous && (a.radius_min != 0 || a.radius_max != 0))
    throw Error("--radius-min and --radius-max need --distribution uniform or gaussian");
  if (dist != Size_distribution::gaussian && a.sigma != 0) throw Error("--sigma needs --distribution gaussian");
  require_disk_count(a.n, "--n");
  Filling_spec spec;
  spec.n = static_cast<std::size_t>(a.n);
  spec.width = a.width;
  spec.distribution = dist;
  spec.radius = a.radius;
  spec.radius2 = a.radius2;
  spec.fraction2 = a.fraction2;
  spec.radius_min = a.radius_min;
  spec.radius_max = a.radius_max;
  spec.sigma = a.sigma;
  spec.periodic = a.periodic;
  spec.fill_fraction = a.fill_fraction;
  spec.seed = a.seed;
  const Filling_names names{"--n",          "--width",      "--radius", "--radius2",      "--fraction2",
                            "--radius-min", "--radius-max", "--sigma",  "--fill-fraction"};
  validate_filling(spec, names);
  const Deposition_options options = a.engine.options(a.seed);
  spec.delta = options.delta;
  Packing p = make_filling(spec);
  Progress bar("deposit", "disks stable", static_cast<double>(a.n), a.quiet);
  Deposition_options o = options;
  o.progress = [&](const Deposition_progress& pr) {
    bar.update(static_cast<double>(pr.total - pr.unstable), std::to_string(pr.sweeps) + " sweeps");
  };
  const auto t0 = std::chrono::steady_clock::now();
  const Deposition_result res = deposit(p, o);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  bar.finish("(" + std::to_string(res.stats.total_moves()) + " moves, " + std::to_string(res.stats.sweeps) +
             " sweeps, " + std::to_string(secs) + " s)");
  p.set_meta("seed", std::to_string(a.seed));
  p.set_meta("delta", io::format_double(options.delta));
  p.set_meta("fill_fraction", io::format_double(a.fill_fraction));
  io::write_packing(a.out, p);
}

void setup(CLI::App& cmd) {
  auto a = std::make_shared<Deposit_args>();
  cmd.add_option("--n", a->n, "number of disks")->required();
  cmd.add_option("--width", a->width, "container width, in diameters")->required();
  cmd.add_option("--seed", a->seed, "random seed")->capture_default_str();
  cmd.add_option("--out", a->out, "packing file to write")->required();
  cmd.add_option(
      "--distribution", a->distribution,
      "size distribution: mono, bidisperse, uniform, gaussian (default mono, or bidisperse with --fraction2)");
  cmd.add_option("--radius", a->radius, "disk radius (0.5 = monodisperse unit diameter); first species; gaussian mean")
      ->capture_default_str();
  cmd.add_option("--radius2", a->radius2, "radius of a second species (bidisperse)");
  cmd.add_option("--fraction2", a->fraction2, "number fraction of the second species")->capture_default_str();
  cmd.add_option("--radius-min", a->radius_min, "smallest radius (uniform, gaussian)");
  cmd.add_option("--radius-max", a->radius_max, "largest radius (uniform, gaussian)");
  cmd.add_option("--sigma", a->sigma, "standard deviation of the gaussian before truncation");
  cmd.add_option("--fill-fraction", a->fill_fraction, "packing fraction of the random initial filling")
      ->capture_default_str();
  cmd.add_flag("--periodic", a->periodic, "periodic lateral boundaries (x wraps with period width)");
  cmd.add_flag("--quiet", a->quiet, "no progress on stderr");
  a->engine.add_to(cmd);
  cmd.callback([a] { run_deposit(*a); });
}

Command_registration reg{"deposit", "Fill a box with N random disks and deposit them (pseudo-dynamics)", 10, setup};

}  // namespace
}  // namespace silo::app
