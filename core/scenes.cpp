#include "core/scenes.h"

#include <cmath>

namespace silo {

std::vector<double> filling_radii(const Filling_spec& spec, Rng& rng) {
  std::vector<double> radii(spec.n, spec.radius);
  if (spec.fraction2 > 0) {
    const auto n2 = static_cast<std::size_t>(std::llround(spec.fraction2 * static_cast<double>(spec.n)));
    for (std::size_t k = 0; k < n2 && k < spec.n; ++k) radii[k] = spec.radius2;
    for (std::size_t k = radii.size(); k > 1; --k) std::swap(radii[k - 1], radii[rng.below(k)]);
  }
  return radii;
}

Packing make_filling(const Filling_spec& spec) {
  Rng rng(spec.seed, 1);
  Container c;
  c.width = spec.width;
  c.periodic = spec.periodic;
  Filling_options fill;
  fill.packing_fraction = spec.fill_fraction;
  fill.clearance = 2 * spec.delta + 1e-6;
  return random_filling(c, filling_radii(spec, rng), fill, rng);
}

}  // namespace silo
