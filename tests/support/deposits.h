// A deposit of n equal disks in a box of the given width, for tests that need a
// realistic packing to work on.
#pragma once
#include <cstddef>
#include <cstdint>

#include "core/deposition.h"
#include "core/scenes.h"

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

}  // namespace silo::test
