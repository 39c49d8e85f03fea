// Scene loader and writer on toml++. All range checks go through core/validate.h
// so that a scene key and the matching command-line flag reject alike.
#include "study/scene_io.h"

#include <toml++/toml.h>

#include <algorithm>
#include <cstdio>
#include <initializer_list>
#include <optional>

#include "core/error.h"
#include "core/format.h"
#include "core/io/atomic_file.h"
#include "core/validate.h"
#include "study/ensemble.h"

namespace silo::study {

namespace {

const char* type_name(toml::node_type t) {
  switch (t) {
    case toml::node_type::none: return "nothing";
    case toml::node_type::table: return "table";
    case toml::node_type::array: return "array";
    case toml::node_type::string: return "string";
    case toml::node_type::integer: return "integer";
    case toml::node_type::floating_point: return "floating-point";
    case toml::node_type::boolean: return "boolean";
    case toml::node_type::date: return "date";
    case toml::node_type::time: return "time";
    case toml::node_type::date_time: return "date-time";
  }
  return "unknown";
}

std::string one_line(std::string_view s) {
  std::string out(s);
  for (auto& c : out)
    if (c == '\n' || c == '\r') c = ' ';
  return out;
}

// Reads typed values out of one parsed document, naming the file and the
// dotted key in every message.
class Scene_reader {
 public:
  explicit Scene_reader(const std::string& source) : source_(source) {}

  [[noreturn]] void fail(const std::string& what) const { throw Error(source_ + ": " + what); }

  // "FILE: section.key", the name passed to the validate.h helpers.
  std::string name(std::string_view key) const { return source_ + ": " + std::string(key); }

  // Every key of `table` (named `prefix`) is one of `allowed`.
  void require_known_keys(const toml::table& table, std::string_view prefix,
                          std::initializer_list<std::string_view> allowed) const {
    for (const auto& [key, node] : table) {
      const std::string_view k = key.str();
      if (std::find(allowed.begin(), allowed.end(), k) == allowed.end())
        fail("unknown key '" + qualified(prefix, k) + "'");
    }
  }

  // The sub-table `key` of the root, or nullptr when absent.
  const toml::table* section(const toml::table& root, std::string_view key, bool required) const {
    const toml::node* node = root.get(key);
    if (!node) {
      if (required) fail("missing section [" + std::string(key) + "]");
      return nullptr;
    }
    if (!node->is_table()) type_error(key, "a table", *node);
    return node->as_table();
  }

  const toml::node* find(const toml::table* t, std::string_view key) const { return t ? t->get(key) : nullptr; }

  const toml::node& required(const toml::table* t, std::string_view prefix, std::string_view key) const {
    const toml::node* n = find(t, key);
    if (!n) fail("missing key '" + qualified(prefix, key) + "'");
    return *n;
  }

  double number(const toml::node& n, const std::string& key) const {
    if (const auto* f = n.as_floating_point()) return f->get();
    if (const auto* i = n.as_integer()) return static_cast<double>(i->get());
    type_error(key, "a number", n);
  }
  std::int64_t integer(const toml::node& n, const std::string& key) const {
    if (const auto* i = n.as_integer()) return i->get();
    type_error(key, "an integer", n);
  }
  bool boolean(const toml::node& n, const std::string& key) const {
    if (const auto* b = n.as_boolean()) return b->get();
    type_error(key, "a boolean", n);
  }
  std::string string(const toml::node& n, const std::string& key) const {
    if (const auto* s = n.as_string()) return s->get();
    type_error(key, "a string", n);
  }
  // A number or an array of numbers; a single number becomes a one-element list.
  std::vector<double> numbers(const toml::node& n, const std::string& key, bool scalar_allowed) const {
    std::vector<double> out;
    if (const auto* a = n.as_array()) {
      for (std::size_t i = 0; i < a->size(); ++i) out.push_back(number((*a)[i], key + "[" + std::to_string(i) + "]"));
      return out;
    }
    if (!scalar_allowed) type_error(key, "an array of numbers", n);
    if (!n.is_number()) type_error(key, "a number or an array of numbers", n);
    out.push_back(number(n, key));
    return out;
  }
  std::vector<std::string> strings(const toml::node& n, const std::string& key) const {
    const auto* a = n.as_array();
    if (!a) type_error(key, "an array of strings", n);
    std::vector<std::string> out;
    for (std::size_t i = 0; i < a->size(); ++i) out.push_back(string((*a)[i], key + "[" + std::to_string(i) + "]"));
    return out;
  }

