// Structure of 500 configurations of 1500 disks (docs/structure.md), on one core: 500
// reference deposits (N = 1500, W = 24.78, seeds 1..500, built once before timing). Variants:
// the whole analysis (cells, contacts, psi6, fabric per region, arches), the power cells
// alone, and the whole analysis with the same beds taken as periodic in x (the triangulation
// then holds every disk three times, docs/structure.md).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <vector>

#include "analysis/structure.h"
#include "core/deposition.h"
#include "core/size_distributions.h"
#include "geometry/power_cells.h"

namespace {

constexpr int configurations = 500;

const std::vector<silo::Packing>& ensemble() {
  static const std::vector<silo::Packing> packings = [] {
    std::vector<silo::Packing> out;
    for (int c = 0; c < configurations; ++c) {
      silo::Filling_spec spec;
      spec.seed = static_cast<std::uint64_t>(c + 1);
      silo::Packing p = silo::make_filling(spec);
      silo::Deposition_options o;
      o.seed = spec.seed;
      silo::deposit(p, o);
      out.push_back(std::move(p));
    }
    return out;
  }();
  return packings;
}

void BM_structure(benchmark::State& state) {
  const bool periodic = state.range(0) != 0;
  std::vector<silo::Packing> packings = ensemble();
  for (auto& p : packings) p.container.periodic = periodic;
  std::size_t contacts = 0;
  for (auto _ : state) {
    contacts = 0;
    for (const auto& p : packings) {
      const auto s = silo::analysis::analyse_structure(p);
      contacts += s.contacts.size();
      benchmark::DoNotOptimize(s.psi6.data());
    }
  }
  state.SetLabel(periodic ? "periodic" : "walls");
  state.counters["configs"] = configurations;
  state.counters["contacts_per_config"] = static_cast<double>(contacts) / configurations;
  state.counters["disks_per_s"] =
      benchmark::Counter(configurations * 1500.0, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_structure)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

void BM_power_cells(benchmark::State& state) {
  const auto& packings = ensemble();
  for (auto _ : state)
    for (const auto& p : packings) {
      double top = 0;
      for (std::size_t i = 0; i < p.size(); ++i) top = std::max(top, p.y[i] + p.r[i]);
      const auto cells = silo::geo::power_cells(p.x, p.y, p.r, {0, p.container.width, 0, top, false});
      benchmark::DoNotOptimize(cells.area.data());
    }
  state.counters["configs"] = configurations;
  state.counters["disks_per_s"] =
      benchmark::Counter(configurations * 1500.0, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_power_cells)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

}  // namespace

BENCHMARK_MAIN();
