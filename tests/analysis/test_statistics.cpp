// Statistics of correlated series (analysis/statistics.h, docs/statistics.md), validated
// on synthetic AR(1) series x_{t+1} = phi x_t + e_t, whose statistical inefficiency is
// g = (1 + phi) / (1 - phi) exactly. Every series comes from the project's Rng with a fixed
// seed, so the rates below are deterministic; they are asserted with the margins the issue
// sets (g within 10%, 95% intervals cover 93-97%, >= 95% of stationary series pass).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "analysis/statistics.h"
#include "core/random.h"
#include "support/synthetic_series.h"

namespace {

using namespace silo::analysis;
using silo::Rng;

std::vector<double> ar1(Rng& rng, std::size_t n, double phi, double mean = 0, double noise = 1) {
  return silo::test::ar1_series(rng, n, phi, mean, noise);
}

double g_exact(double phi) { return (1 + phi) / (1 - phi); }

TEST(Series_statistics, MeanAndSemOfIndependentSamples) {
  const std::vector<double> v = {1, 2, 3, 4};
  const Mean_sem m = mean_sem(v);
  EXPECT_EQ(m.n, 4u);
  EXPECT_DOUBLE_EQ(m.mean, 2.5);
  EXPECT_NEAR(m.sem, std::sqrt(5.0 / 3.0 / 4.0), 1e-15);
  EXPECT_TRUE(std::isnan(mean_sem(std::vector<double>{}).mean));
  EXPECT_TRUE(std::isnan(mean_sem(std::vector<double>{1.0}).sem));
}

TEST(Series_statistics, AutocorrelationMatchesTheDirectSum) {
  const std::vector<double> x = {1, 3, 2, 5, 4, 4, 0, 2};
  const double m = 21.0 / 8;
  double c0 = 0;
  for (double v : x) c0 += (v - m) * (v - m);
  const auto rho = autocorrelation(x, 10);
  ASSERT_EQ(rho.size(), 8u);  // lags past n - 1 are omitted
  for (std::size_t k = 0; k < rho.size(); ++k) {
    double c = 0;
    for (std::size_t i = 0; i + k < x.size(); ++i) c += (x[i] - m) * (x[i + k] - m);
    EXPECT_NEAR(rho[k], c / c0, 1e-13) << "lag " << k;
  }
}

TEST(Series_statistics, AutocorrelationOfAnAr1SeriesDecaysAsPhiToTheLag) {
  Rng rng(11, 0);
  const auto x = ar1(rng, 200000, 0.8);
  const auto rho = autocorrelation(x, 5);
  for (int k = 0; k <= 5; ++k) EXPECT_NEAR(rho[k], std::pow(0.8, k), 0.01) << "lag " << k;
}

TEST(Series_statistics, InefficiencyOfLongAr1SeriesIsWithinTenPercent) {
  for (double phi : {0.0, 0.5, 0.8, 0.9, 0.95}) {
    for (std::uint64_t seed : {1, 2, 3}) {
      Rng rng(seed, 100);
      const auto x = ar1(rng, 100000, phi);
      const Inefficiency ie = statistical_inefficiency(x);
      EXPECT_NEAR(ie.g / g_exact(phi), 1.0, 0.10) << "phi " << phi << " seed " << seed << " g " << ie.g;
      EXPECT_FALSE(ie.constant);
      EXPECT_GE(ie.g, 1.0);
    }
  }
}

TEST(Series_statistics, CorrectedIntervalsCoverTheTrueMean) {
  // 2000 series of 2000 values with g = 9 (about 220 effective samples each).
  Rng rng(5, 7);
  int covered = 0, naive_covered = 0;
  constexpr int series = 2000;
  const double true_mean = 0.85;
  for (int s = 0; s < series; ++s) {
    const auto x = ar1(rng, 2000, 0.8, true_mean, 0.001);
    const Series_summary m = summarise_series(x);
    covered += std::abs(m.mean - true_mean) < 1.96 * m.sem_corrected;
    naive_covered += std::abs(m.mean - true_mean) < 1.96 * m.sem;
  }
  const double coverage = static_cast<double>(covered) / series;
  EXPECT_GE(coverage, 0.93);
  EXPECT_LE(coverage, 0.97);
  // The naive error treats 2000 correlated values as independent: it covers far less.
  EXPECT_LT(static_cast<double>(naive_covered) / series, 0.60);
}

TEST(Series_statistics, ConstantSeriesIsFrozenWithOneEffectiveSample) {
  const std::vector<double> x(500, 0.8796);
  const Inefficiency ie = statistical_inefficiency(x);
  EXPECT_TRUE(ie.constant);
  EXPECT_EQ(ie.g, 500.0);
  const Series_summary s = summarise_series(x);
  EXPECT_DOUBLE_EQ(s.n_eff, 1.0);
  EXPECT_LT(s.sem, 1e-15);  // zero up to the rounding of the mean
  EXPECT_TRUE(std::isnan(s.sem_corrected));
  const Series_analysis a = analyse_series(x);
  EXPECT_EQ(a.verdict, Verdict::frozen);
  EXPECT_DOUBLE_EQ(a.repeats, 1.0);
  const auto w = series_warnings(a, "A = 1.05", "phi");
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("A = 1.05: phi repeats itself in 100% of consecutive values"), std::string::npos) << w[0];
}

