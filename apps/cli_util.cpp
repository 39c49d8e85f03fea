#include "apps/cli_util.h"

#include <cmath>

#include "core/error.h"
#include "core/validate.h"
#include "core/io/atomic_file.h"

namespace silo::app {

void Engine_flags::add_to(CLI::App& cmd) {
  cmd.add_option("--delta", delta, "step length of falls and rolls, in diameters")->capture_default_str();
  cmd.add_option("--index", index, "spatial index backend: grid or delaunay")->capture_default_str();
  cmd.add_option("--numeric", numeric, "numeric mode: filtered (exact predicates), double, extended")
      ->capture_default_str();
  cmd.add_flag("--eager", eager, "move every falling disk individually (no lock-step free fall)");
}

geo::Numeric_mode parse_numeric_mode(const std::string& name, const std::string& what) {
  if (name == "filtered") return geo::Numeric_mode::filtered;
  if (name == "double") return geo::Numeric_mode::plain_double;
  if (name == "extended") return geo::Numeric_mode::extended;
  throw Error(what + " '" + name + "' is not one of filtered, double, extended");
}

Deposition_options Engine_flags::options(std::uint64_t seed) const {
  require_positive(delta, "--delta");
  if (delta > 1) throw Error("--delta " + io::format_double(delta) + " must be at most 1 diameter");
  Deposition_options o;
  o.delta = delta;
  if (index == "grid") o.index = geo::Index_kind::grid;
  else if (index == "delaunay") o.index = geo::Index_kind::delaunay;
  else throw Error("--index '" + index + "' is not one of grid, delaunay");
  o.numeric = parse_numeric_mode(numeric, "--numeric");
  o.lazy_free_fall = !eager;
  o.seed = seed;
  return o;
}

}  // namespace silo::app
