// Sample mean and standard error of the mean, the one definition every report
// uses: SEM = sample standard deviation (n - 1) / sqrt(n). The mean is NaN for
// no values, the SEM NaN for fewer than two.
#pragma once
#include <cmath>
#include <span>

namespace silo::analysis {

struct Mean_sem {
  double mean = NAN, sem = NAN;
  std::size_t n = 0;
};

inline Mean_sem mean_sem(std::span<const double> v) {
  Mean_sem m;
  m.n = v.size();
  if (v.empty()) return m;
  double s = 0;
  for (double x : v) s += x;
  m.mean = s / static_cast<double>(v.size());
  if (v.size() < 2) return m;
  double ss = 0;
  for (double x : v) ss += (x - m.mean) * (x - m.mean);
  m.sem = std::sqrt(ss / static_cast<double>(v.size() - 1) / static_cast<double>(v.size()));
  return m;
}

}  // namespace silo::analysis
