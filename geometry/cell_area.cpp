// Closed-form cell areas and exact membership predicates (see cell_area.h).
//
// Area method. The angular range is cut into convex wedges of at most 90 degrees (a sum, so no
// cancellation); each wedge clipped to the rectangle is a convex polygon P (its vertices are
// intersections of straight lines, computed, not approximated). The area of P ∩ annulus is
// Green's theorem over the boundary of that region:
//  - pieces of P's edges inside the annulus contribute their chord term,
//  - arcs of the outer circle inside P (counter-clockwise) and of the inner circle inside P
//    (clockwise) contribute their chord term plus or minus a circular segment r^2/2 (phi - sin phi).
// Chord terms are taken about a point of the region's own boundary, so a small cell far from O
// loses no digits to cancellation. Whether an edge piece is inside a circle is decided from the
// roots of |a + t e|^2 = r^2 (inside between the roots), not from a rounded midpoint, so edge
// pieces and arcs meet at the very same points and the boundary closes. Near-tangent crossings
// (half-chord below 1e-7 r) are treated as a touch: the lens ignored is below 1e-21 r^2.
#include "geometry/cell_area.h"

#include <CGAL/Gmpq.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace silo::geo {

namespace {

constexpr double pi = 3.14159265358979323846;
constexpr double eps = std::numeric_limits<double>::epsilon();
constexpr double infinity = std::numeric_limits<double>::infinity();

using P2 = Vector_2d;
P2 operator+(P2 a, P2 b) { return {a.x + b.x, a.y + b.y}; }
P2 operator-(P2 a, P2 b) { return {a.x - b.x, a.y - b.y}; }
P2 operator*(double s, P2 a) { return {s * a.x, s * a.y}; }
double cross(P2 a, P2 b) { return a.x * b.y - a.y * b.x; }
double dot(P2 a, P2 b) { return a.x * b.x + a.y * b.y; }

// Keeps the part of the convex polygon where cross(n, v) >= 0 (Sutherland-Hodgman, one plane).
std::vector<P2> clip_to_left_of(const std::vector<P2>& poly, P2 n) {
  std::vector<P2> out;
  const std::size_t m = poly.size();
  for (std::size_t i = 0; i < m; ++i) {
    const P2 a = poly[i], b = poly[(i + 1) % m];
    const double sa = cross(n, a), sb = cross(n, b);
    if (sa >= 0) out.push_back(a);
    if ((sa > 0 && sb < 0) || (sa < 0 && sb > 0)) out.push_back(a + (sa / (sa - sb)) * (b - a));
  }
  return out;
}

bool is_inside_convex(const std::vector<P2>& poly, P2 p) {
  const std::size_t m = poly.size();
  for (std::size_t i = 0; i < m; ++i) {
    const P2 a = poly[i], b = poly[(i + 1) % m];
    if (cross(b - a, p - a) < 0) return false;
  }
  return true;
}

// phi - sin(phi) without cancellation for small phi (Taylor series to phi^19 below 1).
double phi_minus_sin(double phi) {
  if (phi >= 1.0) return phi - std::sin(phi);
  const double p2 = phi * phi;
  double term = phi * p2 / 6.0, sum = 0.0, sign = 1.0;
  for (int n = 3; n <= 19; n += 2) {
    sum += sign * term;
    term *= p2 / ((n + 1.0) * (n + 2.0));
    sign = -sign;
  }
  return sum;
}

// Roots of |a + t e|^2 = r^2, or none for a miss or a near-tangent touch.
struct Roots {
  bool crosses = false;
  double t1 = 0.0, t2 = 0.0;
};

Roots circle_roots(P2 a, P2 e, double r) {
  Roots roots;
  const double e2 = dot(e, e);
  if (!(e2 > 0.0) || !std::isfinite(r)) return roots;
  const double s0 = -dot(a, e) / e2;
  const P2 foot = a + s0 * e;
  const double h = std::hypot(foot.x, foot.y);
  if (!(h < r)) return roots;
  const double w2 = (r - h) * (r + h);  // squared half chord, no cancellation of r^2 - h^2
  if (w2 <= 1e-14 * r * r) return roots;
  const double dt = std::sqrt(w2 / e2);
  roots.crosses = true;
  roots.t1 = s0 - dt;
  roots.t2 = s0 + dt;
  return roots;
}

struct Event {
  double angle;
  P2 point;
};

struct Piece {
  P2 from, to;
  double extra;  // circular-segment term of an arc, 0 for a straight piece
};

// Area of (convex polygon, counter-clockwise, coordinates relative to O) ∩ annulus.
double annulus_polygon_area(std::vector<P2> poly, double r_in, double r_out) {
  // Drop repeated vertices: zero-length edges carry no boundary.
  std::vector<P2> p;
  for (const P2& v : poly)
    if (p.empty() || v.x != p.back().x || v.y != p.back().y) p.push_back(v);
  while (p.size() > 1 && p.front().x == p.back().x && p.front().y == p.back().y) p.pop_back();
  if (p.size() < 3) return 0.0;

  const bool has_inner = r_in > 0.0;
  const bool has_outer = std::isfinite(r_out);
  std::vector<Event> inner_events, outer_events;
  std::vector<Piece> pieces;

  const std::size_t m = p.size();
  for (std::size_t i = 0; i < m; ++i) {
    const P2 a = p[i], b = p[(i + 1) % m], e = b - a;
    const Roots in = has_inner ? circle_roots(a, e, r_in) : Roots{};
    const Roots out = has_outer ? circle_roots(a, e, r_out) : Roots{};
    // Parameters of crossings inside (0, 1) split the edge; crossings within rounding of the
    // ends also become arc events (clamped to the vertex) so that no crossing is ever missed.
    const double e_len = std::sqrt(dot(e, e));
    const double scale = std::hypot(a.x, a.y) + std::hypot(b.x, b.y);
    std::vector<double> cuts{0.0, 1.0};
    auto add = [&](double t, double r, std::vector<Event>& events) {
      const double tol = 16.0 * eps * (scale + r) / e_len;
      if (t < -tol || t > 1.0 + tol) return;
      const double tc = std::clamp(t, 0.0, 1.0);
      const P2 q = tc == 0.0 ? a : tc == 1.0 ? b : a + tc * e;
      events.push_back({std::atan2(q.y, q.x), q});
      if (tc > 0.0 && tc < 1.0) cuts.push_back(tc);
    };
    if (in.crosses) {
      add(in.t1, r_in, inner_events);
      add(in.t2, r_in, inner_events);
    }
    if (out.crosses) {
      add(out.t1, r_out, outer_events);
      add(out.t2, r_out, outer_events);
    }
    std::sort(cuts.begin(), cuts.end());
    for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
      const double ta = cuts[k], tb = cuts[k + 1];
      if (!(tb > ta)) continue;
      const double tm = 0.5 * (ta + tb);
      const bool inside_outer = !has_outer || (out.crosses && tm > out.t1 && tm < out.t2);
      const bool inside_inner = in.crosses && tm > in.t1 && tm < in.t2;
      if (!inside_outer || inside_inner) continue;
      const P2 from = ta == 0.0 ? a : a + ta * e;
      const P2 to = tb == 1.0 ? b : a + tb * e;
      pieces.push_back({from, to, 0.0});
    }
  }

