// Geometric admissibility of a packing read from a file, for the commands that
// must refuse impossible input (tap, discharge, analyze) rather than simulate it.
// `silo check` measures the same quantities to report them; this only decides.
#pragma once
#include <filesystem>
#include <string>

#include "core/packing.h"

namespace silo::io {

// Throws silo::Error "SOURCE: ..." unless the packing is one that a packing file
// can hold (the structural rules of io::parse_packing, for a packing built in
// memory, e.g. from Python arrays): a finite width > 0, a finite aperture in
// [0, width), as many x, y, r, s1, s2 as disks, finite centers and finite radii
// > 0, supports that are support codes or the id of another disk, no s2 without
// s1, and two different supports.
void require_well_formed(const Packing& packing, const std::string& source);

// Largest |coordinate| and width a packing may have, in diameters: beyond it the
// spacing of doubles (0.125 d at 1e15) no longer resolves a disk's own size, so
// no geometric statement about the packing would mean anything.
constexpr double max_coordinate = 1e15;

// Overlap (and wall or base crossing) accepted by the commands that only read a
// packing (analyze, arches, export, plot-packing, view): packings from soft-disk
// DEM codes overlap by up to about 1% of a diameter. The commands that move
// disks accept only `strict_tolerance`, the tolerance of `silo check`.
constexpr double strict_tolerance = 1e-9;
constexpr double analysis_tolerance = 1e-2;

// Throws silo::Error "SOURCE: ..." naming the disk(s) if a disk crosses the base
// (y - r < -tolerance), crosses a wall (x - r < -tolerance or x + r > width +
// tolerance; no wall check for periodic containers, where x is taken modulo the
// width), or two disks overlap by more than `tolerance` (r_i + r_j - |c_i - c_j|).
// Also rejects non-finite coordinates, non-positive radii, and coordinates or a
// width beyond max_coordinate. Expected O(n): a
// uniform cell grid (hashed, so a sparse or very tall packing costs no memory)
// with cells as large as the largest diameter.
void require_inside_and_disjoint(const Packing& packing, const std::string& source,
                                 double tolerance = strict_tolerance);

// read_packing followed by require_inside_and_disjoint: the input of every
// command that moves disks.
Packing read_admissible_packing(const std::filesystem::path& path);

// read_packing followed by require_inside_and_disjoint with analysis_tolerance:
// the input of every command that only reads packings.
Packing read_analysable_packing(const std::filesystem::path& path);

}  // namespace silo::io
