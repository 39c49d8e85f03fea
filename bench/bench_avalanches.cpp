// Avalanche sequence benchmark (docs/clogging.md): the reference deposit
// (`silo deposit --n 1500 --width 24.78 --seed 1`, then `silo tap --amplitude 1.5
// --taps 10 --seed 1`), outlet D = 3.0, tap unclogging at A = 1.5, run to 50
// clogs or until the silo empties (`silo avalanches ... --max-avalanches 50`).
#include <benchmark/benchmark.h>

#include "core/deposition.h"
#include "core/size_distributions.h"
#include "core/tapping.h"
#include "core/unclog.h"

namespace {

using silo::Packing;

const Packing& tapped_reference_deposit() {
  static const Packing p = [] {
    silo::Filling_spec spec;
    spec.n = 1500;
    spec.width = 24.78;
    spec.seed = 1;
    silo::Deposition_options o;
    o.seed = 1;
    spec.delta = o.delta;
    Packing q = silo::make_filling(spec);
    silo::deposit(q, o);
    silo::Tap_options t;
    t.amplitude = 1.5;
    silo::Rng rng(1, 0);
    for (int k = 0; k < 10; ++k) silo::tap(q, t, rng);
    return q;
  }();
  return p;
}

void BM_avalanche_sequence(benchmark::State& state) {
  const Packing& stored = tapped_reference_deposit();
  silo::Sequence_options o;
  o.aperture = 3.0;
  o.unclog.kind = silo::Unclog_kind::tap;
  o.unclog.amplitude = 1.5;
  o.max_clogs = 50;
  o.seed = 1;
  std::size_t avalanches = 0, clogs = 0, out = 0;
  Packing p;
  for (auto _ : state) {
    state.PauseTiming();
    p = stored;
    state.ResumeTiming();
    const silo::Sequence_result r = silo::run_avalanche_sequence(p, o);
    avalanches = r.avalanches.size();
    clogs = r.clogs();
    out = stored.size() - p.size();
    benchmark::DoNotOptimize(p.x.data());
  }
  state.counters["avalanches"] = static_cast<double>(avalanches);
  state.counters["clogs"] = static_cast<double>(clogs);
  state.counters["disks_out"] = static_cast<double>(out);
}
BENCHMARK(BM_avalanche_sequence)->Unit(benchmark::kSecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
