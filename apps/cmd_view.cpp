// silo view PACKING... --out FILE.html: the interactive viewer (docs/viewer.md) for any packing
// files, as one self-contained page. With several files (a tap sequence, a deposit and its
// discharge) the page has a slider; disks are matched between consecutive files by
// viewer::match_disks, which gives displacements and removed disks. The density overlays
// compare the first file ("before") with the last ("after") on the same cells. Every file is
// read and checked before the page is written (atomically), so bad input leaves no output.
#include <memory>
#include <string>
#include <vector>

#include "apps/commands.h"
#include "viewer/packing_files.h"

namespace silo::app {
namespace {

struct View_options {
  viewer::Files_view_options files;
  std::string out;
  bool no_density = false;
};

void run_view(View_options o) {
  o.files.density = !o.no_density;
  viewer::write_viewer_page(o.out, viewer::view_of_files(o.files));
}

void setup(CLI::App& app) {
  auto o = std::make_shared<View_options>();
  app.add_option("packings", o->files.packings, "packing files, shown in this order (a slider when several)")
      ->required();
  app.add_option("--out", o->out, "HTML file to write (one self-contained page)")->required();
  app.add_option("--title", o->files.title, "page title (default: the file names)");
  app.add_option("--fields", o->files.fields,
                 "per-disk values to colour by: a CSV with an id column and numeric columns, or a folder of "
                 "`silo structure` (its disks.csv); the k-th --fields goes with the k-th packing")
      ->allow_extra_args(false)
      ->take_all();
  app.add_option("--rho", o->files.rho, "ring thickness and column cell height of the density overlays, in d")
      ->capture_default_str();
  app.add_option("--dtheta", o->files.dtheta, "sector opening of the density overlays, in degrees (divides 180)")
      ->capture_default_str();
  app.add_flag("--structure", o->files.structure,
               "also colour by the per-disk structure of `silo structure`: local_phi, coordination, psi6, cell_area");
  app.add_flag("--no-density", o->no_density, "no density-cell overlays");
  app.callback([o] { run_view(*o); });
}

const Command_registration registration{"view", "Interactive HTML viewer of packing files (pan, zoom, arches, density)",
                                        57, setup};

}  // namespace
}  // namespace silo::app