TEST(Series_statistics, RepeatsWithinTheToleranceFreezeAChain) {
  // A chain that comes back to the same bed in 70% of its taps, up to rounding.
  Rng rng(3, 0);
  std::vector<double> x;
  double level = 0.88;
  for (int i = 0; i < 300; ++i) {
    if (rng.uniform() < 0.3) level = 0.88 + 0.001 * rng.normal();
    x.push_back(level * (1 + 1e-14 * rng.normal()));
  }
  EXPECT_GT(repeat_fraction(x), 0.6);
  EXPECT_LT(repeat_fraction(x, 0), 0.1);  // tolerance 0: exact repeats only
  EXPECT_EQ(analyse_series(x).verdict, Verdict::frozen);
  Rng noise(4, 0);
  EXPECT_EQ(repeat_fraction(ar1(noise, 300, 0.9)), 0.0);
}

TEST(Series_statistics, StationarySeriesRaiseNoAlarmInAtLeast95PercentOfCases) {
  int alarms_region = 0, alarms_auto = 0;
  constexpr int series = 300;
  for (int s = 0; s < series; ++s) {
    Rng rng(1000 + static_cast<std::uint64_t>(s), 3);
    const double phi = (s % 3 == 0) ? 0.0 : (s % 3 == 1) ? 0.5 : 0.9;
    const auto x = ar1(rng, 2000, phi, 0.85, 0.002);
    Series_options fixed_region;
    fixed_region.region_start = 0;
    const Series_analysis a = analyse_series(x, fixed_region);
    alarms_region += a.verdict != Verdict::stationary;
    const Series_analysis b = analyse_series(x);
    alarms_auto += b.verdict != Verdict::stationary;
    if (a.verdict == Verdict::stationary) {
      EXPECT_TRUE(series_warnings(a, "A", "phi").empty());
    }
  }
  EXPECT_LE(alarms_region, series * 5 / 100) << alarms_region << " of " << series;
  EXPECT_LE(alarms_auto, series * 5 / 100) << alarms_auto << " of " << series;
}

TEST(Series_statistics, StepChangeIsDetectedAndLocated) {
  // A = 1.1-like: phi near 0.849 for 3000 taps, then 0.880 (an ordered state).
  int detected = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    Rng rng(seed, 9);
    auto x = ar1(rng, 5000, 0.9, 0.849, 0.0007);  // marginal sd 0.0016
    for (std::size_t i = 3000; i < x.size(); ++i) x[i] += 0.031;
    Series_options production;
    production.region_start = 0;
    const Series_analysis a = analyse_series(x, production);
    if (a.verdict != Verdict::drifting) continue;
    ++detected;
    ASSERT_EQ(a.changes.size(), 1u) << "seed " << seed;
    EXPECT_NEAR(static_cast<double>(a.changes[0].index), 3000.0, 20.0);
    EXPECT_NEAR(a.changes[0].mean_before, 0.849, 0.002);
    EXPECT_NEAR(a.changes[0].mean_after, 0.880, 0.002);
  }
  EXPECT_EQ(detected, 20);
}

