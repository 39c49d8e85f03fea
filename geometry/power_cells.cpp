// Power cells from CGAL's Regular_triangulation_2, clipped to a rectangle (power_cells.h).
#include "geometry/power_cells.h"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Regular_triangulation_2.h>
#include <CGAL/Regular_triangulation_face_base_2.h>
#include <CGAL/Regular_triangulation_vertex_base_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace silo::geo {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vbb = CGAL::Regular_triangulation_vertex_base_2<K>;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<std::size_t, K, Vbb>;
using Fb = CGAL::Regular_triangulation_face_base_2<K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Regular = CGAL::Regular_triangulation_2<K, Tds>;
using Weighted_point = Regular::Weighted_point;
// Equal radii: the power cells are the Voronoi cells, and the Delaunay triangulation (about a
// third of the regular one's work) gives the same edges unless it meets a degeneracy.
using Dvb = CGAL::Triangulation_vertex_base_with_info_2<std::size_t, K>;
using Dtds = CGAL::Triangulation_data_structure_2<Dvb>;
using Delaunay = CGAL::Delaunay_triangulation_2<K, Dtds>;

// The finite edges (site a, site b) of a triangulation with at least one end a disk (site < n).
template <class Triangulation>
void finite_edges(const Triangulation& t, std::size_t n, std::vector<std::pair<std::size_t, std::size_t>>& edges) {
  edges.clear();
  if (t.dimension() < 1) return;
  for (auto e = t.finite_edges_begin(); e != t.finite_edges_end(); ++e) {
    const std::size_t a = e->first->vertex(Triangulation::cw(e->second))->info();
    const std::size_t b = e->first->vertex(Triangulation::ccw(e->second))->info();
    if (a < n || b < n) edges.emplace_back(a, b);
  }
}

// The edges of the regular triangulation of `sites` (weights all equal) from their Delaunay
// triangulation, or false if that could differ: the sites span less than a plane, two
// coincide, or two adjacent finite triangles are cocircular (the exact in-circle test is 0).
// Otherwise every edge is strictly locally Delaunay, so the Delaunay triangulation is unique,
// and equal weights shift every lifted point by the same amount, so the regular triangulation
// (the same signs of the same exact predicates) is that triangulation: the same edges.
bool delaunay_edges(const std::vector<std::pair<K::Point_2, std::size_t>>& sites, std::size_t n,
                    std::vector<std::pair<std::size_t, std::size_t>>& edges) {
  Delaunay dt;
  dt.insert(sites.begin(), sites.end());
  if (dt.dimension() != 2 || dt.number_of_vertices() != sites.size()) return false;
  const auto in_circle = K().side_of_oriented_circle_2_object();
  for (auto e = dt.finite_edges_begin(); e != dt.finite_edges_end(); ++e) {
    const auto f = e->first;
    const int i = e->second;
    const auto g = f->neighbor(i);
    if (dt.is_infinite(f) || dt.is_infinite(g)) continue;  // a hull edge: in every triangulation
    const auto& s = g->vertex(dt.mirror_index(f, i))->point();
    if (in_circle(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point(), s) ==
        CGAL::ON_ORIENTED_BOUNDARY)
      return false;
  }
  finite_edges(dt, n, edges);
  return true;
}

// A convex polygon in coordinates centered on its disk; bound[v] labels the edge v -> v+1.
struct Polygon {
  std::vector<Point> v;
  std::vector<int> bound;
  std::vector<double> shift;
  void clear() {
    v.clear();
    bound.clear();
    shift.clear();
  }
  void push(Point p, int b, double s) {
    v.push_back(p);
    bound.push_back(b);
    shift.push_back(s);
  }
};

