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

// Every integer option of `cmd` reads decimal digits only, within int64 (and >= 0
// for unsigned ones): "010" is ten, never octal eight; "-1" is refused for a seed
// instead of wrapping to 2^64 - 1; "0x10" and 2^64 are refused. Every floating-point
// option must be finite (nan and inf are refused). Violations throw silo::Error
// "--flag = VALUE must be ...". The bounds of each value are the validate.h helpers.
void require_plain_numbers(CLI::App& cmd);

geo::Numeric_mode parse_numeric_mode(const std::string& name, const std::string& what);

}  // namespace silo::app