  // Optional typed values: `fallback` when the key is absent.
  double number_or(const toml::table* t, std::string_view prefix, std::string_view key, double fallback) const {
    const toml::node* n = find(t, key);
    return n ? number(*n, qualified(prefix, key)) : fallback;
  }
  std::int64_t integer_or(const toml::table* t, std::string_view prefix, std::string_view key,
                          std::int64_t fallback) const {
    const toml::node* n = find(t, key);
    return n ? integer(*n, qualified(prefix, key)) : fallback;
  }
  bool boolean_or(const toml::table* t, std::string_view prefix, std::string_view key, bool fallback) const {
    const toml::node* n = find(t, key);
    return n ? boolean(*n, qualified(prefix, key)) : fallback;
  }

  // One of `choices` (TOML spelling), returned as its position in the list.
  std::size_t choice(const toml::table* t, std::string_view prefix, std::string_view key,
                     std::initializer_list<std::string_view> choices, std::size_t fallback) const {
    const toml::node* n = find(t, key);
    if (!n) return fallback;
    const std::string value = string(*n, qualified(prefix, key));
    std::size_t i = 0;
    for (auto c : choices) {
      if (value == c) return i;
      ++i;
    }
    std::string list;
    for (auto c : choices) list += (list.empty() ? "\"" : ", \"") + std::string(c) + "\"";
    fail(qualified(prefix, key) + " = \"" + one_line(value) + "\" must be one of " + list);
  }

  static std::string qualified(std::string_view prefix, std::string_view key) {
    return prefix.empty() ? std::string(key) : std::string(prefix) + "." + std::string(key);
  }

 private:
  [[noreturn]] void type_error(std::string_view key, const char* wanted, const toml::node& n) const {
    fail("key '" + std::string(key) + "' must be " + wanted + " (got " + type_name(n.type()) + ")");
  }

