// `silo structure --in PACKING --out DIR`: the per-disk structure of one packing
// (analysis/structure.h, docs/structure.md). Writes, each file atomically, after everything
// is computed:
//   DIR/disks.csv       one row per disk (id,cell_area,local_phi,coordination,psi6,arch, ...)
//   DIR/contacts.csv    every contact with its normal and contact point
//   DIR/cells.csv       the vertices of every clipped power cell
//   DIR/structure.json  mean_coordination, psi6_mean, fabric {eigenvalues, ...}, region, and
//                       the same summaries per region (all, bulk, cone, walls)
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "analysis/arches.h"
#include "analysis/structure.h"
#include "apps/commands.h"
#include "core/error.h"
#include "core/io/atomic_file.h"
#include "core/io/packing_checks.h"
#include "core/validate.h"

namespace silo::app {

namespace {

namespace fs = std::filesystem;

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

struct Structure_flags {
  std::string in, out, psi6 = "cell-edges";
  double y_top = std::numeric_limits<double>::quiet_NaN();
  double contact_tolerance = 1e-9, wall_band = 2.0, bulk_margin = 2.0;
};

void run_structure(const Structure_flags& f) {
  analysis::Structure_options o;
  o.psi6 = analysis::parse_psi6_weighting(f.psi6, "--psi6");
  if (!std::isnan(f.y_top)) o.y_top = require_positive(f.y_top, "--y-top");
  o.contact_tolerance = require_non_negative(f.contact_tolerance, "--contact-tolerance");
  o.wall_band = require_non_negative(f.wall_band, "--wall-band");
  o.bulk_margin = require_non_negative(f.bulk_margin, "--bulk-margin");

  const Packing p = io::read_admissible_packing(f.in);
  if (!std::isnan(o.y_top)) {
    double top = 0;
    for (std::size_t i = 0; i < p.size(); ++i) top = std::max(top, p.y[i] + p.r[i]);
    if (o.y_top < top)
      throw Error("--y-top = " + value_text(o.y_top) + " is below the highest disk top " + value_text(top) + " of " +
                  f.in);
  }
  const analysis::Arch_report arches = analysis::analyse_arches(p);
  analysis::Packing_structure s;
  try {
    s = analysis::analyse_structure(p, arches, o);
  } catch (const Error& e) {
    throw Error(f.in + ": " + e.what());
  }
  const std::string disks = analysis::format_structure_disks_csv(p, s);
  const std::string contacts = analysis::format_structure_contacts_csv(s);
  const std::string cells = analysis::format_structure_cells_csv(s);
  const std::string json = structure_json(f.in, p, s, arches, o).dump(2) + "\n";

  const fs::path dir = f.out;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw Error(dir.string() + ": cannot create folder: " + ec.message());
  io::write_file_atomically(dir / "disks.csv", disks);
  io::write_file_atomically(dir / "contacts.csv", contacts);
  io::write_file_atomically(dir / "cells.csv", cells);
  io::write_file_atomically(dir / "structure.json", json);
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
