#include "study/commands.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string_view>

#include "core/container_checks.h"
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
  // The container beyond the box: a hopper needs its bottom and back; the one check of a container.
  if ((a.wall_angle > 0) != (a.hopper_outlet != 0) && std::isfinite(a.wall_angle) && a.wall_angle >= 0 &&
      a.wall_angle < 90)
    throw Error(a.wall_angle > 0 ? name("wall_angle") + " " + format_number(a.wall_angle) + " needs " +
                                       name("hopper_outlet") + " (the width of the hopper's flat bottom)"
                                 : name("hopper_outlet") + " " + format_number(a.hopper_outlet) + " needs " +
                                       name("wall_angle") + " > 0 (a hopper)");
  spec.wall_angle = a.wall_angle;
  spec.hopper_outlet = a.hopper_outlet;
  spec.aperture_x = a.aperture_x;
  spec.obstacles = a.obstacles;
  const Container c = filling_container(spec);
  Container_names cn{name("wall_angle"), name("hopper_outlet"), name("aperture_x"), name("aperture"), {}};
  cn.obstacle = [&](std::size_t k) {
    const Obstacle& o = a.obstacles[k];
    const std::string xyr = format_number(o.x) + "," + format_number(o.y) + "," + format_number(o.radius);
    return style == Parameter_style::flag ? "--obstacle " + xyr : "obstacles[" + std::to_string(k) + "] = " + xyr;
  };
  if (const std::string problem = container_problem(c, cn); !problem.empty()) throw Error(problem);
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

namespace {

constexpr const char* chain_keys[] = {"chain_seed", "chain_taps", "chain_rng", "chain_engine"};

std::string engine_text(const Engine_settings& e) {
  return e.index + "," + e.numeric + "," + (e.eager ? "eager" : "lock-step");
}

// The whole of `text` as an unsigned integer in `base`; nothing else.
template <typename T>
bool parse_whole(std::string_view text, T& value, int base = 10) {
  if (text.empty() || text.front() == '+' || text.front() == '-') return false;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value, base);
  return ec == std::errc() && end == text.data() + text.size();
}

}  // namespace

std::optional<Tap_chain> read_tap_chain(const Packing& p, const std::string& source) {
  bool any = false;
  for (const char* key : chain_keys) any = any || !p.meta(key).empty();
  if (!any) return std::nullopt;
  auto value = [&](const std::string& key) {
    const std::string v = p.meta(key);
    if (v.empty()) throw Error(source + ": header has chain_ keys but no " + key + "=; it was not written by tap");
    return v;
  };
  auto bad = [&](const std::string& key) {
    return Error(source + ": header " + key + "=" + p.meta(key) + " is not a chain's value");
  };
  Tap_chain c;
  if (!parse_whole(value("chain_seed"), c.seed)) throw bad("chain_seed");
  if (!parse_whole(value("chain_taps"), c.taps)) throw bad("chain_taps");
  {
    const std::string rng = value("chain_rng");
    std::size_t at = 0;
    for (std::size_t k = 0; k < 4; ++k) {
      const std::size_t end = k < 3 ? rng.find(',', at) : rng.size();
      if (end == std::string::npos || end - at != 16 || !parse_whole(std::string_view(rng).substr(at, 16), c.rng[k], 16))
        throw bad("chain_rng");
      at = end + 1;
    }
    if (c.rng == Rng::State{}) throw bad("chain_rng");  // xoshiro's one state that never leaves zero
  }
  {
    const std::string engine = value("chain_engine");
    const std::size_t a = engine.find(','), b = a == std::string::npos ? a : engine.find(',', a + 1);
    if (b == std::string::npos) throw bad("chain_engine");
    c.engine.index = engine.substr(0, a);
    c.engine.numeric = engine.substr(a + 1, b - a - 1);
    const std::string mode = engine.substr(b + 1);
    if (mode != "eager" && mode != "lock-step") throw bad("chain_engine");
    c.engine.eager = mode == "eager";
  }
  auto number = [&](const std::string& key) {
    const std::string v = value(key);
    char* end = nullptr;
    const double d = std::strtod(v.c_str(), &end);
    if (end != v.c_str() + v.size() || !std::isfinite(d)) throw bad(key);
    return d;
  };
  c.amplitude = number("amplitude");
  c.engine.delta = number("delta");
  if (!parse_whole(value("mc_sweeps"), c.mc_sweeps)) throw bad("mc_sweeps");
  try {
    Tap_parameters check;
    check.amplitude = c.amplitude;
    check.mc_sweeps = c.mc_sweeps;
    check.engine = c.engine;
    checked_tap_options(check, Parameter_style::keyword);
  } catch (const Error& e) {
    throw Error(source + ": the chain of its header cannot be continued: " + e.what());
  }
  return c;
}

void write_tap_chain(Packing& p, const Tap_chain& c) {
  p.set_meta("amplitude", format_double(c.amplitude));
  p.set_meta("mc_sweeps", std::to_string(c.mc_sweeps));
  p.set_meta("delta", format_double(c.engine.delta));
  p.set_meta("chain_seed", std::to_string(c.seed));
  p.set_meta("chain_taps", std::to_string(c.taps));
  std::string rng;
  for (const std::uint64_t word : c.rng) {
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(word));
    rng += (rng.empty() ? "" : ",") + std::string(hex);
  }
  p.set_meta("chain_rng", rng);
  p.set_meta("chain_engine", engine_text(c.engine));
}

