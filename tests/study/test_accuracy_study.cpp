// The speed/accuracy study runner: results independent of the thread count,
// every packing checked, statistics over chains, z against the reference.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "study/accuracy_study.h"

namespace silo::study {
namespace {

Accuracy_study_options tiny_study() {
  Accuracy_study_options o;
  o.n = 60;
  o.width = 6;
  o.chains = 3;
  o.taps = 3;
  o.skip_taps = 1;
  o.amplitude = 1.5;
  o.aperture = 2.5;
  o.mc_sweeps = 3;
  o.seed = 5;
  o.bulk_margin = 1.0;
  return o;
}

TEST(AccuracyStudy, SameResultsForEveryThreadCountAndEveryPackingChecked) {
  Accuracy_study_options o = tiny_study();
  const Accuracy_setting s{"delta", Deposition_options{}};
  o.threads = 1;
  const Accuracy_row one = run_accuracy_setting(s, o);
  o.threads = 2;
  const Accuracy_row two = run_accuracy_setting(s, o);
  ASSERT_EQ(one.chains.size(), 3u);
  for (std::size_t k = 0; k < one.chains.size(); ++k) {
    EXPECT_EQ(one.chains[k].mean_phi_bulk, two.chains[k].mean_phi_bulk);
    EXPECT_EQ(one.chains[k].avalanche, two.chains[k].avalanche);
    EXPECT_EQ(one.chains[k].max_overlap, two.chains[k].max_overlap);
    // initial deposit + 3 taps + the discharged state
    EXPECT_EQ(one.chains[k].packings, 5u);
  }
  EXPECT_EQ(one.phi_mean, two.phi_mean);
  EXPECT_EQ(one.packings, 15u);
  EXPECT_EQ(one.invalid_packings, 0u);
  EXPECT_LE(one.max_overlap, 1e-9);
  EXPECT_LE(one.max_support_gap, 1e-9);
  EXPECT_GT(one.phi_mean, 0.6);
  EXPECT_LT(one.phi_mean, 0.95);
  EXPECT_GT(one.phi_sem, 0);
  EXPECT_GT(one.ms_per_deposit, 0);
  EXPECT_GT(one.ms_per_tap, 0);
  // Chains differ (independent streams).
  EXPECT_NE(one.chains[0].mean_phi_bulk, one.chains[1].mean_phi_bulk);
}

TEST(AccuracyStudy, StatisticsAreOverChainMeans) {
  Accuracy_study_options o = tiny_study();
  const Accuracy_row r = run_accuracy_setting({"delta", Deposition_options{}}, o);
  double mean = 0;
  for (const auto& c : r.chains) mean += static_cast<double>(c.avalanche);
  mean /= 3;
  double ss = 0;
  for (const auto& c : r.chains)
    ss += (static_cast<double>(c.avalanche) - mean) * (static_cast<double>(c.avalanche) - mean);
  EXPECT_DOUBLE_EQ(r.avalanche_mean, mean);
  EXPECT_DOUBLE_EQ(r.avalanche_sem, std::sqrt(ss / 2 / 3));
}

TEST(AccuracyStudy, ZIsTheDifferenceInUnitsOfTheCombinedError) {
  std::vector<Accuracy_row> rows(2);
  rows[0].phi_mean = 0.80;
  rows[0].phi_sem = 0.003;
  rows[0].avalanche_mean = 10;
  rows[0].avalanche_sem = 0;
  rows[1].phi_mean = 0.84;
  rows[1].phi_sem = 0.004;
  rows[1].avalanche_mean = 10;
  rows[1].avalanche_sem = 0;
  compare_with_reference(rows, 1);
  EXPECT_NEAR(rows[0].z_phi, -0.04 / 0.005, 1e-12);
  EXPECT_EQ(rows[1].z_phi, 0);
  EXPECT_EQ(rows[0].z_avalanche, 0);  // equal means, no error at all
  EXPECT_THROW(compare_with_reference(rows, 2), Error);
}

TEST(AccuracyStudy, DefaultSettingsCoverSectionEightWithTheReferenceLast) {
  const auto s = default_accuracy_settings();
  ASSERT_EQ(s.size(), 12u);
  EXPECT_EQ(s.back().group, "reference");
  EXPECT_EQ(s.back().engine.delta, 0.001);
  EXPECT_EQ(s.back().engine.numeric, geo::Numeric_mode::extended);
  EXPECT_EQ(setting_label(s[4].engine), "delta=0.0062 filtered grid");
}

TEST(AccuracyStudy, BadOptionsNameTheFlag) {
  Accuracy_study_options o = tiny_study();
  o.skip_taps = 3;
  EXPECT_THROW(o.validate(), Error);
  o = tiny_study();
  o.aperture = 6;
  EXPECT_THROW(o.validate(), Error);
  o = tiny_study();
  o.chains = 1;
  EXPECT_THROW(o.validate(), Error);
}

}  // namespace
}  // namespace silo::study
