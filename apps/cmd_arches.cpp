// `silo arches --in PACKING`: the arches of one packing (docs/protocol.md section 5) as one JSON
// object on stdout: "arches" (lists of disk ids, left to right, lowest arch first),
// "fraction_in_arches", "sizes", "spans", "heights", "blocking_arch" (index into
// "arches", or null when the aperture is 0 or no arch spans it). Rules: docs/arches.md.
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "analysis/arches.h"
#include "apps/commands.h"
#include "core/io/packing_checks.h"
#include "core/io/packing_io.h"
#include "study/command_json.h"

namespace silo::app {

namespace {

void setup(CLI::App& app) {
  auto input = std::make_shared<std::string>();
  app.add_option("--in", *input, "Packing file to analyse")->required();
  app.callback([input] {
    const Packing packing = io::read_analysable_packing(*input);
    const auto report = analysis::analyse_arches(packing);
    std::cout << study::arches_json(packing, report).dump() << "\n";
  });
}

Command_registration registration{"arches", "Print the arches (chains of mutually stable disks) of a packing as JSON",
                                  50, setup};

}  // namespace

}  // namespace silo::app
