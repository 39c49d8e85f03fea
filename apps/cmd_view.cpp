// silo view PACKING... --out FILE.html: the interactive viewer (docs/viewer.md) for any packing
// files, as one self-contained page. With several files (a tap sequence, a deposit and its
// discharge) the page has a slider; disks are matched between consecutive files by
// viewer::match_disks, which gives displacements and removed disks. The density overlays
// compare the first file ("before") with the last ("after") on the same cells. Every file is
// read and checked before the page is written (atomically), so bad input leaves no output.
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "analysis/density.h"
#include "apps/commands.h"
#include "core/error.h"
#include "core/io/atomic_file.h"
#include "core/io/packing_checks.h"
#include "core/io/packing_io.h"
#include "viewer/viewer_page.h"

namespace silo::app {
namespace {

namespace fs = std::filesystem;

struct View_options {
  std::vector<std::string> packings;
  std::vector<std::string> fields;
  std::string out, title;
  double rho = 1.0, dtheta = 10.0;
  bool no_density = false, structure = false;
};

// Snapshot labels: file names, or the paths as given when two files share a name.
std::vector<std::string> labels_of(const std::vector<std::string>& paths) {
  std::vector<std::string> names;
  for (const auto& p : paths) names.push_back(fs::path(p).filename().string());
  for (std::size_t i = 0; i < names.size(); ++i)
    for (std::size_t j = 0; j < names.size(); ++j)
      if (i != j && names[i] == names[j]) return paths;
  return names;
}

// The five families with the page's parameters (the column only when some packing has an aperture).
std::vector<viewer::Density_overlay> density_overlays(const std::vector<viewer::Snapshot>& snaps, const View_options& o,
                                                      const std::vector<std::string>& labels) {
  using analysis::Density_family;
  std::vector<viewer::Density_overlay> out;
  const Packing& first = snaps.front().packing;
  const Packing* last = snaps.size() > 1 ? &snaps.back().packing : nullptr;
  if (first.size() == 0) return out;
  for (const auto& s : snaps)
    if (s.packing.container.width != first.container.width) {
      std::cerr << "silo view: no density cells: " << s.label << " is not as wide as " << snaps.front().label << "\n";
      return out;
    }
  double aperture = 0;
  for (const auto& s : snaps) aperture = std::max(aperture, s.packing.container.aperture);
  for (const auto family : {Density_family::rings, Density_family::sectors, Density_family::cone_rings,
                            Density_family::semicircle_sectors, Density_family::column}) {
    analysis::Density_parameters params;
    params.family = family;
    params.rho = o.rho;
    params.dtheta = o.dtheta;
    params.aperture = aperture;
    if (family == Density_family::column && !(aperture > 0)) continue;
    auto d = viewer::make_density_overlay(first, last, params);
    d.before_label = labels.front();
    if (last) d.after_label = labels.back();
    out.push_back(std::move(d));
  }
  return out;
}

void run_view(const View_options& o) {
  if (o.fields.size() > o.packings.size())
    throw Error("--fields: " + std::to_string(o.fields.size()) + " files for " + std::to_string(o.packings.size()) +
                " packings (give at most one per packing, in the same order)");
  if (!(o.rho > 0)) throw Error("--rho: " + io::format_double(o.rho) + " is not a positive number");
  const auto labels = labels_of(o.packings);
  viewer::Group group;
  for (std::size_t k = 0; k < o.packings.size(); ++k) {
    viewer::Snapshot s;
    s.label = labels[k];
    s.packing = io::read_analysable_packing(o.packings[k]);
    if (k < o.fields.size()) {
      fs::path f = o.fields[k];
      if (fs::is_directory(f)) f /= "disks.csv";  // the folder of `silo structure`
      s.fields = viewer::read_disk_fields(f, s.packing.size());
    }
    if (o.structure) {
      try {
        for (auto& f : viewer::structure_fields(s.packing)) s.fields.push_back(std::move(f));
      } catch (const Error& e) {
        throw Error(o.packings[k] + ": " + e.what());
      }
    }
    if (k > 0) s.previous_ids = viewer::match_disks(group.snapshots.back().packing, s.packing);
    group.snapshots.push_back(std::move(s));
  }
  if (!o.no_density) group.density = density_overlays(group.snapshots, o, labels);
  viewer::Viewer_data data;
  data.title = o.title.empty() ? (o.packings.size() == 1 ? labels.front() : labels.front() + " \u2026 " + labels.back())
                               : o.title;
  group.label = data.title;
  data.groups.push_back(std::move(group));
  viewer::write_viewer_page(o.out, data);
}

void setup(CLI::App& app) {
  auto o = std::make_shared<View_options>();
  app.add_option("packings", o->packings, "packing files, shown in this order (a slider when several)")->required();
  app.add_option("--out", o->out, "HTML file to write (one self-contained page)")->required();
  app.add_option("--title", o->title, "page title (default: the file names)");
  app.add_option("--fields", o->fields,
                 "per-disk values to colour by: a CSV with an id column and numeric columns, or a folder of "
                 "`silo structure` (its disks.csv); the k-th --fields goes with the k-th packing")
      ->allow_extra_args(false)
      ->take_all();
  app.add_option("--rho", o->rho, "ring thickness and column cell height of the density overlays, in d")
      ->capture_default_str();
  app.add_option("--dtheta", o->dtheta, "sector opening of the density overlays, in degrees (divides 180)")
      ->capture_default_str();
  app.add_flag("--structure", o->structure,
               "also colour by the per-disk structure of `silo structure`: local_phi, coordination, psi6, cell_area");
  app.add_flag("--no-density", o->no_density, "no density-cell overlays");
  app.callback([o] { run_view(*o); });
}

const Command_registration registration{"view", "Interactive HTML viewer of packing files (pan, zoom, arches, density)",
                                        57, setup};

}  // namespace
}  // namespace silo::app