  double full_circles = 0.0;
  auto add_arcs = [&](std::vector<Event>& events, double r, int orientation) {
    if (events.empty()) {
      // The circle meets no edge: it lies wholly inside P or wholly outside.
      if (is_inside_convex(p, P2{r, 0.0})) full_circles += orientation * pi * r * r;
      return;
    }
    std::sort(events.begin(), events.end(), [](const Event& u, const Event& v) { return u.angle < v.angle; });
    const std::size_t n = events.size();
    for (std::size_t k = 0; k < n; ++k) {
      const Event& u = events[k];
      const Event& v = events[(k + 1) % n];
      double phi = v.angle - u.angle;
      if (k + 1 == n) phi += 2.0 * pi;
      const double mid = u.angle + 0.5 * phi;
      if (!is_inside_convex(p, P2{r * std::cos(mid), r * std::sin(mid)})) continue;
      const double segment = 0.5 * r * r * phi_minus_sin(phi);
      if (orientation > 0)
        pieces.push_back({u.point, v.point, segment});
      else
        pieces.push_back({v.point, u.point, -segment});
    }
  };
  if (has_outer) add_arcs(outer_events, r_out, +1);
  if (has_inner) add_arcs(inner_events, r_in, -1);

  if (pieces.empty()) return std::max(0.0, full_circles);
  const P2 c = pieces.front().from;
  double twice_chords = 0.0, segments = 0.0;
  for (const Piece& piece : pieces) {
    twice_chords += cross(piece.from - c, piece.to - c);
    segments += piece.extra;
  }
  return std::max(0.0, 0.5 * twice_chords + segments + full_circles);
}