// Keeps the part of `in` where a.q <= b (the side of the disk in the power bisector with the
// neighbour `id`); the new edge, if any, is labelled (id, shift). Sutherland-Hodgman: exact
// for convex polygons up to the rounding of the crossing points.
void clip(const Polygon& in, double ax, double ay, double b, int id, double shift, Polygon& out) {
  const std::size_t m = in.v.size();
  out.clear();
  if (m == 0) return;
  double s_cur = in.v[m - 1].x * ax + in.v[m - 1].y * ay - b;
  std::size_t cur = m - 1;
  for (std::size_t nxt = 0; nxt < m; cur = nxt, ++nxt) {
    const double s_nxt = in.v[nxt].x * ax + in.v[nxt].y * ay - b;
    const Point p = in.v[cur], q = in.v[nxt];
    if (s_cur <= 0) {
      out.push(p, in.bound[cur], in.shift[cur]);
      if (s_nxt > 0) {
        const double t = s_cur / (s_cur - s_nxt);
        out.push({p.x + t * (q.x - p.x), p.y + t * (q.y - p.y)}, id, shift);
      }
    } else if (s_nxt <= 0) {
      const double t = s_cur / (s_cur - s_nxt);
      out.push({p.x + t * (q.x - p.x), p.y + t * (q.y - p.y)}, in.bound[cur], in.shift[cur]);
    }
    s_cur = s_nxt;
  }
}

double polygon_area(const std::vector<Point>& v) {
  double twice = 0;
  for (std::size_t k = 0, m = v.size(); k < m; ++k) {
    const Point p = v[k], q = v[(k + 1) % m];
    twice += p.x * q.y - p.y * q.x;
  }
  return 0.5 * twice;
}

void require_finite(double v, const char* what, std::size_t k) {
  if (!std::isfinite(v))
    throw std::invalid_argument(std::string("power_cells: ") + what + " of disk " + std::to_string(k) +
                                " is not finite");
}

}  // namespace

