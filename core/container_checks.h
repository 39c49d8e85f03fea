// The validation of a container beyond the box (docs/containers.md): the one
// place that says which hoppers, outlets and obstacles are valid, for the
// packing reader, the command line and the scenes. Each problem is one phrase
// naming the key and its value.
#pragma once
#include <string>

#include "core/container.h"

namespace silo {

// "" when the container is valid, else what is wrong ("wall_angle 95 must be in [0, 90)").
std::string container_problem(const Container& c);

}  // namespace silo
