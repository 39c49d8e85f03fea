// Small helpers shared by the subcommands: option parsing of engine settings.
#pragma once
#include <CLI/CLI.hpp>
#include <string>

#include "core/commands.h"

namespace silo::app {

// Engine settings common to every command that deposits (core/commands.h).
struct Engine_flags {
  Engine_settings settings;
  void add_to(CLI::App& cmd);
  // Validated options (throws silo::Error naming the flag).
  Deposition_options options(std::uint64_t seed) const { return engine_options(settings, seed, Parameter_style::flag); }
};

}  // namespace silo::app
