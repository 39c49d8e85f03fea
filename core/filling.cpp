#include "core/filling.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"
#include "core/walls.h"
#include "geometry/cell_grid.h"

namespace silo {

double filling_height(const std::vector<double>& radii, double width, double packing_fraction) {
  double area = 0;
  for (double r : radii) area += M_PI * r * r;
  return area / (width * packing_fraction);
}

Packing random_filling(const Container& container, const std::vector<double>& radii, const Filling_options& options,
                       Rng& rng) {
  Packing p;
  p.container = container;
  const std::size_t n = radii.size();
  if (n == 0) return p;
  const double W = container.width;
  double r_max = 0, r_min = radii[0];
  for (double r : radii) r_max = std::max(r_max, r), r_min = std::min(r_min, r);
  const bool one_radius = r_min == r_max;  // (then p.r[id] is r_max: not read)
  if (!container.periodic && 2 * r_max > W)
    throw Error("a disk of diameter " + std::to_string(2 * r_max) + " does not fit in width " + std::to_string(W));
  const double gap = options.clearance;
  // The box is sized for disks inflated by half the clearance, so that the
  // filling stays feasible whatever the clearance (large steps delta).
  std::vector<double> inflated(radii);
  for (double& r : inflated) r += 0.5 * gap;
  double height = std::max(filling_height(inflated, W, options.packing_fraction), 2 * r_max + 2 * gap);
  // A hopper or obstacles: the box grows by the area they take (the filling's fraction is of the free area).
  const Slopes walls = slopes_of(container);
  if (walls.on) height += 0.5 * (walls.wall[0].x0 * walls.wall[0].top + (W - walls.wall[1].x0) * walls.wall[1].top) / W;
  for (const Obstacle& o : container.obstacles) height += M_PI * o.radius * o.radius / W;
  const auto clear_of_container = [&](double x, double y, double r) {
    for (const Slope& w : walls.wall)
      if (walls.on && w.gap(x, y) < r + gap) return false;
    for (const Obstacle& o : container.obstacles)
      if (std::hypot(x - o.x, y - o.y) < r + o.radius + gap) return false;
    return true;
  };
  const bool box = container.is_box();
  // (The grid itself: the overlap test reads the offsets it computes, not the
  // disks' coordinates, scattered in a large filling, and stops at the first overlap.)
  geo::Cell_grid index(W, container.periodic, 2 * r_max + gap + 1e-9, n);
  for (auto* v : {&p.x, &p.y, &p.r}) v->reserve(n);
  p.s1.reserve(n);
  p.s2.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double r = radii[i];
    bool placed = false;
    for (int attempt = 0; attempt < options.max_attempts_per_disk && !placed; ++attempt) {
      const double x = container.periodic ? rng.uniform(0, W) : rng.uniform(r, W - r);
      const double y = rng.uniform(r + gap, std::max(r + gap, height - r));
      if (!box && !clear_of_container(x, y, r)) continue;
      const bool overlap = index.any_offset_within({x, y}, r + r_max + gap, [&](int id, double dx, double dy) {
        const double need = r + (one_radius ? r_max : p.r[id]) + gap;
        return dx * dx + dy * dy < need * need;
      });
      if (overlap) continue;
      index.insert(static_cast<int>(i), {x, y});
      p.add_disk(x, y, r);
      placed = true;
    }
    if (!placed)
      throw Error("cannot place disk " + std::to_string(i) + " of " + std::to_string(n) +
                  " in the initial filling (packing fraction " + std::to_string(options.packing_fraction) +
                  " too high for this box)");
  }
  return p;
}

}  // namespace silo
