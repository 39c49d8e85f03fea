// Synthetic series for the statistics tests: AR(1), x_{t+1} - mean = phi (x_t - mean) + noise e_t,
// started in its stationary law, so its statistical inefficiency is (1 + phi) / (1 - phi)
// from the first value. Drawn from the project's Rng: a fixed seed gives a fixed series.
#pragma once
#include <cmath>
#include <vector>

#include "core/random.h"

namespace silo::test {

inline std::vector<double> ar1_series(Rng& rng, std::size_t n, double phi, double mean = 0, double noise = 1) {
  std::vector<double> x(n);
  double v = rng.normal() / std::sqrt(1 - phi * phi);
  for (auto& xi : x) {
    xi = mean + noise * v;
    v = phi * v + rng.normal();
  }
  return x;
}

}  // namespace silo::test
