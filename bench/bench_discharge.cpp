// Discharge benchmarks (docs/performance-tapping.md): one discharge of the
// reference deposit (N = 1500, W = 24.78, random filling, seed 1) at D = 2.5,
// and the same for a 6000-disk silo of the same width, reported per removed
// disk so that the cost of the static bulk far above the outlet shows; plus the
// engine's fixed cost on a packing that is already stable (setup, one sweep).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "core/deposition.h"
#include "core/discharge.h"
#include "core/filling.h"

namespace {

using silo::Packing;

// The deposit `silo deposit --n n --width 24.78 --seed seed` writes (same Rng
// stream and draws: the radii shuffle, the random filling, the deposition); cached.
const Packing& reference_deposit(int n, int seed) {
  static std::map<std::pair<int, int>, Packing> cache;
  auto it = cache.find({n, seed});
  if (it != cache.end()) return it->second;
  silo::Container c;
  c.width = 24.78;
  silo::Rng rng(static_cast<std::uint64_t>(seed), 1);
  silo::Deposition_options o;
  o.seed = static_cast<std::uint64_t>(seed);
  silo::Filling_options fill;
  fill.clearance = 2 * o.delta + 1e-6;
  std::vector<double> radii(static_cast<std::size_t>(n), 0.5);
  for (std::size_t k = radii.size(); k > 1; --k) std::swap(radii[k - 1], radii[rng.below(k)]);
  Packing p = silo::random_filling(c, radii, fill, rng);
  silo::deposit(p, o);
  return cache.emplace(std::make_pair(n, seed), std::move(p)).first->second;
}

// Args: disks, seed of the deposit; aperture 2.5.
void BM_discharge(benchmark::State& state) {
  const Packing& stored = reference_deposit(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  double removed = 0, moves = 0;
  Packing p;
  silo::Discharge_result r;
  for (auto _ : state) {
    state.PauseTiming();
    p = stored;
    state.ResumeTiming();
    r = silo::discharge(p, 2.5, {});
    removed = static_cast<double>(r.avalanche());
    moves = static_cast<double>(r.stats.total_moves());
    benchmark::DoNotOptimize(r.clogged);
  }
  // Where the work went: how many survivors moved, and from how high.
  std::vector<char> gone(stored.size(), 0);
  for (const int id : r.removed) gone[static_cast<std::size_t>(id)] = 1;
  double moved = 0, moved_far = 0, moved_top = 0, top = 0;
  for (std::size_t i = 0, k = 0; i < stored.size(); ++i) {
    top = std::max(top, stored.y[i]);
    if (gone[i]) continue;
    if (p.x[k] != stored.x[i] || p.y[k] != stored.y[i]) {
      ++moved;
      if (std::hypot(p.x[k] - stored.x[i], p.y[k] - stored.y[i]) > 0.1) ++moved_far;
      moved_top = std::max(moved_top, stored.y[i]);
    }
    ++k;
  }
  state.counters["removed"] = removed;
  state.counters["moves"] = moves;
  state.counters["moved_disks"] = moved;
  state.counters["moved_far"] = moved_far;  // by more than 0.1 d
  state.counters["moved_top"] = moved_top;
  state.counters["top"] = top;
  state.counters["per_removed"] = benchmark::Counter(removed * static_cast<double>(state.iterations()),
                                                     benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_discharge)->ArgsProduct({{1500, 6000}, {1, 2, 3}})->ArgNames({"N", "seed"})->Unit(benchmark::kMillisecond);

// deposit() on a packing already stable: the fixed cost of a run (engine setup,
// index build, one sweep), paid by every discharge whatever its avalanche.
void BM_deposit_stable(benchmark::State& state) {
  const Packing& stored = reference_deposit(static_cast<int>(state.range(0)), 1);
  for (auto _ : state) {
    state.PauseTiming();
    Packing p = stored;
    state.ResumeTiming();
    benchmark::DoNotOptimize(silo::deposit(p, {}).stats.sweeps);
  }
}
BENCHMARK(BM_deposit_stable)->Arg(1500)->Arg(6000)->ArgNames({"N"})->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
