// Tapping (docs/protocol.md section 3): one tap expands the deposit vertically by the
// amplitude A (every center's y, measured from the base y = 0, is multiplied by
// A), shakes it with Monte Carlo sweeps of random displacements that never
// create an overlap, then clears every support and deposits again with the
// engine (core/deposition.h).
//
// Guarantees:
//  - A tap keeps every disk (same ids, same radii); the container must be closed
//    (no aperture), so the redeposition removes nothing.
//  - A Monte Carlo move is accepted only if the disk ends with no overlap with
//    any other disk (center distance >= r_i + r_j), inside the walls
//    (r <= x <= W - r; x wraps instead when the container is periodic) and above
//    the base (y >= r), and in a hopper or with obstacles at least r from each
//    hopper wall's line and clear of every obstacle (core/mc_index.h, Mc_walls).
//    Pairs already closer than contact (rounding of the
//    deposit's contacts) are never pushed closer: every move that ends closer
//    than contact is rejected.
//  - Deterministic: the result depends only on the packing, the options and the
//    state of the Rng given (which the tap advances). No I/O, no printing.
#pragma once
#include <cstddef>
#include <cstdint>

#include "core/deposition.h"
#include "core/packing.h"
#include "core/random.h"

namespace silo {

struct Tap_options {
  double amplitude = 1.1;  // A > 1, finite
  int mc_sweeps = 20;      // M >= 0 Monte Carlo sweeps per tap
  // Engine settings of the redeposition. Its `seed` is replaced, tap by tap, by
  // a number drawn from the tap's Rng, so every tap breaks ties independently.
  Deposition_options deposition;
};

struct Tap_stats {
  std::int64_t mc_trials = 0;
  std::int64_t mc_accepted = 0;
  Deposition_stats deposition;
};

// Throws silo::Error naming the offending value if the options cannot be used.
void validate_tap_options(const Tap_options& options);

// Multiplies every center's y by `amplitude` (docs/protocol.md section 3: y measured from the base).
void expand_vertically(Packing& packing, double amplitude);

// The expansion of a tap in the packing's container (docs/model.md, "Tapping a hopper
// or obstacles"): expand_vertically without obstacles (a hopper's walls only move
// away from a disk that rises); with obstacles, which do not move and are not
// expanded, the disks are placed in the order of their heights (ties: id) at A y
// unless that overlaps an obstacle or a disk already placed off its A y, and
// then at the free height on their vertical nearest to A y and not below y.
void expand_in_container(Packing& packing, double amplitude);

// Largest radius of the packing (0 if empty).
double max_radius(const Packing& packing);

// One full tap: expansion, options.mc_sweeps sweeps with max_step A - 1,
// supports cleared, deposition.
Tap_stats tap(Packing& packing, const Tap_options& options, Rng& rng);

// tap() without validate_tap_options: for the taps of one chain, whose options
// the caller validated once (study/ensemble.h run_chain). The same results.
Tap_stats tap_validated(Packing& packing, const Tap_options& options, Rng& rng);

}  // namespace silo
