// Geometric admissibility of a packing read from a file, for the commands that
// must refuse impossible input (tap, discharge, analyze) rather than simulate it.
// `silo check` measures the same quantities to report them; this only decides.
#pragma once
#include <filesystem>
#include <string>

#include "core/packing.h"

namespace silo::io {

// Throws silo::Error "SOURCE: ..." naming the disk(s) if a disk crosses the base
// (y - r < -tolerance), crosses a wall (x - r < -tolerance or x + r > width +
// tolerance; no wall check for periodic containers, where x is taken modulo the
// width), or two disks overlap by more than `tolerance` (r_i + r_j - |c_i - c_j|).
// Also rejects non-finite coordinates or non-positive radii. Expected O(n): a
// uniform cell grid (hashed, so a sparse or very tall packing costs no memory)
// with cells as large as the largest diameter.
void require_inside_and_disjoint(const Packing& packing, const std::string& source, double tolerance = 1e-9);

// read_packing followed by require_inside_and_disjoint: the input of every
// command that moves disks.
Packing read_admissible_packing(const std::filesystem::path& path);

}  // namespace silo::io
