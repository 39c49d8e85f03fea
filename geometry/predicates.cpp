// Exact fallbacks of the filtered predicates, through CGAL's Epick kernel (whose
// predicates are exact on double input). CGAL stays inside this file.
#include "geometry/predicates.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

namespace silo::geo {

namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
K::Point_2 to_cgal(Point p) { return {p.x, p.y}; }
}  // namespace

namespace detail {

int orientation_exact(Point p, Point q, Point r) {
  return static_cast<int>(CGAL::orientation(to_cgal(p), to_cgal(q), to_cgal(r)));
}

int compare_squared_distance_exact(Point p, Point q, double d2) {
  return static_cast<int>(CGAL::compare_squared_distance(to_cgal(p), to_cgal(q), K::FT(d2)));
}

int dot_sign_exact(Point apex, Point p, Point q) {
  // CGAL::angle(p, apex, q): ACUTE (1), RIGHT (0), OBTUSE (-1) at the apex.
  return static_cast<int>(CGAL::angle(to_cgal(p), to_cgal(apex), to_cgal(q)));
}
}  // namespace detail

}  // namespace silo::geo
