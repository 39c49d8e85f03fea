#include "geometry/equilibrium.h"

namespace silo::geo {

namespace {

// Exact signs of the components of a normal (exact in double), of cross and dot
// products of two (exact with the fallback when Exact).
int sign_x(Point c, const Contact_normal& n) {
  return n.from_point ? compare_x(c, n.obstacle) : n.is_vector ? detail::sign(n.v.x) : n.fx;
}
int sign_y(Point c, const Contact_normal& n) {
  return n.from_point ? compare_y(c, n.obstacle) : n.is_vector ? detail::sign(n.v.y) : n.fy;
}
// A normal as the difference head - tail of two points of doubles (exact input of detail::*_of_differences).
void as_difference(Point c, const Contact_normal& n, Point& head, Point& tail) {
  if (n.from_point) {
    head = c;
    tail = n.obstacle;
  } else {
    head = n.is_vector ? n.v : Point{double(n.fx), double(n.fy)};
    tail = {0, 0};
  }
}

// sign of cross(a, b) = a.x b.y - a.y b.x
template <bool Exact>
int sign_cross(Point c, const Contact_normal& a, const Contact_normal& b) {
  if (a.is_vector || b.is_vector) {
    Point a1, a0, b1, b0;
    as_difference(c, a, a1, a0);
    as_difference(c, b, b1, b0);
    return detail::cross_of_differences(a1, a0, b1, b0);
  }
  if (a.from_point && b.from_point) return orientation<Exact>(c, a.obstacle, b.obstacle);
  if (!a.from_point && !b.from_point) return detail::sign(a.fx * b.fy - a.fy * b.fx);
  if (a.from_point) return -sign_cross<Exact>(c, b, a);
  // a is an axis, b from a point: cross = fx * by - fy * bx
  if (a.fy == 0) return a.fx * sign_y(c, b);
  return -a.fy * sign_x(c, b);  // a.fx == 0
}

template <bool Exact>
int sign_dot(Point c, const Contact_normal& a, const Contact_normal& b) {
  if (a.is_vector || b.is_vector) {
    Point a1, a0, b1, b0;
    as_difference(c, a, a1, a0);
    as_difference(c, b, b1, b0);
    return detail::dot_of_differences(a1, a0, b1, b0);
  }
  if (a.from_point && b.from_point) return dot_sign<Exact>(c, a.obstacle, b.obstacle);
  if (!a.from_point && !b.from_point) return detail::sign(a.fx * b.fx + a.fy * b.fy);
  if (a.from_point) return sign_dot<Exact>(c, b, a);
  if (a.fy == 0) return a.fx * sign_x(c, b);
  return a.fy * sign_y(c, b);
}

}  // namespace

template <bool Exact>
bool is_in_equilibrium(Point c, const Contact_normal& a, const Contact_normal& b) {
  // With u = (0, 1): cross(a, u) = a.x and cross(u, b) = -b.x.
  const int cross_ab = sign_cross<Exact>(c, a, b);
  const int ax = sign_x(c, a), bx = sign_x(c, b);
  if (cross_ab > 0) return ax >= 0 && bx <= 0;
  if (cross_ab < 0) return bx >= 0 && ax <= 0;
  // Parallel normals: the cone is a ray (same direction) or a line (opposite).
  if (sign_dot<Exact>(c, a, b) > 0) return ax == 0 && sign_y(c, a) > 0;
  return ax == 0 && sign_y(c, a) != 0;
}

template bool is_in_equilibrium<true>(Point, const Contact_normal&, const Contact_normal&);
template bool is_in_equilibrium<false>(Point, const Contact_normal&, const Contact_normal&);

}  // namespace silo::geo
