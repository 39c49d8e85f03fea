// Brute-force power cells in exact arithmetic, for validating geo::power_cells: the cell of
// disk i is the region clipped by the power bisector of *every* other disk (and, periodic
// in x, of every image shifted by k W, |k| <= 2), with rational numbers throughout (CGAL's
// Exact_predicates_exact_constructions_kernel). Each vertex is built as the intersection of
// two constraint lines whose coefficients are exact functions of the input doubles, so the
// numbers stay small however many clips a cell sees. Slow (quadratic): tests only.
#pragma once
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>

#include <cstddef>
#include <vector>

namespace silo::test {

using Exact_kernel = CGAL::Exact_predicates_exact_constructions_kernel;
using Exact = Exact_kernel::FT;

// The half-plane a x + b y <= c; `bound` labels what it comes from (a disk id, or < 0 a side).
struct Exact_line {
  Exact a, b, c;
  int bound;
  double shift;
};

struct Exact_vertex {
  Exact x, y;
};

struct Exact_cell {
  std::vector<Exact_vertex> v;
  std::vector<Exact_line> edge;  // edge[k] carries the edge v[k] -> v[k + 1]
  Exact area() const {
    Exact twice = 0;
    for (std::size_t k = 0; k < v.size(); ++k) {
      const auto& p = v[k];
      const auto& q = v[(k + 1) % v.size()];
      twice += p.x * q.y - p.y * q.x;
    }
    return twice / 2;
  }
};

inline Exact_vertex intersect(const Exact_line& l, const Exact_line& m) {
  const Exact det = l.a * m.b - m.a * l.b;
  return {(l.c * m.b - m.c * l.b) / det, (l.a * m.c - m.a * l.c) / det};
}

// Keeps the part of `cell` inside `h` (Sutherland-Hodgman; convex cells).
inline Exact_cell clip_exact(const Exact_cell& cell, const Exact_line& h) {
  Exact_cell out;
  const std::size_t m = cell.v.size();
  if (m == 0) return out;
  auto side = [&](const Exact_vertex& p) { return CGAL::sign(h.a * p.x + h.b * p.y - h.c); };
  std::vector<CGAL::Sign> s(m);
  bool all_inside = true;
  for (std::size_t k = 0; k < m; ++k) {
    s[k] = side(cell.v[k]);
    all_inside = all_inside && s[k] != CGAL::POSITIVE;
  }
  if (all_inside) return cell;
  for (std::size_t k = 0; k < m; ++k) {
    const std::size_t next = (k + 1) % m;
    const bool in_cur = s[k] != CGAL::POSITIVE, in_next = s[next] != CGAL::POSITIVE;
    if (in_cur) {
      out.v.push_back(cell.v[k]);
      out.edge.push_back(cell.edge[k]);
      if (!in_next) {
        // Leaves through h: unless it leaves at the vertex itself, the crossing is new.
        if (s[k] == CGAL::ZERO) {
          out.edge.back() = h;
        } else {
          out.v.push_back(intersect(cell.edge[k], h));
          out.edge.push_back(h);
        }
      }
    } else if (in_next && s[next] != CGAL::ZERO) {
      out.v.push_back(intersect(cell.edge[k], h));
      out.edge.push_back(cell.edge[k]);
    }
  }
  return out;
}

// The exact power cell of disk i among all disks, clipped to [x_lo, x_hi] x [y_lo, y_hi]
// (periodic: to y only, bounded in x by the images).
inline Exact_cell exact_power_cell(const std::vector<double>& x, const std::vector<double>& y,
                                   const std::vector<double>& r, std::size_t i, double x_lo, double x_hi, double y_lo,
                                   double y_hi, bool periodic) {
  const double period = x_hi - x_lo;
  const Exact X0 = periodic ? Exact(x[i]) - 2 * Exact(period) : Exact(x_lo);
  const Exact X1 = periodic ? Exact(x[i]) + 2 * Exact(period) : Exact(x_hi);
  const Exact Y0 = y_lo, Y1 = y_hi;
  // Sides as half-planes: bottom -y <= -y_lo, right x <= x_hi, top y <= y_hi, left -x <= -x_lo.
  const Exact_line bottom{0, -1, -Y0, -3, 0}, right{1, 0, X1, -2, 0}, top{0, 1, Y1, -4, 0}, left{-1, 0, -X0, -1, 0};
  Exact_cell cell;
  cell.v = {{X0, Y0}, {X1, Y0}, {X1, Y1}, {X0, Y1}};
  cell.edge = {bottom, right, top, left};
  const Exact xi = x[i], yi = y[i], ri = r[i];
  const Exact pi = xi * xi + yi * yi - ri * ri;
  const int k_max = periodic ? 2 : 0;
  for (std::size_t j = 0; j < x.size(); ++j)
    for (int k = -k_max; k <= k_max; ++k) {
      if (j == i && k == 0) continue;
      const double shift = k * period;
      const Exact xj = Exact(x[j]) + Exact(k) * Exact(period), yj = y[j], rj = r[j];
      // |p - c_i|^2 - r_i^2 <= |p - c_j|^2 - r_j^2
      const Exact_line h{2 * (xj - xi), 2 * (yj - yi), (xj * xj + yj * yj - rj * rj) - pi, static_cast<int>(j), shift};
      cell = clip_exact(cell, h);
    }
  return cell;
}

}  // namespace silo::test
