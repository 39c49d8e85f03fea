// Small helpers shared by the subcommands: option parsing of engine settings.
#pragma once
#include <CLI/CLI.hpp>
#include <string>

#include "study/commands.h"

namespace silo::app {

// Engine settings common to every command that deposits (study/commands.h).
struct Engine_flags {
  study::Engine_settings settings;
  void add_to(CLI::App& cmd);
  // Validated options (throws silo::Error naming the flag).
  Deposition_options options(std::uint64_t seed) const {
    return study::engine_options(settings, seed, Parameter_style::flag);
  }
};

}  // namespace silo::app
