// libFuzzer target for the command-line option parsing of the subcommands that
// move disks (deposit, tap, discharge, ensemble, discharge-ensemble): the real
// option definitions of apps/cmd_*.cpp are registered as in `silo`, then the
// input, split into arguments at NUL or newline bytes, is parsed. Each command's
// parse-complete callback (which CLI11 runs after the subcommand's conversions,
// validators and requirements, and before its final callback) throws Parsed, so
// only parsing runs (no disk moves, no file is touched). The commands' own
// callbacks stay in place: they own the option structs the options write into. A CLI::ParseError or a
// silo::Error is the expected outcome of bad input; any other exception, a
// crash or a sanitizer report is a bug.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "apps/cli_util.h"
#include "apps/commands.h"
#include "core/error.h"

namespace {
struct Parsed {};  // thrown once a subcommand's options are parsed and validated
}  // namespace

namespace silo::app {
std::vector<Command>& command_registry() {
  static std::vector<Command> registry;
  return registry;
}
}  // namespace silo::app

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::vector<std::string> movers = {"deposit", "tap", "discharge", "ensemble", "discharge-ensemble"};
  std::vector<std::string> args = {"silo"};
  std::string current;
  for (std::size_t i = 0; i < size && args.size() < 64; ++i) {
    const char c = static_cast<char>(data[i]);
    if (c == '\0' || c == '\n') {
      args.push_back(current);
      current.clear();
    } else {
      current += c;
    }
  }
  if (!current.empty()) args.push_back(current);
  CLI::App app{"silo"};
  app.require_subcommand(1);
  for (auto& cmd : silo::app::command_registry()) {
    bool moves = false;
    for (const auto& m : movers) moves = moves || cmd.name == m;
    if (!moves) continue;
    CLI::App* sub = app.add_subcommand(cmd.name, cmd.description);
    cmd.setup(*sub);
    silo::app::require_plain_numbers(*sub);                // as main.cpp
    sub->parse_complete_callback([] { throw Parsed{}; });  // parse only
  }
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const Parsed&) {
  } catch (const CLI::ParseError&) {
  } catch (const silo::Error&) {
  }
  return 0;
}
