// The study pipeline behind `silo run SCENE`: tapping ensembles, discharges,
// arches, density maps, summary, figures and report, all in one output folder
// (layout in docs/run.md).
//
// Guarantees:
//  - Every stage is resumable: finished files are kept and not recomputed, so
//    a stage may be called again after a stop, a kill, or on a folder whose
//    units of work (tapping chains, discharges) other processes finished.
//  - The files written depend only on the scene, never on the thread count or
//    on how the units of work were spread.
//  - Nothing is written before the scene is known to be valid (load_scene
//    validates the whole scene) and the folder is free or holds this scene.
//
// A front end runs the whole study with run_study(), which runs the units of
// study_work_job() (study/work_job.h: the one orchestration, whose units call
// the functions below in the order of docs/run.md), or single units of work:
// run_tapping_chains() for some chains, run_one_discharge() for one stored
// deposit, analyse_amplitude() for one amplitude (study/mpi spreads them over
// processes).
#pragma once
#include <atomic>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "analysis/arches.h"
#include "analysis/clogging.h"
#include "analysis/density.h"
#include "analysis/discharge_stats.h"
#include "analysis/structure_ensemble.h"
#include "core/packing.h"
#include "study/avalanche_files.h"
#include "study/chain_statistics.h"
#include "study/discharge_folder.h"
#include "study/ensemble.h"
#include "study/run_control.h"
#include "study/scene.h"

