// Brute-force power cells in exact arithmetic, for validating geo::power_cells: the cell of
// disk i is the region clipped by the power bisector of *every* other disk (and, periodic
// in x, of every image shifted by k W, |k| <= 2), with rational numbers throughout (CGAL's
// Exact_predicates_exact_constructions_kernel). Each vertex is built as the intersection of
// two constraint lines whose coefficients are exact functions of the input doubles, so the
// numbers stay small however many clips a cell sees. Slow (quadratic): tests only.
#pragma once
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <set>
#include <utility>
#include <vector>

#include "geometry/power_cells.h"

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

// Comparison of a computed cell with an exact one.
inline double edge_length(const geo::Power_cells& c, std::size_t v, std::size_t b, std::size_t e) {
  const geo::Point p = c.vertex[v], q = c.vertex[v + 1 < e ? v + 1 : b];
  return std::hypot(q.x - p.x, q.y - p.y);
}

// What bounds the edges of cell k longer than `min_length`: (bound, shift) pairs.
inline std::set<std::pair<int, double>> bounds_of(const geo::Power_cells& c, std::size_t k, double min_length = 1e-9) {
  std::set<std::pair<int, double>> out;
  for (std::size_t v = c.offset[k]; v < c.offset[k + 1]; ++v)
    if (edge_length(c, v, c.offset[k], c.offset[k + 1]) > min_length) out.emplace(c.edge_bound[v], c.edge_shift[v]);
  return out;
}

inline std::set<std::pair<int, double>> bounds_of(const Exact_cell& c, double min_length = 1e-9) {
  std::set<std::pair<int, double>> out;
  for (std::size_t k = 0; k < c.v.size(); ++k) {
    const auto& p = c.v[k];
    const auto& q = c.v[(k + 1) % c.v.size()];
    const double len = std::hypot(CGAL::to_double(q.x - p.x), CGAL::to_double(q.y - p.y));
    if (len > min_length) out.emplace(c.edge[k].bound, c.edge[k].shift);
  }
  return out;
}

// Largest distance from a vertex of one polygon to the nearest vertex of the other, both ways.
inline double hausdorff_vertices(const geo::Power_cells& c, std::size_t k, const Exact_cell& e) {
  double worst = 0;
  auto nearest = [](double px, double py, auto begin, auto end, auto get) {
    double best = std::numeric_limits<double>::infinity();
    for (auto it = begin; it != end; ++it) {
      const auto [qx, qy] = get(*it);
      best = std::min(best, std::hypot(qx - px, qy - py));
    }
    return best;
  };
  auto exact_xy = [](const Exact_vertex& v) { return std::pair{CGAL::to_double(v.x), CGAL::to_double(v.y)}; };
  auto double_xy = [](const geo::Point& p) { return std::pair{p.x, p.y}; };
  const auto vb = c.vertex.begin() + static_cast<std::ptrdiff_t>(c.offset[k]);
  const auto ve = c.vertex.begin() + static_cast<std::ptrdiff_t>(c.offset[k + 1]);
  for (auto it = vb; it != ve; ++it) worst = std::max(worst, nearest(it->x, it->y, e.v.begin(), e.v.end(), exact_xy));
  for (const auto& v : e.v) {
    const auto [px, py] = exact_xy(v);
    worst = std::max(worst, nearest(px, py, vb, ve, double_xy));
  }
  return worst;
}

}  // namespace silo::test
