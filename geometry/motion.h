// Constructions of the pseudo-dynamic moves (docs/protocol.md section 2): where a falling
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

// A pre-test for a disk touching a rolling one (core/engine/roll.h, docs/model.md
// "Touching candidates a roll moves away from"): the start s of the roll lies
// on the rolling circle (center c, radius R) and on the circle of radius Rk
// about c_k up to the checked amounts; v = s - c, w = c_k - s. True only if
// | |v|^2 - R^2 | <= e R, | |w|^2 - Rk^2 | <= e Rk and the distance from s to
// the line through c and c_k, |v x w| / |c_k - c|, is at least 1.01 chord
// (tested as |v x w| >= 1.01 chord (R + Rk + 2 e), as |c_k - c| <= |v| + |w|).
// Then, when crossings_apart_usable(R, Rk_max, chord, e, eps) holds, the exact
// crossings of the two circles lie one within chord / 4 - eps of s and the
// other farther than 7 chord / 4 + eps from it.
[[gnu::always_inline]] inline bool crossings_apart(Vec<double> v, Vec<double> w, double R, double Rk, double e, double chord) {
  if (!(std::abs(v.x * v.x + v.y * v.y - R * R) <= e * R) || !(std::abs(w.x * w.x + w.y * w.y - Rk * Rk) <= e * Rk))
    return false;
  const double cross = v.x * w.y - v.y * w.x, span = 1.01 * chord * (R + Rk + 2 * e);
  return cross * cross >= span * span;
}
// The bounds of crossings_apart hold for a rolling radius R, obstacle radii
// up to Rk_max and positions of the crossings known to eps: with the distance
// h0 >= chord from s to the line of centers, the offset along that line of s
// from the crossings' chord is at most da = e (R + Rk_max) / (2 chord) and
// their half chord differs from h0 by at most (e R + da (2 R + 2 e + da)) /
// chord (see docs/model.md); their sum must stay below chord / 4 - eps.
inline bool crossings_apart_usable(double R, double Rk_max, double chord, double e, double eps) {
  const double da = e * (R + Rk_max) / (2 * chord);
  const double dh = (e * R + da * (2 * R + 2 * e + da)) / chord;
  return chord > 0 && da + dh + eps <= chord / 4;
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
