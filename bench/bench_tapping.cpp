// CPU per tap of the reference scene (N = 1500, W = 24.78, delta = 0.0062, 20
// Monte Carlo sweeps) per amplitude, after 20 warm-up taps from the reference
// deposit, with the lock-step free fall and with --eager (the ratio of the two
// is the speed-up of the lock-step group); the Monte Carlo phase alone; and the
// scaling of a tap with N at the same aspect ratio (W = 24.78 sqrt(N / 1500)).
//   build/bin/bench_tapping --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>

#include "core/deposition.h"
#include "core/filling.h"
#include "core/mc_index.h"
#include "core/tapping.h"

namespace {

constexpr int warm_up_taps = 20;

// The deposit `silo deposit --n n --width w --seed 1` writes is not needed here:
// one random filling of n monodisperse disks, deposited; cached per n.
const silo::Packing& reference_deposit(int n) {
  static std::map<int, silo::Packing> cache;
  auto it = cache.find(n);
  if (it != cache.end()) return it->second;
  silo::Container c;
  c.width = 24.78 * std::sqrt(n / 1500.0);
  silo::Rng rng(1, 1);
  silo::Filling_options fill;
  fill.clearance = 2 * 0.0062 + 1e-6;
  silo::Packing q = silo::random_filling(c, std::vector<double>(static_cast<std::size_t>(n), 0.5), fill, rng);
  silo::deposit(q, silo::Deposition_options{});
  return cache.emplace(n, std::move(q)).first->second;
}

// The packing after the warm-up taps at amplitude A (the same for both modes).
const silo::Packing& warmed_up(int n, int a100) {
  static std::map<std::pair<int, int>, silo::Packing> cache;
  auto it = cache.find({n, a100});
  if (it != cache.end()) return it->second;
  silo::Packing p = reference_deposit(n);
  silo::Tap_options o;
  o.amplitude = a100 / 100.0;
  silo::Rng rng(7, 0);
  for (int k = 0; k < warm_up_taps; ++k) silo::tap(p, o, rng);
  return cache.emplace(std::make_pair(n, a100), std::move(p)).first->second;
}

void run_taps(benchmark::State& state, int n, int a100, bool lazy) {
  silo::Packing p = warmed_up(n, a100);
  silo::Tap_options o;
  o.amplitude = a100 / 100.0;
  o.deposition.lazy_free_fall = lazy;
  silo::Rng rng(8, 0);
  std::int64_t moves = 0, eager = 0, rolls = 0, certified_rolls = 0;
  for (auto _ : state) {
    const silo::Tap_stats s = silo::tap(p, o, rng);
    moves += s.deposition.total_moves();
    eager += s.deposition.moves;
    rolls += s.deposition.rolls;
    certified_rolls += s.deposition.certified_rolls;
  }
  const double taps = static_cast<double>(state.iterations());
  state.counters["A"] = o.amplitude;
  state.counters["N"] = n;
  state.counters["moves_per_tap"] = static_cast<double>(moves) / taps;
  state.counters["eager_per_tap"] = static_cast<double>(eager) / taps;
  // The fraction of the rolls done under a clearance certificate.
  state.counters["cert_rolls"] = rolls > 0 ? static_cast<double>(certified_rolls) / static_cast<double>(rolls) : 0.0;
}

// Args: A * 100. Lock-step (default) and eager.
void BM_tap(benchmark::State& state) { run_taps(state, 1500, static_cast<int>(state.range(0)), true); }
BENCHMARK(BM_tap)->Arg(105)->Arg(110)->Arg(150)->Arg(200)->Unit(benchmark::kMillisecond)->MinTime(2.0);
void BM_tap_eager(benchmark::State& state) { run_taps(state, 1500, static_cast<int>(state.range(0)), false); }
BENCHMARK(BM_tap_eager)->Arg(105)->Arg(110)->Arg(150)->Arg(200)->Unit(benchmark::kMillisecond)->MinTime(1.0);

// Args: N, A * 100 (W = 24.78 sqrt(N / 1500)).
void BM_tap_scaling(benchmark::State& state) {
  run_taps(state, static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), true);
}
BENCHMARK(BM_tap_scaling)
    ->ArgsProduct({{1500, 6000, 24000}, {110, 200}})
    ->ArgNames({"N", "A100"})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(1.0);

// The Monte Carlo phase alone (expansion + 20 sweeps), on a copy of the warmed-up packing.
void BM_monte_carlo_phase(benchmark::State& state) {
  const int a100 = static_cast<int>(state.range(0));
  const double A = a100 / 100.0;
  const silo::Packing& start = warmed_up(1500, a100);
  silo::Rng rng(7, 0);
  for (auto _ : state) {
    silo::Packing p = start;
    silo::expand_vertically(p, A);
    silo::Mc_index index(p);
    for (int s = 0; s < 20; ++s) silo::monte_carlo_sweep(p, index, A - 1, rng);
    benchmark::DoNotOptimize(p.x.data());
  }
}
BENCHMARK(BM_monte_carlo_phase)->Arg(105)->Arg(110)->Arg(150)->Arg(200)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
