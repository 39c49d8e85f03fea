// Discharge statistics: hand-computed mean, standard error and histograms.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "analysis/discharge_stats.h"

namespace silo {
namespace {

TEST(DischargeStats, HandComputedEnsemble) {
  const std::vector<Discharge_outcome> runs{{10, true}, {20, true}, {30, false}, {0, true}, {40, false}};
  const Discharge_statistics s = discharge_statistics(runs, 10);
  EXPECT_EQ(s.runs, 5u);
  EXPECT_EQ(s.clogged, 3u);
  EXPECT_DOUBLE_EQ(s.clogging_fraction, 0.6);
  // All: mean 20, sample variance 250, sem sqrt(250 / 5) = sqrt(50).
  EXPECT_DOUBLE_EQ(s.all.mean, 20.0);
  EXPECT_DOUBLE_EQ(s.all.sem, std::sqrt(50.0));
  EXPECT_EQ(s.all.min, 0u);
  EXPECT_EQ(s.all.max, 40u);
  EXPECT_EQ(s.all.histogram, (std::vector<std::size_t>{1, 1, 1, 1, 1}));
  // Clogged only: {10, 20, 0}: mean 10, variance 100, sem sqrt(100 / 3).
  EXPECT_EQ(s.clogged_runs.runs, 3u);
  EXPECT_DOUBLE_EQ(s.clogged_runs.mean, 10.0);
  EXPECT_DOUBLE_EQ(s.clogged_runs.sem, std::sqrt(100.0 / 3));
  EXPECT_EQ(s.clogged_runs.histogram, (std::vector<std::size_t>{1, 1, 1}));
}

TEST(DischargeStats, HistogramCountsEveryRunOnce) {
  const std::vector<std::size_t> sizes{3, 3, 4, 7, 0, 9};
  const auto s = avalanche_statistics(sizes, 3);
  EXPECT_EQ(s.histogram, (std::vector<std::size_t>{1, 3, 1, 1}));  // [0,3) [3,6) [6,9) [9,12)
  std::size_t total = 0;
  for (auto c : s.histogram) total += c;
  EXPECT_EQ(total, sizes.size());
  EXPECT_THROW(avalanche_statistics(sizes, 0), std::invalid_argument);
}

TEST(DischargeStats, DegenerateEnsembles) {
  const Discharge_statistics none = discharge_statistics({});
  EXPECT_EQ(none.runs, 0u);
  EXPECT_TRUE(std::isnan(none.clogging_fraction));
  EXPECT_TRUE(std::isnan(none.all.mean));
  const std::vector<Discharge_outcome> one{{5, false}};
  const Discharge_statistics s = discharge_statistics(one);
  EXPECT_DOUBLE_EQ(s.all.mean, 5.0);
  EXPECT_TRUE(std::isnan(s.all.sem)) << "no standard error from one run";
  EXPECT_EQ(s.clogged_runs.runs, 0u);
  EXPECT_TRUE(s.clogged_runs.histogram.empty());
}

}  // namespace
}  // namespace silo