TEST(Series_statistics, ModestStepIsDetected) {
  // A step of one marginal standard deviation at two thirds of a series of g = 19.
  int detected = 0, located = 0;
  constexpr int series = 50;
  for (int s = 0; s < series; ++s) {
    Rng rng(500 + static_cast<std::uint64_t>(s), 1);
    auto x = ar1(rng, 3000, 0.9);
    const double sd = 1 / std::sqrt(1 - 0.81);
    for (std::size_t i = 2000; i < x.size(); ++i) x[i] += sd;
    Series_options production;
    production.region_start = 0;
    const Series_analysis a = analyse_series(x, production);
    detected += a.verdict == Verdict::drifting;
    for (const auto& c : a.changes) located += std::abs(static_cast<double>(c.index) - 2000) < 200;
  }
  EXPECT_GE(detected, series * 9 / 10);
  EXPECT_GE(located, series * 8 / 10);
}

TEST(Series_statistics, SeveralStepsGiveSeveralChangePoints) {
  Rng rng(21, 0);
  auto x = ar1(rng, 6000, 0.5, 0, 0.1);
  for (std::size_t i = 2000; i < x.size(); ++i) x[i] += 1;
  for (std::size_t i = 4000; i < x.size(); ++i) x[i] -= 2;
  const auto c = change_points(x);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_NEAR(static_cast<double>(c[0].index), 2000, 5);
  EXPECT_NEAR(static_cast<double>(c[1].index), 4000, 5);
  EXPECT_NEAR(c[0].mean_before, 0, 0.05);
  EXPECT_NEAR(c[0].mean_after, 1, 0.05);
  EXPECT_NEAR(c[1].mean_after, -1, 0.05);
}

TEST(Series_statistics, LinearDriftIsCaughtByTheThirds) {
  Rng rng(8, 0);
  auto x = ar1(rng, 3000, 0.5);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] += 2.0 * static_cast<double>(i) / 3000;
  const Thirds_test t = thirds_test(x);
  ASSERT_TRUE(t.tested);
  EXPECT_LT(t.p_value, 1e-6);
  EXPECT_LT(t.means[0], t.means[1]);
  EXPECT_LT(t.means[1], t.means[2]);
  Series_options production;
  production.region_start = 0;
  EXPECT_EQ(analyse_series(x, production).verdict, Verdict::drifting);
}

TEST(Series_statistics, EquilibrationSkipsTheInitialTransient) {
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    Rng rng(seed, 2);
    auto x = ar1(rng, 4000, 0.8, 0.85, 0.001);  // marginal sd 0.0017
    // Relaxation from 0.77 with a time constant of 100 taps (below 1 sd after ~400).
    for (std::size_t i = 0; i < x.size(); ++i) x[i] -= 0.08 * std::exp(-static_cast<double>(i) / 100);
    const Equilibration e = detect_equilibration(x);
    EXPECT_GE(e.t0, 300u) << "seed " << seed;
    EXPECT_LE(e.t0, 1200u) << "seed " << seed;
    const Series_analysis a = analyse_series(x);
    EXPECT_EQ(a.region_start, e.t0);
    EXPECT_NEAR(a.region.mean, 0.85, 4 * a.region.sem_corrected);
  }
  // Stationary from the start: little is thrown away.
  Rng rng(77, 0);
  EXPECT_LT(detect_equilibration(ar1(rng, 4000, 0.8)).t0, 1000u);
}

TEST(Series_statistics, RegionStartMustLeaveTwoValues) {
  const std::vector<double> x = {1, 2, 3};
  Series_options o;
  o.region_start = 2;
  EXPECT_THROW(analyse_series(x, o), std::invalid_argument);
}

TEST(Series_statistics, SplitRhatByHand) {
  // Halves [1,2] [3,4] [5,6] [7,8]: W = 0.5, B = 2/3 * 20, var+ = 0.25 + B / 2.
  const std::vector<double> a = {1, 2, 3, 4}, b = {5, 6, 7, 8};
  const double r = split_rhat({a, b});
  EXPECT_NEAR(r, std::sqrt((0.25 + 20.0 / 3.0) / 0.5), 1e-12);
}

TEST(Series_statistics, SplitRhatSeparatesAgreeingFromDisagreeingReplicas) {
  Rng rng(31, 0);
  const auto a = ar1(rng, 2000, 0.8), b = ar1(rng, 2000, 0.8), c = ar1(rng, 2000, 0.8);
  EXPECT_LT(split_rhat({a, b, c}), 1.05);
  auto shifted = c;
  for (auto& v : shifted) v += 3;  // one replica in another state
  EXPECT_GT(split_rhat({a, b, shifted}), 1.1);
}

