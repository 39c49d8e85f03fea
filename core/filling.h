// The random initial filling (docs/protocol.md section 2): N disks placed uniformly at random
// without overlap in a box of the container's width above the base, tall enough
// for the requested packing fraction (default 0.3, see docs/model.md) of disks
// inflated by half the clearance. Disks keep
// a small clearance from each other and from the base so that the first steps
// of the deposition start from a configuration with no contacts.
#pragma once
#include <cstdint>
#include <vector>

#include "core/packing.h"
#include "core/random.h"

namespace silo {

struct Filling_options {
  double packing_fraction = 0.3;  // disk area / box area of the filling
  double clearance = 0.0125;      // minimum gap between disks and to the base (diameters)
  int max_attempts_per_disk = 100000;
};

// Height of the filling box for these radii: total disk area / (width *
// packing_fraction), so the box holds them at that packing fraction.
double filling_height(const std::vector<double>& radii, double width, double packing_fraction);

// Places disks of the given radii (in that order: id i gets radii[i]) in the
// container; supports are empty. Throws silo::Error if they cannot be placed.
Packing random_filling(const Container& container, const std::vector<double>& radii, const Filling_options& options,
                       Rng& rng);

}  // namespace silo
