// `silo arches --in PACKING`: the arches of one packing (SPEC section 5) as one JSON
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

namespace silo::app {

namespace {

nlohmann::json arches_to_json(const Packing& packing, const analysis::Arch_report& report) {
  nlohmann::json arches = nlohmann::json::array(), sizes = nlohmann::json::array(), spans = nlohmann::json::array(),
                 heights = nlohmann::json::array(), lowest = nlohmann::json::array();
  for (const auto& arch : report.arches) {
    arches.push_back(arch.disks);
    sizes.push_back(arch.size());
    spans.push_back(arch.span());
    heights.push_back(arch.height());
    lowest.push_back(arch.y_min);
  }
  nlohmann::json out;
  out["n_disks"] = packing.size();
  out["n_arches"] = report.arches.size();
  out["arches"] = std::move(arches);
  out["fraction_in_arches"] = report.fraction_in_arches;
  out["sizes"] = std::move(sizes);
  out["spans"] = std::move(spans);
  out["heights"] = std::move(heights);
  out["lowest_centers"] = std::move(lowest);
  out["aperture"] = packing.container.aperture;
  out["blocking_arch"] = report.blocking ? nlohmann::json(*report.blocking) : nlohmann::json(nullptr);
  return out;
}

void setup(CLI::App& app) {
  auto input = std::make_shared<std::string>();
  app.add_option("--in", *input, "Packing file to analyse")->required();
  app.callback([input] {
    const Packing packing = io::read_analysable_packing(*input);
    const auto report = analysis::analyse_arches(packing);
    std::cout << arches_to_json(packing, report).dump() << "\n";
  });
}

Command_registration registration{"arches", "Print the arches (chains of mutually stable disks) of a packing as JSON",
                                  50, setup};

}  // namespace

}  // namespace silo::app
