// `silo structure --in PACKING --out DIR`: the per-disk structure of one packing
// (study/packing_structure_files.h: the files written; docs/structure.md).
#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include "analysis/structure.h"
#include "apps/commands.h"
#include "core/validate.h"
#include "study/packing_structure_files.h"

namespace silo::app {

namespace {

struct Structure_flags {
  std::string in, out, psi6 = "cell-edges";
  double y_top = std::numeric_limits<double>::quiet_NaN();
  double contact_tolerance = 1e-9, wall_band = 2.0, bulk_margin = 2.0;
};

void run_structure(const Structure_flags& f) {
  const analysis::Structure_options o = study::structure_options(f.psi6, f.y_top, f.contact_tolerance, f.wall_band,
                                                                 f.bulk_margin, Parameter_style::flag);
  study::write_packing_structure_files(f.in, o, f.out);
}

void setup(CLI::App& cmd) {
  auto f = std::make_shared<Structure_flags>();
  cmd.add_option("--in", f->in, "packing file")->required();
  cmd.add_option("--out", f->out, "output folder (disks.csv, contacts.csv, cells.csv, structure.json)")->required();
  cmd.add_option("--y-top", f->y_top, "top of the tessellated region (default: the highest disk top)");
  cmd.add_option("--psi6", f->psi6, "psi6 neighbour weights: cell-edges | cell-neighbors | contacts")
      ->capture_default_str();
  cmd.add_option("--contact-tolerance", f->contact_tolerance, "largest surface gap counted as a contact (d)")
      ->capture_default_str();
  cmd.add_option("--wall-band", f->wall_band, "width of the near-wall regions (d)")->capture_default_str();
  cmd.add_option("--bulk-margin", f->bulk_margin, "margin of the bulk window (d)")->capture_default_str();
  cmd.callback([f] { run_structure(*f); });
}

Command_registration registration{"structure",
                                  "Power (radical Voronoi) cells, local packing fraction, contacts, psi6 and fabric "
                                  "of one packing",
                                  52, setup};

}  // namespace

}  // namespace silo::app