// Exact sign of a * (b - c) + d * (e - f) for doubles: a floating-point filter with a
// forward error bound, then exact rational arithmetic when the filter cannot decide.
int sign_of_products(double a, double b, double c, double d, double e, double f) {
  const double p1 = a * (b - c), p2 = d * (e - f);
  const double s = p1 + p2;
  const double magnitude = std::abs(p1) + std::abs(p2);
  const double bound = 8.0 * eps * magnitude;
  if (magnitude > 1e-280 && std::isfinite(magnitude)) {
    if (s > bound) return 1;
    if (s < -bound) return -1;
  }
  using Q = CGAL::Gmpq;
  const Q value = Q(a) * (Q(b) - Q(c)) + Q(d) * (Q(e) - Q(f));
  return CGAL::sign(value);
}

}  // namespace

Vector_2d ray_direction(double theta_deg) {
  double t = std::fmod(theta_deg, 360.0);
  if (t < 0.0) t += 360.0;
  if (t >= 360.0) t = 0.0;
  double u = t, sx = 1.0, sy = 1.0;
  if (t > 270.0) {
    u = 360.0 - t;
    sy = -1.0;
  } else if (t > 180.0) {
    u = t - 180.0;
    sx = sy = -1.0;
  } else if (t > 90.0) {
    u = 180.0 - t;
    sx = -1.0;
  }
  double c, s;
  if (u == 0.0) {
    c = 1.0, s = 0.0;
  } else if (u == 90.0) {
    c = 0.0, s = 1.0;
  } else if (u <= 45.0) {
    c = std::cos(u * (pi / 180.0)), s = std::sin(u * (pi / 180.0));
  } else {  // mirror about the diagonal: 90 - u is exact here
    const double v = (90.0 - u) * (pi / 180.0);
    c = std::sin(v), s = std::cos(v);
  }
  return {sx * c, sy * s};
}

double cell_area(const Cell_shape& cell) {
  if (!(cell.x_hi > cell.x_lo) || !(cell.y_hi > cell.y_lo) || !(cell.r_out > cell.r_in) ||
      !(cell.theta_hi > cell.theta_lo))
    return 0.0;
  const std::vector<P2> rect{{cell.x_lo - cell.ox, cell.y_lo - cell.oy},
                             {cell.x_hi - cell.ox, cell.y_lo - cell.oy},
                             {cell.x_hi - cell.ox, cell.y_hi - cell.oy},
                             {cell.x_lo - cell.ox, cell.y_hi - cell.oy}};
  const double r_in = std::max(0.0, cell.r_in);
  if (cell.theta_hi - cell.theta_lo >= 360.0) return annulus_polygon_area(rect, r_in, cell.r_out);
  // Convex wedges of at most 90 degrees; the cut rays lie strictly inside the sweep.
  double area = 0.0;
  for (double lo = cell.theta_lo; lo < cell.theta_hi; lo += 90.0) {
    const double hi = std::min(lo + 90.0, cell.theta_hi);
    const P2 d_lo = ray_direction(lo), d_hi = ray_direction(hi);
    // A sliver wedge whose rounded rays do not turn counter-clockwise is empty.
    if (!(cross(d_lo, d_hi) > 0.0)) continue;
    const auto wedge = clip_to_left_of(clip_to_left_of(rect, d_lo), P2{-d_hi.x, -d_hi.y});
    area += annulus_polygon_area(wedge, r_in, cell.r_out);
  }
  return area;
}

