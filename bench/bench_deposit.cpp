// Deposition benchmarks: a reference deposit (N = 1500, W = 24.78, delta = 0.0062)
// from the random filling, per index backend, with and without lock-step free
// fall. Counters: ns per move (all moves, lazy ones included) and per eager move.
#include <benchmark/benchmark.h>

#include "core/deposition.h"
#include "core/size_distributions.h"

namespace {

void run(benchmark::State& state, silo::geo::Index_kind index, bool lazy) {
  silo::Filling_spec spec;
  spec.n = static_cast<std::size_t>(state.range(0));
  spec.seed = 1;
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

BENCHMARK(BM_deposit_grid)->Arg(1500)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_deposit_delaunay)->Arg(1500)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_deposit_grid_eager)->Arg(1500)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_deposit_delaunay_eager)->Arg(1500)->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace

BENCHMARK_MAIN();
