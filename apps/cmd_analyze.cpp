// silo analyze: density maps of docs/protocol.md section 6 averaged over the packings given (docs/formats.md).
//   silo analyze --family rings|sectors|cone-rings|semicircle-sectors|column [--rho X]
//                [--dtheta DEG] [--aperture D] [--height H] [--unit d|au] --out CSV PACKING...
// Lengths given on the command line and written to the CSV are in --unit (default d); the
// packing files are always in disk diameters. Every check runs before the CSV is written, so
// bad input leaves no output file.
#include <string>
#include <vector>

#include "analysis/density.h"
#include "apps/commands.h"
#include "core/io/packing_checks.h"
#include "core/io/packing_io.h"

namespace silo::app {
namespace {

struct Analyze_options {
  analysis::Density_request request;
  std::string out;
  std::vector<std::string> packings;
};

void run_analyze(const Analyze_options& o) {
  using namespace silo::analysis;
  const Checked_density_request request = check_density_request(o.request, Parameter_style::flag);
  std::vector<Packing> packings;
  packings.reserve(o.packings.size());
  for (const auto& path : o.packings) packings.push_back(io::read_analysable_packing(path));
  const Density_map map = density_of_packings(packings, o.packings, request, Parameter_style::flag);
  write_density_csv(o.out, map, request.length_scale);
}

void setup(CLI::App& app) {
  auto o = std::make_shared<Analyze_options>();
  app.add_option("--family", o->request.family, "rings|sectors|cone-rings|semicircle-sectors|column")->required();
  app.add_option("--rho", o->request.rho, "ring thickness / column cell height, in --unit (default 1 d)");
  app.add_option("--dtheta", o->request.dtheta, "sector opening in degrees, must divide 180 (default 10)");
  app.add_option("--aperture", o->request.aperture, "column width D in --unit (default: the packing's aperture)");
  app.add_option("--height", o->request.height,
                 "sampling height H in --unit (default: the lowest of the packings' tops, max y + r)");
  app.add_option("--unit", o->request.unit, "length unit of flags and CSV: d (disk diameters) or au (1 d = 1.61 au)");
  app.add_option("--out", o->out, "density CSV to write")->required();
  app.add_option("packings", o->packings, "packing files (the ensemble)")->required();
  app.callback([o] { run_analyze(*o); });
}

const Command_registration registration{"analyze", "Density maps in exact sampling cells, averaged over packings", 60,
                                        setup};

}  // namespace
}  // namespace silo::app
