// silo validate-areas: compares the closed-form cell areas with the high-precision reference
// (exact circular kernel + 60-digit floats) on random and degenerate cells; prints JSON.
#include <iostream>
#include <nlohmann/json.hpp>

#include "apps/commands.h"
#include "geometry/cell_area.h"

namespace silo::app {
namespace {

void setup(CLI::App& app) {
  auto cells = std::make_shared<std::size_t>(10000);
  auto seed = std::make_shared<std::uint64_t>(1);
  app.add_option("--cells", *cells, "number of random cells (the degenerate cells are added)");
  app.add_option("--seed", *seed, "random seed");
  app.callback([cells, seed] {
    auto list = geo::random_validation_cells(*cells, *seed);
    const auto degenerate = geo::degenerate_validation_cells();
    list.insert(list.end(), degenerate.begin(), degenerate.end());
    const auto r = geo::validate_cell_areas(list);
    nlohmann::json out{{"cells", r.cells},
                       {"seed", *seed},
                       {"max_relative_difference", r.max_relative_difference},
                       {"max_absolute_difference_zero_area", r.max_absolute_difference_zero},
                       {"worst_cell", r.worst_index},
                       {"worst_area", r.worst_area},
                       {"worst_reference", r.worst_reference}};
    std::cout << out.dump() << "\n";
  });
}

const Command_registration registration{
    "validate-areas", "Check closed-form cell areas against exact/high-precision arithmetic", 90, setup};

}  // namespace
}  // namespace silo::app
