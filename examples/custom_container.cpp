// Builds its own container (width 8, walls or periodic), fills it with a
// bidisperse mixture, lays a few disks on the base by hand, deposits the lot
// through silo's public API and prints the packing fraction.
//   custom_container [--periodic] [--n N] [--seed S]
#include <cstdio>
#include <cstdlib>
#include <string>

#include "silo/analysis/packing_fraction.h"
#include "silo/core/check.h"
#include "silo/core/deposition.h"
#include "silo/core/size_distributions.h"

int main(int argc, char** argv) {
  bool periodic = false;
  std::size_t n = 200;
  std::uint64_t seed = 42;
  for (int k = 1; k < argc; ++k) {
    const std::string arg = argv[k];
    if (arg == "--periodic")
      periodic = true;
    else if (arg == "--n" && k + 1 < argc)
      n = std::strtoul(argv[++k], nullptr, 10);
    else if (arg == "--seed" && k + 1 < argc)
      seed = std::strtoull(argv[++k], nullptr, 10);
    else {
      std::fprintf(stderr, "usage: custom_container [--periodic] [--n N] [--seed S]\n");
      return 2;
    }
  }

  silo::Container container;
  container.width = 8;
  container.periodic = periodic;

  // Radii: half of the disks 0.5, half 0.35 (bidisperse), drawn with silo's
  // deterministic generator, then placed at random without overlap.
  silo::Filling_spec sizes;
  sizes.n = n;
  sizes.distribution = silo::Size_distribution::bidisperse;
  sizes.radius = 0.5;
  sizes.radius2 = 0.35;
  sizes.fraction2 = 0.5;
  silo::Rng rng(seed, 1);
  silo::Packing packing = silo::random_filling(container, silo::filling_radii(sizes, rng), {}, rng);

  // Three large disks laid on the base by hand, resting there from the start;
  // the random disks are lifted clear of them first.
  for (double& y : packing.y) y += 1.3;
  for (double x : {1.0, 4.0, 7.0}) packing.add_disk(x, 0.6, 0.6, silo::support_base);

  silo::Deposition_options options;
  options.seed = seed;
  options.index = periodic ? silo::geo::Index_kind::delaunay : silo::geo::Index_kind::grid;
  const silo::Deposition_result result = silo::deposit(packing, options);

  const silo::Check_report report = silo::check_packing(packing);
  std::printf("container: width %g, %s\n", container.width, periodic ? "periodic" : "walls");
  std::printf("disks: %zu, moves: %lld\n", packing.size(), static_cast<long long>(result.stats.total_moves()));
  std::printf("valid: %s\n", report.valid() ? "yes" : "no");
  std::printf("packing fraction: %.6f\n", silo::global_packing_fraction(packing));
  std::printf("bulk packing fraction: %.6f\n", silo::bulk_packing_fraction(packing));
  return report.valid() ? 0 : 1;
}
