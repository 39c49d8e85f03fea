// Constructions of the pseudo-dynamic moves (SPEC section 2): where a falling
// disk meets an obstacle, and where a disk rolling on a circle about its support
// meets another disk, a wall or a horizontal line. Constructions only: every
// yes/no decision is made by the caller through predicates and the tolerance
// policy. Templates over the number type so the same formulas run in double
// (production), long double (extended mode) and multiprecision (tests).
#pragma once
#include <cmath>
#include <utility>

namespace silo::geo {

template <class Real>
struct Vec {
  Real x, y;
};

// Height of the center of a disk falling along x = xi when it touches a disk
// centered at (xj, yj) at center distance R (requires |xi - xj| < R):
//   y = yj + sqrt(R^2 - dx^2), evaluated as sqrt((R - |dx|)(R + |dx|)) to avoid
// cancellation when the disks are nearly side by side.
template <class Real>
Real fall_contact_y(Real xi, Real xj, Real yj, Real R) {
  using std::abs, std::sqrt;
  const Real dx = abs(xi - xj);
  return yj + sqrt((R - dx) * (R + dx));
}

// Rotation of a rolling center: the disk moves on the circle of radius R about
// the support center; `dir` = -1 clockwise (moving right over the support's
// top), +1 counter-clockwise (moving left). Angles are in radians along that
// direction, measured from the current offset v = c_i - c_j. The first form
// takes the angle's cosine and sine (computed once for many rotations).
template <class Real>
Vec<Real> rotate(Vec<Real> v, Real cos_angle, Real sin_angle, int dir) {
  const Real c = cos_angle, s = sin_angle * dir;
  return {v.x * c - v.y * s, v.x * s + v.y * c};
}
template <class Real>
Vec<Real> rotate(Vec<Real> v, Real angle, int dir) {
  using std::cos, std::sin;
  return rotate(v, Real(cos(angle)), Real(sin(angle)), dir);
}

// Angle in [0, 2 pi) swept in direction `dir` from offset v to offset w.
template <class Real>
Real swept_angle(Vec<Real> v, Vec<Real> w, int dir) {
  using std::atan2;
  const Real cross = v.x * w.y - v.y * w.x;
  const Real dot = v.x * w.x + v.y * w.y;
  Real a = atan2(cross * dir, dot);
  if (a < 0) a += Real(2) * Real(M_PI);
  return a;
}

// Intersections of the circle |p - c0| = R0 with |p - c1| = R1. Returns false
// if they do not cross (or are concentric). Standard construction along the
// line of centers, with the half-chord clamped at 0 for tangent circles.
template <class Real>
bool circle_intersections(Vec<Real> c0, Real R0, Vec<Real> c1, Real R1, Vec<Real>& p, Vec<Real>& q) {
  using std::sqrt;
  const Real dx = c1.x - c0.x, dy = c1.y - c0.y;
  const Real d2 = dx * dx + dy * dy;
  if (d2 == Real(0)) return false;
  const Real d = sqrt(d2);
  if (d > R0 + R1 || d < std::abs(R0 - R1)) return false;
  const Real a = (R0 * R0 - R1 * R1 + d2) / (Real(2) * d);
  Real h2 = R0 * R0 - a * a;
  if (h2 < 0) h2 = 0;
  const Real h = sqrt(h2);
  const Real ux = dx / d, uy = dy / d;
  const Real mx = c0.x + a * ux, my = c0.y + a * uy;
  p = {mx - h * uy, my + h * ux};
  q = {mx + h * uy, my - h * ux};
  return true;
}

// Offset from the support center where the rolling circle of radius R about c
// meets the vertical line x = xl on its upper half (requires |xl - c.x| <= R).
template <class Real>
Vec<Real> circle_at_x(Vec<Real> c, Real R, Real xl) {
  using std::abs, std::sqrt;
  const Real dx = xl - c.x;
  const Real adx = abs(dx);
  return {dx, sqrt((R - adx) * (R + adx))};
}

// Offset where the rolling circle meets the horizontal line y = yl, on the side
// `side` (+1 right, -1 left) of c (requires |yl - c.y| <= R).
template <class Real>
Vec<Real> circle_at_y(Vec<Real> c, Real R, Real yl, int side) {
  using std::abs, std::sqrt;
  const Real dy = yl - c.y;
  const Real ady = abs(dy);
  return {side * sqrt((R - ady) * (R + ady)), dy};
}

}  // namespace silo::geo
