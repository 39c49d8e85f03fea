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
#include <string>

#include "analysis/structure.h"

namespace silo::study {

// Reads the packing `in` (admissible: inside the container, no overlap), analyses it with
// `options` (its y_top, if set, must not be below the highest disk top) and writes `dir`.
// Throws silo::Error naming the file.
void write_packing_structure_files(const std::string& in, const analysis::Structure_options& options,
                                   const std::filesystem::path& dir);

}  // namespace silo::study