  const std::string& source_;
};

// Where a scene came from, for the key names of validate_scene's messages.
struct Scene_keys {
  std::string aperture = "container.aperture";  // a trailing '!' marks a single number (no [i])
};

void validate(const Scene& s, const std::string& source, const Scene_keys& keys) {
  auto name = [&](std::string_view key) { return source + ": " + std::string(key); };
  auto indexed = [](std::string_view key, std::size_t i) { return std::string(key) + "[" + std::to_string(i) + "]"; };
  auto fail = [&](const std::string& what) { throw Error(source + ": " + what); };

  require_positive(s.container.width, name("container.width"));
  const bool single_aperture = keys.aperture.ends_with('!');
  const std::string aperture_key = single_aperture ? keys.aperture.substr(0, keys.aperture.size() - 1) : keys.aperture;
  for (std::size_t i = 0; i < s.container.apertures.size(); ++i)
    require_aperture(s.container.apertures[i], s.container.width,
                     name(single_aperture ? aperture_key : indexed(aperture_key, i)));

  // Particles: the engine's own check of the filling, under the scene's key names.
  const bool gaussian = s.particles.distribution == Scene_particles::Distribution::gaussian;
  Filling_names fn;
  fn.n = name("particles.count");
  fn.width = name("container.width");
  fn.radius = name(gaussian ? "particles.mean" : "particles.radius");
  fn.radius2 = name("particles.radius2");
  fn.fraction2 = name("particles.fraction2");
  fn.radius_min = name("particles.radius_min");
  fn.radius_max = name("particles.radius_max");
  fn.sigma = name("particles.sigma");
  fn.fill_fraction = name("deposition.fill_fraction");
  require_disk_count(s.particles.count, fn.n);
  validate_filling(filling_spec(s), fn);
  require_delta(s.deposition.delta, name("deposition.delta"));

  const auto& tap = s.tapping;
  for (std::size_t i = 0; i < tap.amplitudes.size(); ++i) {
    require_amplitude(tap.amplitudes[i], name(indexed("tapping.amplitudes", i)));
    if (std::find(tap.amplitudes.begin(), tap.amplitudes.begin() + static_cast<std::ptrdiff_t>(i), tap.amplitudes[i]) !=
        tap.amplitudes.begin() + static_cast<std::ptrdiff_t>(i))
      fail(indexed("tapping.amplitudes", i) + " = " + format_number(tap.amplitudes[i]) + " is listed twice");
  }
  require_non_negative_count(tap.mc_sweeps, name("tapping.mc_sweeps"));
  require_non_negative_count(tap.equilibration_taps, name("tapping.equilibration_taps"));
  require_stored_deposits(tap.production_taps, tap.save_every, name("tapping.production_taps"),
                          name("tapping.save_every"));
  require_replicas(tap.replicas, name("tapping.replicas"));
  require_non_negative(tap.target_sem, name("tapping.target_sem"));  // 0 = no target
  if (tap.auto_equilibration && tap.equilibration_taps < min_auto_equilibration_taps)
    fail("tapping.equilibration_taps = " + std::to_string(tap.equilibration_taps) +
         " must be >= " + std::to_string(min_auto_equilibration_taps) +
         " with tapping.equilibration = \"auto\" (it is the cap of the detection)");

  if (s.analysis) {
    const Scene_analysis& a = *s.analysis;
    require_positive(a.rho, name("analysis.rho"));
    require_positive(a.cone_rho, name("analysis.cone_rho"));
    require_positive(a.column_rho, name("analysis.column_rho"));
    for (std::size_t i = 0; i < a.dtheta.size(); ++i)
      analysis::require_sector_opening(a.dtheta[i], name(indexed("analysis.dtheta", i)));
    for (std::size_t i = 0; i < a.families.size(); ++i) {
      const std::string key = indexed("analysis.families", i);
      const auto& f = a.families[i];
      const auto* all_end = std::end(Scene_analysis::all_families);
      if (std::find(std::begin(Scene_analysis::all_families), all_end, f) == all_end)
        fail(key + " = \"" + one_line(f) +
             "\" must be one of \"rings\", \"sectors\", \"cone-rings\", \"semicircle-sectors\", \"column\"");
      if (std::find(a.families.begin(), a.families.begin() + static_cast<std::ptrdiff_t>(i), f) !=
          a.families.begin() + static_cast<std::ptrdiff_t>(i))
        fail(key + " = \"" + f + "\" is listed twice");
      if (f == "column" && s.container.apertures.empty())
        fail(key + " = \"column\" needs an aperture (container.aperture), and the scene has none");
    }
    if (a.height) require_positive(*a.height, name("analysis.height"));
  }

  if (s.structure) {  // the same checks as the flags of `silo structure`
    const Scene_structure& st = *s.structure;
    require_non_negative(st.contact_tolerance, name("structure.contact_tolerance"));
    require_non_negative(st.wall_band, name("structure.wall_band"));
    require_non_negative(st.bulk_margin, name("structure.bulk_margin"));
    require_count(st.local_phi_bins, name("structure.local_phi_bins"));
    if (st.local_phi_bins > Scene_structure::max_local_phi_bins)
      fail("structure.local_phi_bins = " + std::to_string(st.local_phi_bins) +
           " must be <= " + std::to_string(Scene_structure::max_local_phi_bins));
  }

  require_seed(static_cast<std::int64_t>(std::min<std::uint64_t>(s.run.seed, max_seed)), name("run.seed"));
  if (s.run.seed > static_cast<std::uint64_t>(max_seed))
    fail("run.seed = " + std::to_string(s.run.seed) + " must be <= " + std::to_string(max_seed));
  require_thread_count(s.run.threads, name("run.threads"));
  if (s.run.name.find_first_of("/\\\n\r") != std::string::npos || s.run.name == "." || s.run.name == "..")
    fail("run.name = \"" + one_line(s.run.name) + "\" must be usable as a file name (no '/', '\\', newline)");
}

bool is_key_start(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-' ||
         c == '"' || c == '\'';
}

// toml++ 3.3 enters parse_key() on a table header such as "[&" or "[[[" without
// checking its precondition (an assertion in debug builds, undefined behaviour
// under clang with NDEBUG: marzer/tomlplusplus issue #294, fixed by PR #301).
// Found by fuzz/fuzz_scene_loader.cpp. Reject such headers before toml++ sees
// them: a line that starts (after indentation) with '[' or '[[' and whitespace
// must go on with a key or ']'. Inside a multi-line string or array this can
// also fire, but no valid scene has such a string or a nested array there.
void reject_malformed_table_headers(std::string_view text, const std::string& source) {
  if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);  // UTF-8 byte order mark
  std::size_t line = 1;
  for (std::size_t pos = 0; pos < text.size(); ++line) {
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    std::size_t i = pos;
    auto skip_blanks = [&] {
      while (i < end && (text[i] == ' ' || text[i] == '\t')) ++i;
    };
    skip_blanks();
    if (i < end && text[i] == '[') {
      ++i;
      if (i < end && text[i] == '[') ++i;
      skip_blanks();
      if (i == end)
        throw Error(source + ":" + std::to_string(line) + ": table header must start with a key, got the line end");
      if (text[i] != ']' && !is_key_start(text[i]))
        throw Error(source + ":" + std::to_string(line) + ": table header must start with a key, got '" +
                    one_line(text.substr(i, 1)) + "'");
    }
    pos = end + 1;
  }
}

// toml++ 3.3 reaches TOML_UNREACHABLE (undefined behaviour in every build) when
// it tests a code point in U+00A1..U+0499 or U+FBC6..U+FEFE for being whitespace
// (is_non_ascii_horizontal_whitespace has no case for those blocks). Found by
// fuzz/fuzz_scene_loader.cpp. TOML allows non-ASCII text only inside strings and
// comments, so reject it anywhere else before toml++ sees it.
void reject_non_ascii_outside_strings(std::string_view text, const std::string& source) {
  if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);
  std::size_t line = 1;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
    } else if (c == '#') {
      while (i + 1 < text.size() && text[i + 1] != '\n') ++i;
    } else if (c == '"' || c == '\'') {
      const std::string close(text.substr(i, 3) == std::string(3, c) ? 3 : 1, c);
      for (i += close.size(); i < text.size(); ++i) {
        if (text[i] == '\n') {
          ++line;
          if (close.size() == 1) break;  // unterminated: toml++ reports it
        } else if (c == '"' && text[i] == '\\') {
          if (i + 1 < text.size() && text[i + 1] == '\n') ++line;
          ++i;
        } else if (text.substr(i, close.size()) == close) {
          i += close.size() - 1;
          break;
        }
      }
    } else if (static_cast<unsigned char>(c) >= 0x80) {
      throw Error(source + ":" + std::to_string(line) + ": non-ASCII character outside a string or comment");
    }
  }
}

