// Discharge benchmarks (docs/performance-tapping.md): one discharge of the
// reference deposit (N = 1500, W = 24.78, random filling, seed 1) at D = 2.5,
// and the same for a 6000-disk silo of the same width, reported per removed
// disk so that the cost of the static bulk far above the outlet shows; plus the
// engine's fixed cost on a packing that is already stable (setup, one sweep).
// And the flow (docs/performance.md, "Discharges"): the CPU per disk out over
// the discharges at D = 2.75 of ten A = 2.0 deposits of the reference scene, by
// the engine and by plain delta stepping of the same model in the same run
// (every unstable disk moved every sweep, each move a query of the index and a
// full event search: the engine without its accelerators), whose results are
// checked to be the engine's.
//   build/bin/bench_discharge --benchmark_filter=flow --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "core/deposition.h"
#include "core/discharge.h"
#include "core/filling.h"
#include "core/tapping.h"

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

// Ten A = 2.0 deposits of the reference scene: the reference deposit (seed 1)
// tapped 20 times at A = 2.0, then every 10th of 100 taps (as silo run stores them).
const std::vector<Packing>& flow_deposits() {
  static const std::vector<Packing> deposits = [] {
    std::vector<Packing> out;
    Packing p = reference_deposit(1500, 1);
    silo::Tap_options o;
    o.amplitude = 2.0;
    silo::Rng rng(11, 0);
    for (int k = 0; k < 20; ++k) silo::tap(p, o, rng);
    for (int k = 1; k <= 100; ++k) {
      silo::tap(p, o, rng);
      if (k % 10 == 0) out.push_back(p);
    }
    return out;
  }();
  return deposits;
}
constexpr double flow_aperture = 2.75;

// Plain delta stepping of discharge k of the flow deposits: the disks unstable at the start of a
// sweep, lowest center first (then id), each moved once by the engine's rules (Single_stepper:
// no lock-step group, no near lists, no certificates), until none is. Returns the disks out;
// gone: which ones (p keeps them).
std::size_t plain_discharge(Packing& p, std::size_t k, std::vector<char>* gone = nullptr) {
  p.container.aperture = flow_aperture;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.s1[i] == silo::support_base && p.container.is_over_aperture(p.x[i])) p.s1[i] = p.s2[i] = silo::support_none;
  silo::Single_stepper stepper(p, silo::ensemble_discharge_options({}, 1, k));
  std::vector<std::pair<double, int>> movers;
  while (true) {
    movers.clear();
    for (std::size_t i = 0; i < p.size(); ++i) {
      const int id = static_cast<int>(i);
      const bool rests = p.s1[i] == silo::support_base || (p.s1[i] != silo::support_none && p.s2[i] != silo::support_none);
      if (!rests && !stepper.removed(id)) movers.emplace_back(p.y[i], id);
    }
    if (movers.empty()) break;
    std::sort(movers.begin(), movers.end());
    for (const auto& m : movers) stepper.step(m.second);
  }
  std::size_t out = 0;
  if (gone) gone->assign(p.size(), 0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const bool r = stepper.removed(static_cast<int>(i));
    out += r;
    if (gone) (*gone)[i] = r;
  }
  return out;
}

// Plain delta stepping of discharge k ends where the engine's does (the survivors' positions).
bool plain_matches_engine(std::size_t k) {
  Packing a = flow_deposits()[k], b = a;
  silo::discharge(a, flow_aperture, silo::ensemble_discharge_options({}, 1, k));
  std::vector<char> gone;
  plain_discharge(b, k, &gone);
  std::size_t m = 0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (gone[i]) continue;
    if (m >= a.size() || a.x[m] != b.x[i] || a.y[m] != b.y[i]) return false;
    ++m;
  }
  return m == a.size();
}

// Arg: 1 the engine, 0 plain delta stepping. Counters: disks out, moves and CPU per disk out.
void BM_discharge_flow(benchmark::State& state) {
  const bool engine = state.range(0) != 0;
  const std::vector<Packing>& deposits = flow_deposits();
  double out = 0, moves = 0, falls = 0, rolls = 0, certified = 0;
  for (auto _ : state) {
    for (std::size_t k = 0; k < deposits.size(); ++k) {
      state.PauseTiming();
      Packing p = deposits[k];
      state.ResumeTiming();
      if (engine) {
        const silo::Discharge_result r = silo::discharge(p, flow_aperture, silo::ensemble_discharge_options({}, 1, k));
        out += static_cast<double>(r.avalanche());
        moves += static_cast<double>(r.stats.total_moves());
        falls += static_cast<double>(r.stats.falls);
        rolls += static_cast<double>(r.stats.rolls);
        certified += static_cast<double>(r.stats.certified_rolls);
      } else {
        out += static_cast<double>(plain_discharge(p, k));
      }
    }
  }
  if (!engine)
    for (std::size_t k = 0; k < deposits.size(); ++k)
      if (!plain_matches_engine(k)) state.SkipWithError("plain delta stepping differs from the engine");
  const double it = static_cast<double>(state.iterations());
  state.counters["out"] = out / it;
  if (engine) {
    state.counters["moves_per_out"] = moves / out;
    state.counters["falls_per_out"] = falls / out;
    state.counters["rolls_per_out"] = rolls / out;
    state.counters["cert_rolls"] = rolls > 0 ? certified / rolls : 0.0;
  }
  state.counters["cpu_per_out"] = benchmark::Counter(out, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_discharge_flow)->Arg(1)->Arg(0)->ArgNames({"engine"})->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
