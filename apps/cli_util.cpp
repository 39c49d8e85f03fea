#include "apps/cli_util.h"

namespace silo::app {

void Engine_flags::add_to(CLI::App& cmd) {
  cmd.add_option("--delta", settings.delta, "step length of falls and rolls, in diameters")->capture_default_str();
  cmd.add_option("--index", settings.index, "spatial index backend: grid or delaunay")->capture_default_str();
  cmd.add_option("--numeric", settings.numeric, "numeric mode: filtered (exact predicates), double, extended")
      ->capture_default_str();
  cmd.add_flag("--eager", settings.eager, "move every falling disk individually (no lock-step free fall)");
}

}  // namespace silo::app
