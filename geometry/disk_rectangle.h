// Exact area of the intersection of a disk with an axis-aligned rectangle, in
// closed form (integral of the disk's vertical chord, clipped; no sampling).
#pragma once

namespace silo::geo {

// Area of {|p - c| <= r} ∩ [x0, x1] x [y0, y1]; 0 for empty rectangles.
double disk_rectangle_area(double cx, double cy, double r, double x0, double x1, double y0, double y1);

}  // namespace silo::geo
