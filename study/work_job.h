// A computation cut into units of work that several processes may share
// (docs/cluster.md): the units and their dependencies, a step the coordinator
// runs before them, and one it runs after them. The jobs of `silo run`,
// `silo ensemble` and `silo discharge-ensemble` are built here; the MPI
// transport that hands the units out lives in study/mpi/mpi_runner.h.
//
// Guarantees:
//  - Every unit writes its own files into the job's folder (atomically), and
//    `finish` reads them back with the single-process code (run_study(),
//    run_ensemble_folder(), discharge_ensemble() resuming a complete folder),
//    so the files a job leaves are those of a single-process run, byte for
//    byte, whatever processes ran which units.
//  - A unit that finished is never lost: it is on disk, and a rerun of the
//    same job skips it.
#pragma once
#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "study/discharge_folder.h"
#include "study/ensemble_folder.h"
#include "study/pipeline.h"
#include "study/run_control.h"

namespace silo::study {

struct Work_job {
  std::vector<std::string> units;               // one name per unit, for messages ("chain A1.1_r0")
  std::vector<std::vector<std::size_t>> needs;  // needs[u]: units that must finish before u starts
  // The folder the coordinator locks (io::Folder_lock, DIR/.silo.lock) before
  // `prepare` and holds until `finish` returned: one job per folder. The other
  // processes never take the lock; their units write only their own files
  // (atomically) and remove only the temporary files of dead processes.
  std::filesystem::path lock_folder;
  std::function<void()> prepare;  // coordinator, before any unit (checks and creates the folder)
  std::function<void(std::size_t unit, const Run_control&)> run_unit;  // any process; throws Stopped on a stop
  std::function<void(const Run_control&)> finish;                      // coordinator, after every unit
  // Threads of each process, i.e. units it runs at once (one thread each);
  // 0 = the front end's Run_control::threads, and if that is 0 all cores.
  int threads = 0;
  // Optional, one per unit: the progress task the unit belongs to ("ensemble",
  // "discharge A1.1 D=2.5"), what that task counts ("taps", "discharges"), and
  // how much of it the unit is. A one-process run (study/job_runner.h) shows
  // one task per name, as the stages in order did; a unit's own progress
  // events in `counts` (a chain's taps) advance it while the unit runs.
  struct Unit_progress {
    std::string task, counts;
    double amount = 1;
  };
  std::vector<Unit_progress> progress;
};

// Dynamic scheduling of a job's units: hands out the first unit (in list order)
// whose needs are done, so units listed first (the long tapping chains) start
// first and the short ones (discharges) fill the gaps at the end.
class Unit_scheduler {
 public:
  explicit Unit_scheduler(std::vector<std::vector<std::size_t>> needs);
  // The next unit to start, or nullopt if none is ready now (all started, or
  // the ready ones wait for running ones).
  std::optional<std::size_t> next();
  void done(std::size_t unit);
  std::size_t size() const { return needs_.size(); }
  std::size_t finished() const { return finished_; }
  bool all_done() const { return finished_ == needs_.size(); }

 private:
  enum class State { waiting, running, done };
  std::vector<std::vector<std::size_t>> needs_;
  std::vector<State> state_;
  std::size_t finished_ = 0;
  std::size_t first_waiting_ = 0;
};

// The job of `silo run`, the one orchestration of a study (run_study runs it in
// one process, study/mpi over ranks), its units in the order of docs/run.md:
//  1. one unit per tapping chain, the largest amplitudes first;
//  2. one per discharge of a stored deposit through an aperture, needing the
//     chain that stores it (only where plan_deposits() knows the deposits in
//     advance; else the amplitude's analysis unit discharges them);
//  3-4b. one analysis per amplitude (arches, discharges, density, structure),
//     needing its chains and discharges, kept in OUT/analysis/;
//  5, 8. the report's viewer section and the figures in parts, needing every analysis;
// prepare = the clean-up of a killed run and prepare_folder; finish = chain
// statistics, summary.json and index.html from the units' files (6-8), after
// which the finished study (its amplitudes, statistics and figures) is stored in
// *finished if given. Validates a scene built or changed in code (validate_scene;
// one from parse_scene or load_scene was at its load) before planning.
Work_job study_work_job(const Study& study, Study* finished = nullptr);

// `job` with its prepare, run_unit and finish each holding the record of its lock_folder
// (io::Folder_record, shared with the coordinator's lock when there is one), so a job run
// stage by stage (tests, a library caller) records and checks its files as a locked run does.
Work_job recorded(Work_job job);

// The job of `silo ensemble`: one unit per chain; finish runs the whole folder
// (every chain found finished) and stores its result in *result (its
// taps_this_run: the taps the job's units did).
Work_job ensemble_work_job(const Ensemble_folder_options& options, Ensemble_folder_result* result);

// The job of `silo discharge-ensemble`: one unit per deposit; finish writes the
// manifest and stores the rows in *records (`resumed` set for the outputs that
// existed before this job started).
Work_job discharge_work_job(const std::vector<std::filesystem::path>& deposits, const std::filesystem::path& out_dir,
                            const Ensemble_discharge_options& options, std::vector<Discharge_record>* records);

}  // namespace silo::study
