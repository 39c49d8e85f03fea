// Sweeps (docs/run.md "Sweeps"): a scene with [[sweep]] tables, each a scene key
// ("section.name") and its values, is the family of scenes of the tables' product.
// One `silo run` runs every point as a study of its own in OUT/points/<label>/
// (the units of all points in one job: resumable, and spread over MPI ranks as
// any study's), then writes OUT/sweep.json, the comparison figures OUT/figures/
// and OUT/index.html. Parsing is in study/scene_io.h (load_sweep): every point is
// validated there, before anything is written.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "study/pipeline.h"
#include "study/run_control.h"
#include "study/scene.h"
#include "study/work_job.h"

namespace silo::study {

// One key set by a sweep value: "section.name" and the value's text ("0.05",
// "bidisperse") and number (NaN for a string, boolean or array).
struct Sweep_setting {
  std::string key, text;
  double number = 0;
};

// One [[sweep]] table: `key` and `values` (one key per value), or `points` (each
// value an inline table setting one or several keys, e.g. a bidisperse point beside
// gaussian sigma points).
struct Sweep_axis {
  std::string key;                  // "section.name" of a key table; empty for a points table
  std::vector<std::string> values;  // each value's text, as in labels and sweep.json ("0.05", "bidisperse");
                                    // a point's label for a points table
  std::vector<double> numbers;      // each value as a number (NaN for a string, boolean or array, and for a
                                    // point unless every point sets the same one key to a number)
  std::vector<std::vector<Sweep_setting>> settings;  // per value, the keys it sets, in the file's order
  bool numeric() const;             // every value is a number
  bool points_table() const { return key.empty(); }
  std::vector<std::string> keys() const;  // every key the table sets, in order of first appearance
  std::string title() const;              // the key, or the points' keys joined by ", "
};

struct Sweep_point {
  std::string label;                // the folder name: "sigma=0.05" (a key table's name=value, a points
                                    // table's point label), the axes' parts joined by "_"
  std::vector<std::size_t> values;  // per axis, the index of this point's value
  Scene scene;                      // the base scene with these values, validated
};

struct Sweep {
  std::string name;                 // the base scene's run.name
  std::vector<Sweep_axis> axes;     // one per [[sweep]] table, in file order
  std::vector<Sweep_point> points;  // the product, the first table outermost
};

// OUT/points/<label>.
std::filesystem::path sweep_point_folder(const std::filesystem::path& out, const Sweep_point& point);

// The job of a sweep: every point's study_work_job units, in point order (names
// prefixed "<label>: "); prepare = every point's; finish = every point's, then
// sweep.json, the comparison figures (unless the base scene has figures off) and
// index.html. The finished studies are stored in *finished (one per point) if given.
Work_job sweep_work_job(const Sweep& sweep, const std::filesystem::path& out, std::vector<Study>* finished = nullptr);

// The sweep in this process (study/job_runner.h), as run_study for one study.
void run_sweep(const Sweep& sweep, const std::filesystem::path& out, const Run_control& control = {},
               std::vector<Study>* finished = nullptr);

// What the comparison reads of one point's results (its summary.json and
// density/ rings maps), per amplitude and aperture: the mean and its error
// (corrected for the chains' correlation where the study gives it).
struct Sweep_measure {
  double mean = 0, sem = 0;
};
struct Sweep_row {
  double amplitude = 0, aperture = 0;
  Sweep_measure phi_bulk, fraction_in_arches, mean_avalanche;
  // The rarefied region above the outlet after the discharge, from the rings'
  // phi_coverage (docs/run.md): depth = phi_bulk - the lowest ring's value within
  // W/2 of O; extent = the outer radius of the first ring beyond it back within two
  // errors of phi_bulk (its error: half a ring), NaN if none within W/2.
  Sweep_measure rarefied_depth, rarefied_extent;
};
std::vector<Sweep_row> sweep_rows(const std::filesystem::path& point_folder, double width);

}  // namespace silo::study
