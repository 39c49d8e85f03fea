// Steady-state ensembles by tapping (docs/protocol.md section 3): independent chains, one per
// (amplitude, replica), each starting from an initial deposit, then
// `equilibration_taps` taps to reach the steady state and `production_taps`
// taps of which every `save_every`-th deposit is stored. The packing fraction
// (bulk window and global, analysis/packing_fraction.h) of every deposit is
// recorded.
//
// Guarantees:
//  - No I/O here: the caller gets every stored deposit, every tap record and
//    every checkpoint through callbacks (study/ensemble_folder.h writes the folder).
//  - A chain's random numbers come only from its own Rng stream, derived from
//    (seed, amplitude, replica) by chain_stream(); chains run in parallel with
//    OpenMP and the results are identical for every thread count.
//  - A chain resumed from a Chain_state given by the checkpoint callback (its
//    packing, Rng state, tap count and history) continues exactly as the
//    uninterrupted chain would: the state holds everything the next tap uses.
//  - Callbacks run on the chain's thread; callbacks of different chains may run
//    concurrently, those of one chain never do.
#pragma once
#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/packing.h"
#include "core/random.h"
#include "core/size_distributions.h"
#include "core/tapping.h"

namespace silo::study {

struct Chain_id {
  double amplitude = 1.1;
  int replica = 0;
  std::size_t index = 0;  // position in the ensemble's chain list (amplitude-major)
};

// Rng stream of a chain: a hash of the amplitude's bits and the replica, so
// adding an amplitude or a replica does not change the other chains.
std::uint64_t chain_stream(double amplitude, int replica);

struct Tap_record {
  std::int64_t tap = 0;   // 0 = the initial deposit
  double phi_bulk = 0;    // bulk_packing_fraction (NaN if the window is empty)
  double phi_global = 0;  // global_packing_fraction
};

Tap_record measure_deposit(const Packing& packing, std::int64_t tap, double bulk_margin);

// How long a chain equilibrates, which deposits it stores and when it stops
// (docs/statistics.md, "Protocol options"):
//  - equilibration fixed: production starts at tap equilibration_taps + 1;
//    automatic: every save_every taps the chain checks its history
//    (analysis::check_equilibration: the region from the detected t0 is
//    stationary with enough effective samples, or frozen) and starts production
//    at the next tap; equilibration_taps is then the cap;
//  - store every: deposits production_start - 1 + k save_every; decorrelated:
//    the next deposit max(save_every, ceil(g)) taps after the last one, g the
//    statistical inefficiency per tap of phi_bulk since the equilibrated start;
//  - target_sem > 0: production stops at the first stored deposit where the
//    corrected SEM of the stored phi_bulk is at most target_sem (with at least
//    20 effective samples); production_taps is then the cap.
// Every decision depends only on the chain's own history, so it is the same
// whatever the thread count and after a resume.
// Equilibration "auto": effective samples the region from t0 needs, and the
// least cap of the detection; target_sem: effective samples before stopping.
inline constexpr double auto_equilibration_n_eff = 50;
inline constexpr std::int64_t min_auto_equilibration_taps = 20;
inline constexpr double target_sem_n_eff = 20;

struct Ensemble_protocol {
  enum class Equilibration { fixed, automatic };
  enum class Store { every, decorrelated };
  // The taps' settings but the amplitude, which is the chain's (tap_options).
  int mc_sweeps = 20;              // Monte Carlo sweeps per tap
  Deposition_options deposition;  // engine settings of the redepositions
  std::int64_t equilibration_taps = 1000;
  std::int64_t production_taps = 5000;
  std::int64_t save_every = 10;
  Equilibration equilibration = Equilibration::fixed;
  Store store = Store::every;
  double target_sem = 0;  // 0 = no target
  // Taps between checkpoints during equilibration (production checkpoints at
  // every stored deposit); 0 means save_every.
  std::int64_t checkpoint_every = 0;
  double bulk_margin = 2.0;
  std::uint64_t seed = 1;

