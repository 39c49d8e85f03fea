// Small helpers shared by the subcommands: option parsing of engine settings.
#pragma once
#include <CLI/CLI.hpp>
#include <string>

#include "core/deposition.h"

namespace silo::app {

// Engine settings common to every command that deposits.
struct Engine_flags {
  double delta = 0.0062;
  std::string index = "grid";
  std::string numeric = "filtered";
  bool eager = false;
  void add_to(CLI::App& cmd);
  // Validated options (throws silo::Error naming the flag).
  Deposition_options options(std::uint64_t seed) const;
};

geo::Numeric_mode parse_numeric_mode(const std::string& name, const std::string& what);

}  // namespace silo::app
