// High-precision reference areas for validating cell_area() (see cell_area.h).
//
// Independent of the closed form on purpose: the cell data are taken as exact rationals (the
// doubles of the cell and of its ray directions), the clipped wedge polygon is built in exact
// rational arithmetic, the crossings of its edges with the circles come from CGAL's
// Exact_circular_kernel_2 (algebraic points a0 + a1 sqrt(root)), and the area is a fan of
// triangles from O, each intersected with the annulus, summed in 60-digit MPFR floats
// (Boost.Multiprecision). Cancellation in the fan is harmless at 60 digits.
#include <CGAL/Exact_circular_kernel_2.h>
#include <CGAL/Gmpq.h>

#include <algorithm>
#include <boost/multiprecision/mpfr.hpp>
#include <cmath>
#include <random>

#include "geometry/cell_area.h"

namespace silo::geo {

namespace {

using Kernel = CGAL::Exact_circular_kernel_2;
using Q = CGAL::Gmpq;
using Real = boost::multiprecision::number<boost::multiprecision::mpfr_float_backend<60>>;

struct QP {
  Q x, y;
};

Real to_real(const Q& q) {
  Real r;
  mpfr_set_q(r.backend().data(), q.mpq(), MPFR_RNDN);
  return r;
}

template <class Root>
Real root_to_real(const Root& v) {
  Real value = to_real(v.a0());
  if (v.is_extended()) value += to_real(v.a1()) * sqrt(to_real(v.root()));
  return value;
}

Q cross(const QP& a, const QP& b) { return a.x * b.y - a.y * b.x; }

std::vector<QP> clip_exact(const std::vector<QP>& poly, const QP& n) {
  std::vector<QP> out;
  const std::size_t m = poly.size();
  for (std::size_t i = 0; i < m; ++i) {
    const QP& a = poly[i];
    const QP& b = poly[(i + 1) % m];
    const Q sa = cross(n, a), sb = cross(n, b);
    if (sa >= 0) out.push_back(a);
    if ((sa > 0 && sb < 0) || (sa < 0 && sb > 0)) {
      const Q t = sa / (sa - sb);
      out.push_back({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)});
    }
  }
  return out;
}

// Signed area of triangle(O, a, b) ∩ {r_in <= |p| < r_out}.
Real fan_term(const QP& a, const QP& b, const Q& r_in, bool has_outer, const Q& r_out) {
  if (a.x == b.x && a.y == b.y) return Real(0);
  const Real ax = to_real(a.x), ay = to_real(a.y), bx = to_real(b.x), by = to_real(b.y);
  const Real ex = bx - ax, ey = by - ay, e2 = ex * ex + ey * ey;
  std::vector<Real> cuts{Real(0), Real(1)};
  const Kernel::Line_arc_2 arc(Kernel::Segment_2(Kernel::Point_2(a.x, a.y), Kernel::Point_2(b.x, b.y)));
  auto add_crossings = [&](const Q& r) {
    const Kernel::Circle_2 circle(Kernel::Point_2(0, 0), r * r);
    using Result = typename CGAL::CK2_Intersection_traits<Kernel, Kernel::Line_arc_2, Kernel::Circle_2>::type;
    std::vector<Result> results;
    CGAL::intersection(arc, circle, std::back_inserter(results));
    for (const Result& res : results) {
      const auto* point = boost::get<std::pair<Kernel::Circular_arc_point_2, unsigned>>(&res);
      if (!point) continue;
      const Real px = root_to_real(point->first.x()), py = root_to_real(point->first.y());
      cuts.push_back(((px - ax) * ex + (py - ay) * ey) / e2);
    }
  };
  if (r_in > 0) add_crossings(r_in);
  if (has_outer) add_crossings(r_out);
  std::sort(cuts.begin(), cuts.end());
  const Real rin2 = to_real(r_in) * to_real(r_in);
  const Real rout2 = has_outer ? to_real(r_out) * to_real(r_out) : Real(0);
  Real total = 0;
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
    const Real ta = cuts[k], tb = cuts[k + 1];
    if (!(tb > ta)) continue;
    const Real px = ax + ta * ex, py = ay + ta * ey, qx = ax + tb * ex, qy = ay + tb * ey;
    const Real tm = (ta + tb) / 2, mx = ax + tm * ex, my = ay + tm * ey, m2 = mx * mx + my * my;
    const Real c = px * qy - py * qx, d = px * qx + py * qy;
    const Real dphi = atan2(c, d);
    if (m2 < rin2) continue;
    if (!has_outer || m2 < rout2)
      total += c / 2 - rin2 * dphi / 2;
    else
      total += (rout2 - rin2) * dphi / 2;
  }
  return total;
}

