#include "study/ensemble.h"

#include <omp.h>

#include <bit>
#include <cmath>
#include <exception>
#include <mutex>

#include "analysis/packing_fraction.h"
#include "core/check.h"
#include "core/error.h"
#include "core/filling.h"
#include "core/io/atomic_file.h"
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
  validate_tap_options(tap);
  require_non_negative_count(equilibration_taps, "equilibration_taps");
  require_stored_deposits(production_taps, save_every, "production_taps", "save_every");
  require_non_negative_count(checkpoint_every, "checkpoint_every");
  require_non_negative(bulk_margin, "bulk_margin");
}

static void label(Packing& p, const Chain_id& c, const Ensemble_protocol& protocol, std::int64_t tap) {
  p.set_meta("amplitude", io::format_double(c.amplitude));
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
    fill.clearance = 2 * protocol.tap.deposition.delta + 1e-6;
    std::vector<double> radii(start.n, start.radius);
    if (start.sizes) {
      Filling_spec sizes = *start.sizes;
      sizes.n = start.n;
      radii = filling_radii(sizes, rng);
    }
    s.packing = random_filling(start.container, radii, fill, rng);
  }
  Deposition_options d = protocol.tap.deposition;
  d.seed = rng.next();
  const Deposition_result res = deposit(s.packing, d);
  if (!res.removed.empty()) throw Error("the initial deposit lost disks through an aperture");
  label(s.packing, chain, protocol, 0);
  s.rng = rng.state();
  s.taps_done = 0;
  s.history.push_back(measure_deposit(s.packing, 0, protocol.bulk_margin));
  return s;
}

Chain_status run_chain(const Chain_id& chain, Chain_state& state, const Ensemble_protocol& protocol,
                       const Chain_callbacks& cb, std::int64_t max_taps) {
  Tap_options options = protocol.tap;
  options.amplitude = chain.amplitude;
  const std::int64_t checkpoint_every = protocol.checkpoint_every > 0 ? protocol.checkpoint_every : protocol.save_every;
  Rng rng;
  rng.set_state(state.rng);
  std::int64_t done_here = 0;
  while (state.taps_done < protocol.total_taps()) {
    if ((cb.stop_requested && cb.stop_requested()) || (max_taps >= 0 && done_here >= max_taps)) {
      if (cb.checkpoint) cb.checkpoint(chain, state);
      return Chain_status::stopped;
    }
    tap(state.packing, options, rng);
    ++done_here;
    const std::int64_t t = ++state.taps_done;
    state.rng = rng.state();
    label(state.packing, chain, protocol, t);
    const Tap_record rec = measure_deposit(state.packing, t, protocol.bulk_margin);
    state.history.push_back(rec);
    if (cb.tap_done) cb.tap_done(chain, rec);
    const bool stored = protocol.is_stored_tap(t);
    if (stored && cb.deposit_stored) cb.deposit_stored(chain, state.packing, rec);
    const bool due =
        stored || (t <= protocol.equilibration_taps && t % checkpoint_every == 0) || t == protocol.total_taps();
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
  for (const Chain_id& c : chains) {
    Tap_options o = protocol.tap;
    o.amplitude = c.amplitude;
    validate_tap_options(o);
  }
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
