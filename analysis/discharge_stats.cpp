#include "analysis/discharge_stats.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace silo {

Avalanche_statistics avalanche_statistics(std::span<const std::size_t> sizes, std::size_t bin_width) {
  if (bin_width == 0) throw std::invalid_argument("avalanche histogram bin width must be >= 1");
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  Avalanche_statistics s;
  s.bin_width = bin_width;
  s.runs = sizes.size();
  if (sizes.empty()) {
    s.mean = s.sem = nan;
    return s;
  }
  const auto [lo, hi] = std::minmax_element(sizes.begin(), sizes.end());
  s.min = *lo;
  s.max = *hi;
  double sum = 0;
  for (const std::size_t v : sizes) sum += static_cast<double>(v);
  const double n = static_cast<double>(sizes.size());
  s.mean = sum / n;
  if (sizes.size() < 2) {
    s.sem = nan;
  } else {
    double ss = 0;
    for (const std::size_t v : sizes) ss += (static_cast<double>(v) - s.mean) * (static_cast<double>(v) - s.mean);
    s.sem = std::sqrt(ss / (n - 1) / n);
  }
  s.histogram.assign(s.max / bin_width + 1, 0);
  for (const std::size_t v : sizes) ++s.histogram[v / bin_width];
  return s;
}

Discharge_statistics discharge_statistics(std::span<const Discharge_outcome> runs, std::size_t bin_width) {
  Discharge_statistics d;
  d.runs = runs.size();
  std::vector<std::size_t> all, clogged;
  for (const auto& r : runs) {
    all.push_back(r.removed);
    if (r.clogged) clogged.push_back(r.removed);
  }
  d.clogged = clogged.size();
  d.clogging_fraction = runs.empty() ? std::numeric_limits<double>::quiet_NaN()
                                     : static_cast<double>(d.clogged) / static_cast<double>(d.runs);
  d.all = avalanche_statistics(all, bin_width);
  d.clogged_runs = avalanche_statistics(clogged, bin_width);
  return d;
}

}  // namespace silo
