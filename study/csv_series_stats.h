// The report of `silo stats` (docs/formats.md): one time series of a CSV file (one row per
// tap or per stored deposit), or the chains of one file (--replica-column), analysed by
// analysis/statistics.h: n, t0, g, n_eff, mean, sem, sem_corrected, verdict and the tests
// behind it, as one JSON object. Options as the flags of `silo stats`; estimators in
// docs/statistics.md. Reads the files, writes nothing.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

namespace silo::study {

struct Csv_series_options {
  std::string input;           // the CSV file: '#' comment lines, a header row, then one row per value
  std::string column;          // the column analysed
  std::string tap_column;      // tap numbers for t0 and change points (empty: "tap" if present, else row index)
  std::string from;            // production region from this tap on (empty: from the detected t0)
  std::string replica_column;  // the column naming each row's chain (empty: one chain)
  std::vector<std::string> selections;  // COLUMN=NUMBER filters
  std::vector<std::string> deposits;    // stored deposits of the chain, for the frozen-bed test
  std::size_t acf_lags = 0;             // > 0: also the autocorrelation function up to this lag
};

struct Csv_series_stats {
  std::string json;                   // one JSON object (its "warnings" included)
  std::vector<std::string> warnings;  // one line each, for stderr
};

// Throws silo::Error naming the file, line, column or option.
Csv_series_stats csv_series_stats(const Csv_series_options& options);

}  // namespace silo::study
