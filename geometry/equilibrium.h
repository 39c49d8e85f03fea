// The equilibrium test of docs/protocol.md section 2: a disk at c with two contacts is held
// iff the upward vertical lies in the closed cone spanned by the two contact
// normals (pointing from the obstacle toward c). Every sign is decided exactly
// from the input doubles (geometry/predicates.h), so "exactly above its support"
// and "stacked at the same x against a wall" are recognised, never rounded away.
#pragma once
#include "geometry/predicates.h"

namespace silo::geo {

// A contact normal: either from an obstacle center toward the disk center, or a
// fixed axis direction (walls: (+1,0) left wall, (-1,0) right wall; base (0,1)).
struct Contact_normal {
  bool from_point = true;
  Point obstacle;      // used when from_point
  int fx = 0, fy = 0;  // used otherwise, components in {-1, 0, 1}

  static Contact_normal disk(Point center) { return {true, center, 0, 0}; }
  static Contact_normal axis(int fx, int fy) { return {false, {}, fx, fy}; }
};

// True iff (0, 1) lies in the closed cone {s a + t b : s, t >= 0}. `Exact`
// chooses the predicates' exact fallback (geometry/predicates.h); instantiated
// for true and false in equilibrium.cpp.
template <bool Exact = true>
bool is_in_equilibrium(Point c, const Contact_normal& a, const Contact_normal& b);

// is_in_equilibrium for two disk contacts (centers a and b), inline: the same
// signs in the same order (sign_cross = orientation, sign_x = compare_x); the
// parallel case goes to is_in_equilibrium itself.
template <bool Exact = true>
inline bool is_held_by_disks(Point c, Point a, Point b) {
  const int cross_ab = orientation<Exact>(c, a, b);
  if (cross_ab == 0) return is_in_equilibrium<Exact>(c, Contact_normal::disk(a), Contact_normal::disk(b));
  const int ax = compare_x(c, a), bx = compare_x(c, b);
  return cross_ab > 0 ? ax >= 0 && bx <= 0 : bx >= 0 && ax <= 0;
}

}  // namespace silo::geo
