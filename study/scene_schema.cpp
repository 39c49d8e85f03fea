// The scene's keys, each declared once (study/scene_schema.h). The bounds are
// checked through core/validate.h and the engine's own checks, so that a scene
// key and the matching command-line flag reject alike.
#include "study/scene_schema.h"

#include <algorithm>

#include "core/container_checks.h"
#include "core/error.h"
#include "core/format.h"
#include "core/validate.h"

namespace silo::study {

namespace {

using V = Scene_value;
using Distribution = Size_distribution;

std::string one_line(std::string_view s) {
  std::string out(s);
  for (auto& c : out)
    if (c == '\n' || c == '\r') c = ' ';
  return out;
}

template <class T>
const T& as(const V& v) {
  return std::get<T>(v);
}
double number(const V& v) { return as<double>(v); }
std::int64_t integer(const V& v) { return as<std::int64_t>(v); }
template <class E>
E choice(const V& v) {
  return static_cast<E>(as<std::int64_t>(v));
}
template <class E>
V index_of(E e) {
  return static_cast<std::int64_t>(e);
}
// A number_or_numbers value as a list.
std::vector<double> numbers(const V& v) {
  if (const double* x = std::get_if<double>(&v)) return {*x};
  return as<std::vector<double>>(v);
}

// Every element once: the first repeat fails as "KEY[i] = VALUE is listed twice".
template <class T, class Text>
void require_distinct(const std::vector<T>& values, const Key_name& n, Text text) {
  for (std::size_t i = 0; i < values.size(); ++i)
    if (std::find(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(i), values[i]) !=
        values.begin() + static_cast<std::ptrdiff_t>(i))
      throw Error(n.at(i) + " = " + text(values[i]) + " is listed twice");
}

// The particles keys each distribution uses.
std::string unless(const Scene& s, std::initializer_list<Distribution> users) {
  if (std::find(users.begin(), users.end(), s.particles.distribution) != users.end()) return "";
  return std::string("distribution = \"") + to_string(s.particles.distribution) + "\"";
}
bool is(const Scene& s, std::initializer_list<Distribution> kinds) { return unless(s, kinds).empty(); }

// The engine's check of the filling, under the scene's key names.
void check_filling(const Scene& s, const Key_name& n) {
  require_disk_count(s.particles.count, n.full());
  Filling_names fn;
  fn.n = n.full();
  fn.width = n.other("container.width");
  fn.radius = n.other(s.particles.distribution == Distribution::gaussian ? "particles.mean" : "particles.radius");
  fn.radius2 = n.other("particles.radius2");
  fn.fraction2 = n.other("particles.fraction2");
  fn.radius_min = n.other("particles.radius_min");
  fn.radius_max = n.other("particles.radius_max");
  fn.sigma = n.other("particles.sigma");
  fn.fill_fraction = n.other("deposition.fill_fraction");
  validate_filling(filling_spec(s), fn);
}

// The container with each aperture open, under the scene's key names (container_problem):
// the hopper's bottom, the outlet within the base and the bottom, the obstacles.
void check_container(const Scene& s, const Key_name& n) {
  const auto& obstacles = s.container.obstacles;
  const auto item = [&](std::size_t k) { return n.key + "[" + std::to_string(k) + "]"; };
  for (std::size_t k = 0; k < obstacles.size(); ++k) {
    require_finite(obstacles[k].x, n.source + ": " + item(k) + ".x");
    require_finite(obstacles[k].y, n.source + ": " + item(k) + ".y");
    require_positive(obstacles[k].radius, n.source + ": " + item(k) + ".radius");
  }
  Container c = scene_container(s);
  if (c.is_box()) return;
  Container_names names{"container.wall_angle =", "container.hopper_outlet =", "container.aperture_x =",
                        "container.aperture =", {}};
  if (c.has_hopper() && !s.container.hopper_outlet) names.hopper_outlet = "container.hopper_outlet (default: the largest aperture) =";
  names.obstacle = [&](std::size_t k) {
    const Obstacle& o = obstacles[k];
    return item(k) + " = {x = " + format_double(o.x) + ", y = " + format_double(o.y) + ", radius = " +
           format_double(o.radius) + "}";
  };
  const auto apertures = s.container.apertures.empty() ? std::vector<double>{0.0} : s.container.apertures;
  for (std::size_t i = 0; i < apertures.size(); ++i) {
    c.aperture = apertures[i];
    if (s.container.apertures.size() > 1) names.aperture = "container.aperture[" + std::to_string(i) + "] =";
    if (const std::string problem = container_problem(c, names); !problem.empty()) n.fail(problem);
  }
}

Scene_analysis& an(Scene& s) { return *s.analysis; }
const Scene_analysis& an(const Scene& s) { return *s.analysis; }
Scene_structure& st(Scene& s) { return *s.structure; }
const Scene_structure& st(const Scene& s) { return *s.structure; }
double per_d(const Scene& s) { return an(s).unit == Scene_analysis::Unit::au ? Scene_analysis::au_per_d : 1.0; }

std::vector<Scene_key> make_keys() {
  using E = Ensemble_protocol;
  std::vector<Scene_key> k;
  // clang-format off
  // ---- [container]
  k.push_back({"container", "width", Key_type::number, "required", "> 0", "Width of the silo between the walls (d).", {},
    [](const Scene& s) -> V { return s.container.width; },
    [](Scene& s, const V& v) { s.container.width = number(v); },
    [](const Scene& s, const Key_name& n) { require_positive(s.container.width, n.full()); },
    nullptr, [](const Scene&) { return true; }});
  const auto aperture_get = [](const Scene& s) -> V { return s.container.apertures; };
  const auto aperture_set = [](Scene& s, const V& v) {
    const double* one = std::get_if<double>(&v);
    s.container.apertures = one && *one == 0 ? std::vector<double>{} : numbers(v);
  };
  k.push_back({"container", "aperture", Key_type::number_or_numbers, "0", "each > 0 and < width",
    "Aperture of the outlet (d), or a list: one discharge study per aperture; 0 = no discharge.", {},
    aperture_get, aperture_set,
    [](const Scene& s, const Key_name& n) {
      for (std::size_t i = 0; i < s.container.apertures.size(); ++i)
        require_aperture(s.container.apertures[i], s.container.width, n.at(i));
    }});
  k.back().none_text = "0.0";
  k.push_back({"container", "periodic", Key_type::boolean, "false", "",
    "Periodic in x instead of walls (docs/periodic.md).", {},
    [](const Scene& s) -> V { return s.container.periodic; },
    [](Scene& s, const V& v) { s.container.periodic = as<bool>(v); }});
  k.push_back({"container", "wall_angle", Key_type::number, "0", ">= 0, < 90",
    "Hopper: walls at this angle (degrees above the horizontal) from the ends of the flat bottom; 0 = the box.", {},
    [](const Scene& s) -> V { return s.container.wall_angle; },
    [](Scene& s, const V& v) { s.container.wall_angle = number(v); },
    [](const Scene& s, const Key_name& n) {
      const double a = s.container.wall_angle;
      if (!(a >= 0 && a < 90)) n.fail(n.key + " = " + format_number(a) + " must be in [0, 90) degrees");
      if (a > 0 && !s.container.hopper_outlet && s.container.apertures.empty())
        n.fail(n.key + " = " + format_number(a) + " needs container.hopper_outlet (or an aperture: its default)");
    }});
  k.back().written = [](const Scene& s) { return s.container.wall_angle != 0; };
  k.push_back({"container", "hopper_outlet", Key_type::number, "the largest aperture", "> 0, < width; >= each aperture",
    "Width of the hopper's flat bottom between the walls' feet, centred on the outlet (d).", {},
    [](const Scene& s) -> V { return s.container.hopper_outlet.value_or(0); },
    [](Scene& s, const V& v) { s.container.hopper_outlet = number(v); },
    [](const Scene& s, const Key_name& n) {
      if (s.container.hopper_outlet) require_positive(*s.container.hopper_outlet, n.full());
    }});
  k.back().written = [](const Scene& s) { return s.container.hopper_outlet.has_value(); };
  k.push_back({"container", "aperture_x", Key_type::number, "width / 2", "the outlet within the base",
    "Centre of the outlet (and of the hopper's bottom) (d).", {},
    [](const Scene& s) -> V { return s.container.aperture_x.value_or(0); },
    [](Scene& s, const V& v) { s.container.aperture_x = number(v); },
    [](const Scene& s, const Key_name& n) {
      if (s.container.aperture_x) require_finite(*s.container.aperture_x, n.full());
    }});
  k.back().written = [](const Scene& s) { return s.container.aperture_x.has_value(); };
  k.push_back({"container", "obstacles", Key_type::disks, "[]", "clear of the walls, the base and each other",
    "Fixed obstacle disks [{x = ..., y = ..., radius = ...}, ...] (d; obstacle-K is the K-th).", {},
    [](const Scene& s) -> V {
      std::vector<double> v;
      for (const Obstacle& o : s.container.obstacles) v.insert(v.end(), {o.x, o.y, o.radius});
      return v;
    },
    [](Scene& s, const V& v) {
      const auto& xyr = as<std::vector<double>>(v);
      s.container.obstacles.clear();
      for (std::size_t i = 0; i + 2 < xyr.size(); i += 3) s.container.obstacles.push_back({xyr[i], xyr[i + 1], xyr[i + 2]});
    },
    check_container});
  k.back().written = [](const Scene& s) { return !s.container.obstacles.empty(); };
  // ---- [discharge]: the aperture may also be given here
  k.push_back({"discharge", "aperture", Key_type::number_or_numbers, "0", "as container.aperture",
    "Another place for container.aperture (give one of the two).", {}, aperture_get, aperture_set});
  k.back().alias_of = "container.aperture";
  k.back().written = [](const Scene&) { return false; };
  using Mode = Scene_discharge::Mode;
  const auto sequence_only = [](const Scene& s) -> std::string {
    return s.discharge.mode == Mode::sequence ? "" : "discharge.mode = \"single\"";
  };
  k.push_back({"discharge", "mode", Key_type::choice, "\"single\"", "\"sequence\" needs an aperture",
    "\"single\": one discharge per deposit and aperture; \"sequence\": also a sequence of avalanches (docs/clogging.md).",
    {"single", "sequence"},
    [](const Scene& s) -> V { return index_of(s.discharge.mode); },
    [](Scene& s, const V& v) { s.discharge.mode = choice<Mode>(v); },
    [](const Scene& s, const Key_name& n) {
      if (s.discharge.mode == Mode::sequence && s.container.apertures.empty())
        n.fail(n.key + " = \"sequence\" needs an aperture (container.aperture), and the scene has none");
    }});
  k.back().written = [](const Scene& s) { return s.discharge.mode != Mode::single; };  // single: scene.toml as before
  k.push_back({"discharge", "unclog", Key_type::choice, "\"tap\"", "",
    "Unclogging of a sequence: a tap of the whole bed, or the shake of the disks near the outlet.", {"tap", "local"},
    [](const Scene& s) -> V { return index_of(s.discharge.unclog); },
    [](Scene& s, const V& v) { s.discharge.unclog = choice<Unclog_kind>(v); }, nullptr, sequence_only});
  k.push_back({"discharge", "unclog_amplitude", Key_type::number, "1.5", "> 1, <= 100",
    "Amplitude A of the unclogging shake (expansion by A for a tap, Monte Carlo steps up to A - 1).", {},
    [](const Scene& s) -> V { return s.discharge.unclog_amplitude; },
    [](Scene& s, const V& v) { s.discharge.unclog_amplitude = number(v); },
    [](const Scene& s, const Key_name& n) { require_amplitude(s.discharge.unclog_amplitude, n.full()); },
    sequence_only});
  k.push_back({"discharge", "unclog_radius", Key_type::number, "0 (aperture + 1)", ">= 0",
    "Radius (d) around the outlet's centre of the disks a local unclogging shakes; 0: aperture + 1.", {},
    [](const Scene& s) -> V { return s.discharge.unclog_radius; },
    [](Scene& s, const V& v) { s.discharge.unclog_radius = number(v); },
    [](const Scene& s, const Key_name& n) {
      require_non_negative(s.discharge.unclog_radius, n.full());
    },
    [](const Scene& s) -> std::string {
      if (s.discharge.mode != Mode::sequence) return "discharge.mode = \"single\"";
      return s.discharge.unclog == Unclog_kind::local ? "" : "discharge.unclog = \"tap\"";
    }});
  k.back().written = [](const Scene& s) { return s.discharge.unclog_radius != 0; };
  k.push_back({"discharge", "max_avalanches", Key_type::integer, "50", "1 ..= 10^9",
    "A sequence ends at its max_avalanches-th clog (or when the silo empties).", {},
    [](const Scene& s) -> V { return s.discharge.max_avalanches; },
    [](Scene& s, const V& v) { s.discharge.max_avalanches = integer(v); },
    [](const Scene& s, const Key_name& n) { require_count(s.discharge.max_avalanches, n.full()); }, sequence_only});

  // ---- [particles]
  k.push_back({"particles", "count", Key_type::integer, "required", "1 ..= 10^7; the largest disk fits the width",
    "Number of disks.", {},
    [](const Scene& s) -> V { return s.particles.count; },
    [](Scene& s, const V& v) { s.particles.count = integer(v); },
    check_filling, nullptr, [](const Scene&) { return true; }});
  k.push_back({"particles", "distribution", Key_type::choice, "\"mono\"", "",
    "Size distribution of the radii.", {"mono", "bidisperse", "uniform", "gaussian"},
    [](const Scene& s) -> V { return index_of(s.particles.distribution); },
    [](Scene& s, const V& v) { s.particles.distribution = choice<Distribution>(v); }});
  k.push_back({"particles", "radius", Key_type::number, "0.5", "> 0",
    "Radius of every disk (mono), of the first species (bidisperse).", {},
    [](const Scene& s) -> V { return s.particles.radius; },
    [](Scene& s, const V& v) { s.particles.radius = number(v); }, nullptr,
    [](const Scene& s) { return unless(s, {Distribution::mono, Distribution::bidisperse}); }});
  k.push_back({"particles", "radius2", Key_type::number, "required (bidisperse)", "> 0",
    "Radius of the second species (bidisperse).", {},
    [](const Scene& s) -> V { return s.particles.radius2; },
    [](Scene& s, const V& v) { s.particles.radius2 = number(v); }, nullptr,
    [](const Scene& s) { return unless(s, {Distribution::bidisperse}); },
    [](const Scene& s) { return is(s, {Distribution::bidisperse}); }});
  k.push_back({"particles", "fraction2", Key_type::number, "required (bidisperse)", "0 ..= 1",
    "Number fraction of the second species (bidisperse).", {},
    [](const Scene& s) -> V { return s.particles.fraction2; },
    [](Scene& s, const V& v) { s.particles.fraction2 = number(v); }, nullptr,
    [](const Scene& s) { return unless(s, {Distribution::bidisperse}); },
    [](const Scene& s) { return is(s, {Distribution::bidisperse}); }});
  k.push_back({"particles", "mean", Key_type::number, "required (gaussian)", "> 0",
    "Mean radius of the gaussian before truncation.", {},
    [](const Scene& s) -> V { return s.particles.mean; },
    [](Scene& s, const V& v) { s.particles.mean = number(v); }, nullptr,
    [](const Scene& s) { return unless(s, {Distribution::gaussian}); },
    [](const Scene& s) { return is(s, {Distribution::gaussian}); }});
  k.push_back({"particles", "sigma", Key_type::number, "required (gaussian)", "> 0",
    "Standard deviation of the gaussian before truncation.", {},
    [](const Scene& s) -> V { return s.particles.sigma; },
    [](Scene& s, const V& v) { s.particles.sigma = number(v); }, nullptr,
    [](const Scene& s) { return unless(s, {Distribution::gaussian}); },
    [](const Scene& s) { return is(s, {Distribution::gaussian}); }});
  k.push_back({"particles", "radius_min", Key_type::number, "required (uniform, gaussian)", "> 0",
    "Smallest radius: the support (uniform) or the truncation (gaussian).", {},
    [](const Scene& s) -> V { return s.particles.radius_min; },
    [](Scene& s, const V& v) { s.particles.radius_min = number(v); }, nullptr,
    [](const Scene& s) { return unless(s, {Distribution::uniform, Distribution::gaussian}); },
    [](const Scene& s) { return is(s, {Distribution::uniform, Distribution::gaussian}); }});
  k.push_back({"particles", "radius_max", Key_type::number, "required (uniform, gaussian)",
    ">= radius_min (uniform), > radius_min (gaussian)", "Largest radius, as radius_min.", {},
    [](const Scene& s) -> V { return s.particles.radius_max; },
    [](Scene& s, const V& v) { s.particles.radius_max = number(v); }, nullptr,
    [](const Scene& s) { return unless(s, {Distribution::uniform, Distribution::gaussian}); },
    [](const Scene& s) { return is(s, {Distribution::uniform, Distribution::gaussian}); }});

  // ---- [deposition]
  k.push_back({"deposition", "delta", Key_type::number, "0.0062", "> 0, <= 1",
    "Step of the pseudo-dynamics: fall length and roll arc (d).", {},
    [](const Scene& s) -> V { return s.deposition.delta; },
    [](Scene& s, const V& v) { s.deposition.delta = number(v); },
    [](const Scene& s, const Key_name& n) { require_delta(s.deposition.delta, n.full()); }});
  k.push_back({"deposition", "fill_fraction", Key_type::number, "0.3", "> 0, <= 0.5",
    "Packing fraction of the initial random filling.", {},
    [](const Scene& s) -> V { return s.deposition.fill_fraction; },
    [](Scene& s, const V& v) { s.deposition.fill_fraction = number(v); }});
  k.push_back({"deposition", "index", Key_type::choice, "\"grid\"", "", "Spatial index of the engine.",
    {"grid", "delaunay"},
    [](const Scene& s) -> V { return index_of(s.deposition.index); },
    [](Scene& s, const V& v) { s.deposition.index = choice<geo::Index_kind>(v); }});
  k.push_back({"deposition", "numeric", Key_type::choice, "\"filtered\"", "", "Arithmetic of the predicates.",
    {"filtered", "double", "extended"},
    [](const Scene& s) -> V { return index_of(s.deposition.numeric); },
    [](Scene& s, const V& v) { s.deposition.numeric = choice<geo::Numeric_mode>(v); }});

  // ---- [tapping]
  k.push_back({"tapping", "amplitudes", Key_type::numbers, "required", "at least one; each > 1, <= 100, once",
    "Tap amplitudes A: one ensemble per amplitude.", {},
    [](const Scene& s) -> V { return s.tapping.amplitudes; },
    [](Scene& s, const V& v) { s.tapping.amplitudes = as<std::vector<double>>(v); },
    [](const Scene& s, const Key_name& n) {
      const auto& a = s.tapping.amplitudes;
      if (a.empty()) n.fail(n.key + " must list at least one amplitude");
      for (std::size_t i = 0; i < a.size(); ++i) require_amplitude(a[i], n.at(i));
      require_distinct(a, n, [](double x) { return format_number(x); });
    },
    nullptr, [](const Scene&) { return true; }});
  k.push_back({"tapping", "mc_sweeps", Key_type::integer, "20", "0 ..= 10^9", "Monte Carlo sweeps per tap.", {},
    [](const Scene& s) -> V { return s.tapping.mc_sweeps; },
    [](Scene& s, const V& v) { s.tapping.mc_sweeps = integer(v); },
    [](const Scene& s, const Key_name& n) { require_non_negative_count(s.tapping.mc_sweeps, n.full()); }});
  k.push_back({"tapping", "equilibration_taps", Key_type::integer, "1000", "0 ..= 10^9; >= 20 with equilibration = \"auto\"",
    "Taps before production (with equilibration = \"auto\": their cap).", {},
    [](const Scene& s) -> V { return s.tapping.equilibration_taps; },
    [](Scene& s, const V& v) { s.tapping.equilibration_taps = integer(v); },
    [](const Scene& s, const Key_name& n) {
      const auto& t = s.tapping;
      require_non_negative_count(t.equilibration_taps, n.full());
      if (t.equilibration == E::Equilibration::automatic && t.equilibration_taps < min_auto_equilibration_taps)
        n.fail(n.key + " = " + std::to_string(t.equilibration_taps) + " must be >= " +
               std::to_string(min_auto_equilibration_taps) +
               " with tapping.equilibration = \"auto\" (it is the cap of the detection)");
    }});
  k.push_back({"tapping", "production_taps", Key_type::integer, "5000", "1 ..= 10^9, >= save_every",
    "Production taps (with a target_sem: their cap).", {},
    [](const Scene& s) -> V { return s.tapping.production_taps; },
    [](Scene& s, const V& v) { s.tapping.production_taps = integer(v); },
    [](const Scene& s, const Key_name& n) {
      require_stored_deposits(s.tapping.production_taps, s.tapping.save_every, n.full(), n.other("tapping.save_every"));
    }});
  k.push_back({"tapping", "save_every", Key_type::integer, "10", "1 ..= production_taps",
    "Every save_every-th production deposit is stored (the least spacing with store = \"decorrelated\").", {},
    [](const Scene& s) -> V { return s.tapping.save_every; },
    [](Scene& s, const V& v) { s.tapping.save_every = integer(v); }});
  k.push_back({"tapping", "replicas", Key_type::integer, "1", "1 ..= 100000",
    "Independent chains (own initial deposit) per amplitude.", {},
    [](const Scene& s) -> V { return s.tapping.replicas; },
    [](Scene& s, const V& v) { s.tapping.replicas = integer(v); },
    [](const Scene& s, const Key_name& n) { require_replicas(s.tapping.replicas, n.full()); }});
  k.push_back({"tapping", "equilibration", Key_type::choice, "\"fixed\"", "",
    "\"auto\": production starts once the chain is equilibrated (docs/statistics.md).", {"fixed", "auto"},
    [](const Scene& s) -> V { return index_of(s.tapping.equilibration); },
    [](Scene& s, const V& v) { s.tapping.equilibration = choice<E::Equilibration>(v); }});
  k.push_back({"tapping", "store", Key_type::choice, "\"every\"", "",
    "\"decorrelated\": stored deposits spaced by the measured correlation (docs/statistics.md).",
    {"every", "decorrelated"},
    [](const Scene& s) -> V { return index_of(s.tapping.store); },
    [](Scene& s, const V& v) { s.tapping.store = choice<E::Store>(v); }});
  k.push_back({"tapping", "target_sem", Key_type::number, "absent (no target)", "> 0",
    "Production stops once the corrected error of phi_bulk reaches it.", {},
    [](const Scene& s) -> V { return s.tapping.target_sem.value_or(0); },
    [](Scene& s, const V& v) { s.tapping.target_sem = number(v); },
    [](const Scene& s, const Key_name& n) {
      if (s.tapping.target_sem) require_positive(*s.tapping.target_sem, n.full());
    }});
  k.back().written = [](const Scene& s) { return s.tapping.target_sem.has_value(); };

  // ---- [analysis] (optional: density maps)
  k.push_back({"analysis", "unit", Key_type::choice, "\"d\"", "",
    "Unit of the lengths below and of the density CSVs: disk diameters or a.u. (1 d = 1.61 a.u.).", {"d", "au"},
    [](const Scene& s) -> V { return index_of(an(s).unit); },
    [](Scene& s, const V& v) { an(s).unit = choice<Scene_analysis::Unit>(v); }});
  k.push_back({"analysis", "rho", Key_type::number, "1 d", "> 0", "Ring thickness of the rings.", {},
    [](const Scene& s) -> V { return an(s).rho; },
    [](Scene& s, const V& v) { an(s).rho = number(v); },
    [](const Scene& s, const Key_name& n) { require_positive(an(s).rho, n.full()); }});
  k.back().absent = [](Scene& s) { an(s).rho = 1.0 * per_d(s); };
  k.push_back({"analysis", "dtheta", Key_type::number_or_numbers, "[1.0, 10.0]",
    "at least one; each > 0, dividing 180", "Sector openings (degrees) of the sector families.", {},
    [](const Scene& s) -> V { return an(s).dtheta; },
    [](Scene& s, const V& v) { an(s).dtheta = numbers(v); },
    [](const Scene& s, const Key_name& n) {
      const auto& d = an(s).dtheta;
      if (d.empty()) n.fail(n.key + " must list at least one angle");
      for (std::size_t i = 0; i < d.size(); ++i) analysis::require_sector_opening(d[i], n.at(i));
    }});
  k.push_back({"analysis", "cone_rho", Key_type::number, "2 a.u.", "> 0", "Ring thickness inside the cone.", {},
    [](const Scene& s) -> V { return an(s).cone_rho; },
    [](Scene& s, const V& v) { an(s).cone_rho = number(v); },
    [](const Scene& s, const Key_name& n) { require_positive(an(s).cone_rho, n.full()); }});
  k.back().absent = [](Scene& s) { an(s).cone_rho = 2.0 / Scene_analysis::au_per_d * per_d(s); };
  k.push_back({"analysis", "column_rho", Key_type::number, "2 a.u.", "> 0", "Rectangle height of the column.", {},
    [](const Scene& s) -> V { return an(s).column_rho; },
    [](Scene& s, const V& v) { an(s).column_rho = number(v); },
    [](const Scene& s, const Key_name& n) { require_positive(an(s).column_rho, n.full()); }});
  k.back().absent = [](Scene& s) { an(s).column_rho = 2.0 / Scene_analysis::au_per_d * per_d(s); };
  k.push_back({"analysis", "families", Key_type::strings, "all (no \"column\" without an aperture)",
    "at least one; each once; \"column\" needs an aperture",
    "Cell families: \"rings\", \"sectors\", \"cone-rings\", \"semicircle-sectors\", \"column\".", {},
    [](const Scene& s) -> V { return an(s).families; },
    [](Scene& s, const V& v) { an(s).families = as<std::vector<std::string>>(v); },
    [](const Scene& s, const Key_name& n) {
      const auto& f = an(s).families;
      if (f.empty()) n.fail(n.key + " must list at least one family");
      const auto* all_end = std::end(Scene_analysis::all_families);
      for (std::size_t i = 0; i < f.size(); ++i)
        if (std::find(std::begin(Scene_analysis::all_families), all_end, f[i]) == all_end)
          throw Error(n.at(i) + " = \"" + one_line(f[i]) +
                      "\" must be one of \"rings\", \"sectors\", \"cone-rings\", \"semicircle-sectors\", \"column\"");
      require_distinct(f, n, [](const std::string& x) { return "\"" + x + "\""; });
      for (std::size_t i = 0; i < f.size(); ++i)
        if (f[i] == "column" && s.container.apertures.empty())
          throw Error(n.at(i) + " = \"column\" needs an aperture (container.aperture), and the scene has none");
    }});
  k.back().absent = [](Scene& s) {
    if (s.container.apertures.empty()) an(s).families.pop_back();  // the column family is defined over the aperture
  };
  k.push_back({"analysis", "height", Key_type::number, "the lowest top of the stored deposits", "> 0",
    "Top of the sampling region.", {},
    [](const Scene& s) -> V { return an(s).height.value_or(0); },
    [](Scene& s, const V& v) { an(s).height = number(v); },
    [](const Scene& s, const Key_name& n) {
      if (an(s).height) require_positive(*an(s).height, n.full());
    }});
  k.back().written = [](const Scene& s) { return an(s).height.has_value(); };

  // ---- [structure] (optional: per-grain structure, docs/structure.md)
  k.push_back({"structure", "psi6", Key_type::choice, "\"cell-edges\"", "", "Neighbour weights of psi6.",
    {"cell-edges", "cell-neighbors", "contacts"},
    [](const Scene& s) -> V { return index_of(st(s).psi6); },
    [](Scene& s, const V& v) { st(s).psi6 = choice<analysis::Psi6_weighting>(v); }});
  k.push_back({"structure", "contact_tolerance", Key_type::number, "1e-9", ">= 0",
    "Largest surface gap that is a contact (d).", {},
    [](const Scene& s) -> V { return st(s).contact_tolerance; },
    [](Scene& s, const V& v) { st(s).contact_tolerance = number(v); },
    [](const Scene& s, const Key_name& n) { require_non_negative(st(s).contact_tolerance, n.full()); }});
  k.push_back({"structure", "wall_band", Key_type::number, "2", ">= 0", "Width of the near-wall regions (d).", {},
    [](const Scene& s) -> V { return st(s).wall_band; },
    [](Scene& s, const V& v) { st(s).wall_band = number(v); },
    [](const Scene& s, const Key_name& n) { require_non_negative(st(s).wall_band, n.full()); }});
  k.push_back({"structure", "bulk_margin", Key_type::number, "2", ">= 0", "Margin of the bulk window (d).", {},
    [](const Scene& s) -> V { return st(s).bulk_margin; },
    [](Scene& s, const V& v) { st(s).bulk_margin = number(v); },
    [](const Scene& s, const Key_name& n) { require_non_negative(st(s).bulk_margin, n.full()); }});
  k.push_back({"structure", "local_phi_bins", Key_type::integer, "100", "1 ..= 10000",
    "Bins of the local_phi distributions over [0, 1].", {},
    [](const Scene& s) -> V { return st(s).local_phi_bins; },
    [](Scene& s, const V& v) { st(s).local_phi_bins = integer(v); },
    [](const Scene& s, const Key_name& n) {
      require_count(st(s).local_phi_bins, n.full());
      if (st(s).local_phi_bins > Scene_structure::max_local_phi_bins)
        n.fail(n.key + " = " + std::to_string(st(s).local_phi_bins) +
               " must be <= " + std::to_string(Scene_structure::max_local_phi_bins));
    }});

  // ---- [run]
  k.push_back({"run", "seed", Key_type::integer, "1", "0 ..= 2^63 - 1", "Seed of every random stream.", {},
    [](const Scene& s) -> V { return s.run.seed; },
    [](Scene& s, const V& v) { s.run.seed = integer(v); },
    [](const Scene& s, const Key_name& n) { require_seed(s.run.seed, n.full()); }});
  k.push_back({"run", "threads", Key_type::integer, "0 (all cores)", "0 ..= 1024",
    "Threads (--threads overrides it; results do not depend on it).", {},
    [](const Scene& s) -> V { return s.run.threads; },
    [](Scene& s, const V& v) { s.run.threads = integer(v); },
    [](const Scene& s, const Key_name& n) { require_thread_count(s.run.threads, n.full()); }});
  k.push_back({"run", "name", Key_type::string, "the file's stem", "a file name (no '/', '\\', newline)",
    "Label of the run; the default output folder is out/<name>.", {},
    [](const Scene& s) -> V { return s.run.name; },
    [](Scene& s, const V& v) { s.run.name = as<std::string>(v); },
    [](const Scene& s, const Key_name& n) {
      const std::string& name = s.run.name;
      if (name.find_first_of("/\\\n\r") != std::string::npos || name == "." || name == "..")
        n.fail(n.key + " = \"" + one_line(name) + "\" must be usable as a file name (no '/', '\\', newline)");
    }});
  k.back().written = [](const Scene& s) { return !s.run.name.empty(); };

  // ---- [figures]
  k.push_back({"figures", "enabled", Key_type::boolean, "true", "", "Draw the figures (docs/figures.md).", {},
    [](const Scene& s) -> V { return s.figures.enabled; },
    [](Scene& s, const V& v) { s.figures.enabled = as<bool>(v); }});
  // clang-format on
  return k;
}

}  // namespace

void Key_name::fail(const std::string& what) const { throw Error(source + ": " + what); }

const char* to_string(Key_type type) {
  switch (type) {
    case Key_type::boolean: return "boolean";
    case Key_type::integer: return "integer";
    case Key_type::number: return "number";
    case Key_type::string: return "string";
    case Key_type::choice: return "string";
    case Key_type::numbers: return "array of numbers";
    case Key_type::number_or_numbers: return "number or array";
    case Key_type::strings: return "array of strings";
    case Key_type::disks: return "array of {x, y, radius}";
  }
  return "?";
}

const std::vector<Scene_section>& scene_sections() {
  static const std::vector<Scene_section> sections = {
      {"container", true},
      {"discharge", false},
      {"particles", true},
      {"deposition", false},
      {"tapping", true},
      {"analysis", false, [](const Scene& s) { return s.analysis.has_value(); },
       [](Scene& s) { s.analysis.emplace(); }},
      {"structure", false, [](const Scene& s) { return s.structure.has_value(); },
       [](Scene& s) { s.structure.emplace(); }},
      {"run", false},
      {"figures", false},
  };
  return sections;
}

const std::vector<Scene_key>& scene_keys() {
  static const std::vector<Scene_key> keys = make_keys();
  return keys;
}

const Scene_key* find_scene_key(std::string_view section, std::string_view name) {
  for (const Scene_key& k : scene_keys())
    if (k.section == section && k.name == name) return &k;
  return nullptr;
}

std::string scene_keys_markdown() {
  std::string md = "| Key | Type | Default | Bounds | Meaning |\n|---|---|---|---|---|\n";
  auto cell = [](std::string_view text) {
    std::string out;
    for (const char c : text) out += c == '|' ? std::string("\\|") : std::string(1, c);
    return out;
  };
  for (const Scene_key& k : scene_keys()) {
    std::string type = to_string(k.type);
    if (k.type == Key_type::choice) {
      type.clear();
      for (const auto c : k.choices) type += (type.empty() ? "" : ", ") + ("\"" + std::string(c) + "\"");
    }
    md += "| `" + k.dotted() + "` | " + cell(type) + " | " + cell(k.default_text) + " | " +
          (k.bounds.empty() ? std::string("&ndash;") : cell(k.bounds)) + " | " + cell(k.help) + " |\n";
  }
  return md;
}

}  // namespace silo::study
