#include "apps/cli_util.h"

#include <cmath>

#include "core/error.h"
#include "core/validate.h"

namespace silo::app {

void Engine_flags::add_to(CLI::App& cmd) {
  cmd.add_option("--delta", settings.delta, "step length of falls and rolls, in diameters")->capture_default_str();
  cmd.add_option("--index", settings.index, "spatial index backend: grid or delaunay")->capture_default_str();
  cmd.add_option("--numeric", settings.numeric, "numeric mode: filtered (exact predicates), double, extended")
      ->capture_default_str();
  cmd.add_flag("--eager", settings.eager, "move every falling disk individually (no lock-step free fall)");
}

void require_plain_numbers(CLI::App& cmd) {
  for (CLI::Option* opt : cmd.get_options()) {
    const std::string type = opt->get_type_name();
    const std::string name = opt->get_name();
    if (type == "INT" || type == "UINT") {
      const bool is_unsigned = type == "UINT";
      opt->transform(
          [name, is_unsigned](std::string text) {
            const std::int64_t v = parse_decimal_integer(text, name);
            if (is_unsigned && v < 0) throw Error(name + " = " + text + " must be an integer >= 0");
            return std::to_string(v);
          },
          "", "decimal");
    } else if (type == "FLOAT") {
      opt->check(
          [name](const std::string& text) {
            double v = 0;
            if (CLI::detail::lexical_cast(text, v)) require_finite(v, name);
            return std::string();
          },
          "", "finite");
    } else if (type == "TEXT") {
      // An empty path or name is a mistake of the shell ($UNSET), never a choice: `--out ''` used
      // to write hidden files ".dump", ".vtp" in the current folder, or the default folder.
      opt->check(
          [name](const std::string& text) {
            if (text.empty()) throw Error(name + " = '' must not be empty");
            return std::string();
          },
          "", "non-empty");
    }
  }
}

}  // namespace silo::app
