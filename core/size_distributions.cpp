#include "core/size_distributions.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/error.h"
#include "core/format.h"
#include "core/bounds.h"
#include "core/validate.h"

namespace silo {

namespace {

bool is_bidisperse(const Filling_spec& spec) {
  return spec.distribution == Size_distribution::bidisperse ||
         (spec.distribution == Size_distribution::mono && spec.fraction2 > 0);
}

// One radius of the truncated gaussian: uniform proposal, accepted with the
// density relative to its maximum over the proposal interval (at the mode).
double truncated_gaussian(const Filling_spec& spec, Rng& rng) {
  const double mode = std::clamp(spec.radius, spec.radius_min, spec.radius_max);
  const double lo = std::max(spec.radius_min, mode - 9 * spec.sigma);
  const double hi = std::min(spec.radius_max, mode + 9 * spec.sigma);
  const double inv_two_var = 1.0 / (2 * spec.sigma * spec.sigma);
  const double peak = (mode - spec.radius) * (mode - spec.radius);
  for (;;) {
    const double x = rng.uniform(lo, hi);
    const double accept = std::exp(-((x - spec.radius) * (x - spec.radius) - peak) * inv_two_var);
    if (rng.uniform() < accept) return x;
  }
}

}  // namespace

Size_distribution parse_size_distribution(const std::string& name, const std::string& what) {
  if (name == "mono") return Size_distribution::mono;
  if (name == "bidisperse") return Size_distribution::bidisperse;
  if (name == "uniform") return Size_distribution::uniform;
  if (name == "gaussian") return Size_distribution::gaussian;
  throw Error(what + " '" + name + "' is not one of mono, bidisperse, uniform, gaussian");
}

const char* to_string(Size_distribution kind) {
  switch (kind) {
    case Size_distribution::mono: return "mono";
    case Size_distribution::bidisperse: return "bidisperse";
    case Size_distribution::uniform: return "uniform";
    case Size_distribution::gaussian: return "gaussian";
  }
  return "?";
}

void validate_size_distribution(const Filling_spec& spec, const Filling_names& names) {
  const bool gaussian = spec.distribution == Size_distribution::gaussian;
  if (gaussian)
    require_positive(spec.radius, names.radius);  // the mean: not a radius, it may lie outside the range
  else
    require_radius(spec.radius, names.radius);
  if (is_bidisperse(spec)) {
    require_fraction(spec.fraction2, names.fraction2);
    require_radius(spec.radius2, names.radius2);
  }
  if (spec.distribution == Size_distribution::uniform || gaussian) {
    require_radius(spec.radius_min, names.radius_min);
    require_radius(spec.radius_max, names.radius_max);
    if (!(spec.radius_min <= spec.radius_max) || (gaussian && !(spec.radius_min < spec.radius_max)))
      throw Error(names.radius_min + " = " + format_number(spec.radius_min) + " must be " + (gaussian ? "<" : "<=") +
                  " " + std::string(bare_name(names.radius_max)) + " = " + format_number(spec.radius_max));
  }
  if (gaussian) {
    if (!(spec.sigma > 0))
      throw Error(names.sigma + " = " + format_number(spec.sigma) +
                  " must be > 0 (a gaussian of zero width is distribution mono with radius = the mean)");
    require_positive(spec.sigma, names.sigma);
    if (!(spec.sigma >= min_sigma))
      throw Error(names.sigma + " = " + format_number(spec.sigma) + " must be >= " + format_number(min_sigma) +
                  " (radii closer than the contact band are not told apart: use distribution mono)");
    // The sampler draws uniformly over the range clipped to 9 sigma around the mode (the range's
    // end nearest the mean) and accepts with the density relative to the mode's. With the mean a
    // distance d >> sigma beyond the range about sigma / (9 d) of the draws are kept; with d = 1000
    // sigma about one in 9000, a few milliseconds a radius. Further out the work grows as d / sigma
    // and the squares in the acceptance overflow (a mean of 1e300 never returned a radius).
    const double outside = spec.radius < spec.radius_min   ? spec.radius_min - spec.radius
                           : spec.radius > spec.radius_max ? spec.radius - spec.radius_max
                                                           : 0.0;
    if (!(outside <= 1000 * spec.sigma))
      throw Error(names.radius + " = " + format_number(spec.radius) + " must lie within 1000 " +
                  std::string(bare_name(names.sigma)) + " = " + format_number(1000 * spec.sigma) + " of [" +
                  format_number(spec.radius_min) + ", " + format_number(spec.radius_max) +
                  "] (further out nearly every radius drawn is rejected: the sampler would not finish)");
  }
}

void validate_filling(const Filling_spec& spec, const Filling_names& names) {
  validate_size_distribution(spec, names);
  require_fill_fraction(spec.fill_fraction, names.fill_fraction);
  require_fillable(static_cast<std::int64_t>(std::min<std::size_t>(spec.n, INT64_MAX)), spec.width, max_radius(spec),
                   names.n, names.width);
  // Every coordinate of the filling resolves a step: the width and the height the disks are
  // placed in (their area over width times fill fraction) at most 2^48 delta. With a delta the
  // caller refuses itself (require_delta), there is no step to resolve: nothing to check here.
  if (!(spec.delta >= min_delta && spec.delta <= max_delta)) return;
  const double limit = max_resolved_coordinate(spec.delta);
  const std::string why = "2^48 delta: beyond, a step of delta = " + format_number(spec.delta) +
                          " is less than 16 units in the last place of a coordinate and a deposit need not end";
  if (!(spec.width <= limit))
    throw Error(names.width + " = " + format_number(spec.width) + " must be <= " + format_number(limit) + " (" + why +
                ")");
  if (spec.distribution == Size_distribution::gaussian && !(spec.sigma <= spec.width))
    throw Error(names.sigma + " = " + format_number(spec.sigma) + " must be <= " + std::string(bare_name(names.width)) +
                " = " + format_number(spec.width) + " (a wider gaussian is uniform over the range in effect)");
  const double r = max_radius(spec) + 2 * spec.delta;  // the filling's clearance included
  const double area = static_cast<double>(spec.n) * M_PI * r * r;
  const double height = area / (spec.width * spec.fill_fraction);
  if (!(height <= limit))
    throw Error(names.fill_fraction + " = " + format_number(spec.fill_fraction) + " must be >= " +
                format_number(area / (spec.width * limit)) + " (the initial filling would be " + format_number(height) +
                " diameters high; heights must stay <= " + format_number(limit) + ", " + why + ")");
}

double max_radius(const Filling_spec& spec) {
  if (is_bidisperse(spec)) return std::max(spec.radius, spec.radius2);
  if (spec.distribution == Size_distribution::uniform || spec.distribution == Size_distribution::gaussian)
    return spec.radius_max;
  return spec.radius;
}

std::vector<double> filling_radii(const Filling_spec& spec, Rng& rng) {
  validate_size_distribution(spec);
  std::vector<double> radii(spec.n, spec.radius);
  if (is_bidisperse(spec)) {
    if (spec.fraction2 > 0) {
      const auto n2 = static_cast<std::size_t>(std::llround(spec.fraction2 * static_cast<double>(spec.n)));
      for (std::size_t k = 0; k < n2 && k < spec.n; ++k) radii[k] = spec.radius2;
      for (std::size_t k = radii.size(); k > 1; --k) std::swap(radii[k - 1], radii[rng.below(k)]);
    }
  } else if (spec.distribution == Size_distribution::uniform) {
    for (double& r : radii)
      r = spec.radius_min == spec.radius_max ? spec.radius_min : rng.uniform(spec.radius_min, spec.radius_max);
  } else if (spec.distribution == Size_distribution::gaussian) {
    for (double& r : radii) r = truncated_gaussian(spec, rng);
  }
  return radii;
}

Container filling_container(const Filling_spec& spec) {
  Container c;
  c.width = spec.width;
  c.periodic = spec.periodic;
  c.wall_angle = spec.wall_angle;
  c.hopper_outlet = spec.wall_angle > 0 ? spec.hopper_outlet : 0.0;
  c.aperture_x = spec.aperture_x;
  c.obstacles = spec.obstacles;
  return c;
}

Packing make_filling(const Filling_spec& spec) {
  validate_filling(spec);
  Rng rng(spec.seed, 1);
  const Container c = filling_container(spec);
  Filling_options fill;
  fill.packing_fraction = spec.fill_fraction;
  fill.clearance = 2 * spec.delta + 1e-6;
  return random_filling(c, filling_radii(spec, rng), fill, rng);
}

}  // namespace silo
