// A scene: everything `silo run` needs to reproduce a study (container, particles,
// deposition, tapping protocol, discharges, density analysis, per-grain structure,
// run settings).
// Pure data with the defaults of docs/formats.md and docs/protocol.md; each key of
// the TOML scene is declared once, in study/scene_schema.cpp (its name, type,
// default, bounds and meaning, and the field it fills here), which drives loading,
// validation and writing (study/scene_io.h) and the key table of docs/run.md. The
// enumerations are the engine's own. Lengths are in disk diameters except the
// [analysis] lengths, which are in `Scene_analysis::unit`.
#pragma once
#include <algorithm>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "analysis/density.h"
#include "analysis/structure.h"
#include "core/deposition.h"
#include "core/size_distributions.h"
#include "core/unclog.h"
#include "study/ensemble.h"

namespace silo::study {

struct Scene_container {
  double width = 24.78;
  std::vector<double> apertures;  // one discharge study per aperture; empty = no discharge
  bool periodic = false;
  // Beyond the box (docs/containers.md): a hopper (wall_angle > 0; its flat bottom
  // hopper_outlet wide, absent: the largest aperture), the outlet's centre (absent:
  // width / 2) and fixed obstacles.
  double wall_angle = 0;
  std::optional<double> hopper_outlet;
  std::optional<double> aperture_x;
  std::vector<Obstacle> obstacles;
  // The hopper's bottom in effect: hopper_outlet, else the largest aperture (0 if none).
  double bottom() const {
    double b = 0;
    for (const double D : apertures) b = std::max(b, D);
    return hopper_outlet.value_or(b);
  }
  bool operator==(const Scene_container&) const = default;
};

// [discharge]: what follows the opening of each aperture under a stored deposit.
// "single": one discharge until the flow stops (the outputs of docs/run.md);
// "sequence": in addition, one sequence of avalanches per stored deposit and
// aperture (core/unclog.h: flow, clog, unclog, ... until max_avalanches clogs or
// the silo empties; docs/clogging.md), in OUT/sequences/.
struct Scene_discharge {
  enum class Mode { single, sequence };
  Mode mode = Mode::single;
  Unclog_kind unclog = Unclog_kind::tap;
  double unclog_amplitude = 1.5;
  double unclog_radius = 0;  // local only; 0 = aperture + 1
  std::int64_t max_avalanches = 50;
  bool operator==(const Scene_discharge&) const = default;
};

struct Scene_particles {
  std::int64_t count = 1500;
  Size_distribution distribution = Size_distribution::mono;
  double radius = 0.5;      // mono: every disk; bidisperse: the first species
  double radius2 = 0.0;     // bidisperse: the second species
  double fraction2 = 0.0;   // bidisperse: number fraction of the second species
  double radius_min = 0.0;  // uniform: support; gaussian: truncation
  double radius_max = 0.0;
  double mean = 0.0;   // gaussian: mean radius before truncation
  double sigma = 0.0;  // gaussian: standard deviation before truncation
  bool operator==(const Scene_particles&) const = default;
};

struct Scene_deposition {
  double delta = 0.0062;
  double fill_fraction = 0.3;  // packing fraction of the initial random filling
  geo::Index_kind index = geo::Index_kind::grid;
  geo::Numeric_mode numeric = geo::Numeric_mode::filtered;  // TOML: "filtered", "double", "extended"
  bool operator==(const Scene_deposition&) const = default;
};

struct Scene_tapping {
  std::vector<double> amplitudes;
  std::int64_t mc_sweeps = 20;
  std::int64_t equilibration_taps = 1000;
  std::int64_t production_taps = 5000;
  std::int64_t save_every = 10;
  std::int64_t replicas = 1;  // independent runs (own initial deposit) per amplitude
  // Protocol options (docs/statistics.md). Equilibration "auto": equilibration_taps
  // is the cap of the detection; a target_sem: production_taps is the cap.
  Ensemble_protocol::Equilibration equilibration = Ensemble_protocol::Equilibration::fixed;  // "fixed" | "auto"
  Ensemble_protocol::Store store = Ensemble_protocol::Store::every;  // "every" | "decorrelated"
  std::optional<double> target_sem;
  bool operator==(const Scene_tapping&) const = default;
};

struct Scene_analysis {
  enum class Unit { d, au };
  static constexpr double au_per_d = analysis::au_per_diameter;  // docs/protocol.md section 1: d = 1.61 a.u.
  static constexpr const char* all_families[5] = {"rings", "sectors", "cone-rings", "semicircle-sectors", "column"};
  Unit unit = Unit::d;
  // Lengths below are in `unit`; to_d() converts to disk diameters.
  double rho = 1.0;                       // ring thickness, families (a)
  std::vector<double> dtheta{1.0, 10.0};  // sector openings in degrees, (b) and (d)
  double cone_rho = 2.0 / au_per_d;       // ring thickness inside the cone, (c)
  double column_rho = 2.0 / au_per_d;     // rectangle height of the column, (e)
  std::vector<std::string> families{all_families, all_families + 5};
  std::optional<double> height;  // top of the sampling region; absent = from the initial deposits

