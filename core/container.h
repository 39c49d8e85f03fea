// The container of a packing: a flat base y = 0 between walls x = 0 and x = width,
// an optional aperture in the base (centred, or at aperture_x), optionally periodic
// in x (no walls); optionally a hopper (two straight walls rising at wall_angle
// from the ends of a flat bottom of width hopper_outlet, centred on the outlet,
// up to the side walls) and fixed obstacle disks (docs/containers.md).
// All lengths in disk diameters; the engine works in these container coordinates.
#pragma once
#include <cmath>
#include <limits>
#include <vector>

namespace silo {

// A fixed disk of the container: moving disks collide with it, rest and roll on it.
struct Obstacle {
  double x = 0, y = 0, radius = 0;
  bool operator==(const Obstacle&) const = default;
};

struct Container {
  double width = 24.78;
  double aperture = 0.0;  // width of the opening in the base; 0 = closed base
  bool periodic = false;  // x wraps with period `width`; no walls then
  // Where the container's base-left corner lies in the coordinates of the file
  // it was read from (header keys base_x, base_y; docs/model.md). The engine
  // ignores them: it always works with the base at y = 0 and the left wall at x = 0.
  double origin_x = 0.0, origin_y = 0.0;
  // The outlet's centre; NaN: the middle, width / 2 (the box of every older file).
  double aperture_x = std::numeric_limits<double>::quiet_NaN();
  // Hopper: wall_angle in degrees above the horizontal, [0, 90); 0 = the flat box.
  // hopper_outlet: the flat bottom's width b (centred on the outlet), used when wall_angle > 0.
  double wall_angle = 0.0, hopper_outlet = 0.0;
  std::vector<Obstacle> obstacles{};

  bool has_hopper() const { return wall_angle > 0.0; }
  bool off_centre() const { return !std::isnan(aperture_x); }
  // Anything beyond the flat box with a centred outlet.
  bool is_box() const { return !has_hopper() && obstacles.empty() && !off_centre(); }

  double center_x() const { return off_centre() ? aperture_x : 0.5 * width; }
  // (The centred bounds keep their formula: old runs give the same bits.)
  double aperture_lo() const { return off_centre() ? aperture_x - 0.5 * aperture : 0.5 * (width - aperture); }
  double aperture_hi() const { return off_centre() ? aperture_x + 0.5 * aperture : 0.5 * (width + aperture); }
  // The aperture is the open interval (lo, hi) of the base line: a center exactly
  // on an edge is over the base (docs/protocol.md section 4: edges are never obstacles, but
  // the base exists wherever the aperture is not).
  bool is_over_aperture(double x) const { return aperture > 0.0 && x > aperture_lo() && x < aperture_hi(); }
  // x of the periodic image of a point at `x_of` nearest to `x_near` (x_of itself
  // when not periodic). The one rule for every caller: the image whose offset is
  // the rounded number of periods (half a period exactly: std::round, away from 0).
  double nearest_image_x(double x_of, double x_near) const {
    if (!periodic) return x_of;
    return x_of + width * std::round((x_near - x_of) / width);
  }
};

}  // namespace silo