TEST(Series_statistics, HeterogeneityOfReplicaMeans) {
  const std::vector<double> same = {0.85, 0.85, 0.85}, sems = {0.001, 0.001, 0.001};
  const Heterogeneity h = replica_heterogeneity(same, sems);
  EXPECT_EQ(h.k, 3u);
  EXPECT_DOUBLE_EQ(h.q, 0);
  EXPECT_DOUBLE_EQ(h.p_value, 1);
  EXPECT_DOUBLE_EQ(h.i2, 0);
  // Two replicas 10 errors apart: Q = 50, chi^2 with 1 dof: p = erfc(5).
  const std::vector<double> apart = {0.849, 0.850}, e = {1e-4, 1e-4};
  const Heterogeneity g = replica_heterogeneity(apart, e);
  EXPECT_NEAR(g.q, 50, 1e-6);
  EXPECT_NEAR(g.p_value / std::erfc(5.0), 1, 1e-6);
  EXPECT_NEAR(g.mean, 0.8495, 1e-12);
  EXPECT_NEAR(g.i2, 49.0 / 50.0, 1e-9);
  // Replicas of one stationary process agree in about 95% of cases at the 5% level.
  int rejected = 0;
  for (std::uint64_t s = 0; s < 200; ++s) {
    Rng rng(s, 44);
    std::vector<double> m, se;
    for (int r = 0; r < 4; ++r) {
      const Series_summary x = summarise_series(ar1(rng, 1000, 0.5));
      m.push_back(x.mean);
      se.push_back(x.sem_corrected);
    }
    rejected += replica_heterogeneity(m, se).p_value < 0.05;
  }
  EXPECT_LE(rejected, 20);
  EXPECT_GE(rejected, 2);
}

TEST(Series_statistics, CageTrackerFreezesACagedBedAndNotARearrangedOne) {
  const std::vector<double> x0 = {0.5, 1.5, 2.5, 3.5}, y0 = {0.5, 0.5, 0.5, 0.5};
  Cage_tracker caged;
  caged.add(x0, y0);
  EXPECT_FALSE(caged.is_frozen());  // one deposit proves nothing
  const std::vector<double> x1 = {0.55, 1.45, 2.5, 3.6}, y1 = {0.5, 0.52, 0.49, 0.5};
  caged.add(x1, y1);
  caged.add(x0, y0);
  EXPECT_TRUE(caged.is_frozen());
  EXPECT_DOUBLE_EQ(caged.max_escaped_fraction(), 0);
  EXPECT_DOUBLE_EQ(caged.last_mean_displacement(), 0);

  Cage_tracker moving(0.5, 0.2);  // frozen while at most 20% escape
  moving.add(x0, y0);
  const std::vector<double> x2 = {0.5, 1.5, 3.5, 2.5};  // two disks swapped places
  moving.add(x2, y0);
  EXPECT_DOUBLE_EQ(moving.max_escaped_fraction(), 0.5);
  EXPECT_FALSE(moving.is_frozen());
  EXPECT_DOUBLE_EQ(moving.last_mean_displacement(), 0.5);

  const std::vector<double> three = {0.5, 1.5, 2.5};
  EXPECT_THROW(caged.add(three, three), std::invalid_argument);

  // With positions frozen, the chain is frozen whatever its values say.
  Rng rng(2, 0);
  const Series_analysis a = analyse_series(ar1(rng, 500, 0.0, 0.88, 0.0008));
  EXPECT_EQ(a.verdict, Verdict::stationary);
  EXPECT_EQ(combined_verdict(a, &caged), Verdict::frozen);
  EXPECT_EQ(combined_verdict(a, &moving), Verdict::stationary);
  const auto w = series_warnings(a, "A = 1.05", "phi", {}, &caged);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0].rfind("A = 1.05: the bed is frozen: over 3 stored deposits at most 0% of the disks moved", 0), 0u)
      << w[0];
}

TEST(Series_statistics, WarningSentenceOfAJump) {
  // The production region of A = 1.1 in the issue: taps 1001..6000, a jump at tap 4000.
  Rng rng(4, 4);
  std::vector<double> taps, x = ar1(rng, 5000, 0.6, 0.849, 0.001);
  for (std::size_t i = 0; i < x.size(); ++i) {
    taps.push_back(1001.0 + static_cast<double>(i));
    if (taps.back() >= 4000) x[i] += 0.031;
  }
  Series_options production;
  production.region_start = 0;
  const Series_analysis a = analyse_series(x, production);
  ASSERT_EQ(a.verdict, Verdict::drifting);
  const auto w = series_warnings(a, "A = 1.1", "phi", taps);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0],
            "A = 1.1: phi jumps from 0.849 to 0.880 at tap ~4000; the production region is not stationary; "
            "results mix two states");
}

