#include "core/container_checks.h"

#include <cmath>

#include "core/format.h"
#include "core/walls.h"

namespace silo {

std::string container_problem(const Container& c, const Container_names& names) {
  const auto num = [](double v) { return format_double(v); };
  if (!std::isfinite(c.wall_angle) || c.wall_angle < 0 || c.wall_angle >= 90)
    return names.wall_angle + " " + num(c.wall_angle) + " must be in [0, 90) degrees";
  if ((c.has_hopper() || !c.obstacles.empty()) && c.periodic) return "a periodic container has no hopper or obstacles";
  const double D = c.aperture;
  if (c.off_centre()) {
    if (!std::isfinite(c.aperture_x) || c.aperture_x - 0.5 * D < 0 || c.aperture_x + 0.5 * D > c.width)
      return names.aperture_x + " " + num(c.aperture_x) + " puts the outlet (width " + num(D) + ") outside the base [0, " +
             num(c.width) + "]";
  }
  if (c.has_hopper()) {
    const double b = c.hopper_outlet;
    if (!std::isfinite(b) || !(b > 0)) return names.hopper_outlet + " " + num(b) + " must be a positive number";
    if (D > b)
      return names.aperture + " " + num(D) + " is wider than the hopper's bottom (" + names.hopper_outlet + " " +
             num(b) + ")";
    const double xl = c.center_x() - 0.5 * b, xr = c.center_x() + 0.5 * b;
    if (!(xl > 0) || !(xr < c.width))
      return names.hopper_outlet + " " + num(b) + " centred at " + num(c.center_x()) +
             " leaves no room for the walls in width " + num(c.width);
  }
  const Slopes walls = slopes_of(c);
  const auto obstacle_name = [&](std::size_t k) {
    if (names.obstacle) return names.obstacle(k);
    const Obstacle& o = c.obstacles[k];
    return "obstacle " + std::to_string(k) + " (" + num(o.x) + ", " + num(o.y) + ", radius " + num(o.radius) + ")";
  };
  for (std::size_t k = 0; k < c.obstacles.size(); ++k) {
    const Obstacle& o = c.obstacles[k];
    const std::string name = obstacle_name(k);
    if (!std::isfinite(o.x) || !std::isfinite(o.y) || !std::isfinite(o.radius) || !(o.radius > 0))
      return name + ": x, y and a radius > 0 must be finite numbers";
    if (o.x - o.radius < 0 || o.x + o.radius > c.width || o.y - o.radius < 0)
      return name + " overlaps a wall or the base";
    for (const Slope& w : walls.wall)
      if (walls.on && w.gap(o.x, o.y) < o.radius)
        return name + " lies in the solid below the " +
               (w.code == support_hopper_left ? std::string("hopper-left") : std::string("hopper-right")) + " wall";
    for (std::size_t m = 0; m < k; ++m) {
      const Obstacle& q = c.obstacles[m];
      if (std::hypot(o.x - q.x, o.y - q.y) < o.radius + q.radius)
        return name + " overlaps " + (names.obstacle ? obstacle_name(m) : "obstacle " + std::to_string(m));
    }
  }
  return "";
}

}  // namespace silo
