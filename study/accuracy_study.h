// Speed against accuracy (docs/protocol.md section 8): the same small ensemble run under
// several engine settings (step delta, numeric mode, spatial index), with the
// cost and the measured observables of each, compared with the most accurate
// setting. No I/O here: format_accuracy_csv and format_accuracy_markdown give
// the texts that `silo study-accuracy` (apps/cmd_study_accuracy.cpp) writes.
//
// The ensemble: `chains` independent chains; chain k draws every random number
// (filling, engine seeds, Monte Carlo) from Rng(seed, k), so a setting's results
// do not depend on the thread count. Each chain: random filling + deposit, `taps`
// taps at `amplitude` (the bulk packing fraction of every deposit after tap
// `skip_taps` is recorded), then one discharge of the final deposit through
// `aperture`. Every packing produced is checked with check_packing.
//
// Statistics are over chains (independent): a chain's observable is the mean of
// its recorded deposits; the standard error is the standard deviation of those
// chain means over sqrt(chains).
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/deposition.h"

namespace silo::study {

struct Accuracy_setting {
  std::string group;  // "delta", "numeric", "index", "reference"
  Deposition_options engine;
};

// The settings of docs/protocol.md section 8 without duplicates: delta in {0.1 ... 0.001}
// (filtered, grid), numeric double and extended at 0.0062, the Delaunay index at
// 0.0062, and the reference (delta 0.001, extended, grid), last.
std::vector<Accuracy_setting> default_accuracy_settings();

// "delta=0.0062 filtered grid".
std::string setting_label(const Deposition_options& engine);

struct Accuracy_study_options {
  std::size_t n = 500;
  double width = 15;
  int chains = 48;
  int taps = 20;
  int skip_taps = 5;  // taps 1..skip_taps are not recorded (relaxation from the first deposit)
  double amplitude = 1.5;
  double aperture = 2.5;
  int mc_sweeps = 20;
  double bulk_margin = 2.0;
  double fill_fraction = 0.3;
  std::uint64_t seed = 1;
  int threads = 0;  // <= 0: the OpenMP default
  // Throws silo::Error naming the offending value.
  void validate() const;
};

// What one chain produced.
struct Chain_measurement {
  double deposit_cpu_seconds = 0;  // the initial deposit (thread CPU time)
  double tap_cpu_seconds = 0;      // all taps
  double mean_phi_bulk = 0;        // over the recorded taps
  double mean_fraction_in_arches = 0;
  std::size_t avalanche = 0;
  bool clogged = false;
  double max_overlap = 0, max_support_gap = 0;  // over every packing of the chain
  std::size_t invalid_packings = 0;             // check_packing(...).valid() false
  std::size_t packings = 0;
};

struct Accuracy_row {
  Accuracy_setting setting;
  std::vector<Chain_measurement> chains;
  double wall_seconds = 0;
  double ms_per_deposit = 0, ms_per_tap = 0;  // mean CPU time
  double phi_mean = 0, phi_sem = 0;
  double avalanche_mean = 0, avalanche_sem = 0;
  double fraction_in_arches = 0;
  double clog_fraction = 0;
  double max_overlap = 0, max_support_gap = 0;
  std::size_t invalid_packings = 0, packings = 0;
  // (mean - reference mean) / sqrt(sem^2 + reference sem^2); 0 for the reference.
  double z_phi = 0, z_avalanche = 0;
};

// One chain of the ensemble under `engine` (chain index k selects the stream).
Chain_measurement run_accuracy_chain(const Deposition_options& engine, const Accuracy_study_options& options,
                                     std::size_t k);

// Every chain of one setting, in parallel; fills the row's statistics (z left 0).
Accuracy_row run_accuracy_setting(const Accuracy_setting& setting, const Accuracy_study_options& options);

// Sets z_phi and z_avalanche of every row against rows[reference].
void compare_with_reference(std::vector<Accuracy_row>& rows, std::size_t reference);

// Runs every setting in order (the last one is the reference unless
// `reference` says otherwise), calling `row_done` after each.
std::vector<Accuracy_row> run_accuracy_study(const std::vector<Accuracy_setting>& settings,
                                             const Accuracy_study_options& options, std::size_t reference,
                                             const std::function<void(const Accuracy_row&)>& row_done = {});

// One CSV row per setting, every number in shortest round-trip form.
std::string format_accuracy_csv(const std::vector<Accuracy_row>& rows);

// The Markdown report (docs/speed-accuracy.md): machine, date, `command` (the
// command line that reproduces it), the protocol, the results table; `csv_path`
// names the CSV with the same numbers ("" if none was written).
std::string format_accuracy_markdown(const Accuracy_study_options& options, const std::vector<Accuracy_row>& rows,
                                     const std::string& command, const std::string& csv_path, double total_seconds);

}  // namespace silo::study
