// silo: command-line front end. Parses arguments, dispatches to a subcommand,
// and turns any silo::Error into one line on stderr and a non-zero exit.
#include <algorithm>
#include <cstdio>
#include <iostream>

#include "apps/commands.h"
#include "apps/stop_signal.h"
#include "core/error.h"
#include "study/run_control.h"

namespace silo::app {
std::vector<Command>& command_registry() {
  static std::vector<Command> registry;
  return registry;
}
}  // namespace silo::app

int main(int argc, char** argv) {
  using namespace silo::app;
  CLI::App app{
      "silo: pseudo-dynamic packings of hard disks in a 2D silo (deposition, tapping, discharge, "
      "arches, density maps)"};
  app.set_version_flag("--version", std::string("silo ") + SILO_VERSION);
  app.require_subcommand(1);
  auto& registry = command_registry();
  std::sort(registry.begin(), registry.end(), [](const Command& a, const Command& b) { return a.order < b.order; });
  for (auto& cmd : registry) {
    CLI::App* sub = app.add_subcommand(cmd.name, cmd.description);
    cmd.setup(*sub);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    std::cerr << "silo: " << e.what() << "\n";
    return 2;
  } catch (const silo::study::Stopped& e) {
    std::cerr << "silo: " << e.what() << "\n";
    return e.status();
  } catch (const silo::Error& e) {
    std::cerr << "silo: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "silo: internal error: " << e.what() << "\n";
    return 3;
  }
  return 0;
}
