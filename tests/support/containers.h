// The hand-built container of the downstream tests (arches, density, structure, viewer,
// exports): width 10, 45-degree hopper walls from the ends of the flat bottom (4, 6) up to
// (0, 4) and (10, 4), so two solid triangles of area 8, an aperture of 1 (4.5, 5.5), and an
// obstacle of radius 0.5 at (5, 3).
#pragma once
#include "core/container.h"

namespace silo::test {

inline Container hopper_with_obstacle() {
  Container c;
  c.width = 10;
  c.aperture = 1;
  c.wall_angle = 45;
  c.hopper_outlet = 2;
  c.obstacles.push_back({5, 3, 0.5});
  return c;
}

}  // namespace silo::test
