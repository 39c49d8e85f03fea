// Discharges on files (docs/protocol.md section 4, docs/formats.md `silo discharge`): the metadata a
// discharged packing carries, and the resumable ensemble discharge that the
// `discharge-ensemble` command and the scene runner share.
//
// Ensemble layout (docs/discharge.md): for every deposit FILE.packing, the
// output OUT_DIR/FILE.discharge-D<aperture>.packing, written atomically; and the
// manifest OUT_DIR/discharge-D<aperture>.csv with one row per deposit, in input
// order. A deposit whose output already exists is not discharged again: its row
// is read back from that file's header, so an interrupted run resumes where it
// stopped and gives the same files as an uninterrupted one. An output records
// what it was made from (the deposit's content hash, the seed, the deposit's
// index, delta, the numeric mode); a resume with other inputs is refused with
// a message naming the first difference.
#pragma once
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "core/deposition.h"
#include "core/discharge.h"
#include "core/packing.h"
#include "study/run_control.h"

namespace silo::study {

// Header keys of a discharged packing: removed=, clogged= (0|1), initial=,
// discharge_seed=, removed_ids= (the deposit's ids of the disks that left, in order of
// leaving); the aperture is the container's own header field.
void record_discharge(Packing& discharged, const Discharge_result& result, std::uint64_t seed);

// One row of the manifest.
struct Discharge_record {
  std::string deposit_file;  // relative to the output folder (absolute if on another tree)
  double aperture = 0;
  std::size_t removed = 0;
  bool clogged = false;
  std::size_t remaining = 0;
  std::string output_file;  // file name inside the output folder
  bool resumed = false;     // the output existed already (not written in this run)
};

struct Ensemble_discharge_options {
  double aperture = 2.5;
  Deposition_options engine;                // its seed and progress are replaced per discharge
  std::uint64_t seed = 1;                   // discharge k uses discharge_seed(seed, k)
  std::string task = "discharge-ensemble";  // the name of the progress task (unit "discharges")
  // Checked during each discharge (Deposition_options::stop); discharge_ensemble
  // takes control.stop when this is unset. discharge_one throws silo::Interrupted.
  const std::atomic<bool>* stop = nullptr;
  // discharge_one queues its output here when set (the caller then waits for the
  // writer before the file is read); else it writes it at once.
  io::Background_writer* writer = nullptr;
  // Called with discharge k's output when it was already on disk (read back and
  // checked), so that a caller analysing the outputs need not read them again.
  std::function<void(std::size_t k, const Packing& output)> on_read_back;
};

// Output file name of a deposit's discharge: "<stem>.discharge-D<aperture>.packing".
std::string discharge_output_name(const std::filesystem::path& deposit, double aperture);

// Output file names of an ensemble's discharges, one per deposit in order:
// discharge_output_name() when the deposits' stems are all different; else
// (e.g. the replicas A1.1_r0/deposit_000012.csv, A1.1_r1/deposit_000012.csv)
// every name is prefixed with its deposit's folder name and "_"
// ("A1.1_r1_deposit_000012.discharge-D2.5.packing"). Throws silo::Error naming
// both deposits if two names still collide, or a path holds a comma or a line
// break (the manifest is a CSV).
std::vector<std::string> discharge_output_names(const std::vector<std::filesystem::path>& deposits, double aperture);

// Manifest file name for an aperture: "discharge-D<aperture>.csv".
std::string discharge_manifest_name(double aperture);

// One unit of work: discharge number `index` of an ensemble, deposit `deposit`
// into out_dir/output_name (out_dir must exist; the name from
// discharge_output_names), or its row read back if the output exists. Any
// process may run it; the output file is written atomically.
Discharge_record discharge_one(const std::filesystem::path& deposit, const std::filesystem::path& out_dir,
                               const std::string& output_name, const Ensemble_discharge_options& options,
                               std::size_t index);

// Discharges every deposit once into out_dir (created if missing), in parallel
// over control.threads, skipping those whose output exists; writes the manifest;
// returns its rows in input order. Throws silo::Error naming the file on bad
// input (after the other discharges finished, so a rerun only redoes the failed
// ones). On a stop request the discharges not yet started are skipped, no
// manifest is written, and Stopped is thrown.
std::vector<Discharge_record> discharge_ensemble(const std::vector<std::filesystem::path>& deposits,
                                                 const std::filesystem::path& out_dir,
                                                 const Ensemble_discharge_options& options,
                                                 const Run_control& control = {});

std::string format_discharge_manifest(const std::vector<Discharge_record>& records);

// Rows of a discharge manifest written by discharge_ensemble.
std::vector<Discharge_record> read_discharge_manifest(const std::filesystem::path& manifest);

// Deposit files listed in a CSV with a header row: the column "deposit_file",
// "file", "packing" or "path" (the first present). Relative paths are taken
// relative to the manifest's folder.
std::vector<std::filesystem::path> read_deposit_list(const std::filesystem::path& manifest);

}  // namespace silo::study
