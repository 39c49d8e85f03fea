// Standard scenes, built in one place and shared by the commands, the tests and
// the benchmarks: the random initial filling of a container with given radii.
#pragma once
#include <cstdint>
#include <vector>

#include "core/filling.h"
#include "core/packing.h"

namespace silo {

struct Filling_spec {
  std::size_t n = 1500;
  double width = 24.78;
  double radius = 0.5;     // radius of the first (or only) species
  double radius2 = 0.0;    // radius of a second species; used when fraction2 > 0
  double fraction2 = 0.0;  // number fraction of the second species
  bool periodic = false;
  double fill_fraction = 0.3;
  double delta = 0.0062;   // the filling keeps a clearance of 2 delta between disks
  std::uint64_t seed = 1;
};

// Radii of the spec, the second species spread at random through the ids.
std::vector<double> filling_radii(const Filling_spec& spec, Rng& rng);

// The random initial filling of the spec (stream 1 of its seed).
Packing make_filling(const Filling_spec& spec);

}  // namespace silo
