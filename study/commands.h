// The commands that move disks (`silo deposit`, `silo tap`, `silo discharge`) as
// library calls, shared by the command line (apps/cmd_*.cpp) and the Python
// module (python/): the same parameters are checked the same way and give the
// same packing, bit for bit, with the same header keys.
//
// Parameters are named in messages in the caller's style (core/validate.h):
// "--delta" on the command line, "delta" in Python. No file I/O here: the
// callers read their input, check it (io::require_inside_and_disjoint) and
// write the result.
#pragma once
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "core/deposition.h"
#include "core/discharge.h"
#include "core/packing.h"
#include "core/random.h"
#include "core/size_distributions.h"
#include "core/tapping.h"
#include "core/validate.h"

namespace silo::study {

// Engine settings of every command that deposits (--delta, --index, --numeric, --eager).
struct Engine_settings {
  double delta = 0.0062;
  std::string index = "grid";        // grid | delaunay
  std::string numeric = "filtered";  // filtered | double | extended
  bool eager = false;                // move every falling disk individually (no lock-step free fall)
};

// "filtered" | "double" | "extended"; throws silo::Error naming `what` otherwise.
geo::Numeric_mode parse_numeric_mode(const std::string& name, const std::string& what);

// The checked engine options of `settings` with the given seed (0 < delta <= 1,
// known index and numeric mode); throws silo::Error naming the parameter.
Deposition_options engine_options(const Engine_settings& settings, std::uint64_t seed, Parameter_style style);

// The parameters of `silo deposit`.
struct Deposit_parameters {
  std::int64_t n = 1500;
  double width = 24.78;
  // mono | bidisperse | uniform | gaussian; empty: mono, or bidisperse if fraction2 > 0.
  std::string distribution;
  double radius = 0.5;  // mono radius; first species (bidisperse); mean (gaussian)
  double radius2 = 0;
  double fraction2 = 0;
  double radius_min = 0;
  double radius_max = 0;
  double sigma = 0;
  double fill_fraction = 0.3;
  bool periodic = false;
  std::uint64_t seed = 1;
  Engine_settings engine;
  // The container beyond the box (docs/containers.md): a hopper (wall_angle > 0
  // needs hopper_outlet, the flat bottom's width), the outlet's centre (NaN:
  // width / 2; the hopper is centred on it) and fixed obstacles.
  double wall_angle = 0, hopper_outlet = 0;
  double aperture_x = std::numeric_limits<double>::quiet_NaN();
  std::vector<Obstacle> obstacles;
};

struct Deposit_outcome {
  Packing packing;
  Deposition_result result;
};

// Checks every parameter (and their combinations: --radius2 needs bidisperse,
// the largest disk must fit between the walls, the container is valid with
// container_problem, --hopper-outlet needs --wall-angle and back, ...), fills the container with
// make_filling and deposits it; the packing carries the header keys seed,
// delta and fill_fraction. `progress` is the engine's progress callback (it may
// throw to abandon the deposit).
Deposit_outcome deposit_filling(const Deposit_parameters& parameters, Parameter_style style,
                                const std::function<void(const Deposition_progress&)>& progress = {});

// The chain of taps a packing written by `silo tap` (or silo.tap) carries, so that
// another call can go on with it: k calls of one tap then equal one call of k taps,
// byte for byte. Header keys (docs/formats.md), besides the amplitude=, mc_sweeps= and
// delta= that every tap writes and that belong to the chain:
//   chain_seed=S      the seed the chain started from
//   chain_taps=K      taps done since then
//   chain_rng=H,H,H,H the random stream's position after them (the xoshiro256** state
//                     words, 16 hex digits each)
//   chain_engine=INDEX,NUMERIC,lock-step|eager  the engine options of the redepositions
struct Tap_chain {
  std::uint64_t seed = 1;
  std::int64_t taps = 0;
  Rng::State rng{};
  double amplitude = 0;
  std::int64_t mc_sweeps = 0;
  Engine_settings engine;
};

// The chain of `packing`, or nothing if it carries none (no chain_ keys). Throws
// silo::Error naming `source` and the key if the keys are incomplete or malformed.
std::optional<Tap_chain> read_tap_chain(const Packing& packing, const std::string& source);
// Writes the chain_ keys (and amplitude=, mc_sweeps=, delta=) of `chain`.
void write_tap_chain(Packing& packing, const Tap_chain& chain);
// Removes the chain_ keys (a discharged packing is no longer a chain: it cannot be tapped).
void erase_tap_chain(Packing& packing);

// The parameters of `silo tap`.
struct Tap_parameters {
  double amplitude = 1.1;
  std::int64_t taps = 0;
  std::int64_t mc_sweeps = 20;
  std::uint64_t seed = 1;
  Engine_settings engine;
  // Set by continue_tap_chain: the chain this series goes on with (its stream and
  // taps), instead of a new chain from Rng(seed, 0).
  std::optional<Tap_chain> continues;
};

// Which of the parameters the caller gave explicitly (the others are the chain's).
struct Tap_given {
  bool mc_sweeps = false, delta = false, index = false, numeric = false, eager = false;
};

// `parameters` made to continue the chain of `packing` (`source` in messages): its seed,
// its stream; mc_sweeps and the engine settings not `given` are the chain's, and those
// given must equal the chain's, as must the amplitude (silo::Error naming the parameter
// otherwise). A packing without a chain is an error saying to give a seed.
Tap_parameters continue_tap_chain(const Packing& packing, Tap_parameters parameters, const Tap_given& given,
                                  const std::string& source, Parameter_style style);

// The checked options of one tap (amplitude > 1, mc_sweeps >= 0, taps >= 0, engine).
Tap_options checked_tap_options(const Tap_parameters& parameters, Parameter_style style);

struct Tap_series_stats {
  std::int64_t mc_trials = 0;
  std::int64_t mc_accepted = 0;
  double mc_acceptance() const {
    return mc_trials > 0 ? static_cast<double>(mc_accepted) / static_cast<double>(mc_trials) : 0.0;
  }
};

// Taps `packing` parameters.taps times with `options` (from checked_tap_options),
// drawing from Rng(seed, 0), or from the stream of parameters.continues; `source`
// names the packing in errors (no disks, an open base). `between_taps(k)` runs
// before tap k (k = 0, 1, ...) and may throw to stop; the packing is then left
// between taps. `after_tap(k, stats)` runs after tap k with that tap's counts. On
// success the packing carries the header keys amplitude, taps (added to an earlier
// taps=), mc_sweeps, seed, delta and its chain (write_tap_chain).
Tap_series_stats tap_series(Packing& packing, const Tap_parameters& parameters, const Tap_options& options,
                            const std::string& source, const std::function<void(std::int64_t)>& between_taps = {},
                            const std::function<void(std::int64_t, const Tap_stats&)>& after_tap = {});

// Checks 0 < aperture < width of the packing (the message names the parameter
// and `source`); sets the outlet's centre to aperture_x unless NaN (a hopper's
// outlet is centred on its bottom: another centre is refused); checks the
// container with the aperture open (container_problem: the outlet within the
// base and the hopper's bottom), discharges it (core/discharge.h) with `options` and records the
// header keys of a discharge (record_discharge, with the seed of `options`: removed=,
// clogged=, initial=, discharge_seed=, removed_ids=; the viewer matches disks
// before and after through removed_ids).
Discharge_result discharge_deposit(Packing& packing, double aperture, const Deposition_options& options,
                                   const std::string& source, Parameter_style style,
                                   double aperture_x = std::numeric_limits<double>::quiet_NaN());

}  // namespace silo::study