toml::table parse_toml(std::string_view text, const std::string& source) {
  reject_non_ascii_outside_strings(text, source);
  reject_malformed_table_headers(text, source);
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw Error(source + ":" + std::to_string(e.source().begin.line) + ": " + one_line(e.description()));
  }
}

void read_container(const Scene_reader& in, const toml::table& root, Scene& s, Scene_keys& keys) {
  const toml::table* t = in.section(root, "container", true);
  in.require_known_keys(*t, "container", {"width", "aperture", "periodic"});
  s.container.width = in.number(in.required(t, "container", "width"), "container.width");
  s.container.periodic = in.boolean_or(t, "container", "periodic", false);

  // The apertures come from [container] aperture or [discharge] aperture; a
  // single 0 (or an empty list) means no discharge.
  const toml::table* d = in.section(root, "discharge", false);
  if (d) in.require_known_keys(*d, "discharge", {"aperture"});
  const toml::node* from_container = in.find(t, "aperture");
  const toml::node* from_discharge = in.find(d, "aperture");
  if (from_container && from_discharge)
    in.fail("give the aperture as container.aperture or as discharge.aperture, not both");
  const std::string key = from_container ? "container.aperture" : "discharge.aperture";
  const toml::node* node = from_container ? from_container : from_discharge;
  if (!node) return;
  const bool is_list = node->is_array();
  auto apertures = in.numbers(*node, key, true);
  if (!is_list && apertures.size() == 1 && apertures[0] == 0.0) return;
  s.container.apertures = std::move(apertures);
  keys.aperture = is_list ? key : key + "!";
}

