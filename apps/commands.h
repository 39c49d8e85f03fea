// Subcommand registry of the `silo` tool. Each cmd_*.cpp defines one static
// Command_registration; main() builds the CLI11 app from all of them.
//   static silo::app::Command_registration reg{"deposit", "Deposit disks ...", 10, setup};
// `setup` adds options to the subcommand and sets its callback; the callback may
// throw silo::Error, which main() turns into a one-line message and exit code 1.
#pragma once
#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace silo::app {

struct Command {
  std::string name;
  std::string description;
  int order;  // position in `silo --help`
  std::function<void(CLI::App&)> setup;
};

std::vector<Command>& command_registry();

struct Command_registration {
  Command_registration(std::string name, std::string description, int order, std::function<void(CLI::App&)> setup) {
    command_registry().push_back({std::move(name), std::move(description), order, std::move(setup)});
  }
};

}  // namespace silo::app
