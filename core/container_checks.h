// The validation of a container beyond the box (docs/containers.md): the one
// place that says which hoppers, outlets and obstacles are valid, for the
// packing reader, the command line and the scenes. Each problem is one phrase
// naming the key and its value.
#pragma once
#include <cstddef>
#include <functional>
#include <string>

#include "core/container.h"

namespace silo {

// How a problem names the container's values: each name is followed by a space and
// the value ("wall_angle 95", "--wall-angle 95", "container.wall_angle = 95"). The
// defaults are the packing file's header keys; `obstacle(k)` names obstacle k
// (default "obstacle K (X, Y, radius R)").
struct Container_names {
  std::string wall_angle = "wall_angle", hopper_outlet = "hopper_outlet", aperture_x = "aperture_x",
              aperture = "aperture";
  std::function<std::string(std::size_t)> obstacle;
};

// "" when the container is valid, else what is wrong ("wall_angle 95 must be in [0, 90)").
std::string container_problem(const Container& c, const Container_names& names = {});

}  // namespace silo