Power_cells power_cells(std::span<const double> x, std::span<const double> y, std::span<const double> r,
                        const Power_region& region) {
  const std::size_t n = x.size();
  if (y.size() != n || r.size() != n) throw std::invalid_argument("power_cells: x, y and r differ in size");
  if (!(region.x_hi > region.x_lo) || !(region.y_hi > region.y_lo) || !std::isfinite(region.x_hi - region.x_lo) ||
      !std::isfinite(region.y_hi - region.y_lo))
    throw std::invalid_argument("power_cells: the region is empty or not finite");
  const bool periodic = region.periodic_x;
  const double period = region.x_hi - region.x_lo;

  // Centers (x wrapped into [x_lo, x_hi) when periodic) and the sites: the disks, and in a
  // periodic region their images at -W and +W (site c * n + k is copy c of disk k).
  std::vector<double> cx(n);
  for (std::size_t k = 0; k < n; ++k) {
    require_finite(x[k], "x", k);
    require_finite(y[k], "y", k);
    require_finite(r[k], "r", k);
    if (r[k] < 0) throw std::invalid_argument("power_cells: radius of disk " + std::to_string(k) + " is negative");
    cx[k] = x[k];
    if (periodic) {
      double w = region.x_lo + std::fmod(x[k] - region.x_lo, period);
      if (w < region.x_lo) w += period;
      if (w >= region.x_hi) w = region.x_lo;
      cx[k] = w;
    }
  }
  const std::size_t copies = periodic ? 3 : 1;
  const double copy_shift[3] = {0.0, -period, period};
  std::vector<std::pair<std::size_t, std::size_t>> edges;
  edges.reserve(3 * copies * n);
  const bool equal_radii = std::all_of(r.begin(), r.end(), [&](double v) { return v == r[0]; });
  bool found = false;
  if (equal_radii && n > 0) {
    std::vector<std::pair<K::Point_2, std::size_t>> points;
    points.reserve(copies * n);
    for (std::size_t c = 0; c < copies; ++c)
      for (std::size_t k = 0; k < n; ++k) points.emplace_back(K::Point_2(cx[k] + copy_shift[c], y[k]), c * n + k);
    found = delaunay_edges(points, n, edges);
  }
  if (!found) {
    std::vector<std::pair<Weighted_point, std::size_t>> sites;
    sites.reserve(copies * n);
    for (std::size_t c = 0; c < copies; ++c)
      for (std::size_t k = 0; k < n; ++k)
        sites.emplace_back(Weighted_point(K::Point_2(cx[k] + copy_shift[c], y[k]), r[k] * r[k]), c * n + k);
    Regular rt;
    rt.insert(sites.begin(), sites.end());

    // A disk whose site is not a vertex has an empty cell (hidden, or coinciding with another).
    std::vector<char> present(n, 0);
    for (auto v = rt.finite_vertices_begin(); v != rt.finite_vertices_end(); ++v)
      if (v->info() < n) present[v->info()] = 1;
    for (std::size_t k = 0; k < n; ++k)
      if (!present[k])
        throw std::invalid_argument("power_cells: disk " + std::to_string(k) +
                                    " has an empty power cell (it is hidden by overlapping disks)");
    // Power neighbours of the disks (copy 0) from the finite edges.
    finite_edges(rt, n, edges);
  }

  Power_cells out;
  out.center_x = cx;
  // The neighbours in CSR form.
  out.neighbor_offset.assign(n + 1, 0);
  for (const auto& [a, b] : edges) {
    if (a < n) ++out.neighbor_offset[a + 1];
    if (b < n) ++out.neighbor_offset[b + 1];
  }
  for (std::size_t k = 0; k < n; ++k) out.neighbor_offset[k + 1] += out.neighbor_offset[k];
  out.neighbor.resize(out.neighbor_offset[n]);
  {
    std::vector<std::size_t> fill(out.neighbor_offset.begin(), out.neighbor_offset.end() - 1);
    auto add = [&](std::size_t from, std::size_t to) {
      out.neighbor[fill[from]++] = {static_cast<int>(to % n), copy_shift[to / n]};
    };
    for (const auto& [a, b] : edges) {
      if (a < n) add(a, b);
      if (b < n) add(b, a);
    }
  }
  // The triangulation is unique (CGAL resolves degeneracies by symbolic perturbation), but the
  // order in which it lists edges depends on the memory it was given. Clipping in a canonical
  // order makes every output bit depend on the input alone (so on no thread count).
  for (std::size_t k = 0; k < n; ++k)
    std::sort(out.neighbor.begin() + static_cast<std::ptrdiff_t>(out.neighbor_offset[k]),
              out.neighbor.begin() + static_cast<std::ptrdiff_t>(out.neighbor_offset[k + 1]),
              [](const Power_neighbor& l, const Power_neighbor& r) {
                return l.id != r.id ? l.id < r.id : l.shift_x < r.shift_x;
              });

  // Each cell: the region (periodic: the strip of y, two periods wide around the center,
  // which the cell's own images cut down to one), clipped by every power neighbour.
  out.offset.assign(1, 0);
  out.area.resize(n);
  out.vertex.reserve(7 * n);
  out.edge_bound.reserve(7 * n);
  out.edge_shift.reserve(7 * n);
  Polygon a, b;
  for (std::size_t k = 0; k < n; ++k) {
    const double xk = cx[k], yk = y[k], rk2 = r[k] * r[k];
    const double x0 = periodic ? -period : region.x_lo - xk, x1 = periodic ? period : region.x_hi - xk;
    const double y0 = region.y_lo - yk, y1 = region.y_hi - yk;
    a.clear();
    a.push({x0, y0}, side_bottom, 0);
    a.push({x1, y0}, side_right, 0);
    a.push({x1, y1}, side_top, 0);
    a.push({x0, y1}, side_left, 0);
    for (std::size_t m = out.neighbor_offset[k]; m < out.neighbor_offset[k + 1]; ++m) {
      const Power_neighbor nb = out.neighbor[m];
      const auto j = static_cast<std::size_t>(nb.id);
      const double dx = cx[j] + nb.shift_x - xk, dy = y[j] - yk;
      // |q|^2 - r_k^2 <= |q - d|^2 - r_j^2  <=>  q.d <= (|d|^2 + r_k^2 - r_j^2) / 2
      const double bound = 0.5 * (dx * dx + dy * dy + rk2 - r[j] * r[j]);
      // Most neighbours cut nothing off once the nearest ones have clipped the cell.
      bool cuts = false;
      for (const Point& q : a.v) cuts = cuts || q.x * dx + q.y * dy - bound > 0;
      if (!cuts) continue;
      clip(a, dx, dy, bound, nb.id, nb.shift_x, b);
      std::swap(a, b);
    }
    out.area[k] = a.v.empty() ? 0.0 : polygon_area(a.v);
    for (std::size_t v = 0; v < a.v.size(); ++v) {
      out.vertex.push_back({a.v[v].x + xk, a.v[v].y + yk});
      out.edge_bound.push_back(a.bound[v]);
      out.edge_shift.push_back(a.shift[v]);
    }
    out.offset.push_back(out.vertex.size());
  }
  return out;
}

