// Exact horizontal side of one point relative to the vertical line through another
// (the "left/right of its center" question of docs/protocol.md section 5).
//
// Guarantee: the answer is exact for finite doubles. Comparing two doubles is exact,
// and in a periodic strip the only rounded step is the choice of the nearest image,
// which is ambiguous only for points about half a period apart, never for touching
// disks of a strip wider than two diameters.
#pragma once

namespace silo::geo {

enum class Horizontal_side { left, on, right };

// Side of x = `x_point` relative to the vertical line x = `x_line`.
Horizontal_side horizontal_side(double x_point, double x_line);

// Same in a strip periodic in x with period `period` > 0: the nearest image of
// `x_point` decides (an image exactly half a period away counts without wrapping).
Horizontal_side periodic_horizontal_side(double x_point, double x_line, double period);

// Displacement from `x_from` to the nearest image of `x_to` in a strip of period
// `period` (rounded like one subtraction and at most one addition).
double periodic_displacement(double x_from, double x_to, double period);

}  // namespace silo::geo
