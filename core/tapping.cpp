#include "core/tapping.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "core/error.h"
#include "core/validate.h"

namespace silo {

void validate_tap_options(const Tap_options& o) {
  require_amplitude(o.amplitude, "amplitude");
  require_non_negative_count(o.mc_sweeps, "mc_sweeps");
  require_delta(o.deposition.delta, "delta");
}

void expand_vertically(Packing& p, double amplitude) {
  for (double& y : p.y) y *= amplitude;
}

double max_radius(const Packing& p) {
  double r_max = 0;
  for (double r : p.r) r_max = std::max(r_max, r);
  return r_max;
}

std::unique_ptr<geo::Cell_grid> make_mc_index(const Packing& p) {
  const double r_max = max_radius(p);
  auto index =
      std::make_unique<geo::Cell_grid>(p.container.width, p.container.periodic, std::max(2 * r_max, 1e-6), p.size());
  for (std::size_t i = 0; i < p.size(); ++i) index->insert(static_cast<int>(i), {p.x[i], p.y[i]});
  return index;
}

bool try_displacement(Packing& p, geo::Cell_grid& index, double r_max, std::size_t i, double dx, double dy) {
  const double r = p.r[i];
  const double W = p.container.width;
  double x = p.x[i] + dx;
  const double y = p.y[i] + dy;
  if (y - r < 0) return false;
  if (p.container.periodic) {
    x -= W * std::floor(x / W);
    if (x >= W) x = 0;  // rounding of a tiny negative x
  } else if (x - r < 0 || x + r > W) {
    return false;
  }
  const bool overlap = index.any_within({x, y}, r + r_max, [&](int id, double shift) {
    const auto k = static_cast<std::size_t>(id);
    if (k == i) return false;
    const double ex = p.x[k] + shift - x;
    const double ey = p.y[k] - y;
    const double contact = r + p.r[k];
    return ex * ex + ey * ey < contact * contact;
  });
  if (overlap) return false;
  p.x[i] = x;
  p.y[i] = y;
  index.move(static_cast<int>(i), {x, y});
  return true;
}

std::int64_t monte_carlo_sweep(Packing& p, geo::Cell_grid& index, double r_max, double max_step, Rng& rng) {
  const std::size_t n = p.size();
  thread_local std::vector<std::size_t> order;
  order.resize(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  for (std::size_t k = n; k > 1; --k) std::swap(order[k - 1], order[rng.below(k)]);
  std::int64_t accepted = 0;
  for (const std::size_t i : order) {
    // Length uniform in the open interval (0, max_step): u = 0 is redrawn.
    double u;
    do u = rng.uniform();
    while (u == 0.0);
    const double length = max_step * u;
    const double angle = 2 * M_PI * rng.uniform();
    if (try_displacement(p, index, r_max, i, length * std::cos(angle), length * std::sin(angle))) ++accepted;
  }
  return accepted;
}

Tap_stats tap(Packing& p, const Tap_options& options, Rng& rng) {
  validate_tap_options(options);
  if (p.container.aperture > 0)
    throw Error("tapping needs a closed base, but the packing has aperture " + value_text(p.container.aperture));
  Tap_stats stats;
  expand_vertically(p, options.amplitude);
  if (options.mc_sweeps > 0 && p.size() > 0) {
    const double r_max = max_radius(p);
    auto index = make_mc_index(p);
    const double max_step = options.amplitude - 1.0;
    for (int s = 0; s < options.mc_sweeps; ++s) {
      if (options.deposition.stop && options.deposition.stop->load(std::memory_order_relaxed)) throw Interrupted();
      stats.mc_accepted += monte_carlo_sweep(p, *index, r_max, max_step, rng);
      stats.mc_trials += static_cast<std::int64_t>(p.size());
    }
  }
  p.clear_supports();
  Deposition_options d = options.deposition;
  d.seed = rng.next();
  const Deposition_result res = deposit(p, d);
  if (!res.removed.empty()) throw Error("tap lost " + std::to_string(res.removed.size()) + " disks");
  stats.deposition = res.stats;
  return stats;
}

}  // namespace silo
