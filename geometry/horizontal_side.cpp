#include "geometry/horizontal_side.h"

namespace silo::geo {

Horizontal_side horizontal_side(double x_point, double x_line) {
  if (x_point < x_line) return Horizontal_side::left;
  if (x_point > x_line) return Horizontal_side::right;
  return Horizontal_side::on;
}

double periodic_displacement(double x_from, double x_to, double period) {
  double dx = x_to - x_from;
  const double half = 0.5 * period;
  if (dx > half)
    dx -= period;
  else if (dx < -half)
    dx += period;
  return dx;
}

Horizontal_side periodic_horizontal_side(double x_point, double x_line, double period) {
  const double dx = x_point - x_line;  // its sign is exact: rounding never flips or zeroes it
  const double half = 0.5 * period;
  // Beyond half a period the nearest image lies one period away, on the other side
  // (or on the line itself when the two points are exactly one period apart).
  if (dx > half) return horizontal_side(dx, period);
  if (dx < -half) return horizontal_side(dx, -period);
  return horizontal_side(x_point, x_line);
}

}  // namespace silo::geo
