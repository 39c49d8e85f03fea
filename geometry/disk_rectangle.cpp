#include "geometry/disk_rectangle.h"

#include <algorithm>
#include <cmath>

namespace silo::geo {

namespace {

// Primitive of sqrt(r^2 - x^2).
double chord_primitive(double x, double r) {
  const double t = std::clamp(x / r, -1.0, 1.0);
  return 0.5 * (x * std::sqrt(std::max(0.0, r * r - x * x)) + r * r * std::asin(t));
}

// Integral over x in [a, b] (within [-r, r]) of the height of the disk (center
// at the origin) below the line y = h: max(0, min(h, s) + s), s = sqrt(r^2 - x^2).
double below_line(double a, double b, double r, double h) {
  a = std::max(a, -r);
  b = std::min(b, r);
  if (b <= a) return 0.0;
  if (h >= r) return 2.0 * (chord_primitive(b, r) - chord_primitive(a, r));
  if (h <= -r) return 0.0;
  const double xs = std::sqrt(std::max(0.0, r * r - h * h));  // where s = |h|
  double total = 0.0;
  // |x| <= xs: s >= |h|.  Outside: s < |h|.
  const double lo = std::max(a, -xs), hi = std::min(b, xs);
  if (h >= 0) {
    // inside |x| <= xs: min(h, s) = h -> h + s; outside: 2 s.
    if (hi > lo) total += h * (hi - lo) + chord_primitive(hi, r) - chord_primitive(lo, r);
    if (a < -xs) total += 2.0 * (chord_primitive(std::min(b, -xs), r) - chord_primitive(a, r));
    if (b > xs) total += 2.0 * (chord_primitive(b, r) - chord_primitive(std::max(a, xs), r));
  } else {
    // h < 0: height s + h where s > -h, i.e. |x| < xs; zero outside.
    if (hi > lo) total += h * (hi - lo) + chord_primitive(hi, r) - chord_primitive(lo, r);
  }
  return total;
}

}  // namespace

double disk_rectangle_area(double cx, double cy, double r, double x0, double x1, double y0, double y1) {
  if (x1 <= x0 || y1 <= y0 || r <= 0) return 0.0;
  const double a = x0 - cx, b = x1 - cx;
  const double area = below_line(a, b, r, y1 - cy) - below_line(a, b, r, y0 - cy);
  return std::max(0.0, area);
}

}  // namespace silo::geo
