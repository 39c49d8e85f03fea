// Deposition benchmarks: a reference deposit (N = 1500, W = 24.78, delta = 0.0062)
// from the random filling, per index backend, with and without lock-step free
// fall; and the same disks in a hopper (walls at 30, 45 and 60 degrees from a flat
// bottom of width 3, docs/containers.md; the argument pair is N and the angle) and
// in the box with an obstacle of radius 1 at height 4 above the outlet. Counters:
// ns per move (all moves, lazy ones included) and per eager move.
#include <benchmark/benchmark.h>

#include "core/deposition.h"
#include "core/size_distributions.h"

namespace {

void run(benchmark::State& state, silo::geo::Index_kind index, bool lazy, double wall_angle = 0,
         bool obstacle = false) {
  silo::Filling_spec spec;
  spec.n = static_cast<std::size_t>(state.range(0));
  spec.seed = 1;
  spec.wall_angle = wall_angle;
  spec.hopper_outlet = 3;
  if (obstacle) spec.obstacles.push_back({0.5 * spec.width, 4, 1});
  const silo::Packing filling = silo::make_filling(spec);
  silo::Deposition_options o;
  o.index = index;
  o.lazy_free_fall = lazy;
  std::int64_t moves = 0, eager = 0;
  for (auto _ : state) {
    state.PauseTiming();
    silo::Packing p = filling;
    state.ResumeTiming();
    const auto res = silo::deposit(p, o);
    moves += res.stats.total_moves();
    eager += res.stats.moves;
    benchmark::DoNotOptimize(p.y.data());
  }
  state.counters["moves_per_deposit"] = static_cast<double>(moves) / static_cast<double>(state.iterations());
  state.counters["eager_moves_per_deposit"] = static_cast<double>(eager) / static_cast<double>(state.iterations());
  // Seconds per move (printed with an SI prefix: "25n" is 25 ns).
  state.counters["s_per_move"] =
      benchmark::Counter(static_cast<double>(moves), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["s_per_eager_move"] =
      benchmark::Counter(static_cast<double>(eager), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_deposit_grid(benchmark::State& s) { run(s, silo::geo::Index_kind::grid, true); }
void BM_deposit_delaunay(benchmark::State& s) { run(s, silo::geo::Index_kind::delaunay, true); }
void BM_deposit_grid_eager(benchmark::State& s) { run(s, silo::geo::Index_kind::grid, false); }
void BM_deposit_delaunay_eager(benchmark::State& s) { run(s, silo::geo::Index_kind::delaunay, false); }
void BM_deposit_hopper(benchmark::State& s) {
  run(s, silo::geo::Index_kind::grid, true, static_cast<double>(s.range(1)));
}
void BM_deposit_obstacle(benchmark::State& s) { run(s, silo::geo::Index_kind::grid, true, 0, true); }

BENCHMARK(BM_deposit_grid)->Arg(1500)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_deposit_delaunay)->Arg(1500)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_deposit_grid_eager)->Arg(1500)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_deposit_delaunay_eager)->Arg(1500)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(BM_deposit_hopper)->Args({1500, 30})->Args({1500, 45})->Args({1500, 60})
    ->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_deposit_obstacle)->Arg(1500)->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