  double to_d(double length_in_unit) const { return unit == Unit::au ? length_in_unit / au_per_d : length_in_unit; }
  bool operator==(const Scene_analysis&) const = default;
};

// [structure]: the per-grain structure (power cells, local packing fraction,
// coordination, psi6, fabric; docs/structure.md) of every stored deposit and of
// every clogged discharged state, aggregated per amplitude and aperture. The
// keys are the options of `silo structure`; lengths in disk diameters.
struct Scene_structure {
  analysis::Psi6_weighting psi6 = analysis::Psi6_weighting::cell_edges;  // "cell-edges", "cell-neighbors", "contacts"
  double contact_tolerance = 1e-9;    // largest surface gap that is a contact
  double wall_band = 2.0;             // width of the near-wall regions
  double bulk_margin = 2.0;           // margin of the bulk window
  std::int64_t local_phi_bins = 100;  // bins of the local_phi distributions over [0, 1]
  static constexpr std::int64_t max_local_phi_bins = 10000;
  bool operator==(const Scene_structure&) const = default;
};

struct Scene_run {
  std::int64_t seed = 1;
  std::int64_t threads = 0;  // 0 = all hardware threads
  std::string name;          // label of the run; load_scene defaults it to the file's stem
  bool operator==(const Scene_run&) const = default;
};

struct Scene_figures {
  bool enabled = true;
  bool operator==(const Scene_figures&) const = default;
};

struct Scene;

// The values validate_scene last passed, carried by the scene that parse_scene or
// load_scene returns, so that study_work_job checks again only a scene built or
// changed in code (scene_is_validated, study/scene_io.h). Invisible to ==.
struct Scene_validation {
  std::shared_ptr<const Scene> passed;
  bool operator==(const Scene_validation&) const { return true; }
};

struct Scene {
  Scene_container container;
  Scene_discharge discharge;
  Scene_particles particles;
  Scene_deposition deposition;
  Scene_tapping tapping;
  std::optional<Scene_analysis> analysis;    // absent = no density maps
  std::optional<Scene_structure> structure;  // absent = no structure (and no cost)
  Scene_run run;
  Scene_figures figures;
  Scene_validation validation;
  bool operator==(const Scene&) const = default;
};

// The engine's own settings of a scene (the conversions every stage uses):
// the random initial filling (n, width, sizes, fill fraction, delta, seed), the
// deposition options (delta, index, numeric mode, seed), and the tapping
// protocol and start of its chains.
Filling_spec filling_spec(const Scene& scene);
// The container of the scene's deposits (closed base: aperture 0).
Container scene_container(const Scene& scene);
Deposition_options deposition_options(const Scene& scene);
Ensemble_protocol ensemble_protocol(const Scene& scene);
Chain_start chain_start(const Scene& scene);

}  // namespace silo::study