TEST(Series_statistics, ApproximatePositions) {
  EXPECT_EQ(approximate_position(4017), "4000");
  EXPECT_EQ(approximate_position(3612), "3600");
  EXPECT_EQ(approximate_position(252), "250");
  EXPECT_EQ(approximate_position(37), "37");
  EXPECT_EQ(approximate_position(12960), "13000");
}

TEST(Series_statistics, FewEffectiveSamplesAreWarnedAbout) {
  Rng rng(6, 0);
  Series_options production;
  production.region_start = 0;
  const Series_analysis a = analyse_series(ar1(rng, 200, 0.97), production);
  ASSERT_LT(a.region.n_eff, 10);
  const auto w = series_warnings(a, "A = 2", "phi");
  ASSERT_FALSE(w.empty());
  EXPECT_NE(w.back().find("effective samples in the production region"), std::string::npos) << w.back();
}

}  // namespace

namespace {

using namespace silo::analysis;
using silo::Rng;

TEST(Chain_decisions, EquilibrationIsDeclaredAfterTheTransientWithEnoughSamples) {
  Rng rng(12, 0);
  auto x = silo::test::ar1_series(rng, 3000, 0.8, 0.85, 0.001);  // g = 9
  for (std::size_t i = 0; i < x.size(); ++i) x[i] -= 0.08 * std::exp(-static_cast<double>(i) / 100);
  // Scanning the growing history as a chain does, every 10 taps.
  std::size_t declared = 0;
  for (std::size_t n = 20; n <= x.size(); n += 10) {
    const Equilibration_check c = check_equilibration(std::span(x).first(n));
    if (c.equilibrated) {
      declared = n;
      EXPECT_GE(c.n_eff, 50);
      EXPECT_GE(c.t0, 250u);
      break;
    }
  }
  // The transient lasts ~300-400 taps; 50 effective samples of g ~ 9 need ~450 more.
  EXPECT_GE(declared, 600u);
  EXPECT_LE(declared, 2000u);
  EXPECT_FALSE(check_equilibration(std::span(x).first(19)).equilibrated);
  // A frozen history is equilibrated at once: more taps would not change it.
  EXPECT_TRUE(check_equilibration(std::vector<double>(40, 0.88)).equilibrated);
}

TEST(Chain_decisions, TargetSemNeedsTheErrorAndEnoughEffectiveSamples) {
  Rng rng(13, 0);
  const auto x = silo::test::ar1_series(rng, 4000, 0.8, 0.85, 0.001);  // sd 0.00167, g = 9
  const Series_summary s = summarise_series(x);
  EXPECT_TRUE(is_target_sem_reached(x, s.sem_corrected * 1.01));
  EXPECT_FALSE(is_target_sem_reached(x, s.sem_corrected * 0.99));
  // Few values: a generous target is not met before 20 effective samples.
  const auto first = std::span(x).first(100);
  EXPECT_LT(summarise_series(first).n_eff, 20);
  EXPECT_FALSE(is_target_sem_reached(first, 1.0));
  EXPECT_FALSE(is_target_sem_reached(std::vector<double>(500, 0.88), 1.0));  // frozen: no error at all
}

TEST(Chain_decisions, DecorrelatedSpacingIsAtLeastGAndTheFloor) {
  Rng rng(14, 0);
  const auto x = silo::test::ar1_series(rng, 20000, 0.95, 0, 1);  // g = 39
  const auto spacing = decorrelated_spacing(x, 10);
  EXPECT_GE(spacing, 35);
  EXPECT_LE(spacing, 44);
  EXPECT_EQ(spacing, static_cast<std::int64_t>(std::ceil(statistical_inefficiency(x).g)));
  const auto white = silo::test::ar1_series(rng, 2000, 0.0);
  EXPECT_EQ(decorrelated_spacing(white, 10), 10);
  EXPECT_EQ(decorrelated_spacing(std::vector<double>{1.0}, 7), 7);
}

}  // namespace

