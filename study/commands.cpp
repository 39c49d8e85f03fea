#include "study/commands.h"

#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/format.h"
#include "core/random.h"
#include "study/discharge_folder.h"

namespace silo::study {

namespace {

// A setting as the user wrote it: "--distribution bidisperse" or "distribution='bidisperse'".
std::string setting_text(std::string_view field, const std::string& value, Parameter_style style) {
  if (style == Parameter_style::flag) return parameter_name(field, style) + " " + value;
  return std::string(field) + "='" + value + "'";
}

}  // namespace

geo::Numeric_mode parse_numeric_mode(const std::string& name, const std::string& what) {
  if (name == "filtered") return geo::Numeric_mode::filtered;
  if (name == "double") return geo::Numeric_mode::plain_double;
  if (name == "extended") return geo::Numeric_mode::extended;
  throw Error(what + " '" + name + "' is not one of filtered, double, extended");
}

Deposition_options engine_options(const Engine_settings& settings, std::uint64_t seed, Parameter_style style) {
  require_delta(settings.delta, parameter_name("delta", style));
  Deposition_options o;
  o.delta = settings.delta;
  if (settings.index == "grid")
    o.index = geo::Index_kind::grid;
  else if (settings.index == "delaunay")
    o.index = geo::Index_kind::delaunay;
  else
    throw Error(parameter_name("index", style) + " '" + settings.index + "' is not one of grid, delaunay");
  o.numeric = parse_numeric_mode(settings.numeric, parameter_name("numeric", style));
  o.lazy_free_fall = !settings.eager;
  o.seed = seed;
  return o;
}

namespace {

Filling_spec checked_filling_spec(const Deposit_parameters& a, Parameter_style style) {
  auto name = [style](std::string_view field) { return parameter_name(field, style); };
  Size_distribution dist = a.fraction2 > 0 ? Size_distribution::bidisperse : Size_distribution::mono;
  if (!a.distribution.empty()) dist = parse_size_distribution(a.distribution, name("distribution"));
  // Parameters of another distribution are an error, not silently ignored.
  const bool continuous = dist == Size_distribution::uniform || dist == Size_distribution::gaussian;
  const std::string needs_uniform_or_gaussian =
      name("distribution") + (style == Parameter_style::flag ? " uniform or gaussian" : " 'uniform' or 'gaussian'");
  if (dist != Size_distribution::bidisperse && (a.fraction2 != 0 || a.radius2 != 0))
    throw Error(name("fraction2") + " and " + name("radius2") + " need " +
                setting_text("distribution", "bidisperse", style));
  if (!continuous && (a.radius_min != 0 || a.radius_max != 0))
    throw Error(name("radius_min") + " and " + name("radius_max") + " need " + needs_uniform_or_gaussian);
  if (dist != Size_distribution::gaussian && a.sigma != 0)
    throw Error(name("sigma") + " needs " + setting_text("distribution", "gaussian", style));
  require_disk_count(a.n, name("n"));
  Filling_spec spec;
  spec.n = static_cast<std::size_t>(a.n);
  spec.width = a.width;
  spec.distribution = dist;
  spec.radius = a.radius;
  spec.radius2 = a.radius2;
  spec.fraction2 = a.fraction2;
  spec.radius_min = a.radius_min;
  spec.radius_max = a.radius_max;
  spec.sigma = a.sigma;
  spec.periodic = a.periodic;
  spec.fill_fraction = a.fill_fraction;
  spec.seed = a.seed;
  // The one check of a filling (core/size_distributions.h), with the parameters named in `style`.
  const Filling_names names{name("n"),          name("width"),     name("radius"),
                            name("radius2"),    name("fraction2"), name("radius_min"),
                            name("radius_max"), name("sigma"),     name("fill_fraction")};
  validate_filling(spec, names);
  return spec;
}

}  // namespace

Deposit_outcome deposit_filling(const Deposit_parameters& parameters, Parameter_style style,
                                const std::function<void(const Deposition_progress&)>& progress) {
  Filling_spec spec = checked_filling_spec(parameters, style);
  Deposition_options options = engine_options(parameters.engine, parameters.seed, style);
  spec.delta = options.delta;
  Deposit_outcome out;
  out.packing = make_filling(spec);
  options.progress = progress;
  out.result = deposit(out.packing, options);
  out.packing.set_meta("seed", std::to_string(parameters.seed));
  out.packing.set_meta("delta", format_double(options.delta));
  out.packing.set_meta("fill_fraction", format_double(parameters.fill_fraction));
  return out;
}

Tap_options checked_tap_options(const Tap_parameters& a, Parameter_style style) {
  auto name = [style](std::string_view field) { return parameter_name(field, style); };
  require_amplitude(a.amplitude, name("amplitude"));
  require_non_negative_count(a.mc_sweeps, name("mc_sweeps"));  // at most max_count: fits an int
  require_non_negative_count(a.taps, name("taps"));
  Tap_options options;
  options.amplitude = a.amplitude;
  options.mc_sweeps = static_cast<int>(a.mc_sweeps);
  options.deposition = engine_options(a.engine, a.seed, style);
  return options;
}

Tap_series_stats tap_series(Packing& p, const Tap_parameters& parameters, const Tap_options& options,
                            const std::string& source, const std::function<void(std::int64_t)>& between_taps) {
  if (p.size() == 0) throw Error(source + ": has no disks");
  if (p.container.aperture > 0)
    throw Error(source + ": has aperture " + format_double(p.container.aperture) + "; tapping needs a closed base");
  Rng rng(parameters.seed, 0);
  Tap_series_stats stats;
  for (std::int64_t k = 0; k < parameters.taps; ++k) {
    if (between_taps) between_taps(k);
    const Tap_stats s = tap(p, options, rng);
    stats.mc_trials += s.mc_trials;
    stats.mc_accepted += s.mc_accepted;
  }
  long long before = 0;
  try {
    before = std::stoll(p.meta("taps", "0"));
  } catch (...) {
    before = 0;
  }
  p.set_meta("amplitude", format_double(options.amplitude));
  p.set_meta("taps", std::to_string(before + parameters.taps));
  p.set_meta("mc_sweeps", std::to_string(options.mc_sweeps));
  p.set_meta("seed", std::to_string(parameters.seed));
  p.set_meta("delta", format_double(options.deposition.delta));
  return stats;
}

Discharge_result discharge_deposit(Packing& p, double aperture, const Deposition_options& options,
                                   const std::string& source, Parameter_style style) {
  try {
    validate_aperture(aperture, p.container.width);
  } catch (const Error& e) {
    throw Error((style == Parameter_style::flag ? "--" : "") + std::string(e.what()) + " of " + source);
  }
  Discharge_result result = discharge(p, aperture, options);
  record_discharge(p, result, options.seed);
  return result;
}

}  // namespace silo::study
