// Taps per second of the reference scene (N = 1500, W = 24.78, delta = 0.0062,
// 20 Monte Carlo sweeps) per amplitude, and the cost split between the Monte
// Carlo phase and the redeposition. Each benchmark starts from the same
// deposit, tapped a few times first so that it is near the steady state.
//   build/bin/bench_tapping --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include "core/deposition.h"
#include "core/filling.h"
#include "core/tapping.h"

namespace {

silo::Packing reference_deposit() {
  static const silo::Packing p = [] {
    silo::Container c;
    c.width = 24.78;
    silo::Rng rng(1, 1);
    silo::Filling_options fill;
    fill.clearance = 2 * 0.0062 + 1e-6;
    silo::Packing q = silo::random_filling(c, std::vector<double>(1500, 0.5), fill, rng);
    silo::deposit(q, silo::Deposition_options{});
    return q;
  }();
  return p;
}

void BM_tap(benchmark::State& state) {
  const double A = static_cast<double>(state.range(0)) / 100.0;
  silo::Packing p = reference_deposit();
  silo::Tap_options o;
  o.amplitude = A;
  silo::Rng rng(7, 0);
  for (int k = 0; k < 5; ++k) silo::tap(p, o, rng);
  std::int64_t moves = 0;
  for (auto _ : state) {
    const silo::Tap_stats s = silo::tap(p, o, rng);
    moves += s.deposition.total_moves();
  }
  state.counters["A"] = A;
  state.counters["taps_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["moves_per_tap"] = static_cast<double>(moves) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_tap)->Arg(105)->Arg(110)->Arg(150)->Arg(200)->Unit(benchmark::kMillisecond)->MinTime(3.0);

// The Monte Carlo phase alone (expansion + 20 sweeps), on a copy of one deposit.
void BM_monte_carlo_phase(benchmark::State& state) {
  const double A = static_cast<double>(state.range(0)) / 100.0;
  const silo::Packing start = reference_deposit();
  silo::Rng rng(7, 0);
  for (auto _ : state) {
    silo::Packing p = start;
    silo::expand_vertically(p, A);
    auto index = silo::make_mc_index(p);
    for (int s = 0; s < 20; ++s) silo::monte_carlo_sweep(p, *index, 0.5, A - 1, rng);
    benchmark::DoNotOptimize(p.x.data());
  }
}
BENCHMARK(BM_monte_carlo_phase)->Arg(110)->Arg(200)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
