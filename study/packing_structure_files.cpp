// The report of `silo structure` (see packing_structure_files.h).
#include "study/packing_structure_files.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "analysis/arches.h"
#include "core/error.h"
#include "core/format.h"
#include "core/io/atomic_file.h"
#include "core/io/packing_checks.h"
#include "core/validate.h"

namespace silo::study {

namespace {

nlohmann::json fabric_json(const analysis::Fabric& f) {
  return {{"contacts", f.contacts},
          {"tensor", {{f.xx, f.xy}, {f.xy, f.yy}}},
          {"eigenvalues", {f.major, f.minor}},
          {"anisotropy", f.anisotropy},
          {"direction_deg", f.direction_deg}};
}

nlohmann::json region_json(const analysis::Region_summary& r) {
  return {{"disks", r.disks},
          {"mean_coordination", r.mean_coordination},
          {"psi6_mean", r.psi6_mean},
          {"mean_local_phi", r.mean_local_phi},
          {"phi", r.phi},
          {"fabric", fabric_json(r.fabric)}};
}

}  // namespace

nlohmann::json structure_json(const std::string& source, const Packing& p, const analysis::Packing_structure& s,
                              const analysis::Arch_report& arches, const analysis::Structure_options& o) {
  using analysis::Structure_region;
  const analysis::Region_summary& all = s.summary(Structure_region::all);
  std::size_t walls = 0, base = 0, surface = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    walls += static_cast<std::size_t>(s.wall_contacts[i]);
    base += static_cast<std::size_t>(s.base_contacts[i]);
    surface += s.free_surface[i];
  }
  nlohmann::json j;
  j["file"] = source;
  j["n_disks"] = p.size();
  j["periodic"] = s.periodic;
  j["region"] = {{"x_lo", s.region.x_lo}, {"x_hi", s.region.x_hi}, {"y_lo", s.region.y_lo}, {"y_hi", s.region.y_hi}};
  j["contact_tolerance"] = o.contact_tolerance;
  j["psi6_weighting"] = std::string(analysis::psi6_weighting_name(o.psi6));
  j["phi"] = s.phi;
  j["cell_area_sum"] = s.cell_area_sum;
  j["mean_local_phi"] = all.mean_local_phi;
  j["free_surface_disks"] = surface;
  j["contacts"] = s.contacts.size();
  j["wall_contacts"] = walls;
  j["base_contacts"] = base;
  j["mean_coordination"] = all.mean_coordination;
  j["psi6_mean"] = all.psi6_mean;
  j["psi6_global"] = s.psi6_global;
  j["fabric"] = fabric_json(all.fabric);
  j["arches"] = arches.arches.size();
  j["fraction_in_arches"] = arches.fraction_in_arches;
  nlohmann::json regions;
  for (Structure_region r : analysis::structure_regions)
    regions[std::string(analysis::region_name(r))] = region_json(s.summary(r));
  regions["bulk"]["margin"] = o.bulk_margin;
  regions["walls"]["band"] = o.wall_band;
  j["regions"] = std::move(regions);
  return j;
}

analysis::Structure_options structure_options(const std::string& psi6, double y_top, double contact_tolerance,
                                              double wall_band, double bulk_margin, Parameter_style style) {
  auto name = [style](std::string_view field) { return parameter_name(field, style); };
  analysis::Structure_options o;
  o.psi6 = analysis::parse_psi6_weighting(psi6, name("psi6"));
  if (!std::isnan(y_top)) o.y_top = require_positive(y_top, name("y_top"));
  o.contact_tolerance = require_non_negative(contact_tolerance, name("contact_tolerance"));
  o.wall_band = require_non_negative(wall_band, name("wall_band"));
  o.bulk_margin = require_non_negative(bulk_margin, name("bulk_margin"));
  return o;
}

analysis::Packing_structure checked_structure(const Packing& p, const analysis::Arch_report& arches,
                                              const analysis::Structure_options& o, const std::string& source,
                                              Parameter_style style) {
  if (!std::isnan(o.y_top)) {
    double top = 0;
    for (std::size_t i = 0; i < p.size(); ++i) top = std::max(top, p.y[i] + p.r[i]);
    if (o.y_top < top)
      throw Error(parameter_name("y_top", style) + " = " + format_number(o.y_top) + " is below the highest disk top " +
                  format_number(top) + " of " + source);
  }
  try {
    return analysis::analyse_structure(p, arches, o);
  } catch (const Error& e) {
    throw Error(source + ": " + e.what());
  }
}

void write_packing_structure_files(const std::string& in, const analysis::Structure_options& o,
                                   const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  const Packing p = io::read_admissible_packing(in);
  const analysis::Arch_report arches = analysis::analyse_arches(p);
  const analysis::Packing_structure s = checked_structure(p, arches, o, in, Parameter_style::flag);
  const std::string disks = analysis::format_structure_disks_csv(p, s);
  const std::string contacts = analysis::format_structure_contacts_csv(s);
  const std::string cells = analysis::format_structure_cells_csv(s);
  const std::string json = structure_json(in, p, s, arches, o).dump(2) + "\n";

  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw Error(dir.string() + ": cannot create folder: " + ec.message());
  io::write_file_atomically(dir / "disks.csv", disks);
  io::write_file_atomically(dir / "contacts.csv", contacts);
  io::write_file_atomically(dir / "cells.csv", cells);
  io::write_file_atomically(dir / "structure.json", json);
}

}  // namespace silo::study
