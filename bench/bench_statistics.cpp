// Speed of the series statistics (analysis/statistics.h) on a 6000-tap chain (the
// reference protocol's length): Geyer's g, equilibration detection over 200 candidates,
// and the whole analysis (t0, g, thirds, change points), for short (phi = 0.5) and long
// (phi = 0.99) correlations.
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "analysis/statistics.h"
#include "core/random.h"

namespace {

std::vector<double> ar1(double phi, std::size_t n) {
  silo::Rng rng(3, 0);
  std::vector<double> x(n);
  double v = 0;
  for (auto& xi : x) {
    v = phi * v + rng.normal();
    xi = 0.85 + 0.001 * v;
  }
  return x;
}

void BM_statistical_inefficiency(benchmark::State& state) {
  const auto x = ar1(static_cast<double>(state.range(0)) / 100, 6000);
  for (auto _ : state) benchmark::DoNotOptimize(silo::analysis::statistical_inefficiency(x).g);
}
void BM_detect_equilibration(benchmark::State& state) {
  const auto x = ar1(static_cast<double>(state.range(0)) / 100, 6000);
  for (auto _ : state) benchmark::DoNotOptimize(silo::analysis::detect_equilibration(x).t0);
}
void BM_analyse_series(benchmark::State& state) {
  const auto x = ar1(static_cast<double>(state.range(0)) / 100, 6000);
  for (auto _ : state) benchmark::DoNotOptimize(silo::analysis::analyse_series(x).verdict);
}

BENCHMARK(BM_statistical_inefficiency)->Arg(50)->Arg(99)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_detect_equilibration)->Arg(50)->Arg(99)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_analyse_series)->Arg(50)->Arg(99)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
