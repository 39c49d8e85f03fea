// silo: command-line front end. Parses arguments, dispatches to a subcommand,
// and turns any silo::Error into one line on stderr and a non-zero exit.
#include <algorithm>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string_view>

#include "apps/cli_util.h"
#include "apps/commands.h"
#include "apps/stop_signal.h"
#include "core/error.h"
#include "core/error_text.h"
#include "core/format.h"
#include "core/io/folder_record.h"
#include "study/run_control.h"

namespace silo::app {
std::vector<Command>& command_registry() {
  static std::vector<Command> registry;
  return registry;
}
}  // namespace silo::app

namespace {

// One line on stderr, whatever the message holds: every word (a run without
// spaces) longer than 200 characters is cut to its start and end, so a field of
// millions of characters echoed by a parser does not flood the terminal.
std::string one_line(std::string_view message) {
  std::string out;
  std::size_t i = 0;
  while (i < message.size()) {
    const std::size_t end = std::min(message.find_first_of(" \n\r\t", i), message.size());
    const std::string_view word = message.substr(i, end - i);
    out += word.size() > 200 ? silo::excerpt(word, 120) : silo::excerpt(word, word.size() + 24);
    if (end < message.size()) out += ' ';
    i = end + 1;
  }
  return out;
}

int report(std::string_view message, int status) {
  std::cerr << "silo: " << one_line(message) << "\n";
  return status;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace silo::app;
  // Beyond the file size limit (ulimit -f) a write fails with EFBIG, reported with the file's
  // name and its temporary file removed, instead of the signal ending the process silently.
  std::signal(SIGXFSZ, SIG_IGN);
  // A command never replaces one of its own inputs (`view P --out P`), by file identity.
  silo::io::track_inputs(true);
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
    require_plain_numbers(*sub);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    return report(e.what(), 2);
  } catch (const silo::study::Stopped& e) {
    return report(e.what(), e.status());
  } catch (const silo::Interrupted&) {
    return report("stopped on request; run the same command again to resume", 130);
  } catch (const silo::Error& e) {
    return report(e.what(), 1);
  } catch (const std::filesystem::filesystem_error& e) {
    // A path the user gave that the system refuses is a user error, not an internal one.
    const std::string path = e.path1().empty() ? std::string("a file") : e.path1().string();
    return report(path + ": " + e.code().message(), 1);
  } catch (const std::bad_alloc& e) {
    return report(silo::describe(e), 1);
  } catch (const std::system_error& e) {
    // A thread that could not start (memory or process limits) is a limit of the machine.
    if (e.code() == std::errc::resource_unavailable_try_again) return report(silo::describe(e), 1);
    return report(std::string("internal error: ") + e.what(), 3);
  } catch (const std::exception& e) {
    return report(std::string("internal error: ") + e.what(), 3);
  }
  return 0;
}