void read_particles(const Scene_reader& in, const toml::table& root, Scene& s) {
  using Distribution = Scene_particles::Distribution;
  const toml::table* t = in.section(root, "particles", true);
  in.require_known_keys(
      *t, "particles",
      {"count", "distribution", "radius", "radius2", "fraction2", "radius_min", "radius_max", "mean", "sigma"});
  auto& p = s.particles;
  p.count = in.integer(in.required(t, "particles", "count"), "particles.count");
  p.distribution = static_cast<Distribution>(
      in.choice(t, "particles", "distribution", {"mono", "bidisperse", "uniform", "gaussian"}, 0));

  // Keys that belong to another distribution are an error, not silently ignored.
  auto uses = [&](std::initializer_list<std::string_view> keys) {
    for (std::string_view k : {"radius", "radius2", "fraction2", "radius_min", "radius_max", "mean", "sigma"})
      if (in.find(t, k) && std::find(keys.begin(), keys.end(), k) == keys.end())
        in.fail("key 'particles." + std::string(k) + "' is not used by distribution = \"" + to_string(p.distribution) +
                "\"");
  };
  auto number = [&](std::string_view key) {
    return in.number(in.required(t, "particles", key), "particles." + std::string(key));
  };
  switch (p.distribution) {
    case Distribution::mono:
      uses({"radius"});
      p.radius = in.number_or(t, "particles", "radius", 0.5);
      break;
    case Distribution::bidisperse:
      uses({"radius", "radius2", "fraction2"});
      p.radius = in.number_or(t, "particles", "radius", 0.5);
      p.radius2 = number("radius2");
      p.fraction2 = number("fraction2");
      break;
    case Distribution::uniform:
      uses({"radius_min", "radius_max"});
      p.radius_min = number("radius_min");
      p.radius_max = number("radius_max");
      break;
    case Distribution::gaussian:
      uses({"mean", "sigma", "radius_min", "radius_max"});
      p.mean = number("mean");
      p.sigma = number("sigma");
      p.radius_min = number("radius_min");
      p.radius_max = number("radius_max");
      break;
  }
}

void read_deposition(const Scene_reader& in, const toml::table& root, Scene& s) {
  using Index = Scene_deposition::Index;
  using Numeric = Scene_deposition::Numeric;
  const toml::table* t = in.section(root, "deposition", false);
  if (t) in.require_known_keys(*t, "deposition", {"delta", "fill_fraction", "index", "numeric"});
  auto& dep = s.deposition;
  dep.delta = in.number_or(t, "deposition", "delta", dep.delta);
  dep.fill_fraction = in.number_or(t, "deposition", "fill_fraction", dep.fill_fraction);
  dep.index = static_cast<Index>(in.choice(t, "deposition", "index", {"grid", "delaunay"}, 0));
  dep.numeric = static_cast<Numeric>(in.choice(t, "deposition", "numeric", {"filtered", "double", "extended"}, 0));
}

void read_tapping(const Scene_reader& in, const toml::table& root, Scene& s) {
  const toml::table* t = in.section(root, "tapping", true);
  in.require_known_keys(*t, "tapping",
                        {"amplitudes", "mc_sweeps", "equilibration_taps", "production_taps", "save_every", "replicas",
                         "equilibration", "store", "target_sem"});
  auto& tap = s.tapping;
  tap.amplitudes = in.numbers(in.required(t, "tapping", "amplitudes"), "tapping.amplitudes", false);
  if (tap.amplitudes.empty()) in.fail("tapping.amplitudes must list at least one amplitude");
  tap.mc_sweeps = in.integer_or(t, "tapping", "mc_sweeps", tap.mc_sweeps);
  tap.equilibration_taps = in.integer_or(t, "tapping", "equilibration_taps", tap.equilibration_taps);
  tap.production_taps = in.integer_or(t, "tapping", "production_taps", tap.production_taps);
  tap.save_every = in.integer_or(t, "tapping", "save_every", tap.save_every);
  tap.replicas = in.integer_or(t, "tapping", "replicas", tap.replicas);
  tap.auto_equilibration = in.choice(t, "tapping", "equilibration", {"fixed", "auto"}, 0) == 1;
  tap.decorrelated_store = in.choice(t, "tapping", "store", {"every", "decorrelated"}, 0) == 1;
  tap.target_sem = in.number_or(t, "tapping", "target_sem", tap.target_sem);
  // 0 means "no target" in the scene; written in the file it is a mistake (validate
  // checks the rest).
  if (in.find(t, "target_sem") && tap.target_sem == 0)
    in.fail("tapping.target_sem = 0 must be > 0 (leave the key out for no target)");
}

