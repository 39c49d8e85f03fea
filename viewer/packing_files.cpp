// The page of `silo view` for packing files (see packing_files.h).
#include "viewer/packing_files.h"

#include <algorithm>
#include <filesystem>
#include <iostream>

#include "analysis/density.h"
#include "core/error.h"
#include "core/io/packing_checks.h"
#include "core/io/packing_io.h"
#include "core/validate.h"

namespace silo::viewer {

namespace {

namespace fs = std::filesystem;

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
std::vector<Density_overlay> density_overlays(const std::vector<Snapshot>& snaps, const Files_view_options& o,
                                              const std::vector<std::string>& labels) {
  using analysis::Density_family;
  std::vector<Density_overlay> out;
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
    auto d = make_density_overlay(first, last, params);
    d.before_label = labels.front();
    if (last) d.after_label = labels.back();
    out.push_back(std::move(d));
  }
  return out;
}

}  // namespace

Viewer_data view_of_files(const Files_view_options& o) {
  if (o.fields.size() > o.packings.size())
    throw Error("--fields: " + std::to_string(o.fields.size()) + " files for " + std::to_string(o.packings.size()) +
                " packings (give at most one per packing, in the same order)");
  require_positive(o.rho, "--rho");
  const auto labels = labels_of(o.packings);
  Group group;
  for (std::size_t k = 0; k < o.packings.size(); ++k) {
    Snapshot s;
    s.label = labels[k];
    s.packing = io::read_analysable_packing(o.packings[k]);
    if (k < o.fields.size()) {
      fs::path f = o.fields[k];
      if (fs::is_directory(f)) f /= "disks.csv";  // the folder of `silo structure`
      s.fields = read_disk_fields(f, s.packing.size());
    }
    if (o.structure) {
      try {
        for (auto& f : structure_fields(s.packing)) s.fields.push_back(std::move(f));
      } catch (const Error& e) {
        throw Error(o.packings[k] + ": " + e.what());
      }
    }
    if (k > 0) s.previous_ids = match_disks(group.snapshots.back().packing, s.packing);
    group.snapshots.push_back(std::move(s));
  }
  if (o.density) group.density = density_overlays(group.snapshots, o, labels);
  Viewer_data data;
  data.title = o.title.empty() ? (o.packings.size() == 1 ? labels.front() : labels.front() + " \u2026 " + labels.back())
                               : o.title;
  group.label = data.title;
  data.groups.push_back(std::move(group));
  return data;
}

}  // namespace silo::viewer