int compare_distance_to_radius(double ox, double oy, double px, double py, double r) {
  const double dx = px - ox, dy = py - oy;
  const double s = dx * dx + dy * dy - r * r;
  const double magnitude = dx * dx + dy * dy + r * r;
  const double bound = 8.0 * eps * magnitude;
  if (magnitude > 1e-280 && std::isfinite(magnitude)) {
    if (s > bound) return 1;
    if (s < -bound) return -1;
  }
  using Q = CGAL::Gmpq;
  const Q qx = Q(px) - Q(ox), qy = Q(py) - Q(oy), qr = Q(r);
  return CGAL::sign(qx * qx + qy * qy - qr * qr);
}

namespace {

// Position of v = p - O counter-clockwise from d: 0 for [0, 180), 1 for [180, 360).
// O itself is given theta = 0, i.e. it is treated as the virtual point O + (1, 0).
int half_from(Vector_2d d, double ox, double oy, double px, double py) {
  int c, t;
  if (px == ox && py == oy) {
    c = d.y > 0 ? -1 : d.y < 0 ? 1 : 0;
    t = d.x > 0 ? 1 : d.x < 0 ? -1 : 0;
  } else {
    c = sign_of_products(d.x, py, oy, -d.y, px, ox);
    if (c > 0) return 0;
    if (c < 0) return 1;
    t = sign_of_products(d.x, px, ox, d.y, py, oy);
  }
  return (c > 0 || (c == 0 && t > 0)) ? 0 : 1;
}

// Sign of cross(d, p - O), with the same convention at O.
int side_of(Vector_2d d, double ox, double oy, double px, double py) {
  if (px == ox && py == oy) return d.y > 0 ? -1 : d.y < 0 ? 1 : 0;
  return sign_of_products(d.x, py, oy, -d.y, px, ox);
}

}  // namespace

Prepared_cell::Prepared_cell(const Cell_shape& cell) : cell_(cell) {
  has_inner_ = cell.r_in > 0.0;
  has_outer_ = cell.r_out < infinity;
  no_angles_ = !(cell.theta_hi > cell.theta_lo);
  all_angles_ = !no_angles_ && cell.theta_hi - cell.theta_lo >= 360.0;
  if (!all_angles_ && !no_angles_) {
    d_lo_ = ray_direction(cell.theta_lo);
    d_hi_ = ray_direction(cell.theta_hi);
    hi_half_ = half_from(d_lo_, 0.0, 0.0, d_hi_.x, d_hi_.y);  // both are doubles: exact too
  }
}

bool Prepared_cell::contains(double px, double py) const {
  const Cell_shape& c = cell_;
  if (!(px >= c.x_lo && px < c.x_hi && py >= c.y_lo && py < c.y_hi)) return false;
  if (has_inner_ && compare_distance_to_radius(c.ox, c.oy, px, py, c.r_in) < 0) return false;
  if (has_outer_ && compare_distance_to_radius(c.ox, c.oy, px, py, c.r_out) >= 0) return false;
  if (all_angles_) return true;
  if (no_angles_) return false;
  // Angle of v = p - O counter-clockwise from d_lo compared with that of d_hi.
  const int v_half = half_from(d_lo_, c.ox, c.oy, px, py);
  if (v_half != hi_half_) return v_half < hi_half_;
  // Same half: v comes first iff d_hi is strictly counter-clockwise of v.
  return side_of(d_hi_, c.ox, c.oy, px, py) < 0;
}

bool is_in_angle_range(double ox, double oy, double theta_lo, double theta_hi, double px, double py) {
  Cell_shape cell;
  cell.ox = ox, cell.oy = oy, cell.theta_lo = theta_lo, cell.theta_hi = theta_hi;
  cell.x_lo = cell.y_lo = -infinity;
  cell.x_hi = cell.y_hi = infinity;
  return Prepared_cell(cell).contains(px, py);
}

bool is_in_cell(const Cell_shape& cell, double px, double py) { return Prepared_cell(cell).contains(px, py); }

}  // namespace silo::geo