void read_analysis(const Scene_reader& in, const toml::table& root, Scene& s) {
  using Unit = Scene_analysis::Unit;
  const toml::table* t = in.section(root, "analysis", false);
  if (!t) return;
  in.require_known_keys(*t, "analysis", {"unit", "rho", "dtheta", "cone_rho", "column_rho", "families", "height"});
  Scene_analysis a;
  a.unit = static_cast<Unit>(in.choice(t, "analysis", "unit", {"d", "au"}, 0));
  // Defaults are physical lengths (rho = 1 d, cone/column rho = 2 a.u.), expressed in the chosen unit.
  const double per_d = a.unit == Unit::au ? Scene_analysis::au_per_d : 1.0;
  auto length = [&](std::string_view key, double default_in_d) {
    return in.number_or(t, "analysis", key, default_in_d * per_d);
  };
  a.rho = length("rho", 1.0);
  a.cone_rho = length("cone_rho", 2.0 / Scene_analysis::au_per_d);
  a.column_rho = length("column_rho", 2.0 / Scene_analysis::au_per_d);
  if (const toml::node* n = in.find(t, "dtheta")) {
    a.dtheta = in.numbers(*n, "analysis.dtheta", true);
    if (a.dtheta.empty()) in.fail("analysis.dtheta must list at least one angle");
  }
  if (const toml::node* n = in.find(t, "families")) {
    a.families = in.strings(*n, "analysis.families");
    if (a.families.empty()) in.fail("analysis.families must list at least one family");
  } else if (s.container.apertures.empty()) {
    a.families.pop_back();  // the column family is defined over the aperture
  }
  if (const toml::node* n = in.find(t, "height")) a.height = in.number(*n, "analysis.height");
  s.analysis = std::move(a);
}

void read_structure(const Scene_reader& in, const toml::table& root, Scene& s) {
  using Psi6 = Scene_structure::Psi6;
  const toml::table* t = in.section(root, "structure", false);
  if (!t) return;
  in.require_known_keys(*t, "structure", {"psi6", "contact_tolerance", "wall_band", "bulk_margin", "local_phi_bins"});
  Scene_structure st;
  st.psi6 = static_cast<Psi6>(in.choice(t, "structure", "psi6", {"cell-edges", "cell-neighbors", "contacts"}, 0));
  st.contact_tolerance = in.number_or(t, "structure", "contact_tolerance", st.contact_tolerance);
  st.wall_band = in.number_or(t, "structure", "wall_band", st.wall_band);
  st.bulk_margin = in.number_or(t, "structure", "bulk_margin", st.bulk_margin);
  st.local_phi_bins = in.integer_or(t, "structure", "local_phi_bins", st.local_phi_bins);
  s.structure = st;
}

void read_run(const Scene_reader& in, const toml::table& root, Scene& s) {
  const toml::table* t = in.section(root, "run", false);
  if (t) in.require_known_keys(*t, "run", {"seed", "threads", "name"});
  s.run.seed = static_cast<std::uint64_t>(require_seed(in.integer_or(t, "run", "seed", 1), in.name("run.seed")));
  s.run.threads = in.integer_or(t, "run", "threads", 0);
  if (const toml::node* n = in.find(t, "name")) {
    s.run.name = in.string(*n, "run.name");
  }
}

void read_figures(const Scene_reader& in, const toml::table& root, Scene& s) {
  const toml::table* t = in.section(root, "figures", false);
  if (t) in.require_known_keys(*t, "figures", {"enabled"});
  s.figures.enabled = in.boolean_or(t, "figures", "enabled", true);
}

// TOML text of a double: shortest round-trip digits, always recognisable as a float.
std::string toml_number(double v) {
  std::string s = format_double(v);
  if (s.find_first_of(".eEni") == std::string::npos) s += ".0";
  return s;
}

std::string toml_list(const std::vector<double>& values) {
  std::string s = "[";
  for (std::size_t i = 0; i < values.size(); ++i) s += (i ? ", " : "") + toml_number(values[i]);
  return s + "]";
}

std::string toml_string(std::string_view value) {
  std::string s = "\"";
  for (const char c : value) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      s += '\\';
      s += c;
    } else if (u < 0x20 || u == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", u);
      s += buf;
    } else {
      s += c;
    }
  }
  return s + "\"";
}

}  // namespace

Scene parse_scene(std::string_view text, const std::string& source) {
  const toml::table root = parse_toml(text, source);
  const Scene_reader in(source);
  in.require_known_keys(
      root, "",
      {"container", "particles", "deposition", "tapping", "discharge", "analysis", "structure", "run", "figures"});
  Scene s;
  Scene_keys keys;
  read_container(in, root, s, keys);
  read_particles(in, root, s);
  read_deposition(in, root, s);
  read_tapping(in, root, s);
  read_analysis(in, root, s);
  read_structure(in, root, s);
  read_run(in, root, s);
  read_figures(in, root, s);
  validate(s, source, keys);
  return s;
}

