// Size distributions of the random filling: each deposits and checks, the
// deposit keeps every disk's radius (so the fraction of each size), radii lie
// in their range, sample moments match the distribution, same seed same bytes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/check.h"
#include "core/deposition.h"
#include "core/error.h"
#include "core/io/packing_io.h"
#include "core/size_distributions.h"

namespace silo {
namespace {

Filling_spec spec_of(Size_distribution kind) {
  Filling_spec spec;
  spec.n = 300;
  spec.width = 12;
  spec.seed = 5;
  spec.distribution = kind;
  switch (kind) {
    case Size_distribution::mono: break;
    case Size_distribution::bidisperse:
      spec.radius2 = 0.7;
      spec.fraction2 = 0.3;
      break;
    case Size_distribution::uniform:
      spec.radius_min = 0.4;
      spec.radius_max = 0.6;
      break;
    case Size_distribution::gaussian:
      spec.radius = 0.5;
      spec.sigma = 0.05;
      spec.radius_min = 0.42;
      spec.radius_max = 0.65;
      break;
  }
  return spec;
}

class Distribution : public ::testing::TestWithParam<Size_distribution> {};

TEST_P(Distribution, DepositsCleanlyAndKeepsEveryRadius) {
  const Filling_spec spec = spec_of(GetParam());
  Packing p = make_filling(spec);
  const std::vector<double> before = p.r;
  deposit(p, {});
  const auto rep = check_packing(p);
  EXPECT_TRUE(rep.valid()) << rep.max_overlap << " " << rep.max_support_gap << " " << rep.unstable.size();
  ASSERT_EQ(p.size(), spec.n);
  EXPECT_EQ(p.r, before);  // ids and radii unchanged: every size fraction conserved
  const auto [lo, hi] = std::minmax_element(p.r.begin(), p.r.end());
  switch (GetParam()) {
    case Size_distribution::mono:
      EXPECT_EQ(*lo, 0.5);
      EXPECT_EQ(*hi, 0.5);
      break;
    case Size_distribution::bidisperse:
      EXPECT_EQ(std::count(p.r.begin(), p.r.end(), 0.7), 90);
      EXPECT_EQ(std::count(p.r.begin(), p.r.end(), 0.5), 210);
      break;
    default:
      EXPECT_GE(*lo, spec.radius_min);
      EXPECT_LE(*hi, spec.radius_max);
      EXPECT_LT(*hi - *lo, spec.radius_max - spec.radius_min);
      EXPECT_GT(*hi - *lo, 0.5 * (spec.radius_max - spec.radius_min));
  }
}

TEST_P(Distribution, SameSeedGivesIdenticalBytes) {
  Filling_spec spec = spec_of(GetParam());
  spec.n = 150;
  auto run = [&] {
    Packing p = make_filling(spec);
    deposit(p, {});
    return io::format_packing(p);
  };
  const std::string a = run();
  EXPECT_EQ(a, run());
  spec.seed = 6;
  EXPECT_NE(a, run());
}

INSTANTIATE_TEST_SUITE_P(Kinds, Distribution,
                         ::testing::Values(Size_distribution::mono, Size_distribution::bidisperse,
                                           Size_distribution::uniform, Size_distribution::gaussian),
                         [](const auto& info) { return std::string(to_string(info.param)); });

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

TEST(FillingRadii, UniformHasTheMeanOfItsRange) {
  Filling_spec spec = spec_of(Size_distribution::uniform);
  spec.n = 40000;
  Rng rng(3);
  const auto r = filling_radii(spec, rng);
  // Standard error of the mean: 0.2 / sqrt(12 n) = 2.9e-4.
  EXPECT_NEAR(mean(r), 0.5, 1.5e-3);
  for (double x : r) ASSERT_TRUE(x >= 0.4 && x < 0.6) << x;
}

TEST(FillingRadii, TruncatedGaussianHasTheTruncatedMean) {
  // Asymmetric truncation: the mean moves off mu by sigma (phi(a) - phi(b)) / Z.
  Filling_spec spec;
  spec.distribution = Size_distribution::gaussian;
  spec.n = 40000;
  spec.radius = 0.5;
  spec.sigma = 0.1;
  spec.radius_min = 0.45;
  spec.radius_max = 0.8;
  Rng rng(4);
  const auto r = filling_radii(spec, rng);
  const double a = (spec.radius_min - spec.radius) / spec.sigma, b = (spec.radius_max - spec.radius) / spec.sigma;
  auto phi = [](double t) { return std::exp(-0.5 * t * t) / std::sqrt(2 * M_PI); };
  auto Phi = [](double t) { return 0.5 * std::erfc(-t / std::sqrt(2.0)); };
  const double expected = spec.radius + spec.sigma * (phi(a) - phi(b)) / (Phi(b) - Phi(a));
  EXPECT_NEAR(expected, 0.5504, 1e-3);  // hand value of the formula
  // Standard error about 0.075 / sqrt(n) = 3.8e-4.
  EXPECT_NEAR(mean(r), expected, 2e-3);
  for (double x : r) ASSERT_TRUE(x >= spec.radius_min && x <= spec.radius_max) << x;
  // The mode is mu: the lower third of the range holds more than the upper third.
  const auto lower = std::count_if(r.begin(), r.end(), [](double x) { return x < 0.45 + 0.35 / 3; });
  const auto upper = std::count_if(r.begin(), r.end(), [](double x) { return x > 0.8 - 0.35 / 3; });
  EXPECT_GT(lower, 5 * upper);
}

TEST(FillingRadii, AGaussianCenteredOutsideItsRangeStillSamples) {
  Filling_spec spec;
  spec.distribution = Size_distribution::gaussian;
  spec.n = 1000;
  spec.radius = 0.2;  // far below the range: mass piles up at radius_min
  spec.sigma = 0.01;
  spec.radius_min = 0.4;
  spec.radius_max = 0.6;
  Rng rng(1);
  const auto r = filling_radii(spec, rng);
  EXPECT_LT(mean(r), 0.4 + 1e-3);
  for (double x : r) ASSERT_GE(x, 0.4);
}

TEST(FillingRadii, InvalidSpecsNameTheField) {
  auto message = [](Filling_spec spec) {
    try {
      Rng rng(1);
      filling_radii(spec, rng);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  Filling_spec s = spec_of(Size_distribution::uniform);
  s.radius_max = 0.3;
  EXPECT_NE(message(s).find("radius_max"), std::string::npos);
  s = spec_of(Size_distribution::gaussian);
  s.sigma = 0;
  EXPECT_NE(message(s).find("sigma"), std::string::npos);
  s = spec_of(Size_distribution::bidisperse);
  s.radius2 = -1;
  EXPECT_NE(message(s).find("radius2"), std::string::npos);
  EXPECT_THROW(parse_size_distribution("lognormal"), Error);
  EXPECT_EQ(parse_size_distribution("gaussian"), Size_distribution::gaussian);
}

TEST(FillingRadii, MonoWithASecondFractionStaysBidisperse) {
  // Existing callers set fraction2 without a distribution: same radii as before.
  Filling_spec old_style;
  old_style.n = 100;
  old_style.radius2 = 0.7;
  old_style.fraction2 = 0.5;
  Filling_spec explicit_spec = old_style;
  explicit_spec.distribution = Size_distribution::bidisperse;
  Rng a(2), b(2);
  EXPECT_EQ(filling_radii(old_style, a), filling_radii(explicit_spec, b));
}

}  // namespace
}  // namespace silo
