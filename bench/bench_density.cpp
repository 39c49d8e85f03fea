// Density analysis of 500 configurations of 1500 disks for each of the five families
// (docs/protocol.md section 6), on one core. Positions are random non-overlapping-ish centers in a
// 24.78 x ~60 box (no engine needed): a jittered triangular lattice.
// The maps include the columns phi_area, phi_coverage and r_mean (docs/density.md).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <random>
#include <vector>

#include "analysis/density.h"

namespace {

using namespace silo::analysis;

const std::vector<silo::Packing>& ensemble() {
  static const std::vector<silo::Packing> packings = [] {
    std::vector<silo::Packing> out;
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<double> jitter(-0.04, 0.04);
    for (int c = 0; c < 500; ++c) {
      silo::Packing p;
      p.container.width = 24.78;
      p.container.aperture = 2.5;
      // 24 disks per row, rows 0.95 apart, 63 rows ~ 1512 slots; keep 1500. Every disk lies
      // between the walls (x - r >= 0, x + r <= W) and above the base (y - r >= 0), as in a
      // packing: the bottom row's jitter below the base is cut off, those disks rest on it.
      for (int row = 0; row < 63 && p.size() < 1500; ++row)
        for (int i = 0; i < 24 && p.size() < 1500; ++i) {
          const double x = 0.54 + i * 1.0 + 0.5 * (row % 2) * 0.98 + jitter(rng);
          p.add_disk(x, std::max(0.5, 0.5 + row * 0.95 + jitter(rng)), 0.5);
        }
      out.push_back(std::move(p));
    }
    return out;
  }();
  return packings;
}

void BM_density_family(benchmark::State& state) {
  const auto family = static_cast<Density_family>(state.range(0));
  Density_parameters params;
  params.family = family;
  params.rho = family == Density_family::rings ? 1.0 : 2.0 / au_per_diameter;
  params.dtheta = 1.0;
  params.aperture = 2.5;
  const auto& packings = ensemble();
  for (auto _ : state) {
    auto map = compute_density_map(packings, params);
    benchmark::DoNotOptimize(map.stats.data());
  }
  state.SetLabel(std::string(family_name(family)));
  state.counters["centers"] = benchmark::Counter(500.0 * 1500.0, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_density_family)->DenseRange(0, 4)->Unit(benchmark::kMillisecond);

void BM_density_all_families(benchmark::State& state) {
  const auto& packings = ensemble();
  for (auto _ : state) {
    for (int f = 0; f < 5; ++f) {
      Density_parameters params;
      params.family = static_cast<Density_family>(f);
      params.rho = f == 0 ? 1.0 : 2.0 / au_per_diameter;
      params.dtheta = 1.0;
      params.aperture = 2.5;
      auto map = compute_density_map(packings, params);
      benchmark::DoNotOptimize(map.stats.data());
    }
  }
}
BENCHMARK(BM_density_all_families)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
