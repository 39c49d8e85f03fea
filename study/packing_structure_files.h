// The report of `silo structure` (analysis/structure.h, docs/structure.md): the per-disk
// structure of one packing file written into a folder, each file atomically and only after
// everything is computed (so bad input leaves nothing):
//   DIR/disks.csv       one row per disk (id,cell_area,local_phi,coordination,psi6,arch, ...)
//   DIR/contacts.csv    every contact with its normal and contact point
//   DIR/cells.csv       the vertices of every clipped power cell
//   DIR/structure.json  mean_coordination, psi6_mean, fabric {eigenvalues, ...}, region, and
//                       the same summaries per region (all, bulk, cone, walls)
#pragma once
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "analysis/structure.h"
#include "core/validate.h"

namespace silo::study {

// The options of `silo structure` from its flags (or silo.structure's keywords, named
// in `style`): psi6 weighting by name, y_top (NaN: the highest disk top) > 0, the
// tolerance, band and margin >= 0.
analysis::Structure_options structure_options(const std::string& psi6, double y_top, double contact_tolerance,
                                              double wall_band, double bulk_margin, Parameter_style style);

// analyse_structure of an admissible packing (inside, no overlap) after the checks of
// the command: y_top not below the highest disk top (`style` names it); errors name `source`.
analysis::Packing_structure checked_structure(const Packing& packing, const analysis::Arch_report& arches,
                                              const analysis::Structure_options& options, const std::string& source,
                                              Parameter_style style);

// structure.json: the summaries of `s` (whole packing and per region), `source` as "file".
nlohmann::json structure_json(const std::string& source, const Packing& packing, const analysis::Packing_structure& s,
                              const analysis::Arch_report& arches, const analysis::Structure_options& options);

// Reads the packing `in` (admissible: inside the container, no overlap), analyses it with
// `options` (its y_top, if set, must not be below the highest disk top) and writes `dir`.
// Throws silo::Error naming the file.
void write_packing_structure_files(const std::string& in, const analysis::Structure_options& options,
                                   const std::filesystem::path& dir);

}  // namespace silo::study
