// The files of an avalanche sequence (`silo avalanches`, docs/clogging.md): the
// sequence of core/unclog.h run on a deposit, one row per avalanche with the
// geometry of the arch that ended it, written to a folder:
//   DIR/avalanches.csv      one row per avalanche (avalanches_csv_header)
//   DIR/sequence.json       the summary (sequence_json), also the last line on stdout
//   DIR/state_0001.packing  with save_states: the bed after the first clog, ...
// Every file is written atomically; the CSV and the JSON at the end, so a
// folder with avalanches.csv holds a finished sequence.
#pragma once
#include <cstddef>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "analysis/clogging.h"
#include "core/packing.h"
#include "core/unclog.h"

namespace silo::study {

struct Avalanche_run {
  Sequence_options options;
  std::string source;  // the deposit's file, for the summary
  bool save_states = false;
};

struct Avalanche_row {
  Avalanche avalanche;
  analysis::Arch_geometry arch;  // the blocking arch of the clog that ended it (disks = 0: none)
  double bed_height = 0;         // analysis::bed_height of the bed the avalanche started from
  std::size_t clogs = 0;         // clogs so far, this one included
  std::string state_file;        // with save_states and a clog: its file name in the folder
};

struct Avalanche_sequence {
  std::size_t initial = 0;  // disks of the deposit
  std::vector<Avalanche_row> rows;
  Sequence_end end = Sequence_end::clogs;
};

// What a front end gives for a sequence (`silo avalanches`, silo.avalanches), before checking.
struct Avalanche_settings {
  std::string unclog;  // "tap" | "local"
  double aperture = 0, amplitude = 0;
  std::optional<double> radius;  // local only; absent: aperture + 1
  std::int64_t max_avalanches = 100, sweeps = 20, max_attempts = 100;
  std::uint64_t seed = 1;
};

// The sequence's options from the settings, every bound checked against `packing` (the
// aperture inside its width), with messages naming the flag or keyword in `style`
// (--unclog-radius, unclog_radius); the engine's settings are `engine` with the seed.
Sequence_options checked_sequence_options(const Avalanche_settings& settings, const Packing& packing,
                                          const Deposition_options& engine, Parameter_style style);

// "state_0001.packing" for the first clog.
std::string state_file_name(std::size_t clog);

// Refuses (silo::Error naming `name` and the path) a folder that holds the files
// of a sequence (avalanches.csv, sequence.json, state_*.packing) or a path that
// is not a folder; creates it if missing.
void require_fresh_sequence_folder(const std::filesystem::path& dir, const std::string& name);

// Runs the sequence on `packing` (in place) and writes the folder. `row_done` is
// called after every avalanche (progress; it may throw to stop).
Avalanche_sequence run_avalanche_folder(Packing& packing, const Avalanche_run& run, const std::filesystem::path& dir,
                                        const std::function<void(const Avalanche_row&)>& row_done = {});

// The same without files (states not written): the rows of the sequence.
Avalanche_sequence run_avalanche_rows(Packing& packing, const Avalanche_run& run,
                                      const std::function<void(const Avalanche_row&, const Packing&)>& row_done = {});

extern const char* const avalanches_csv_header;
std::string avalanches_csv(const Avalanche_sequence& sequence);
// The rows read back from avalanches.csv (the fields the statistics use); throws
// silo::Error "FILE:LINE: ..." on a malformed file.
std::vector<Avalanche_row> read_avalanches_csv(const std::filesystem::path& file);

// What the statistics use of the rows (analysis/clogging.h): the complete avalanches
// (after an unclogging, ended by a clog), the censored last one, and per clog its arch
// and the complete avalanche that followed it.
analysis::Sequence_sample sequence_sample(const std::vector<Avalanche_row>& rows);
std::vector<analysis::Clog_record> clog_records(const std::vector<Avalanche_row>& rows);

// The avalanches of several sequences at one aperture, pooled in the order added:
// the complete sizes one after the other, the censored disks summed, the clogs in turn.
struct Sequence_pool {
  analysis::Sequence_sample sample;
  std::vector<analysis::Clog_record> clogs;
  void add(const std::vector<Avalanche_row>& rows);
};

nlohmann::json statistics_json(const analysis::Sequence_statistics& statistics);
nlohmann::json arches_json(const analysis::Arch_distributions& arches);
nlohmann::json clogging_fit_json(const analysis::Clogging_fit& fit);

// The summary: parameters, counts, end, and the statistics of the sequence
// (`statistics`: sequence_statistics with the sequence's seed; `arches`).
nlohmann::json sequence_json(const Avalanche_sequence& sequence, const Avalanche_run& run);

// The statistics of several sequence folders (each with avalanches.csv and
// sequence.json), pooled per aperture in the order given, and the fits of the mean
// avalanche against the aperture over the apertures (`silo avalanche-stats`).
nlohmann::json avalanche_statistics_json(const std::vector<std::filesystem::path>& folders, std::size_t bootstrap,
                                         std::uint64_t seed);

}  // namespace silo::study
