// silo analyze: density maps of SPEC section 6 averaged over the packings given (CONTRACT.md).
//   silo analyze --family rings|sectors|cone-rings|semicircle-sectors|column [--rho X]
//                [--dtheta DEG] [--aperture D] [--height H] [--unit d|au] --out CSV PACKING...
// Lengths given on the command line and written to the CSV are in --unit (default d); the
// packing files are always in disk diameters. Every check runs before the CSV is written, so
// bad input leaves no output file.
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "analysis/density.h"
#include "apps/commands.h"
#include "core/error.h"
#include "core/io/atomic_file.h"
#include "core/io/packing_checks.h"
#include "core/io/packing_io.h"

namespace silo::app {
namespace {

struct Analyze_options {
  std::string family;
  std::optional<double> rho, dtheta, aperture, height;
  std::string unit = "d";
  std::string out;
  std::vector<std::string> packings;
};

void run_analyze(const Analyze_options& o) {
  using namespace silo::analysis;
  Density_parameters params;
  params.family = parse_density_family(o.family);
  const double scale = length_scale_of_unit(o.unit);
  if (o.packings.empty()) throw Error("no packing files given");
  if (o.rho && !(*o.rho > 0.0)) throw Error("--rho: " + io::format_double(*o.rho) + " is not a positive number");
  if (o.height && !(*o.height > 0.0))
    throw Error("--height: " + io::format_double(*o.height) + " is not a positive number");
  if (o.aperture && !(*o.aperture > 0.0))
    throw Error("--aperture: " + io::format_double(*o.aperture) + " is not a positive number");
  if (o.rho) params.rho = *o.rho / scale;
  if (o.dtheta) params.dtheta = *o.dtheta;

  std::vector<Packing> packings;
  packings.reserve(o.packings.size());
  for (const auto& path : o.packings) {
    packings.push_back(io::read_analysable_packing(path));
    if (packings.back().size() == 0) throw Error(path + ": packing has no disks");
    // One ensemble, one container: every packing must have the first one's.
    const Container &c = packings.back().container, &c0 = packings.front().container;
    if (c.width != c0.width)
      throw Error(path + ": width " + io::format_double(c.width) + " differs from " + io::format_double(c0.width) +
                  " of " + o.packings.front());
    if (c.aperture != c0.aperture)
      throw Error(path + ": aperture " + io::format_double(c.aperture) + " differs from " +
                  io::format_double(c0.aperture) + " of " + o.packings.front() + " (average one aperture at a time)");
    if (c.periodic != c0.periodic)
      throw Error(path + ": periodic=" + (c.periodic ? "1" : "0") + " differs from " + o.packings.front());
  }
  if (params.family == Density_family::column) {
    params.aperture = o.aperture ? *o.aperture / scale : packings.front().container.aperture;
    if (!(params.aperture > 0.0))
      throw Error("--aperture: not given and " + o.packings.front() + " has aperture 0 (the column needs a width)");
  }
  const std::optional<double> height = o.height ? std::optional<double>(*o.height / scale) : std::nullopt;
  const Density_map map = compute_density_map(packings, params, height);
  write_density_csv(o.out, map, scale);
}

void setup(CLI::App& app) {
  auto o = std::make_shared<Analyze_options>();
  app.add_option("--family", o->family, "rings|sectors|cone-rings|semicircle-sectors|column")->required();
  app.add_option("--rho", o->rho, "ring thickness / column cell height, in --unit (default 1 d)");
  app.add_option("--dtheta", o->dtheta, "sector opening in degrees, must divide 180 (default 10)");
  app.add_option("--aperture", o->aperture, "column width D in --unit (default: the packing's aperture)");
  app.add_option("--height", o->height,
                 "sampling height H in --unit (default: the lowest of the packings' tops, max y + r)");
  app.add_option("--unit", o->unit, "length unit of flags and CSV: d (disk diameters) or au (1 d = 1.61 au)");
  app.add_option("--out", o->out, "density CSV to write")->required();
  app.add_option("packings", o->packings, "packing files (the ensemble)")->required();
  app.callback([o] { run_analyze(*o); });
}

const Command_registration registration{"analyze", "Density maps in exact sampling cells, averaged over packings", 60,
                                        setup};

}  // namespace
}  // namespace silo::app