void clip_power_cells(Power_cells& cells, std::span<const Half_plane> planes) {
  if (planes.empty()) return;
  Power_cells out = cells;
  out.offset.assign(1, 0);
  out.vertex.clear();
  out.edge_bound.clear();
  out.edge_shift.clear();
  struct Labelled {
    Point p;
    int bound;
    double shift;
  };
  std::vector<Labelled> poly, next;
  for (std::size_t k = 0; k < cells.size(); ++k) {
    poly.clear();
    for (std::size_t v = cells.offset[k]; v < cells.offset[k + 1]; ++v)
      poly.push_back({cells.vertex[v], cells.edge_bound[v], cells.edge_shift[v]});
    for (std::size_t h = 0; h < planes.size() && !poly.empty(); ++h) {
      const Half_plane& hp = planes[h];
      const int code = side_clip - static_cast<int>(h);
      auto side = [&](Point q) { return hp.nx * (q.x - hp.ax) + hp.ny * (q.y - hp.ay); };
      next.clear();
      // Sutherland-Hodgman with labels: a kept vertex keeps its edge's bound; where the
      // boundary leaves the half-plane, the piece along the line (to where it comes back)
      // is bounded by the line.
      const std::size_t m = poly.size();
      for (std::size_t i = 0; i < m; ++i) {
        const Labelled& u = poly[i];
        const Labelled& v = poly[(i + 1) % m];
        const double su = side(u.p), sv = side(v.p);
        if (su >= 0 && sv >= 0) {
          next.push_back(u);
        } else if (su >= 0) {  // leaving
          if (su > 0) {
            next.push_back(u);
            const double t = su / (su - sv);
            next.push_back({{u.p.x + t * (v.p.x - u.p.x), u.p.y + t * (v.p.y - u.p.y)}, code, 0.0});
          } else {
            next.push_back({u.p, code, 0.0});
          }
        } else if (sv > 0) {  // entering
          const double t = su / (su - sv);
          next.push_back({{u.p.x + t * (v.p.x - u.p.x), u.p.y + t * (v.p.y - u.p.y)}, u.bound, u.shift});
        }
      }
      poly.swap(next);
      if (poly.size() < 3) poly.clear();
    }
    std::vector<Point> points;
    for (const Labelled& l : poly) {
      out.vertex.push_back(l.p);
      out.edge_bound.push_back(l.bound);
      out.edge_shift.push_back(l.shift);
      points.push_back(l.p);
    }
    out.offset.push_back(out.vertex.size());
    out.area[k] = points.empty() ? 0.0 : polygon_area(points);
  }
  cells = std::move(out);
}

}  // namespace silo::geo
