// The study pipeline behind `silo run SCENE`: tapping ensembles, discharges,
// arches, density maps, summary, figures and report, all in one output folder.
// Each stage is resumable: finished files are kept and not recomputed.
#pragma once
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "analysis/arches.h"
#include "analysis/density.h"
#include "analysis/discharge_stats.h"
#include "core/packing.h"
#include "core/scene.h"

namespace silo::app {

// One amplitude's stored deposits ("before") and, per aperture, their discharged
// states ("after"), in the same order.
struct Amplitude_results {
  double amplitude = 0;  // 0 when the scene has no tapping (plain deposits)
  std::vector<std::filesystem::path> deposit_files;
  std::vector<Packing> deposits;
  std::vector<double> phi_bulk, phi_global;
  struct Aperture_results {
    double aperture = 0;
    std::vector<Packing> discharged;
    std::vector<Discharge_outcome> outcomes;
    std::vector<analysis::Arch_report> arches_after;
    Discharge_statistics stats;
    std::vector<std::string> density_csvs;  // file names inside density/
    std::map<std::string, analysis::Density_before_after> density;  // by CSV stem
  };
  std::vector<Aperture_results> apertures;
  std::vector<analysis::Arch_report> arches_before;
};

struct Study {
  Scene scene;
  std::filesystem::path out;
  std::vector<Amplitude_results> amplitudes;
  std::vector<std::string> figures;  // PNG files inside figures/, in report order
  std::map<std::string, std::string> captions;
};

// Runs the whole pipeline; `threads` <= 0 uses the scene's value (0 = all cores).
void run_study(Study& study, int threads, bool quiet);

// Figures of SPEC section 7 from a finished study (PNG and SVG into out/figures).
void write_study_figures(Study& study);

// summary.json and index.html.
void write_study_summary(const Study& study);
void write_study_report(const Study& study);

}  // namespace silo::app