namespace silo::study {

// The rows of structure/configurations.csv and structure/distributions.csv that
// one amplitude contributes (no header), in file order.
struct Structure_rows {
  std::string configurations, distributions;
};

// One amplitude's stored deposits ("before") and, per aperture, their discharged
// states ("after"), in the same order. The packings themselves stay on disk
// (memory does not grow with the ensemble): the stages read them one at a time
// and keep only what is derived from them.
struct Amplitude_results {
  double amplitude = 0;
  std::vector<std::filesystem::path> deposit_files;
  std::vector<double> phi_bulk, phi_global;
  // Per stored deposit: its chain (replica) and tap.
  std::vector<int> replicas;
  std::vector<std::int64_t> taps;
  // analysis::default_sampling_height of the deposits (set by analyse_amplitude).
  double sampling_height = 0;
  // Set by analyse_amplitude as the deposits stream by: the height of each bed, and
  // per replica the positions test of its stored deposits (chain statistics).
  std::vector<double> bed_heights;
  std::vector<analysis::Cage_tracker> chain_positions;
  struct Aperture_results {
    double aperture = 0;
    std::vector<std::filesystem::path> discharged_files;  // same order as deposit_files
    std::vector<Discharge_outcome> outcomes;
    std::vector<analysis::Arch_summary> arches_after;  // summaries only: the structure stage re-reads the files
    Discharge_statistics stats;
    std::vector<std::string> density_csvs;                          // file names inside density/
    std::map<std::string, analysis::Density_before_after> density;  // by CSV stem
    // [structure] only: the clogged runs, before (their deposits) and after the discharge.
    std::optional<analysis::Structure_ensemble> structure_before, structure_after;
    // discharge.mode = "sequence" only (read_study_sequences): the sequence of
    // avalanches of every stored deposit (OUT/sequences/), and the statistics of
    // their avalanches pooled in deposit order (study/avalanche_files.h).
    struct Sequences {
      std::vector<std::filesystem::path> folders;    // same order as deposit_files
      std::vector<std::vector<Avalanche_row>> rows;  // per deposit
      analysis::Sequence_statistics statistics;
      analysis::Arch_distributions arches;
    };
    std::optional<Sequences> sequences;
  };
  std::vector<Aperture_results> apertures;
  std::vector<analysis::Arch_summary> arches_before;
  // discharge.mode = "sequence" only: the fits of the mean avalanche of the sequences
  // against the aperture, of the complete avalanches' means and of the censored
  // means 1/p (analysis::fit_clogging; not converged below three apertures).
  std::optional<analysis::Clogging_fit> clogging_fit, clogging_fit_censored;
  // Equilibration, correlation-corrected errors, verdict and warnings of the
  // chains (analyse_chains).
  Amplitude_statistics statistics;
  std::optional<analysis::Structure_ensemble> structure;  // [structure] only: every stored deposit
  Structure_rows structure_rows;                          // [structure] only
  // A field derived here by analyse_amplitude must also be stored by
  // study/analysis_cache.cpp (ctest mpi_identity fails otherwise).
};

struct Study {
  Scene scene;
  std::filesystem::path out;
  std::vector<Amplitude_results> amplitudes;
  std::vector<std::string> figures;  // PNG files inside figures/, in report order
  std::map<std::string, std::string> captions;
};

// The threads a stage uses: control.threads if > 0, else the scene's run.threads (0 = all cores).
int study_threads(const Study& study, const Run_control& control);

// 1. Creates the folder and records the effective scene in scene.toml (the scene
//    already validated: study_work_job sees to it before it plans); refuses
//    (silo::Error, nothing written) a folder that holds a run of another scene.
void prepare_folder(const Study& study);

// 2. The deposits, read: the tapping ensemble (ensembles/), every chain found
//    finished (or run to its end here), its manifest written and read. Fills
//    study.amplitudes with the stored deposit files and their packing
//    fractions. Throws Stopped on a stop request (checkpoints written).
void run_deposits(Study& study, const Run_control& control = {});

// 4b. The statistics of the tapping chains (study/chain_statistics.h): fills
//    every amplitude's `statistics` from the per-tap histories (ensembles/),
//    the stored deposits and their discharges. Needs every amplitude analysed.
void analyse_chains(Study& study);

// Warnings of every amplitude, in order (empty for healthy chains).
std::vector<std::string> study_warnings(const Study& study);

// Per-grain structure (only with a [structure] section; docs/structure.md) of
// one amplitude (after its arches, discharges and density maps): of every stored
// deposit, and of the clogged runs before and after each discharge; fills its
// structure ensembles and returns its rows of structure/configurations.csv (one
// row per configuration and region) and structure/distributions.csv; and the
// two files from the rows of every amplitude.
Structure_rows run_amplitude_structure(const Study& study, Amplitude_results& amplitude, int threads);
void write_structure_files(const Study& study, const std::vector<Structure_rows>& amplitudes);

// Stages 3-4b for one amplitude (an index into study.amplitudes, its deposits
// listed by run_deposits or read_amplitude_deposits): the arches and packing
// fractions of its deposits, its discharges (run or resumed, with the arches of
// the discharged states), density maps (nothing without [analysis]) and structure.
// Then the result is stored in OUT/analysis/ (study/analysis_cache.h). Throws
// Stopped on a stop request.
void analyse_amplitude(Study& study, std::size_t amplitude, const Run_control& control = {});

// Every amplitude analysed (read back from OUT/analysis/ where a unit stored it,
// analysed here otherwise), then analyse_chains; with `write_structure` the
// structure files. What the figures, the summary and the report need.
void analyse_study(Study& study, const Run_control& control = {}, bool write_structure = true);

// Without running anything: fills study.amplitudes[amplitude] with the deposits its
// chains stored and their manifest columns (phi, replica, tap), read from the
// chains' own checkpoints once these chains finished: what run_deposits gives for
// this amplitude, before the other amplitudes' chains ended. Throws silo::Error if
// a chain has not finished, or if the amplitude had planned deposits
// (plan_deposits) other than those stored.
void read_amplitude_deposits(Study& study, std::size_t amplitude);

// The options of analysis::analyse_structure that a [structure] section gives.
analysis::Structure_ensemble_options structure_ensemble_options(const Scene_structure& structure);

// 6. Figures of docs/protocol.md section 7 (figures/, PNG and SVG); fills study.figures. The figures
// are drawn in parallel on study_threads(study, control); the files do not depend on the count.
// Figures are numbered in report order; only those with number % part.count ==
// part.index are drawn (and none without part.draw), every one is listed: several
// processes draw the figures of one study in parts (study/work_job.h).
struct Figure_part {
  std::size_t index = 0, count = 1;
  bool draw = true;
};
void write_study_figures(Study& study, Figure_part part = {}, const Run_control& control = {});

// 7. summary.json and index.html.
void write_study_summary(const Study& study);
// The report's section of packings (the viewer, docs/viewer.md; empty without
// figures), the costly part of index.html, written to `file` (atomically, as it is
// made); write_study_report computes it unless given that file (a unit of work
// wrote it, study/work_job.h), which it then copies a piece at a time.
void write_study_report_viewer(const Study& study, const std::filesystem::path& file);
void write_study_report(const Study& study, const std::optional<std::filesystem::path>& viewer_file = std::nullopt);

// The whole study: the units of study_work_job on the threads of this process
// (study/job_runner.h), holding the folder's lock (io::Folder_lock: a second run
// on the folder is refused) after removing the temporary files a killed run
// left; figures only if scene.figures.enabled. Validates the scene first.
void run_study(Study& study, const Run_control& control = {});

// Units of work. The tapping chains of the scene:
std::vector<Chain_id> tapping_chains(const Scene& scene);
// Runs (or resumes) only these chains (indices into tapping_chains) into the
// study's ensemble folder; true if afterwards every chain of the ensemble is
// finished (then the ensemble's manifest is written). Throws Stopped on a stop.
bool run_tapping_chains(const Study& study, const std::vector<std::size_t>& chains, const Run_control& control = {});
// Discharge of stored deposit `deposit` of amplitude `amplitude` (indices into
// study.amplitudes and its deposit_files, after run_deposits) through aperture
// `aperture` (an index into scene.container.apertures), written into the folder
// analyse_amplitude reads; returns its manifest row. With `stop`, it is checked
// during the discharge (silo::Interrupted is thrown, nothing written). With
// `writer`, the output is queued there (Run_control::writer) instead of written at once.
Discharge_record run_one_discharge(const Study& study, std::size_t amplitude, std::size_t aperture, std::size_t deposit,
                                   const std::atomic<bool>* stop = nullptr, io::Background_writer* writer = nullptr);
// discharge.mode = "sequence": the sequence of avalanches of stored deposit
// `deposit` through aperture `aperture` (indices as run_one_discharge), written
// to its folder sequence_folder() (avalanches.csv, sequence.json, the state
// after every clog; study/avalanche_files.h). Its seed is discharge_seed(run.seed,
// deposit); the unclogging is the scene's [discharge] keys with the tapping's
// mc_sweeps. The folder is made as FOLDER.partial and renamed when complete: a
// finished sequence is skipped, a killed one is run again from its deposit (the
// same files). With `stop`, silo::Interrupted is thrown and nothing is kept.
void run_one_sequence(const Study& study, std::size_t amplitude, std::size_t aperture, std::size_t deposit,
                      const std::atomic<bool>* stop = nullptr);
// OUT/sequences/A<A>/<deposit>.sequence-D<D>/ (the name of the deposit's discharge output).
std::filesystem::path sequence_folder(const Study& study, std::size_t amplitude, std::size_t aperture,
                                      std::size_t deposit);
// discharge.mode = "sequence": fills every aperture's `sequences` and every amplitude's
// clogging fits from the finished sequence folders (throws silo::Error if one is missing).
void read_study_sequences(Study& study);

// Fills study.amplitudes with the deposit files the scene's deposits stage
// will store (names and order of its manifest), without running or reading
// anything: what run_one_discharge needs before the deposits stage ended.
// When the chains decide what they store (equilibration "auto", storing
// "decorrelated", a target_sem), nothing is known in advance and the
// amplitudes' deposit_files stay empty; so they do when the schedule stores
// more than max_planned_deposits in all (a plan of units that long would cost
// more memory than the run; the analysis unit of each amplitude then
// discharges its deposits).
inline constexpr std::int64_t max_planned_deposits = 20000;
void plan_deposits(Study& study);

}  // namespace silo::study
