// A deposit of n equal disks in a box of the given width, for tests that need a
// realistic packing to work on.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/deposition.h"
#include "core/filling.h"
#include "core/random.h"
#include "core/size_distributions.h"

namespace silo::test {

inline Packing deposit_of(std::size_t n, double width, std::uint64_t seed) {
  Filling_spec spec;
  spec.n = n;
  spec.width = width;
  spec.seed = seed;
  Packing p = make_filling(spec);
  deposit(p, {});
  return p;
}

// The random filling (not deposited) of 300 disks with radii uniform in [0.3, 0.6]
// between periodic walls 12 apart: the polydisperse periodic case of the engine tests.
inline Packing polydisperse_periodic_filling() {
  Filling_spec spec;
  spec.n = 300;
  spec.width = 12;
  spec.distribution = Size_distribution::uniform;
  spec.radius_min = 0.3;
  spec.radius_max = 0.6;
  spec.periodic = true;
  spec.seed = 4;
  return make_filling(spec);
}

// The random filling (not deposited) of 200 equal disks in a 60-degree hopper of width 10 with
// a flat bottom 3 wide: the hopper case of the engine tests.
inline Packing hopper_filling() {
  Container c;
  c.width = 10;
  c.wall_angle = 60;
  c.hopper_outlet = 3;
  Rng rng(7, 0);
  return random_filling(c, std::vector<double>(200, 0.5), Filling_options{}, rng);
}

}  // namespace silo::test
