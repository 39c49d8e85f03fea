#include "core/size_distributions.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/error.h"
#include "core/format.h"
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
  require_positive(spec.radius, names.radius);
  if (is_bidisperse(spec)) {
    require_fraction(spec.fraction2, names.fraction2);
    require_positive(spec.radius2, names.radius2);
  }
  const bool gaussian = spec.distribution == Size_distribution::gaussian;
  if (spec.distribution == Size_distribution::uniform || gaussian) {
    require_positive(spec.radius_min, names.radius_min);
    require_positive(spec.radius_max, names.radius_max);
    if (!(spec.radius_min <= spec.radius_max) || (gaussian && !(spec.radius_min < spec.radius_max)))
      throw Error(names.radius_min + " = " + format_number(spec.radius_min) + " must be " + (gaussian ? "<" : "<=") +
                  " " + std::string(bare_name(names.radius_max)) + " = " + format_number(spec.radius_max));
  }
  if (gaussian) {
    if (!(spec.sigma > 0))
      throw Error(names.sigma + " = " + format_number(spec.sigma) +
                  " must be > 0 (a gaussian of zero width is distribution mono with radius = the mean)");
    require_positive(spec.sigma, names.sigma);
  }
}

void validate_filling(const Filling_spec& spec, const Filling_names& names) {
  validate_size_distribution(spec, names);
  require_fill_fraction(spec.fill_fraction, names.fill_fraction);
  require_fillable(static_cast<std::int64_t>(std::min<std::size_t>(spec.n, INT64_MAX)), spec.width, max_radius(spec),
                   names.n, names.width);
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

Packing make_filling(const Filling_spec& spec) {
  validate_filling(spec);
  Rng rng(spec.seed, 1);
  Container c;
  c.width = spec.width;
  c.periodic = spec.periodic;
  Filling_options fill;
  fill.packing_fraction = spec.fill_fraction;
  fill.clearance = 2 * spec.delta + 1e-6;
  return random_filling(c, filling_radii(spec, rng), fill, rng);
}

}  // namespace silo