Real annulus_polygon_area_exact(const std::vector<QP>& poly, const Q& r_in, bool has_outer, const Q& r_out) {
  Real total = 0;
  for (std::size_t i = 0; i < poly.size(); ++i)
    total += fan_term(poly[i], poly[(i + 1) % poly.size()], r_in, has_outer, r_out);
  return total;
}

}  // namespace

double cell_area_high_precision(const Cell_shape& cell) {
  if (!(cell.x_hi > cell.x_lo) || !(cell.y_hi > cell.y_lo) || !(cell.r_out > cell.r_in) ||
      !(cell.theta_hi > cell.theta_lo))
    return 0.0;
  const Q ox(cell.ox), oy(cell.oy);
  const std::vector<QP> rect{{Q(cell.x_lo) - ox, Q(cell.y_lo) - oy},
                             {Q(cell.x_hi) - ox, Q(cell.y_lo) - oy},
                             {Q(cell.x_hi) - ox, Q(cell.y_hi) - oy},
                             {Q(cell.x_lo) - ox, Q(cell.y_hi) - oy}};
  const Q r_in(std::max(0.0, cell.r_in));
  const bool has_outer = std::isfinite(cell.r_out);
  const Q r_out(has_outer ? cell.r_out : 0.0);
  Real area = 0;
  if (cell.theta_hi - cell.theta_lo >= 360.0) {
    area = annulus_polygon_area_exact(rect, r_in, has_outer, r_out);
  } else {
    // The sweep from d_lo counter-clockwise to d_hi, decided exactly from the two directions;
    // a sweep beyond 180 degrees is cut by the exact perpendicular of d_lo.
    const Vector_2d lo = ray_direction(cell.theta_lo), hi = ray_direction(cell.theta_hi);
    const QP d_lo{Q(lo.x), Q(lo.y)}, d_hi{Q(hi.x), Q(hi.y)};
    const Q turn = cross(d_lo, d_hi), along = d_lo.x * d_hi.x + d_lo.y * d_hi.y;
    std::vector<std::pair<QP, QP>> wedges;
    if (turn > 0) {
      wedges.push_back({d_lo, d_hi});
    } else if (turn == 0 && along > 0) {
      // same ray: an empty sweep
    } else {
      // 180 degrees or more: cut by the exact perpendicular and, beyond 180, by -d_lo.
      const QP perp{-d_lo.y, d_lo.x}, back{-d_lo.x, -d_lo.y};
      wedges.push_back({d_lo, perp});
      if (turn == 0) {
        wedges.push_back({perp, d_hi});
      } else {
        wedges.push_back({perp, back});
        wedges.push_back({back, d_hi});
      }
    }
    for (const auto& [a, b] : wedges) {
      const auto poly = clip_exact(clip_exact(rect, a), QP{-b.x, -b.y});
      area += annulus_polygon_area_exact(poly, r_in, has_outer, r_out);
    }
  }
  return static_cast<double>(area);
}

std::vector<Cell_shape> degenerate_validation_cells() {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<Cell_shape> cells;
  auto add = [&](double ox, double oy, double r_in, double r_out, double t_lo, double t_hi, double x_lo, double x_hi,
                 double y_lo, double y_hi) {
    cells.push_back({ox, oy, r_in, r_out, t_lo, t_hi, x_lo, x_hi, y_lo, y_hi});
  };
  // Outer circle tangent to a rectangle side from inside (full disk) and from outside (touch only).
  add(0, 0, 0, 1, 0, 360, -2, 2, -3, 1);
  add(0, 0, 0, 1, 0, 360, -2, 2, 1, 3);
  add(0, 0, 1, 2, 0, 360, -1, 1, -1, 1);  // inner circle tangent to all four sides: 4 - pi
  add(0, 0, 1, 3, 0, 360, -1, 1, -5, 5);  // inner circle tangent to two sides
  // Half disk touching the top and both sides of its rectangle.
  add(0, 0, 0, 1, 0, 180, -1, 1, 0, 1);
  // Rectangle corners exactly on circles (3-4-5 triangle).
  add(0, 0, 0, 5, 0, 360, 0, 3, 0, 4);
  add(0, 0, 5, inf, 0, 360, 3, 6, 4, 8);
  add(0, 0, 0, 5, 0, 360, 3, 6, 4, 8);
  add(0, 0, 3, 5, 0, 90, 0, 3, 0, 4);
  // Rays along rectangle sides and through a corner.
  add(0, 0, 0, inf, 0, 90, 0, 1, 0, 1);
  add(0, 0, 0, inf, 0, 45, 0, 1, 0, 1);
  add(0, 0, 0, inf, 90, 180, 0, 1, 0, 1);
  add(12.39, 0, 0, inf, 0, 180, 0, 24.78, 0, 60);
  add(12.39, 0, 0, inf, 170, 180, 0, 24.78, 0, 60);
  add(12.39, 0, 0, 12.39, 60, 120, 0, 24.78, 0, 60);
  // Circle through rectangle corners up to rounding (r = sqrt(2)).
  add(0, 0, 0, std::sqrt(2.0), 0, 360, -1, 1, -1, 1);
  add(0, 0, std::sqrt(2.0), inf, 0, 360, -1, 1, -1, 1);
  // Zero-area cells: empty rectangle, empty sweep, empty annulus, rectangle out of reach.
  add(0, 0, 0, 5, 0, 360, 1, 1, 0, 4);
  add(0, 0, 0, 5, 30, 30, 0, 3, 0, 4);
  add(0, 0, 2, 2, 0, 360, -3, 3, -3, 3);
  add(0, 0, 0, 1, 0, 360, 2, 3, 2, 3);
  add(0, 0, 10, 11, 0, 360, -3, 3, -3, 3);
  add(0, 0, 0, inf, 180, 360, -3, 3, 0, 3);
  // r_in = 0 and r_out = inf with no angular limit: the rectangle itself.
  add(0, 0, 0, inf, 0, 360, -3, 4, -2, 5);
  // Sweeps beyond 180 degrees and negative angles.
  add(0, 0, 0.5, 2, -30, 250, -1.5, 1.5, -1.5, 1.5);
  add(1, 1, 0, 3, 350, 710, -1, 2, -1, 2);
  return cells;
}

