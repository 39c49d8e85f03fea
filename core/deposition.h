// Deposition by pseudo-dynamics (docs/protocol.md section 2): disks that are not stable move
// one at a time by falls and rolls of length delta until every remaining disk is
// on the base or held in equilibrium by two supports.
//
// Guarantees:
//  - Follows docs/protocol.md section 2 to the letter, including its three traps and the
//    documented sweep order (disks unstable at the start of a sweep, lowest
//    center first, one step each, states updated at once).
//  - Contacts are topology recorded when made; the tolerance policy is in
//    Tolerances (docs/tolerances.md). Decisions at the start of a step are by
//    distance within that tolerance; sign decisions use exact predicates.
//  - Free-falling disks move lazily in lock-step (positions y0 - k delta, the
//    same formula the eager move uses) until something that does not fall in
//    lock-step can reach them, so the lazy and eager runs give identical
//    packings (docs/model.md has the argument).
//  - The same options (seed included) give the same packing, on either index.
//  - With an aperture, disks leaving through it are removed and reported.
//  - A run that stops making progress throws silo::Error naming the disks.
#pragma once
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "core/packing.h"
#include "geometry/predicates.h"
#include "geometry/spatial_index.h"

namespace silo {

struct Tolerances {
  // Two disks (or a disk and a wall/base) whose gap is at most this are in
  // contact at the start of a step (diameters).
  double contact = 1e-10;
  // A motion goes "into" a touching obstacle when the cosine between the unit
  // motion and the unit direction to the obstacle exceeds this; below it the
  // motion is tangent or away and only a far crossing counts.
  double direction = 1e-9;
  // Crossings closer than this angle (radians) to the start of a roll from a
  // touching obstacle are the near crossing of a tangent contact, not an entry.
  double tangent_angle = 1e-6;
};

struct Deposition_progress {
  std::int64_t sweeps = 0;
  std::int64_t moves = 0;       // eager moves so far
  std::int64_t lazy_moves = 0;  // lock-step free-fall moves so far
  std::size_t unstable = 0;     // disks not yet stable
  std::size_t total = 0;        // disks remaining
};

struct Deposition_options {
  double delta = 0.0062;
  geo::Index_kind index = geo::Index_kind::grid;
  geo::Numeric_mode numeric = geo::Numeric_mode::filtered;
  Tolerances tolerances;
  // Free-falling disks move lazily in lock-step (false: every disk moves every
  // sweep, --eager; the same bits either way, docs/model.md "Lock-step free fall").
  bool lazy_free_fall = true;
  std::uint64_t seed = 1;  // random side for a disk exactly above its support
  // Sweeps in a row without any displacement before giving up with an error.
  std::int64_t max_idle_sweeps = 2000;
  // Called every `progress_every` sweeps (never from numeric kernels' inner loops).
  std::function<void(const Deposition_progress&)> progress;
  std::int64_t progress_every = 2000;
  // If set, checked once per sweep: when true, deposit() throws silo::Interrupted
  // (core/error.h) and the packing is left in an unspecified state. A long
  // discharge stops within a sweep of a Ctrl-C this way.
  const std::atomic<bool>* stop = nullptr;
};

struct Deposition_stats {
  std::int64_t sweeps = 0;
  std::int64_t moves = 0;  // eager moves (falls + rolls, including blocked ones)
  std::int64_t falls = 0;
  std::int64_t rolls = 0;
  std::int64_t lazy_moves = 0;  // falls done in lock-step
  // Of the rolls above, those done under a clearance certificate (without an
  // event search); diagnostics, written to no output.
  std::int64_t certified_rolls = 0;
  // Of those, the ones whose certificate watched disks near the roller.
  std::int64_t watched_rolls = 0;
  std::int64_t total_moves() const { return moves + lazy_moves; }
};

struct Deposition_result {
  Deposition_stats stats;
  // Ids (in the packing given) of disks removed through the aperture, in order.
  std::vector<int> removed;
};

// Deposits `packing` in place. Supports already recorded are kept (a disk with
// s1 = base, or two supports, is stable); all others move. Removed disks are
// erased from the packing at the end and the remaining ids renumbered (supports
// remapped), keeping the order of the survivors.
Deposition_result deposit(Packing& packing, const Deposition_options& options);

namespace detail {
class Engine_base;
}

// Moves single disks one step at a time with the engine's rules (lazy free fall
// off; the numeric mode of the options is honoured): for tests of individual
// moves and for diagnostics. The packing is updated in place after every step;
// removed disks stay in it (and are never moved again).
class Single_stepper {
 public:
  Single_stepper(Packing& packing, const Deposition_options& options);
  ~Single_stepper();
  void step(int i);  // no-op if i is stable or removed
  bool removed(int i) const;  // i has left through the aperture

 private:
  Deposition_options options_;
  std::unique_ptr<detail::Engine_base> engine_;
};

}  // namespace silo
