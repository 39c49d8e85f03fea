// Ensemble folders: runs the chains of study/ensemble.h and writes their
// stored deposits, packing-fraction records and checkpoints into one folder
// (layout in docs/tapping.md), resumable after SIGINT or SIGKILL.
//
// Guarantees:
//  - Every file is written atomically (core/io/atomic_file.h).
//  - Started again on the same folder with the same parameters, a stopped or
//    killed run continues from each chain's last checkpoint and ends with the
//    same files, byte for byte, as an uninterrupted run (any thread count).
//  - Started on a folder made with other parameters, it refuses (silo::Error
//    naming the folder and the first differing key) and writes nothing.
//  - Chains are independent units of work: a call may run only some of them
//    (`chains`), e.g. one process per chain on a shared folder; such a call
//    touches only its chains' folders (it removes stale temporaries there
//    alone), errors in the other chains' checkpoints are left to the calls
//    that run them (such a chain counts as unfinished), and the folder's
//    manifest is written by whichever call finds every chain finished.
#pragma once
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "study/ensemble.h"
#include "study/run_control.h"

namespace silo::study {

struct Ensemble_folder_options {
  std::filesystem::path out;
  std::vector<double> amplitudes;
  int replicas = 1;
  Ensemble_protocol protocol;
  Chain_start start;
  // Text naming the start in ensemble.json (e.g. the input file and its hash);
  // part of the parameters checked on resume.
  std::string start_description;
  // Indices (Chain_id::index) of the chains this call runs; empty = all.
  std::vector<std::size_t> chains;
  std::int64_t stop_after_taps = -1;  // test hook: each chain stops after this many taps in this run
};

struct Chain_summary {
  Chain_id chain;
  std::int64_t taps_done = 0;
  std::int64_t deposits = 0;          // stored deposits
  std::int64_t production_start = 0;  // first production tap (0: still equilibrating)
  double phi_bulk_mean = 0, phi_bulk_sem = 0;
  double phi_global_mean = 0, phi_global_sem = 0;
};

struct Ensemble_folder_result {
  bool complete = false;  // every chain finished; manifest.csv, phi_vs_tap.csv and chains.csv written
  std::int64_t taps_this_run = 0;
  std::vector<Chain_summary> chains;  // one per chain, in ensemble order
};

// Runs (or resumes) the ensemble, or the chains it selects, into options.out.
// Progress: one task "ensemble" counting taps, advanced (on the tapping chain's
// thread, under the task's lock) right after each tap and before that tap's files
// are written; nothing here ends the process. A stop request ends every chain
// after its current tap (checkpoint written); the result is then incomplete.
Ensemble_folder_result run_ensemble_folder(const Ensemble_folder_options& options, const Run_control& control = {});

// What run_ensemble_folder does before any chain: validates the options,
// creates the folder and its parameter file or refuses one made with other
// parameters (silo::Error naming the first differing key), and removes the
// temporary files a killed run left. A coordinator calls it once before
// handing the chains out to other processes. Returns the taps the chains'
// checkpoints already hold (what a run then adds is the rest).
std::int64_t prepare_ensemble_folder(const Ensemble_folder_options& options, const Run_control& control = {});

// The state a finished chain of the ensemble recorded in its checkpoint: its
// stored taps (`stored`) and the records of every tap (`history`), the values
// the ensemble's manifest copies. Throws silo::Error naming the chain's folder
// if the chain has not finished (or its files cannot be read).
Chain_state finished_chain_state(const Ensemble_folder_options& options, const Chain_id& chain);

// Folder of a chain inside the ensemble folder, e.g. "A1.1_r0".
std::string chain_folder_name(const Chain_id& chain);

// Stored deposit file name, e.g. "deposit_000010.csv".
std::string deposit_file_name(std::int64_t tap);

}  // namespace silo::study
