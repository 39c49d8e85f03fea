// `silo plot-packing --in PACKING --out FILE.png [--svg FILE.svg]`: a snapshot of one
// packing (docs/protocol.md section 7): disks, contacts with recorded supports (thin blue),
// mutually stable pairs of arches (thick red), walls, base and aperture.
#include <memory>

#include "apps/commands.h"
#include "core/io/packing_checks.h"
#include "core/io/packing_io.h"
#include "plot/plot.h"

namespace silo::app {

namespace {

struct Plot_packing_options {
  std::string input, png, svg;
  plot::Snapshot_options snapshot;
  bool no_contacts = false, no_arches = false;
};

void setup(CLI::App& app) {
  auto o = std::make_shared<Plot_packing_options>();
  app.add_option("--in", o->input, "Packing file to draw")->required();
  app.add_option("--out", o->png, "PNG file to write")->required();
  app.add_option("--svg", o->svg, "Also write this SVG file");
  app.add_option("--title", o->snapshot.title, "Title above the picture (default: the packing file name)");
  app.add_option("--max-width", o->snapshot.max_width, "Largest picture width in pixels")
      ->default_val(1000)
      ->check(CLI::Range(100, 20000));
  app.add_option("--max-height", o->snapshot.max_height, "Largest picture height in pixels")
      ->default_val(1400)
      ->check(CLI::Range(100, 20000));
  app.add_flag("--no-contacts", o->no_contacts, "Do not draw the contact lines");
  app.add_flag("--no-arches", o->no_arches, "Do not draw the arches");
  app.callback([o] {
    const Packing packing = io::read_analysable_packing(o->input);
    plot::Snapshot_options snapshot = o->snapshot;
    if (snapshot.title.empty()) snapshot.title = std::filesystem::path(o->input).filename().string();
    snapshot.contacts = !o->no_contacts;
    snapshot.arches = !o->no_arches;
    const std::filesystem::path svg = o->svg;
    plot::write_snapshot(packing, o->png, o->svg.empty() ? nullptr : &svg, snapshot);
  });
}

Command_registration registration{"plot-packing", "Draw a packing (disks, contacts, arches) as PNG and SVG", 55, setup};

}  // namespace

}  // namespace silo::app