std::vector<Cell_shape> random_validation_cells(std::size_t count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  auto below = [&](int n) { return static_cast<int>(std::uniform_int_distribution<int>(0, n - 1)(rng)); };
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<Cell_shape> cells;
  cells.reserve(count);
  while (cells.size() < count) {
    Cell_shape c;
    if (below(5) < 2) {
      // Generic cell.
      c.ox = uniform(-5, 30), c.oy = uniform(-5, 5);
      c.x_lo = uniform(-10, 30), c.x_hi = c.x_lo + uniform(0.01, 30);
      c.y_lo = uniform(-10, 30), c.y_hi = c.y_lo + uniform(0.01, 30);
      c.r_in = below(5) == 0 ? 0.0 : uniform(0, 30);
      c.r_out = below(7) == 0 ? inf : c.r_in + uniform(0.01, 30);
      c.theta_lo = uniform(-360, 360);
      c.theta_hi = c.theta_lo + uniform(0.1, 400);
    } else {
      // A cell of one of the five density families (docs/protocol.md section 6), random parameters.
      const double w = uniform(10, 40), h = uniform(5, 80), rho = uniform(0.3, 3);
      const double dtheta = 180.0 / (1 + below(180));
      c.ox = w / 2, c.oy = 0, c.x_lo = 0, c.x_hi = w, c.y_lo = 0, c.y_hi = h;
      switch (below(5)) {
        case 0: {  // ring
          const int k = below(static_cast<int>(5 * w / rho));
          c.r_in = k * rho, c.r_out = std::min((k + 1) * rho, 5 * w);
          break;
        }
        case 1: {  // sector
          const int k = below(static_cast<int>(std::lround(180 / dtheta)));
          c.r_out = inf, c.theta_lo = k * dtheta, c.theta_hi = (k + 1) * dtheta;
          break;
        }
        case 2: {  // cone ring
          const int k = below(std::max(1, static_cast<int>(w / 2 / rho)));
          c.r_in = k * rho, c.r_out = std::min((k + 1) * rho, w / 2), c.theta_lo = 60, c.theta_hi = 120;
          break;
        }
        case 3: {  // semicircle sector
          const int k = below(static_cast<int>(std::lround(180 / dtheta)));
          c.r_out = w / 2, c.theta_lo = k * dtheta, c.theta_hi = (k + 1) * dtheta;
          break;
        }
        default: {  // column rectangle
          const double d = uniform(1, 5);
          const int k = below(std::max(1, static_cast<int>(h / rho)));
          c.x_lo = w / 2 - d / 2, c.x_hi = w / 2 + d / 2, c.y_lo = k * rho, c.y_hi = std::min((k + 1) * rho, h);
          break;
        }
      }
    }
    cells.push_back(c);
  }
  return cells;
}

Area_validation_result validate_cell_areas(const std::vector<Cell_shape>& cells) {
  Area_validation_result result;
  result.cells = cells.size();
  double worst = -1.0;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const double area = cell_area(cells[i]);
    const double reference = cell_area_high_precision(cells[i]);
    const double difference = std::abs(area - reference);
    if (std::abs(reference) < 1e-40) {  // a zero-area cell: judged by absolute difference
      result.max_absolute_difference_zero = std::max(result.max_absolute_difference_zero, difference);
      continue;
    }
    const double relative = difference / std::abs(reference);
    if (relative > worst) {
      worst = relative;
      result.max_relative_difference = relative;
      result.worst_index = i;
      result.worst_area = area;
      result.worst_reference = reference;
    }
  }
  return result;
}

}  // namespace silo::geo
