// Honest error bars of a study (docs/statistics.md): the statistics of the
// tapping chains of each amplitude, from analysis/statistics.h.
//
// Per amplitude, over its replicas (independent chains):
//  - the per-tap history of phi_bulk of every chain: the equilibration point t0
//    detected over the whole history, and the production region (from the
//    chain's first production tap) tested for steps, drifts and freezing, with
//    the positions of the stored deposits (a frozen bed); this gives the verdict
//    (stationary, drifting, frozen) and the warnings, one plain sentence each;
//  - the stored deposits (the values every mean of the study is over): for
//    phi_bulk, phi_global, the bed height, the fraction of disks in arches and,
//    per aperture, the avalanche size, the mean with its naive and its
//    correlation-corrected standard error, g and the effective sample size.
//
// Guarantees: results depend only on the values given (no I/O, no randomness);
// series with fewer than 2 finite values are reported as not analysed, never
// as stationary.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "analysis/statistics.h"

namespace silo::study {

// One observable over the stored deposits (or discharges) of one amplitude.
struct Observable_statistics {
  std::string name;                  // "phi_bulk", "phi_global", "bed_height", "fraction_in_arches", "avalanche"
  bool analysed = false;             // every replica had at least 2 finite values
  analysis::Replica_analysis stats;  // region: every stored value (they are all production)
};

// One tapping chain (replica) of one amplitude.
struct Chain_input {
  int replica = 0;
  std::int64_t production_start = 0;   // first production tap
  std::vector<double> taps, phi_bulk;  // the whole per-tap history (tap 0 = the initial deposit)
  // The positions of its stored deposits, added in tap order by the caller (the
  // deposits stay on disk: the tracker keeps only the first one's centers).
  analysis::Cage_tracker positions;
};

struct Chain_statistics {
  int replica = 0;
  std::int64_t production_start = 0;
  bool analysed = false;                            // at least 2 finite production values
  double t0_tap = NAN;                              // detected equilibration point over the whole history, as a tap
  analysis::Series_analysis production;             // per-tap phi_bulk; region = the production taps
  std::vector<double> change_taps;                  // the tap of each of production.changes
  std::optional<analysis::Cage_tracker> positions;  // with at least 2 stored deposits
  analysis::Verdict verdict = analysis::Verdict::stationary;  // values and positions
};

struct Amplitude_statistics {
  bool computed = false;
  std::vector<Chain_statistics> chains;
  // The per-tap production regions of the chains combined (R-hat, agreement of replicas).
  analysis::Replica_analysis production;
  double g_per_tap = NAN;  // pooled statistical inefficiency of the per-tap production series
  // Stored deposits: phi_bulk first, then phi_global, bed_height, fraction_in_arches.
  std::vector<Observable_statistics> observables;
  std::vector<Observable_statistics> avalanches;  // per aperture, in scene order
  bool analysed = false;                          // the verdict rests on analysed chains
  analysis::Verdict verdict = analysis::Verdict::stationary;
  std::vector<std::string> warnings;  // plain sentences, starting with "A = <amplitude>"
};

// The statistics of one observable: `values[r]` the stored values of replica r.
// Non-finite values (an empty bulk window) are left out. `frozen[r]` (empty: none)
// marks a replica whose bed is frozen (its positions test): it counts as one
// effective sample whatever its values say, its verdict is frozen, and the error
// of the mean is then the spread of the replica means (k >= 2), or none (NaN).
Observable_statistics observable_statistics(const std::string& name, const std::vector<std::vector<double>>& values,
                                            const std::vector<bool>& frozen = {});

// Everything above for one amplitude. `stored[r]` holds, per observable name in
// `names`, the stored values of chain r; `avalanches[a][r]` the avalanche sizes
// of the discharges of chain r's deposits through aperture a.
struct Amplitude_input {
  double amplitude = 0;
  std::vector<Chain_input> chains;
  std::vector<std::string> names;                            // observable names, phi_bulk first
  std::vector<std::vector<std::vector<double>>> stored;      // [observable][replica][deposit]
  std::vector<std::vector<std::vector<double>>> avalanches;  // [aperture][replica][deposit]
};
Amplitude_statistics amplitude_statistics(const Amplitude_input& input);

}  // namespace silo::study