void erase_tap_chain(Packing& p) {
  std::erase_if(p.metadata, [](const auto& kv) {
    return std::find(std::begin(chain_keys), std::end(chain_keys), kv.first) != std::end(chain_keys);
  });
}

Tap_parameters continue_tap_chain(const Packing& p, Tap_parameters a, const Tap_given& given,
                                  const std::string& source, Parameter_style style) {
  auto name = [style](std::string_view field) { return parameter_name(field, style); };
  const std::optional<Tap_chain> chain = read_tap_chain(p, source);
  if (!chain)
    throw Error(source + ": carries no chain to continue (no chain_seed= in its header: it was not written by tap); " +
                (style == Parameter_style::flag ? "give --seed instead of --continue" : "give a seed"));
  auto refuse = [&](std::string_view field, const std::string& yours, const std::string& chains) {
    return Error(name(field) + " = " + yours + " differs from the chain's " + chains + " (" + source +
                 "); a continued chain keeps its settings, a new seed starts a new chain");
  };
  if (a.amplitude != chain->amplitude)
    throw refuse("amplitude", format_number(a.amplitude), format_double(chain->amplitude));
  if (given.mc_sweeps && a.mc_sweeps != chain->mc_sweeps)
    throw refuse("mc_sweeps", std::to_string(a.mc_sweeps), std::to_string(chain->mc_sweeps));
  if (given.delta && a.engine.delta != chain->engine.delta)
    throw refuse("delta", format_number(a.engine.delta), format_double(chain->engine.delta));
  if (given.index && a.engine.index != chain->engine.index) throw refuse("index", a.engine.index, chain->engine.index);
  if (given.numeric && a.engine.numeric != chain->engine.numeric)
    throw refuse("numeric", a.engine.numeric, chain->engine.numeric);
  if (given.eager && a.engine.eager != chain->engine.eager)
    throw refuse("eager", a.engine.eager ? "true" : "false", chain->engine.eager ? "true" : "false");
  a.mc_sweeps = chain->mc_sweeps;
  a.engine = chain->engine;
  a.seed = chain->seed;
  a.continues = chain;
  return a;
}

Tap_series_stats tap_series(Packing& p, const Tap_parameters& parameters, const Tap_options& options,
                            const std::string& source, const std::function<void(std::int64_t)>& between_taps,
                            const std::function<void(std::int64_t, const Tap_stats&)>& after_tap) {
  if (p.size() == 0) throw Error(source + ": has no disks");
  if (p.container.aperture > 0)
    throw Error(source + ": has aperture " + format_double(p.container.aperture) + "; tapping needs a closed base");
  validate_tap_options(options);  // once for the series: its taps use tap_validated
  Rng rng(parameters.seed, 0);
  if (parameters.continues) rng.set_state(parameters.continues->rng);
  Tap_series_stats stats;
  for (std::int64_t k = 0; k < parameters.taps; ++k) {
    if (between_taps) between_taps(k);
    const Tap_stats s = tap_validated(p, options, rng);
    stats.mc_trials += s.mc_trials;
    stats.mc_accepted += s.mc_accepted;
    if (after_tap) after_tap(k, s);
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
  Tap_chain chain;
  chain.seed = parameters.seed;
  chain.taps = (parameters.continues ? parameters.continues->taps : 0) + parameters.taps;
  chain.rng = rng.state();
  chain.amplitude = options.amplitude;
  chain.mc_sweeps = options.mc_sweeps;
  chain.engine = parameters.engine;
  chain.engine.delta = options.deposition.delta;
  write_tap_chain(p, chain);
  return stats;
}

Discharge_result discharge_deposit(Packing& p, double aperture, const Deposition_options& options,
                                   const std::string& source, Parameter_style style, double aperture_x) {
  try {
    validate_aperture(aperture, p.container.width);
  } catch (const Error& e) {
    throw Error((style == Parameter_style::flag ? "--" : "") + std::string(e.what()) + " of " + source);
  }
  if (!std::isnan(aperture_x)) {
    const std::string given = parameter_name("aperture_x", style) + " " + format_number(aperture_x);
    if (!std::isfinite(aperture_x)) throw Error(given + " must be a finite number");
    if (p.container.has_hopper() && aperture_x != p.container.center_x())
      throw Error(given + " moves the outlet off the centre " + format_double(p.container.center_x()) +
                  " of the hopper's flat bottom in " + source + " (a hopper's outlet is centred on its bottom)");
  }
  Container open = p.container;
  open.aperture = aperture;
  if (!std::isnan(aperture_x)) open.aperture_x = aperture_x;
  if (!open.is_box()) {
    const Container_names cn{"wall_angle", "hopper_outlet", parameter_name("aperture_x", style),
                             parameter_name("aperture", style), {}};
    if (const std::string problem = container_problem(open, cn); !problem.empty())
      throw Error(problem + " (" + source + ")");
  }
  if (!p.container.has_hopper()) p.container.aperture_x = open.aperture_x;  // a hopper's stays (its centre)
  Discharge_result result = discharge(p, aperture, options);
  record_discharge(p, result, options.seed);
  return result;
}

}  // namespace silo::study
