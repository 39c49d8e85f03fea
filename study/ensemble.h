// Steady-state ensembles by tapping (SPEC section 3): independent chains, one per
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
#include "core/scenes.h"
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

struct Ensemble_protocol {
  Tap_options tap;  // amplitude is set per chain
  std::int64_t equilibration_taps = 1000;
  std::int64_t production_taps = 5000;
  std::int64_t save_every = 10;
  // Taps between checkpoints during equilibration (production checkpoints at
  // every stored deposit); 0 means save_every.
  std::int64_t checkpoint_every = 0;
  double bulk_margin = 2.0;
  std::uint64_t seed = 1;

  std::int64_t total_taps() const { return equilibration_taps + production_taps; }
  // Production taps E+1..E+P; stored if (tap - E) is a multiple of save_every.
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
};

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

// Continues `state` until the protocol's last tap, or until stop_requested, or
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