namespace {

using namespace silo::analysis;
using silo::Rng;

TEST(Replica_statistics, AgreeingReplicasCombineTheirEffectiveSamples) {
  std::vector<std::vector<double>> chains;
  for (std::uint64_t r = 0; r < 4; ++r) {
    Rng rng(40 + r, 1);
    chains.push_back(silo::test::ar1_series(rng, 2000, 0.8, 0.85, 0.001));
  }
  const std::vector<std::span<const double>> spans(chains.begin(), chains.end());
  Series_options production;
  production.region_start = 0;
  const Replica_analysis a = analyse_replicas(spans, {production});
  ASSERT_EQ(a.replicas.size(), 4u);
  EXPECT_TRUE(a.replicas_agree);
  EXPECT_EQ(a.verdict, Verdict::stationary);
  EXPECT_EQ(a.n, 8000u);
  double n_eff = 0, var = 0, sum = 0;
  for (const auto& r : a.replicas) {
    n_eff += r.region.n_eff;
    var += r.region.sem_corrected * r.region.sem_corrected / 16;
    sum += r.region.mean;
  }
  EXPECT_DOUBLE_EQ(a.n_eff, n_eff);
  EXPECT_NEAR(a.mean, sum / 4, 1e-14);
  EXPECT_NEAR(a.sem_corrected, std::sqrt(var), 1e-15);
  EXPECT_NEAR(a.g, 8000 / n_eff, 1e-12);
  EXPECT_LT(a.rhat, 1.05);
  EXPECT_NEAR(a.sem_corrected, 0.0017 * 3 / std::sqrt(8000.0), 0.0017 * 3 / std::sqrt(8000.0) * 0.2);
  EXPECT_TRUE(replica_warnings(a, "A = 2", "phi").empty());
}

TEST(Replica_statistics, ReplicasInDifferentStatesDisagree) {
  // One chain ordered (0.880), three disordered (0.849): issue 19's A = 1.1 with replicas.
  std::vector<std::vector<double>> chains;
  for (std::uint64_t r = 0; r < 4; ++r) {
    Rng rng(50 + r, 1);
    chains.push_back(silo::test::ar1_series(rng, 2000, 0.8, r == 2 ? 0.880 : 0.849, 0.001));
  }
  const std::vector<std::span<const double>> spans(chains.begin(), chains.end());
  Series_options production;
  production.region_start = 0;
  const Replica_analysis a = analyse_replicas(spans, {production});
  EXPECT_FALSE(a.replicas_agree);
  EXPECT_EQ(a.verdict, Verdict::stationary);  // each chain is stationary on its own
  EXPECT_LT(a.heterogeneity.p_value, 1e-10);
  EXPECT_GT(a.rhat, 1.5);
  EXPECT_DOUBLE_EQ(a.sem_corrected, a.sem_between);
  // sd of {0.849, 0.849, 0.880, 0.849} is 0.031 / 2; over sqrt(4) replicas, 0.031 / 4.
  EXPECT_NEAR(a.sem_between, 0.031 / 4, 0.001);
  const auto w = replica_warnings(a, "A = 1.1", "phi");
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0].rfind("A = 1.1: the replicas disagree on phi (means 0.849, 0.849, 0.880, 0.849;", 0), 0u) << w[0];
}

TEST(Replica_statistics, OneDriftingOrFrozenReplicaDecidesTheVerdict) {
  std::vector<std::vector<double>> chains;
  for (std::uint64_t r = 0; r < 3; ++r) {
    Rng rng(60 + r, 1);
    chains.push_back(silo::test::ar1_series(rng, 1000, 0.5, 0.85, 0.001));
  }
  for (std::size_t i = 600; i < 1000; ++i) chains[1][i] += 0.02;
  const std::vector<std::span<const double>> spans(chains.begin(), chains.end());
  Series_options production;
  production.region_start = 0;
  const Replica_analysis a = analyse_replicas(spans, {production});
  EXPECT_EQ(a.verdict, Verdict::drifting);
  const auto w = replica_warnings(a, "A = 1.1", "phi");
  ASSERT_GE(w.size(), 1u);
  EXPECT_EQ(w[0].rfind("A = 1.1, replica 1: phi jumps from", 0), 0u) << w[0];

  Cage_tracker frozen;
  const std::vector<double> x = {0.5, 1.5}, y = {0.5, 0.5};
  frozen.add(x, y);
  frozen.add(x, y);
  chains[1] = chains[0];
  const std::vector<std::span<const double>> calm(chains.begin(), chains.end());
  EXPECT_EQ(analyse_replicas(calm, {production}, {nullptr, nullptr, &frozen}).verdict, Verdict::frozen);
}

}  // namespace
