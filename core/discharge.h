// Discharge through a centered aperture in the base (docs/protocol.md section 4): from a
// stored deposit, open an aperture of width D and let the pseudo-dynamics of
// docs/protocol.md section 2 run until every remaining disk is stable.
//
// Guarantees:
//  - The aperture is the open interval (W/2 - D/2, W/2 + D/2) of the base line
//    (Container::is_over_aperture); its edges are never obstacles. A disk on the
//    base whose center lies over it loses the base support and falls through; a
//    disk over it whose center drops below y = r is removed at once (the engine).
//  - Disks are conserved: remaining + removed = initial.
//  - Deterministic: the same deposit, aperture and options (seed included) give
//    the same result; an ensemble gives byte-identical results for any thread
//    count (each deposit gets its own seed from (seed, deposit index)).
//  - Pure: no I/O, no printing. File handling lives in study/discharge_folder.h.
#pragma once
#include <cstdint>
#include <vector>

#include "core/deposition.h"
#include "core/packing.h"

namespace silo {

struct Discharge_result {
  double aperture = 0;             // width D of the opening
  std::size_t initial = 0;         // disks before the discharge
  std::vector<int> removed;        // ids (in the deposit given) of the disks that left, in order of leaving
  std::vector<int> over_aperture;  // ids (in the final packing) of the disks whose center lies over the aperture
  bool clogged = false;            // some remaining disk's center lies over the aperture (an arch blocks it)
  Deposition_stats stats;          // work done by the engine

  std::size_t avalanche() const { return removed.size(); }  // avalanche size: disks removed
  std::size_t remaining() const { return initial - removed.size(); }
};

// Throws silo::Error naming the value unless 0 < aperture < width (finite).
void validate_aperture(double aperture, double width);

// Discharges `packing` (a stored deposit) in place through a centered aperture of width `aperture`:
// sets container.aperture, releases the disks resting on the base over the
// opening, and deposits (docs/protocol.md section 4). On return `packing` holds the final
// arrangement with its supports (removed disks erased, survivors renumbered in
// order). Metadata is left as it was. Throws silo::Error on a bad aperture or if
// the engine stops making progress.
Discharge_result discharge(Packing& packing, double aperture, const Deposition_options& options);

// Ids of the disks whose center lies over the container's aperture.
std::vector<int> disks_over_aperture(const Packing& packing);

// Engine seed of discharge number `index` of an ensemble run with `seed`: an
// independent stream per deposit, so results do not depend on the schedule.
std::uint64_t discharge_seed(std::uint64_t seed, std::size_t index);

// Engine options of discharge number `index` of an ensemble: `options` with
// seed = discharge_seed(seed, index) and no progress callback.
Deposition_options ensemble_discharge_options(const Deposition_options& options, std::uint64_t seed, std::size_t index);

// Discharges every packing of `deposits` in place, in parallel over deposits
// (OpenMP, `threads` <= 0: the OpenMP default). Discharge k uses
// ensemble_discharge_options(options, seed, k). Results are in input order
// and identical for any thread count. If a discharge throws, the first error
// (lowest index) is rethrown after all ran.
std::vector<Discharge_result> discharge_all(std::vector<Packing>& deposits, double aperture,
                                            const Deposition_options& options, std::uint64_t seed, int threads = 0);

}  // namespace silo