void validate_scene(const Scene& scene, const std::string& source) { validate(scene, source, Scene_keys{}); }

Scene load_scene(const std::filesystem::path& path) {
  Scene s = parse_scene(io::read_file(path), path.string());
  if (s.run.name.empty()) s.run.name = path.stem().string();
  return s;
}

std::string scene_to_toml(const Scene& s) {
  using Distribution = Scene_particles::Distribution;
  std::string out = "# Effective scene (every key written out); `silo run` reads it back unchanged.\n";
  auto line = [&](std::string_view key, const std::string& value) { out += std::string(key) + " = " + value + "\n"; };
  out += "\n[container]\n";
  line("width", toml_number(s.container.width));
  line("aperture", s.container.apertures.empty() ? "0.0" : toml_list(s.container.apertures));
  line("periodic", s.container.periodic ? "true" : "false");

  const auto& p = s.particles;
  out += "\n[particles]\n";
  line("count", std::to_string(p.count));
  line("distribution", toml_string(to_string(p.distribution)));
  switch (p.distribution) {
    case Distribution::mono: line("radius", toml_number(p.radius)); break;
    case Distribution::bidisperse:
      line("radius", toml_number(p.radius));
      line("radius2", toml_number(p.radius2));
      line("fraction2", toml_number(p.fraction2));
      break;
    case Distribution::uniform:
      line("radius_min", toml_number(p.radius_min));
      line("radius_max", toml_number(p.radius_max));
      break;
    case Distribution::gaussian:
      line("mean", toml_number(p.mean));
      line("sigma", toml_number(p.sigma));
      line("radius_min", toml_number(p.radius_min));
      line("radius_max", toml_number(p.radius_max));
      break;
  }

  out += "\n[deposition]\n";
  line("delta", toml_number(s.deposition.delta));
  line("fill_fraction", toml_number(s.deposition.fill_fraction));
  line("index", toml_string(to_string(s.deposition.index)));
  line("numeric", toml_string(to_string(s.deposition.numeric)));

  const auto& t = s.tapping;
  out += "\n[tapping]\n";
  line("amplitudes", toml_list(t.amplitudes));
  line("mc_sweeps", std::to_string(t.mc_sweeps));
  line("equilibration_taps", std::to_string(t.equilibration_taps));
  line("production_taps", std::to_string(t.production_taps));
  line("save_every", std::to_string(t.save_every));
  line("replicas", std::to_string(t.replicas));
  line("equilibration", toml_string(t.auto_equilibration ? "auto" : "fixed"));
  line("store", toml_string(t.decorrelated_store ? "decorrelated" : "every"));
  if (t.target_sem > 0) line("target_sem", toml_number(t.target_sem));

  if (s.analysis) {
    const auto& a = *s.analysis;
    out += "\n[analysis]\n";
    line("unit", toml_string(to_string(a.unit)));
    line("rho", toml_number(a.rho));
    line("dtheta", toml_list(a.dtheta));
    line("cone_rho", toml_number(a.cone_rho));
    line("column_rho", toml_number(a.column_rho));
    std::string families = "[";
    for (std::size_t i = 0; i < a.families.size(); ++i) families += (i ? ", " : "") + toml_string(a.families[i]);
    line("families", families + "]");
    if (a.height) line("height", toml_number(*a.height));
  }

  if (s.structure) {
    const auto& st = *s.structure;
    out += "\n[structure]\n";
    line("psi6", toml_string(to_string(st.psi6)));
    line("contact_tolerance", toml_number(st.contact_tolerance));
    line("wall_band", toml_number(st.wall_band));
    line("bulk_margin", toml_number(st.bulk_margin));
    line("local_phi_bins", std::to_string(st.local_phi_bins));
  }

  out += "\n[run]\n";
  line("seed", std::to_string(s.run.seed));
  line("threads", std::to_string(s.run.threads));
  if (!s.run.name.empty()) line("name", toml_string(s.run.name));

  out += "\n[figures]\n";
  line("enabled", s.figures.enabled ? "true" : "false");
  return out;
}

}  // namespace silo::study
