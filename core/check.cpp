#include "core/check.h"

#include <algorithm>
#include <cmath>

#include "core/validate.h"
#include "geometry/equilibrium.h"
#include "geometry/spatial_index.h"

namespace silo {

geo::Contact_normal support_normal(const Packing& p, Support s, double xs) {
  if (s == support_left) return geo::Contact_normal::axis(1, 0);
  if (s == support_right) return geo::Contact_normal::axis(-1, 0);
  if (s == support_base) return geo::Contact_normal::axis(0, 1);
  return geo::Contact_normal::disk({xs, p.y[s]});
}

Check_report check_packing(const Packing& p, double tolerance) {
  require_check_tolerance(tolerance, "tolerance");
  Check_report rep;
  rep.tolerance = tolerance;
  const std::size_t n = p.size();
  if (n == 0) return rep;
  const double W = p.container.width;
  double r_max = 0;
  for (double r : p.r) r_max = std::max(r_max, r);
  auto index = geo::make_grid_index(W, p.container.periodic, 2 * r_max + 1e-6, n);
  for (std::size_t i = 0; i < n; ++i) index->insert(static_cast<int>(i), {p.x[i], p.y[i]});
  auto note_overlap = [&](double ov, int a, int b) {
    if (ov > rep.max_overlap) {
      rep.max_overlap = ov;
      rep.worst_overlap_a = a;
      rep.worst_overlap_b = b;
    }
  };
  std::vector<geo::Neighbor> near;
  for (std::size_t i = 0; i < n; ++i) {
    const int id = static_cast<int>(i);
    const double x = p.x[i], y = p.y[i], r = p.r[i];
    note_overlap(r - y, id, -1);
    if (!p.container.periodic) {
      note_overlap(r - x, id, -1);
      note_overlap(x + r - W, id, -1);
    }
    near.clear();
    index->query({x, y}, r + r_max, id, near);
    for (const auto& nb : near) {
      if (nb.id <= id) continue;
      const double dx = p.x[nb.id] + nb.shift_x - x, dy = p.y[nb.id] - y;
      const double distance = std::sqrt(dx * dx + dy * dy);
      note_overlap(r + p.r[nb.id] - distance, id, nb.id);
      if (rep.nested_inner < 0 && distance < std::max(r, p.r[nb.id])) {
        rep.nested_inner = r <= p.r[nb.id] ? id : nb.id;
        rep.nested_outer = r <= p.r[nb.id] ? nb.id : id;
      }
    }
    // Recorded supports must touch.
    for (const Support s : {p.s1[i], p.s2[i]}) {
      double gap = 0;
      if (s == support_none) continue;
      if (s == support_base)
        gap = std::fabs(y - r);
      else if (s == support_left)
        gap = std::fabs(x - r);
      else if (s == support_right)
        gap = std::fabs(W - r - x);
      else {
        const double dx = p.container.nearest_image_x(p.x[s], x) - x, dy = p.y[s] - y;
        gap = std::fabs(std::sqrt(dx * dx + dy * dy) - r - p.r[s]);
      }
      if (gap > rep.max_support_gap) {
        rep.max_support_gap = gap;
        rep.worst_gap_disk = id;
      }
    }
    // Stability.
    const Support a = p.s1[i], b = p.s2[i];
    bool stable = false;
    if (a == support_base)
      stable = !p.container.is_over_aperture(x);
    else if (a != support_none && b != support_none) {
      auto normal = [&](Support s) {
        return support_normal(p, s, is_disk(s) ? p.container.nearest_image_x(p.x[s], x) : 0.0);
      };
      stable = geo::is_in_equilibrium({x, y}, normal(a), normal(b));
    }
    if (!stable) rep.unstable.push_back(id);
  }
  return rep;
}

double global_packing_fraction(const Packing& p) {
  double area = 0, top = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    area += M_PI * p.r[i] * p.r[i];
    top = std::max(top, p.y[i] + p.r[i]);
  }
  return top > 0 ? area / (p.container.width * top) : 0.0;
}

}  // namespace silo
