// Filtered exact predicates on double coordinates (STYLE: "every yes/no decision
// goes through a predicate"). Each predicate first evaluates in double with a
// forward error bound (Shewchuk-style static filter); only when the result is
// within that bound does it fall back to CGAL's exact evaluation (Epick), so the
// sign returned is always the sign of the exact expression on the input doubles.
// The fallback is a compile-time choice (template parameter `Exact`, default
// true): Numeric_mode::plain_double runs the engine with Exact = false, which
// skips it (for the speed/accuracy study). No global state: the mode is a value
// the caller passes down (core/deposition.cpp instantiates its engine per mode).
#pragma once
#include <cmath>

namespace silo::geo {

struct Point {
  double x = 0, y = 0;
};

enum class Numeric_mode { filtered, plain_double, extended };

// Exact fallbacks of the filtered predicates below (not for direct use).
namespace detail {
int orientation_exact(Point p, Point q, Point r);
int compare_squared_distance_exact(Point p, Point q, double d2);
int dot_sign_exact(Point apex, Point p, Point q);
// Exact signs of cross(a1 - a0, b1 - b0) and dot(a1 - a0, b1 - b0) (rational arithmetic).
int cross_of_differences_exact(Point a1, Point a0, Point b1, Point b0);
int dot_of_differences_exact(Point a1, Point a0, Point b1, Point b0);
inline int sign(double v) { return (v > 0) - (v < 0); }

// The same signs, exact whatever the numeric mode (the equilibrium test with an
// inclined wall's normal vector): in double first, with the static bound of
// `orientation` (four rounded differences, two rounded products, one rounded
// sum: |error| <= (3 + 16 eps) eps (|a| + |b|), eps = 2^-53, Shewchuk 1997), and
// the rational evaluation only within it, or where a product may have
// underflowed (|a| + |b| below 1e-290, where that relative bound fails).
inline int sign_with_bound(double a, double b, double d) {
  const double sum = std::fabs(a) + std::fabs(b);
  const double errbound = 3.3306690738754716e-16 * sum;
  return (d > errbound || -d > errbound) && sum > 1e-290 ? sign(d) : 2;  // 2: undecided
}
inline int cross_of_differences(Point a1, Point a0, Point b1, Point b0) {
  const double a = (a1.x - a0.x) * (b1.y - b0.y), b = (a1.y - a0.y) * (b1.x - b0.x);
  const int s = sign_with_bound(a, b, a - b);
  return s != 2 ? s : cross_of_differences_exact(a1, a0, b1, b0);
}
inline int dot_of_differences(Point a1, Point a0, Point b1, Point b0) {
  const double a = (a1.x - a0.x) * (b1.x - b0.x), b = (a1.y - a0.y) * (b1.y - b0.y);
  const int s = sign_with_bound(a, b, a + b);
  return s != 2 ? s : dot_of_differences_exact(a1, a0, b1, b0);
}
}  // namespace detail

// Sign of x_p - x_q and y_p - y_q: exact in double already.
inline int compare_x(Point p, Point q) { return detail::sign(p.x - q.x); }
inline int compare_y(Point p, Point q) { return detail::sign(p.y - q.y); }

// +1 if p, q, r turn counter-clockwise, -1 clockwise, 0 collinear (exact).
template <bool Exact = true>
inline int orientation(Point p, Point q, Point r) {
  const double detleft = (p.x - r.x) * (q.y - r.y);
  const double detright = (p.y - r.y) * (q.x - r.x);
  const double det = detleft - detright;
  const double errbound = 3.3306690738754716e-16 * (std::fabs(detleft) + std::fabs(detright));
  if (det > errbound || -det > errbound || !Exact) return detail::sign(det);
  return detail::orientation_exact(p, q, r);
}

namespace detail {
// |p - q|^2 - d2 in double, and the static bound of its rounding error.
struct Squared_distance_diff {
  double diff, errbound;
};
inline Squared_distance_diff squared_distance_diff(Point p, Point q, double d2) {
  const double dx = p.x - q.x, dy = p.y - q.y;
  const double s = dx * dx + dy * dy;
  return {s - d2, 8.9e-16 * (s + std::fabs(d2))};
}
}  // namespace detail

// Sign of |p - q|^2 - d2 (exact for the given doubles).
template <bool Exact = true>
inline int compare_squared_distance(Point p, Point q, double d2) {
  const auto [diff, errbound] = detail::squared_distance_diff(p, q, d2);
  if (diff > errbound || -diff > errbound || !Exact) return detail::sign(diff);
  return detail::compare_squared_distance_exact(p, q, d2);
}

// compare_squared_distance(p, q, d2) <= 0, by the same filter and fallback
// (a NaN difference, whose sign is 0, gives true as there).
template <bool Exact = true>
inline bool within_squared_distance(Point p, Point q, double d2) {
  const auto [diff, errbound] = detail::squared_distance_diff(p, q, d2);
  if (diff > errbound) return false;
  if (-diff > errbound || !Exact) return !(diff > 0);
  return detail::compare_squared_distance_exact(p, q, d2) <= 0;
}

// Sign of (p - apex) . (q - apex) (exact): +1 acute, 0 right angle, -1 obtuse.
template <bool Exact = true>
inline int dot_sign(Point apex, Point p, Point q) {
  const double a = (p.x - apex.x) * (q.x - apex.x);
  const double b = (p.y - apex.y) * (q.y - apex.y);
  const double d = a + b;
  const double errbound = 3.3306690738754716e-16 * (std::fabs(a) + std::fabs(b));
  if (d > errbound || -d > errbound || !Exact) return detail::sign(d);
  return detail::dot_sign_exact(apex, p, q);
}

}  // namespace silo::geo
