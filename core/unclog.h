// Sequences of avalanches from one fill (docs/clogging.md, docs/model.md
// "Unclogging"): open the outlet, let the bed flow until an arch clogs it,
// unclog it with a shake, let it flow until the next clog, and so on.
//
// Unclogging protocols:
//  - tap: the tapping protocol's shake of the whole bed (expansion of every y by
//    A, Monte Carlo sweeps with steps up to A - 1) with the outlet open, then
//    every support is cleared and the flow goes on (discharge()).
//  - local: the same Monte Carlo sweeps applied only to the disks whose center
//    lies within `radius` of the outlet's centre (W/2, 0), without the
//    expansion; the rest keeps its place and its supports, except those that
//    rested on a disk that moved or left (the engine's release rule).
// A Monte Carlo move over the open outlet: the base is absent there; a move
// whose new center lies over the opening below the base level (y < r) and
// overlaps no disk takes the disk out of the silo (it counts in the avalanche).
//
// Guarantees:
//  - Disks are conserved: initial = remaining + the sum of the avalanche sizes.
//  - Deterministic: the unclogging shakes draw from their own stream
//    Rng(seed, unclog_stream(kind)), the flow after the k-th unclogging attempt
//    (k = 0: the opening) from discharge_seed(seed, k); the same input and
//    options give the same sequence, whatever the thread count.
//  - Every state after a clog is a stable packing (the end of a discharge).
//  - Pure: no I/O; a stop flag (Deposition_options::stop) interrupts within a sweep.
#pragma once
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/deposition.h"
#include "core/packing.h"
#include "core/random.h"
#include "core/validate.h"

namespace silo {

enum class Unclog_kind { tap, local };
const char* to_string(Unclog_kind kind);
// "tap" | "local"; throws silo::Error naming `what` otherwise.
Unclog_kind parse_unclog_kind(const std::string& name, const std::string& what);

struct Unclog_options {
  Unclog_kind kind = Unclog_kind::tap;
  double amplitude = 1.5;  // A > 1: expansion (tap) and largest Monte Carlo step A - 1 (both)
  double radius = 0;       // local: disks within this distance of (W/2, 0); 0: aperture + 1
  int mc_sweeps = 20;      // Monte Carlo sweeps per unclogging attempt
};

// The radius a local shake uses: options.radius, or aperture + 1 when it is 0.
double unclog_radius(const Unclog_options& options, double aperture);

// Throws silo::Error naming the value (amplitude as a tap's, radius >= 0 and
// finite, mc_sweeps >= 0) as unclog_amplitude, unclog_radius, unclog_sweeps in `style`.
void validate_unclog_options(const Unclog_options& options, Parameter_style style);

struct Unclog_stats {
  std::size_t shaken = 0;  // disks the Monte Carlo moved (tried): all, or those within the radius
  std::int64_t mc_trials = 0, mc_accepted = 0;
  std::vector<int> removed;  // ids (in the packing given) of the disks that left during the shake, in order
};

// The random stream of an unclogging protocol.
std::uint64_t unclog_stream(Unclog_kind kind);

// One unclogging shake of a clogged packing (container.aperture > 0) in place:
// after it, the disks that left are erased (survivors renumbered in order) and
// the supports are those the flow must start from (see above), so that
// deposit()/discharge() continues the flow.
Unclog_stats unclog(Packing& packing, const Unclog_options& options, Rng& rng,
                    const std::atomic<bool>* stop = nullptr);

struct Avalanche {
  std::size_t index = 0;           // 1, 2, ...; 1 is the opening of the outlet under the deposit
  std::size_t size = 0;            // disks out: during the shakes and the flow
  std::size_t unclog_removed = 0;  // of which during the shakes
  int attempts = 0;                // unclogging attempts before a disk left (0 for the opening)
  bool clogged = false;            // the flow ended with a disk over the outlet
  std::size_t remaining = 0;       // disks in the silo after the avalanche
  std::int64_t mc_trials = 0, mc_accepted = 0;
  Deposition_stats flow;  // summed over the attempts
};

enum class Sequence_end { clogs, emptied, stuck };
const char* to_string(Sequence_end end);

struct Sequence_options {
  double aperture = 3.0;
  Unclog_options unclog;
  std::int64_t max_clogs = 100;  // K: the sequence ends at the K-th clog
  // Attempts of one unclogging after which the sequence gives up (end = stuck):
  // an attempt after which no disk left is repeated (the arch resisted).
  int max_attempts = 100;
  std::uint64_t seed = 1;
  Deposition_options deposition;  // engine settings of the flows (its seed is replaced)
};

struct Sequence_result {
  std::vector<Avalanche> avalanches;
  Sequence_end end = Sequence_end::clogs;
  std::size_t clogs() const;
};

// Runs the sequence on `packing` in place (a deposit; its aperture is set to
// options.aperture). `after` is called after every avalanche with the packing
// as it ended (the clogged state, or the emptied silo); it may throw to stop.
Sequence_result run_avalanche_sequence(Packing& packing, const Sequence_options& options,
                                       const std::function<void(const Avalanche&, const Packing&)>& after = {});

}  // namespace silo
