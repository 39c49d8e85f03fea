#include "study/ensemble.h"

#include <omp.h>

#include <bit>
#include <cmath>
#include <exception>
#include <mutex>

#include "analysis/packing_fraction.h"
#include "analysis/statistics.h"
#include "core/check.h"
#include "core/error.h"
#include "core/filling.h"
#include "core/format.h"
#include "core/validate.h"

namespace silo::study {

namespace {
std::uint64_t mix64(std::uint64_t x) {
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}
}  // namespace

std::uint64_t chain_stream(double amplitude, int replica) {
  // Stream 0 and 1 are used by `silo tap` and `silo deposit`; chains start at 2^32.
  return (std::uint64_t{1} << 32) + mix64(std::bit_cast<std::uint64_t>(amplitude) ^
                                          mix64(static_cast<std::uint64_t>(replica) + 0x632BE59BD9B4E019ull));
}

Tap_record measure_deposit(const Packing& p, std::int64_t tap, double bulk_margin) {
  return {tap, bulk_packing_fraction(p, bulk_margin), global_packing_fraction(p)};
}

bool Ensemble_protocol::is_stored_tap(std::int64_t t) const {
  return t > equilibration_taps && t <= total_taps() && (t - equilibration_taps) % save_every == 0;
}

void Ensemble_protocol::validate() const {
  require_non_negative_count(mc_sweeps, "mc_sweeps");
  require_delta(deposition.delta, "delta");
  require_non_negative_count(equilibration_taps, "equilibration_taps");
  require_stored_deposits(production_taps, save_every, "production_taps", "save_every");
  require_non_negative_count(checkpoint_every, "checkpoint_every");
  require_non_negative(bulk_margin, "bulk_margin");
  require_non_negative(target_sem, "target_sem");  // 0 = no target
  if (equilibration == Equilibration::automatic && equilibration_taps < min_auto_equilibration_taps)
    throw Error("equilibration_taps = " + std::to_string(equilibration_taps) +
                " must be >= " + std::to_string(min_auto_equilibration_taps) +
                " with equilibration = \"auto\" (they are the cap of the detection)");
}

namespace {

// phi_bulk of the history from tap `from` on (finite values: an empty bulk window is NaN).
std::vector<double> phi_history(const Chain_state& s, std::int64_t from) {
  std::vector<double> v;
  for (const Tap_record& r : s.history)
    if (r.tap >= from && std::isfinite(r.phi_bulk)) v.push_back(r.phi_bulk);
  return v;
}

// Taps to the next stored deposit after tap t.
std::int64_t store_spacing(const Chain_state& s, const Ensemble_protocol& p) {
  if (p.store == Ensemble_protocol::Store::every) return p.save_every;
  return analysis::decorrelated_spacing(phi_history(s, s.stats_start), p.save_every);
}

// Production starts at the tap after the last one done: the start of the
// equilibrated history is the t0 detected on it (docs/statistics.md).
void begin_production(Chain_state& s, const Ensemble_protocol& p) {
  const std::int64_t t = s.taps_done;
  s.production_start = t + 1;
  std::vector<double> phi;
  std::vector<std::int64_t> taps;
  for (const Tap_record& r : s.history)
    if (std::isfinite(r.phi_bulk)) {
      phi.push_back(r.phi_bulk);
      taps.push_back(r.tap);
    }
  s.stats_start = phi.empty() ? 0 : taps[analysis::detect_equilibration(phi).t0];
  s.next_store = t + store_spacing(s, p);
}

}  // namespace

void fixed_schedule_decisions(Chain_state& s, const Ensemble_protocol& p) {
  if (!p.is_fixed_schedule())
    throw Error("a chain without recorded protocol decisions can only resume the fixed schedule");
  s.production_start = s.taps_done >= p.equilibration_taps ? p.equilibration_taps + 1 : 0;
  s.stats_start = 0;
  s.stored.clear();
  for (std::int64_t t = p.equilibration_taps + p.save_every; t <= s.taps_done; t += p.save_every) s.stored.push_back(t);
  s.next_store = p.equilibration_taps + p.save_every * static_cast<std::int64_t>(s.stored.size() + 1);
  s.ended = s.taps_done >= p.total_taps();
}

static void label(Packing& p, const Chain_id& c, const Ensemble_protocol& protocol, std::int64_t tap) {
  p.set_meta("amplitude", format_double(c.amplitude));
  p.set_meta("replica", std::to_string(c.replica));
  p.set_meta("tap", std::to_string(tap));
  p.set_meta("seed", std::to_string(protocol.seed));
}

Chain_state initial_chain_state(const Chain_id& chain, const Ensemble_protocol& protocol, const Chain_start& start) {
  Rng rng(protocol.seed, chain_stream(chain.amplitude, chain.replica));
  Chain_state s;
  if (start.packing) {
    s.packing = *start.packing;
  } else {
    Filling_options fill;
    fill.packing_fraction = start.fill_fraction;
    fill.clearance = 2 * protocol.deposition.delta + 1e-6;
    std::vector<double> radii(start.n, start.radius);
    if (start.sizes) {
      Filling_spec sizes = *start.sizes;
      sizes.n = start.n;
      radii = filling_radii(sizes, rng);
    }
    s.packing = random_filling(start.container, radii, fill, rng);
  }
  Deposition_options d = protocol.deposition;
  d.seed = rng.next();
  const Deposition_result res = deposit(s.packing, d);
  if (!res.removed.empty()) throw Error("the initial deposit lost disks through an aperture");
  label(s.packing, chain, protocol, 0);
  s.rng = rng.state();
  s.taps_done = 0;
  s.history.push_back(measure_deposit(s.packing, 0, protocol.bulk_margin));
  if (protocol.equilibration == Ensemble_protocol::Equilibration::fixed && protocol.equilibration_taps == 0)
    begin_production(s, protocol);
  s.ended = protocol.total_taps() == 0;
  return s;
}

Chain_status run_chain(const Chain_id& chain, Chain_state& state, const Ensemble_protocol& protocol,
                       const Chain_callbacks& cb, std::int64_t max_taps) {
  const Tap_options options = protocol.tap_options(chain.amplitude);
  validate_tap_options(options);  // once for the chain: its taps use tap_validated
  const std::int64_t checkpoint_every = protocol.checkpoint_every > 0 ? protocol.checkpoint_every : protocol.save_every;
  Rng rng;
  rng.set_state(state.rng);
  std::int64_t done_here = 0;
  using Eq = Ensemble_protocol::Equilibration;
  while (!state.ended) {
    if ((cb.stop_requested && cb.stop_requested()) || (max_taps >= 0 && done_here >= max_taps)) {
      if (cb.checkpoint) cb.checkpoint(chain, state);
      return Chain_status::stopped;
    }
    tap_validated(state.packing, options, rng);
    ++done_here;
    const std::int64_t t = ++state.taps_done;
    state.rng = rng.state();
    label(state.packing, chain, protocol, t);
    const Tap_record rec = measure_deposit(state.packing, t, protocol.bulk_margin);
    state.history.push_back(rec);
    if (cb.tap_done) cb.tap_done(chain, rec);
    const bool equilibrating = state.production_start == 0;
    bool stored = false;
    if (equilibrating) {
      if (protocol.equilibration == Eq::fixed) {
        if (t >= protocol.equilibration_taps) begin_production(state, protocol);
      } else if (t >= protocol.equilibration_taps ||
                 (t % protocol.save_every == 0 &&
                  analysis::check_equilibration(phi_history(state, 0), auto_equilibration_n_eff).equilibrated)) {
        begin_production(state, protocol);
      }
    } else {
      if (t == state.next_store) {
        stored = true;
        state.stored.push_back(t);
        if (cb.deposit_stored) cb.deposit_stored(chain, state.packing, rec);
        if (protocol.target_sem > 0) {
          std::vector<double> phi;
          std::size_t k = 0;
          for (const Tap_record& r : state.history)
            if (k < state.stored.size() && r.tap == state.stored[k]) {
              ++k;
              if (std::isfinite(r.phi_bulk)) phi.push_back(r.phi_bulk);
            }
          state.ended = analysis::is_target_sem_reached(phi, protocol.target_sem, target_sem_n_eff);
        }
        state.next_store = t + store_spacing(state, protocol);
      }
      if (t >= state.production_start - 1 + protocol.production_taps) state.ended = true;
    }
    if (t >= protocol.total_taps()) state.ended = true;
    const bool due = stored || (equilibrating && t % checkpoint_every == 0) || state.ended;
    if (due && cb.checkpoint) cb.checkpoint(chain, state);
  }
  return Chain_status::finished;
}

std::vector<Chain_id> ensemble_chains(const std::vector<double>& amplitudes, int replicas) {
  std::vector<Chain_id> chains;
  for (double a : amplitudes)
    for (int r = 0; r < replicas; ++r) chains.push_back({a, r, chains.size()});
  return chains;
}

std::vector<Chain_status> run_ensemble(const std::vector<Chain_id>& chains, const Ensemble_protocol& protocol,
                                       const Chain_start& start,
                                       const std::function<std::optional<Chain_state>(const Chain_id&)>& resume,
                                       const Chain_callbacks& callbacks, int threads, std::int64_t max_taps) {
  protocol.validate();
  for (const Chain_id& c : chains) require_amplitude(c.amplitude, "amplitude");
  std::vector<Chain_status> status(chains.size(), Chain_status::stopped);
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  Chain_callbacks cb = callbacks;
  cb.stop_requested = [&] { return failed.load() || (callbacks.stop_requested && callbacks.stop_requested()); };
  const int n = static_cast<int>(chains.size());
  const int team = threads > 0 ? threads : omp_get_max_threads();
#pragma omp parallel for schedule(dynamic, 1) num_threads(team)
  for (int k = 0; k < n; ++k) {
    const Chain_id& chain = chains[static_cast<std::size_t>(k)];
    try {
      if (cb.stop_requested()) continue;
      std::optional<Chain_state> state = resume ? resume(chain) : std::nullopt;
      if (!state) {
        state = initial_chain_state(chain, protocol, start);
        if (cb.checkpoint) cb.checkpoint(chain, *state);
      }
      status[static_cast<std::size_t>(k)] = run_chain(chain, *state, protocol, cb, max_taps);
    } catch (...) {
      std::lock_guard lock(error_mutex);
      if (!error) error = std::current_exception();
      failed = true;
    }
  }
  if (error) std::rethrow_exception(error);
  return status;
}

}  // namespace silo::study
