// The statistics of the chains of one amplitude (study/chain_statistics.h) on
// synthetic histories: a stationary AR(1) chain gets no warning and a corrected
// error sqrt(g) times the naive one; a chain that jumps is drifting with the step
// at its tap; a constant chain and a chain whose stored deposits never move are
// frozen; replicas in different states disagree.
#include <gtest/gtest.h>

#include "core/packing.h"
#include "study/chain_statistics.h"
#include "support/synthetic_series.h"

namespace silo::study {
namespace {

// One chain: taps 0..n-1, production from `start`, values from `values`.
Chain_input chain(int replica, const std::vector<double>& values, std::int64_t start) {
  Chain_input c;
  c.replica = replica;
  c.production_start = start;
  c.phi_bulk = values;
  for (std::size_t i = 0; i < values.size(); ++i) c.taps.push_back(static_cast<double>(i));
  return c;
}

// Every `every`-th production value, as the stored deposits of the chain.
std::vector<double> stored(const std::vector<double>& values, std::size_t start, std::size_t every) {
  std::vector<double> out;
  for (std::size_t i = start; i < values.size(); i += every) out.push_back(values[i]);
  return out;
}

Amplitude_input one_chain(const std::vector<double>& values, std::size_t start, std::size_t every) {
  Amplitude_input in;
  in.amplitude = 1.1;
  in.chains.push_back(chain(0, values, static_cast<std::int64_t>(start)));
  in.names = {"phi_bulk"};
  in.stored = {{stored(values, start, every)}};
  return in;
}

TEST(ChainStatistics, StationaryChainHasNoWarningAndAnHonestError) {
  Rng rng(11, 3);
  const auto x = test::ar1_series(rng, 6000, 0.95, 0.85, 0.001);  // g = 39 per tap
  const auto s = amplitude_statistics(one_chain(x, 1000, 5));     // stored every 5 taps: g ~ 1 + 2 * 0.77 / 0.23
  ASSERT_TRUE(s.analysed);
  EXPECT_EQ(s.verdict, analysis::Verdict::stationary);
  EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();
  EXPECT_NEAR(s.g_per_tap, 39, 39 * 0.35);
  ASSERT_EQ(s.observables.size(), 1u);
  const auto& phi = s.observables[0];
  ASSERT_TRUE(phi.analysed);
  EXPECT_EQ(phi.stats.n, 1000u);
  const double g_stored = (1 + std::pow(0.95, 5)) / (1 - std::pow(0.95, 5));
  EXPECT_NEAR(phi.stats.g, g_stored, 0.35 * g_stored);
  EXPECT_NEAR(phi.stats.sem_corrected / phi.stats.sem, std::sqrt(phi.stats.g), 1e-9);
  EXPECT_NEAR(phi.stats.n_eff, 1000 / phi.stats.g, 1e-9);
  EXPECT_GT(phi.stats.sem_corrected, 2 * phi.stats.sem);
  // t0 is detected on the whole history; the AR(1) chain starts in its stationary law.
  EXPECT_LT(s.chains[0].t0_tap, 1000);
}

TEST(ChainStatistics, AJumpIsFoundAtItsTapAndWarnedAbout) {
  Rng rng(12, 3);
  auto x = test::ar1_series(rng, 6000, 0.9, 0.849, 0.002);
  for (std::size_t i = 4000; i < x.size(); ++i) x[i] += 0.031;
  const auto s = amplitude_statistics(one_chain(x, 1000, 10));
  EXPECT_EQ(s.verdict, analysis::Verdict::drifting);
  ASSERT_EQ(s.chains[0].change_taps.size(), 1u);
  EXPECT_NEAR(s.chains[0].change_taps[0], 4000, 20);
  ASSERT_FALSE(s.warnings.empty());
  EXPECT_EQ(s.warnings[0].rfind("A = 1.1: phi jumps from 0.8", 0), 0u) << s.warnings[0];
  EXPECT_NE(s.warnings[0].find(" at tap ~4000; the production region is not stationary; results mix two states"),
            std::string::npos)
      << s.warnings[0];
}

TEST(ChainStatistics, AConstantChainIsFrozen) {
  const std::vector<double> x(3000, 0.8796);
  const auto s = amplitude_statistics(one_chain(x, 1000, 10));
  EXPECT_EQ(s.verdict, analysis::Verdict::frozen);
  ASSERT_FALSE(s.warnings.empty());
  EXPECT_NE(s.warnings[0].find("frozen"), std::string::npos) << s.warnings[0];
  EXPECT_EQ(s.observables[0].stats.verdict, analysis::Verdict::frozen);
  EXPECT_FALSE(std::isfinite(s.observables[0].stats.sem_corrected));  // no error bar to give
}

TEST(ChainStatistics, AFrozenBedIsFrozenWhateverItsValuesSay) {
  Rng rng(13, 3);
  const auto x = test::ar1_series(rng, 3000, 0.0, 0.8796, 3.6e-5 * std::sqrt(200.0));  // white noise: g ~ 1
  Amplitude_input in = one_chain(x, 1000, 10);
  // Stored deposits that rattle by 0.01 d about the same bed.
  std::vector<Packing> beds(20);
  for (std::size_t k = 0; k < beds.size(); ++k)
    for (int i = 0; i < 50; ++i) beds[k].add_disk(0.5 + i + 0.01 * rng.uniform(), 0.5 + 0.01 * rng.uniform(), 0.5);
  const auto track = [&] {
    in.chains[0].positions = analysis::Cage_tracker();
    for (const auto& b : beds) in.chains[0].positions.add(b.x, b.y);
  };
  track();
  const auto s = amplitude_statistics(in);
  EXPECT_EQ(s.chains[0].production.verdict, analysis::Verdict::stationary);  // the values alone
  EXPECT_EQ(s.verdict, analysis::Verdict::frozen);
  ASSERT_FALSE(s.warnings.empty());
  EXPECT_NE(s.warnings[0].find("A = 1.1: the bed is frozen"), std::string::npos) << s.warnings[0];
  // One bed is one sample of the ensemble: no error bar from its rattling.
  EXPECT_EQ(s.observables[0].stats.verdict, analysis::Verdict::frozen);
  EXPECT_EQ(s.observables[0].stats.n_eff, 1);
  EXPECT_FALSE(std::isfinite(s.observables[0].stats.sem_corrected));
  EXPECT_TRUE(std::isfinite(s.observables[0].stats.sem));
  // A bed that rearranges is not frozen.
  for (std::size_t k = 1; k < beds.size(); k += 2) beds[k].x[static_cast<std::size_t>(k)] += 1.0;
  track();
  const auto moving = amplitude_statistics(in);
  EXPECT_EQ(moving.verdict, analysis::Verdict::stationary);
  EXPECT_GT(moving.observables[0].stats.n_eff, 50);
}

TEST(ChainStatistics, ReplicasInDifferentStatesDisagree) {
  Rng rng(14, 3);
  Amplitude_input in;
  in.amplitude = 1.1;
  in.names = {"phi_bulk"};
  in.stored.resize(1);
  for (int r = 0; r < 3; ++r) {
    const auto x = test::ar1_series(rng, 3000, 0.8, r == 1 ? 0.880 : 0.849, 0.002);
    in.chains.push_back(chain(r, x, 500));
    in.stored[0].push_back(stored(x, 500, 10));
  }
  const auto s = amplitude_statistics(in);
  EXPECT_FALSE(s.production.replicas_agree);
  EXPECT_FALSE(s.observables[0].stats.replicas_agree);
  // The error of the pooled mean then comes from the spread of the three means.
  // Means 0.849, 0.880, 0.849: sd 0.031 / sqrt(3), over sqrt(3) replicas: 0.0103.
  EXPECT_EQ(s.observables[0].stats.sem_corrected, s.observables[0].stats.sem_between);
  EXPECT_NEAR(s.observables[0].stats.sem_corrected, 0.031 / 3, 0.0015);
  bool said = false;
  for (const auto& w : s.warnings) said = said || w.find("the replicas disagree") != std::string::npos;
  EXPECT_TRUE(said);
}

TEST(ChainStatistics, TooShortChainsAreNotAssessedRatherThanCalledStationary) {
  const auto s = amplitude_statistics(one_chain({0.80, 0.81, NAN}, 2, 1));
  EXPECT_FALSE(s.analysed);
  ASSERT_FALSE(s.warnings.empty());
  EXPECT_NE(s.warnings.back().find("cannot be assessed"), std::string::npos);
  EXPECT_FALSE(s.observables[0].analysed);
}

}  // namespace
}  // namespace silo::study
