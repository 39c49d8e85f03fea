// Statistics of an ensemble of discharges (docs/protocol.md sections 4 and 7): clogging
// fraction, mean avalanche size with its standard error, and the avalanche-size
// distribution, over all runs and over the clogged runs only.
//
// Guarantees: read-only, no I/O; the standard error is the sample standard
// deviation (n - 1) over sqrt(n), NaN when fewer than two runs are counted; the
// mean is NaN for no runs. Histogram bin k counts sizes in [k w, (k + 1) w).
#pragma once
#include <cstddef>
#include <span>
#include <vector>

namespace silo {

// One discharge as the statistics see it.
struct Discharge_outcome {
  std::size_t removed = 0;  // avalanche size
  bool clogged = false;
};

struct Avalanche_statistics {
  std::size_t runs = 0;
  double mean = 0;  // mean avalanche size
  double sem = 0;   // standard error of the mean
  std::size_t min = 0, max = 0;
  std::size_t bin_width = 1;
  std::vector<std::size_t> histogram;  // counts per bin, bins 0 .. max / bin_width
};

struct Discharge_statistics {
  std::size_t runs = 0;
  std::size_t clogged = 0;
  double clogging_fraction = 0;       // clogged / runs (NaN for no runs)
  Avalanche_statistics all;           // every run
  Avalanche_statistics clogged_runs;  // the clogged runs only
};

// Avalanche statistics of the given sizes; bin_width >= 1.
Avalanche_statistics avalanche_statistics(std::span<const std::size_t> sizes, std::size_t bin_width = 1);

Discharge_statistics discharge_statistics(std::span<const Discharge_outcome> runs, std::size_t bin_width = 1);

}  // namespace silo
