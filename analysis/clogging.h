// Clogging statistics of avalanche sequences (docs/clogging.md): the geometry of
// the arch that blocks the outlet, the statistics of the avalanches of one
// aperture, and the fits of the mean avalanche against the aperture.
//
// Guarantees: read-only, no I/O; results depend only on the input (and on the
// seed given for the bootstrap p-value, drawn from its own Rng stream).
#pragma once
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "analysis/arches.h"
#include "core/packing.h"

namespace silo::analysis {

// ---- The blocking arch ----------------------------------------------------------------

// Angle (degrees, in [0, 360)) at every disk of `arch`, left to right: at disk i,
// between the segments from its center to its left and right neighbours, measured
// on the side facing the outlet (below the arch): phi_i = (atan2(b) - atan2(a))
// mod 360 with a = left neighbour - c_i, b = right neighbour - c_i. A straight
// horizontal chain gives 180, the crown of an arch bent upward less than 180, a
// disk lower than both neighbours (a "defect", Lozano et al., PRL 109, 068001,
// 2012) more than 180. The neighbours of the end disks outside the arch are the
// supports they rest on: a disk's center, or the contact point on a wall.
std::vector<double> arch_angles(const Packing& packing, const Arch& arch);

struct Arch_geometry {
  std::size_t disks = 0;  // 0: no blocking arch
  double span = NAN;      // horizontal extent of the centers
  double height = NAN;    // vertical extent of the centers
  double max_angle = NAN;  // the largest of arch_angles (degrees)
};

// The blocking arch of a packing over its aperture (analyse_arches), or disks = 0.
Arch_geometry blocking_arch_geometry(const Packing& packing);
Arch_geometry arch_geometry(const Packing& packing, const Arch& arch);

}  // namespace silo::analysis
