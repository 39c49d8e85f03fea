// Calibration of the series statistics (analysis/statistics.h) on synthetic AR(1) series:
// prints the two tables of docs/statistics.md (estimated g, coverage of nominal 95%
// intervals, false alarms on stationary series; power against steps). Deterministic
// (the project's Rng, fixed seeds); about a minute on one core.
//   build/bin/calibrate_statistics [series_per_row]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <tuple>
#include <utility>
#include <vector>

#include "analysis/statistics.h"
#include "core/random.h"

namespace {

using namespace silo::analysis;
using silo::Rng;

std::vector<double> ar1(Rng& rng, std::size_t n, double phi) {
  std::vector<double> x(n);
  double v = rng.normal() / std::sqrt(1 - phi * phi);
  for (auto& xi : x) {
    xi = v;
    v = phi * v + rng.normal();
  }
  return x;
}

void coverage_row(double phi, std::size_t n, int reps) {
  Rng rng(2024, 5);
  int cover = 0, cover_auto = 0, alarms = 0, alarms_auto = 0, naive = 0;
  double g_sum = 0, g_sq = 0, t0 = 0;
  for (int k = 0; k < reps; ++k) {
    const auto x = ar1(rng, n, phi);  // true mean 0
    Series_options fixed_region;
    fixed_region.region_start = 0;
    const Series_analysis a = analyse_series(x, fixed_region), b = analyse_series(x);
    g_sum += a.region.g;
    g_sq += a.region.g * a.region.g;
    cover += std::abs(a.region.mean) < 1.96 * a.region.sem_corrected;
    naive += std::abs(a.region.mean) < 1.96 * a.region.sem;
    cover_auto += std::abs(b.region.mean) < 1.96 * b.region.sem_corrected;
    alarms += a.verdict != Verdict::stationary;
    alarms_auto += b.verdict != Verdict::stationary;
    t0 += static_cast<double>(b.equilibration.t0);
  }
  const double g = (1 + phi) / (1 - phi), mean_g = g_sum / reps, sd_g = std::sqrt(g_sq / reps - mean_g * mean_g);
  const auto share = [&](int c) { return static_cast<double>(c) / reps; };
  std::printf("| %g | %zu | %.0f | %.2f | %.2f +- %.2f | %.3f | %.3f | %.3f | %.3f | %.3f | %.0f |\n", phi, n,
              static_cast<double>(n) / g, g, mean_g, sd_g, share(naive), share(cover), share(cover_auto), share(alarms),
              share(alarms_auto), t0 / reps);
}

void power_row(double phi, std::size_t n, double step, int reps) {
  Rng rng(77, 5);
  const double sd = 1 / std::sqrt(1 - phi * phi);
  int detected = 0, located = 0;
  const double at = 2.0 * static_cast<double>(n) / 3;
  for (int k = 0; k < reps; ++k) {
    auto x = ar1(rng, n, phi);
    for (std::size_t i = 2 * n / 3; i < n; ++i) x[i] += step * sd;
    Series_options fixed_region;
    fixed_region.region_start = 0;
    const Series_analysis a = analyse_series(x, fixed_region);
    detected += a.verdict == Verdict::drifting;
    for (const auto& c : a.changes)
      located += std::abs(static_cast<double>(c.index) - at) < static_cast<double>(n) / 20;
  }
  std::printf("| %g | %zu | %g | %.2f | %.2f |\n", phi, n, step, static_cast<double>(detected) / reps,
              static_cast<double>(located) / reps);
}

}  // namespace

int main(int argc, char** argv) {
  const int reps = argc > 1 ? std::atoi(argv[1]) : 1000;
  if (reps < 1) {
    std::fprintf(stderr, "calibrate_statistics: series_per_row must be a positive integer\n");
    return 1;
  }
  std::printf(
      "| phi | n | n/g | g | g estimated (mean +- sd) | naive cover | corrected cover | cover from t0 | alarms | "
      "alarms from t0 | mean t0 |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
  const std::pair<double, std::size_t> rows[] = {{0, 500},    {0.5, 1000}, {0.8, 2000},  {0.9, 600},
                                                 {0.9, 2000}, {0.9, 5000}, {0.95, 5000}, {0.98, 5000}};
  for (const auto& [phi, n] : rows) coverage_row(phi, n, reps);
  std::printf("\n| phi | n | step / sd | detected | located within n/20 |\n|---|---|---|---|---|\n");
  const std::tuple<double, std::size_t, double> steps[] = {{0.9, 2000, 0.25}, {0.9, 2000, 0.5}, {0.9, 2000, 1},
                                                           {0.9, 6000, 0.25}, {0.9, 6000, 0.5}, {0.5, 1000, 0.25},
                                                           {0.5, 1000, 0.5}};
  for (const auto& [phi, n, step] : steps) power_row(phi, n, step, std::max(1, reps / 2));
  return 0;
}
