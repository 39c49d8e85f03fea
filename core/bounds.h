// The bounds of user values derived from what the engine can finish (docs/reliability.md,
// "Bounds the engine can finish"); require_delta (core/validate.h) and the filling's checks
// (core/size_distributions.h) apply them.
#pragma once
#include <string_view>

namespace silo {

// Shortest step (docs/reliability.md, "Bounds the engine can finish"): a deposit's work grows
// as 1/delta (a roll of one diameter is 1/delta steps), so at 1e-6 a deposit of 30 disks takes
// seconds and one of 1500 about ten minutes; below, hours. The step also stays four orders above
// the contact band (1e-10 d), which the tolerance policy needs far below delta.
inline constexpr double min_delta = 1e-6;

// Smallest disk radius, in diameters: four orders above the contact band (1e-10 d), so that a
// contact is resolved to 1e-4 of the smallest disk. Disks of 1e-308 used to be "deposited" on
// top of each other (and `check` called that valid).
inline constexpr double min_radius = 1e-6;

// Smallest gaussian sigma: the contact band (1e-10 d). Radii that differ by less are not told
// apart by any contact test: such a spread is the monodisperse bed.
inline constexpr double min_sigma = 1e-10;

// Largest coordinate the engine resolves with steps of `delta`: 2^48 delta, where a step is
// still 16 units in the last place of the coordinate (beyond, a step can leave a disk where it
// was, and a deposit never ends). Bounds the width and the height of the initial filling.
double max_resolved_coordinate(double delta);

// A disk radius: finite, min_radius <= r (the upper bound is the container's: require_fillable).
double require_radius(double r, std::string_view name);

}  // namespace silo
