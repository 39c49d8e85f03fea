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

// Every integer option of `cmd` reads decimal digits only, within int64 (and >= 0
// for unsigned ones): "010" is ten, never octal eight; "-1" is refused for a seed
// instead of wrapping to 2^64 - 1; "0x10" and 2^64 are refused. Every floating-point
// option must be finite (nan and inf are refused), and no text option or argument may be empty
// (`--out ''`, `--distribution ''`). Violations throw silo::Error
// "--flag = VALUE must be ...". The bounds of each value are the validate.h helpers.
void require_plain_numbers(CLI::App& cmd);

}  // namespace silo::app