  // The options of a tap of a chain at `amplitude`.
  Tap_options tap_options(double amplitude) const { return {amplitude, mc_sweeps, deposition}; }
  // The most taps a chain makes (equilibration and production at their caps).
  std::int64_t total_taps() const { return equilibration_taps + production_taps; }
  // Whether every chain follows the fixed schedule (fixed equilibration, every
  // save_every-th deposit stored, no target): then the stored taps are known in advance.
  bool is_fixed_schedule() const {
    return equilibration == Equilibration::fixed && store == Store::every && !(target_sem > 0);
  }
  // The fixed schedule: production taps E+1..E+P; stored if (tap - E) is a
  // multiple of save_every. (Any schedule: Chain_state::stored.)
  bool is_stored_tap(std::int64_t tap) const;
  // Throws silo::Error naming the offending value.
  void validate() const;
};

// How a chain starts: from a copy of `packing` if given (deposited first, which
// leaves a stable deposit unchanged), else from a random filling of `n` disks of
// radius `radius` in `container` deposited with the chain's stream.
struct Chain_start {
  std::optional<Packing> packing;
  std::size_t n = 1500;
  Container container;
  double radius = 0.5;
  double fill_fraction = 0.3;
  // Size distribution of the filling (its n, width and seed are not used: the
  // chain's own stream draws the radii); absent = every disk of `radius`.
  std::optional<Filling_spec> sizes;
};

struct Chain_state {
  Packing packing;  // the deposit after `taps_done` taps
  Rng::State rng{};
  std::int64_t taps_done = 0;
  std::vector<Tap_record> history;  // records of taps 0..taps_done
  // The protocol's decisions so far (Ensemble_protocol):
  std::int64_t production_start = 0;  // first production tap; 0 while equilibrating
  std::int64_t stats_start = 0;       // first tap of the equilibrated history (detected t0)
  std::int64_t next_store = 0;        // the next tap to store (production only)
  std::vector<std::int64_t> stored;   // taps of the deposits stored so far
  bool ended = false;                 // production is over (its cap, or target_sem reached)
};

// The decisions of a chain that followed the fixed schedule up to taps_done
// (for checkpoints written before the decisions were recorded).
void fixed_schedule_decisions(Chain_state& state, const Ensemble_protocol& protocol);

// The initial deposit (tap 0) of a chain, with its record in the history.
Chain_state initial_chain_state(const Chain_id& chain, const Ensemble_protocol& protocol, const Chain_start& start);

struct Chain_callbacks {
  std::function<void(const Chain_id&, const Tap_record&)> tap_done;
  // A production deposit to store (its metadata holds amplitude, replica, tap, seed).
  std::function<void(const Chain_id&, const Packing&, const Tap_record&)> deposit_stored;
  // State to resume from; called after the initial deposit, after every stored
  // deposit (after deposit_stored), every checkpoint_every taps of
  // equilibration, at the end and when the chain stops early.
  std::function<void(const Chain_id&, const Chain_state&)> checkpoint;
  // Polled between taps; true stops the chain (after a checkpoint).
  std::function<bool()> stop_requested;
};

enum class Chain_status { finished, stopped };

// Continues `state` until its production ends, or until stop_requested, or
// until `max_taps` taps were done in this call (if >= 0; a test hook that
// behaves as a stop request).
Chain_status run_chain(const Chain_id& chain, Chain_state& state, const Ensemble_protocol& protocol,
                       const Chain_callbacks& callbacks, std::int64_t max_taps = -1);

// The chains of an ensemble: amplitude-major, replicas 0..replicas-1.
std::vector<Chain_id> ensemble_chains(const std::vector<double>& amplitudes, int replicas);

// Runs every chain (in parallel over `threads`, 0 = OpenMP default), each from
// `resume(chain)` if that returns a state, else from its initial deposit.
// Returns one status per chain; an exception in any chain stops the others at
// their next tap and is rethrown.
std::vector<Chain_status> run_ensemble(const std::vector<Chain_id>& chains, const Ensemble_protocol& protocol,
                                       const Chain_start& start,
                                       const std::function<std::optional<Chain_state>(const Chain_id&)>& resume,
                                       const Chain_callbacks& callbacks, int threads, std::int64_t max_taps = -1);

}  // namespace silo::study
