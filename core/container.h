// The container of a packing: a flat base y = 0 between walls x = 0 and x = width,
// an optional centered aperture in the base, optionally periodic in x (no walls).
// All lengths in disk diameters; the engine works in these container coordinates.
#pragma once
#include <cmath>

namespace silo {

struct Container {
  double width = 24.78;
  double aperture = 0.0;  // width of the centered opening in the base; 0 = closed base
  bool periodic = false;  // x wraps with period `width`; no walls then
  // Where the container's base-left corner lies in the coordinates of the file
  // it was read from (header keys base_x, base_y; docs/model.md). The engine
  // ignores them: it always works with the base at y = 0 and the left wall at x = 0.
  double origin_x = 0.0, origin_y = 0.0;

  double center_x() const { return 0.5 * width; }
  double aperture_lo() const { return 0.5 * (width - aperture); }
  double aperture_hi() const { return 0.5 * (width + aperture); }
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
