// Stability at the extremes (docs/protocol.md section 8): tiny and large delta, amplitudes
// close to 1 and large, apertures barely wider than a disk and nearly the whole
// base, a single column, a very tall bed, exactly tangent and exactly stacked
// disks, coordinates far from the origin. Each must finish (no hang), keep every
// coordinate finite, and leave a packing that check_packing accepts.
// The test named Slow_* takes several seconds; `ctest -LE slow` leaves it out.
#include <gtest/gtest.h>

#include <cmath>

#include "core/check.h"
#include "core/deposition.h"
#include "core/discharge.h"
#include "core/error.h"
#include "core/format.h"
#include "core/io/packing_io.h"
#include "core/size_distributions.h"
#include "core/tapping.h"

namespace silo {
namespace {

void expect_sound(const Packing& p, const std::string& what) {
  for (std::size_t i = 0; i < p.size(); ++i) {
    ASSERT_TRUE(std::isfinite(p.x[i]) && std::isfinite(p.y[i])) << what << ": disk " << i << " is not finite";
  }
  const Check_report c = check_packing(p);
  EXPECT_TRUE(c.valid()) << what << ": overlap " << c.max_overlap << " gap " << c.max_support_gap << " unstable "
                         << c.unstable.size();
  EXPECT_LE(c.max_overlap, 1e-9) << what;
  EXPECT_LE(c.max_support_gap, 1e-9) << what;
}

Packing deposited(std::size_t n, double width, double delta, std::uint64_t seed = 1) {
  Filling_spec spec;
  spec.n = n;
  spec.width = width;
  spec.delta = delta;
  spec.seed = seed;
  Packing p = make_filling(spec);
  Deposition_options o;
  o.delta = delta;
  o.seed = seed;
  const Deposition_result r = deposit(p, o);
  EXPECT_TRUE(r.removed.empty());
  EXPECT_EQ(p.size(), n);
  return p;
}

TEST(Extremes, TinyDelta) {
  const Packing p = deposited(30, 5, 1e-5);
  expect_sound(p, "delta 1e-5");
}

TEST(Extremes, LargeDelta) {
  const Packing p = deposited(300, 12, 0.5);
  expect_sound(p, "delta 0.5");
}

TEST(Extremes, TapAmplitudeCloseToOneAndLarge) {
  const Packing bed = deposited(200, 10, 0.0062);
  for (double amplitude : {1.0001, 10.0}) {
    Packing p = bed;
    Tap_options o;
    o.amplitude = amplitude;
    Rng rng(3, 0);
    for (int t = 0; t < 2; ++t) tap(p, o, rng);
    EXPECT_EQ(p.size(), bed.size());
    expect_sound(p, "A = " + format_double(amplitude));
  }
}

TEST(Extremes, ApertureBarelyWiderThanADiskAndNearlyTheWholeBase) {
  const double width = 10;
  const Packing bed = deposited(200, width, 0.0062);
  for (double aperture : {1.01, width - 0.01}) {
    Packing p = bed;
    const Discharge_result r = discharge(p, aperture, {});
    EXPECT_EQ(p.size() + r.avalanche(), bed.size());
    expect_sound(p, "D = " + format_double(aperture));
    if (aperture > 9) {
      // Only the disks resting on the last 0.005 beside each wall can stay.
      EXPECT_FALSE(r.clogged);
      for (std::size_t i = 0; i < p.size(); ++i) EXPECT_FALSE(p.container.is_over_aperture(p.x[i]));
    }
  }
}

TEST(Extremes, SingleColumnJustWiderThanADisk) {
  const double width = 1.01;
  Packing p = deposited(100, width, 0.0062);
  expect_sound(p, "W = 1.01");
  // A column: every disk stands on the one below, zigzagging between the walls.
  double top = 0;
  for (std::size_t i = 0; i < p.size(); ++i) top = std::max(top, p.y[i]);
  EXPECT_GT(top, 0.5 + 99 * std::sqrt(1 - 0.01 * 0.01) - 1e-9);
  Tap_options o;
  o.amplitude = 1.5;
  Rng rng(1, 0);
  tap(p, o, rng);
  expect_sound(p, "W = 1.01 tapped");
  const Discharge_result r = discharge(p, 1.005, {});
  EXPECT_EQ(r.avalanche(), 100u);  // every center is over the opening
  EXPECT_EQ(p.size(), 0u);
}

TEST(Extremes, Slow_TwentyThousandDisks) {
  const Packing p = deposited(20000, 24.78, 0.0062);
  expect_sound(p, "N = 20000");
  double top = 0;
  for (std::size_t i = 0; i < p.size(); ++i) top = std::max(top, p.y[i]);
  EXPECT_GT(top, 700);  // about 20000 / 24.78 / 0.9 rows of 0.87
}

TEST(Extremes, DiskFallingExactlyBetweenTwoTangentDisksRestsOnBoth) {
  // Base disks exactly tangent (x = 1.5, 2.5); a disk falling exactly at their
  // midpoint meets both at the same height and is held by both, unmoved sideways.
  Packing p;
  p.container.width = 4;
  p.add_disk(1.5, 0.5, 0.5, support_base);
  p.add_disk(2.5, 0.5, 0.5, support_base);
  p.add_disk(2.0, 3.0, 0.5);
  Deposition_options o;
  deposit(p, o);
  EXPECT_EQ(p.x[2], 2.0);
  EXPECT_NEAR(p.y[2], 0.5 + std::sqrt(0.75), 1e-14);
  EXPECT_TRUE((p.s1[2] == 0 && p.s2[2] == 1) || (p.s1[2] == 1 && p.s2[2] == 0)) << p.s1[2] << " " << p.s2[2];
  expect_sound(p, "symmetric");
}

TEST(Extremes, DisksStackedExactlyAboveOneAnother) {
  // A tower of exactly touching disks on one x: each is balanced on the one
  // below and must pick a side (random) and come down; repeated for several seeds.
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    Packing p;
    p.container.width = 8;
    for (int k = 0; k < 6; ++k) p.add_disk(4.0, 0.5 + k, 0.5, k == 0 ? support_base : support_none);
    Deposition_options o;
    o.seed = seed;
    deposit(p, o);
    EXPECT_EQ(p.size(), 6u);
    expect_sound(p, "tower seed " + std::to_string(seed));
  }
}

TEST(Extremes, FarFromTheOriginDepositsAsAtTheOrigin) {
  Filling_spec spec;
  spec.n = 40;
  spec.width = 6;
  spec.seed = 9;
  const Packing at_origin = make_filling(spec);

  // The same filling written in coordinates with the base at y = 1e6.
  Packing shifted = at_origin;
  shifted.container.origin_y = 1e6;
  const std::string text = io::format_packing(shifted);
  EXPECT_NE(text.find(" base_x=0 base_y=1e+06\n"), std::string::npos);  // shortest round-trip form
  EXPECT_NE(text.find(",1000"), std::string::npos);                     // the rows hold the shifted y
  Packing read = io::parse_packing(text, "shifted.csv");
  EXPECT_EQ(read.container.origin_y, 1e6);
  ASSERT_EQ(read.size(), at_origin.size());
  for (std::size_t i = 0; i < read.size(); ++i) {
    EXPECT_EQ(read.x[i], at_origin.x[i]);
    // y went through the file at the magnitude 1e6: rounded to its ulp (1.2e-10).
    EXPECT_NEAR(read.y[i], at_origin.y[i], 1.2e-10);
  }

  Packing a = at_origin;
  deposit(a, {});
  deposit(read, {});
  expect_sound(read, "far from the origin");
  ASSERT_EQ(a.size(), read.size());
  double worst = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    worst = std::max(worst, std::hypot(a.x[i] - read.x[i], a.y[i] - read.y[i]));
    EXPECT_EQ(a.s1[i], read.s1[i]) << i;
    EXPECT_EQ(a.s2[i], read.s2[i]) << i;
  }
  EXPECT_LE(worst, 1e-9);  // the check tolerance (docs/tolerances.md)

  // Written back with the origin and read again: the same container coordinates
  // up to the rounding at 1e6, and the origin kept.
  const Packing again = io::parse_packing(io::format_packing(read), "again.csv");
  EXPECT_EQ(again.container.origin_y, 1e6);
  for (std::size_t i = 0; i < again.size(); ++i) EXPECT_NEAR(again.y[i], read.y[i], 1.2e-10);
}

TEST(Extremes, FilesWithoutOriginKeepTheirFormat) {
  Packing p;
  p.container.width = 3;
  p.add_disk(1.5, 0.5, 0.5, support_base);
  const std::string text = io::format_packing(p);
  EXPECT_EQ(text.find("base_"), std::string::npos);
  const Packing q = io::parse_packing(text, "p.csv");
  EXPECT_EQ(q.container.origin_x, 0);
  EXPECT_EQ(q.container.origin_y, 0);
  EXPECT_EQ(io::format_packing(q), text);
  EXPECT_THROW(
      io::parse_packing("# silo-packing 1\n# width=3 aperture=0 periodic=0 base_y=nan\nid,x,y,r,s1,s2\n", "bad.csv"),
      Error);
}

}  // namespace
}  // namespace silo
