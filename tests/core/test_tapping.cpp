// Tapping (SPEC section 3): expansion from the base, Monte Carlo moves that never
// create overlaps, a tap that keeps every disk and ends in a valid deposit.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/check.h"
#include "core/deposition.h"
#include "core/error.h"
#include "core/filling.h"
#include "core/io/packing_io.h"
#include "core/tapping.h"

namespace silo {
namespace {

Packing small_deposit(std::size_t n, double width, std::uint64_t seed, bool periodic = false,
                      double second_radius = 0.5) {
  Container c;
  c.width = width;
  c.periodic = periodic;
  Rng rng(seed, 7);
  std::vector<double> radii(n, 0.5);
  for (std::size_t i = 0; i < n; i += 3) radii[i] = second_radius;
  Filling_options fill;
  fill.clearance = 0.02;
  Packing p = random_filling(c, radii, fill, rng);
  Deposition_options d;
  d.seed = seed;
  deposit(p, d);
  return p;
}

// Largest penetration between two disks, or of a disk into a wall or the base (>= 0).
double max_penetration(const Packing& p) {
  double worst = 0;
  const double W = p.container.width;
  for (std::size_t i = 0; i < p.size(); ++i) {
    worst = std::max(worst, p.r[i] - p.y[i]);
    if (!p.container.periodic) worst = std::max({worst, p.r[i] - p.x[i], p.x[i] + p.r[i] - W});
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      const double dx = p.container.nearest_image_x(p.x[j], p.x[i]) - p.x[i];
      const double dy = p.y[j] - p.y[i];
      worst = std::max(worst, p.r[i] + p.r[j] - std::sqrt(dx * dx + dy * dy));
    }
  }
  return worst;
}

TEST(Tapping, ExpansionMultipliesHeightFromTheBase) {
  Packing p;
  p.container.width = 5;
  p.add_disk(1.0, 0.5, 0.5, support_base);
  p.add_disk(2.5, 1.7, 0.5);
  expand_vertically(p, 1.5);
  EXPECT_DOUBLE_EQ(p.y[0], 0.75);  // a disk on the base rises to A r
  EXPECT_DOUBLE_EQ(p.y[1], 2.55);
  EXPECT_DOUBLE_EQ(p.x[0], 1.0);
}

TEST(Tapping, DisplacementIntoAnotherDiskIsRejected) {
  Packing p;
  p.container.width = 10;
  p.add_disk(2.0, 1.0, 0.5);
  p.add_disk(3.2, 1.0, 0.5);
  auto index = make_mc_index(p);
  const double r_max = max_radius(p);
  EXPECT_FALSE(try_displacement(p, *index, r_max, 0, 0.3, 0.0));  // centers 0.9 apart
  EXPECT_EQ(p.x[0], 2.0);
  EXPECT_EQ(p.y[0], 1.0);
  EXPECT_TRUE(try_displacement(p, *index, r_max, 0, 0.2, 0.0));  // exactly in contact is allowed
  EXPECT_DOUBLE_EQ(p.x[0], 2.2);
  EXPECT_FALSE(try_displacement(p, *index, r_max, 0, 0.01, 0.0));
  EXPECT_TRUE(try_displacement(p, *index, r_max, 0, -0.5, 0.1));
}

TEST(Tapping, DisplacementThroughWallOrBaseIsRejected) {
  Packing p;
  p.container.width = 4;
  p.add_disk(0.6, 1.0, 0.5);
  p.add_disk(3.3, 2.0, 0.5);
  auto index = make_mc_index(p);
  EXPECT_FALSE(try_displacement(p, *index, 0.5, 0, -0.2, 0.0));  // left wall
  EXPECT_FALSE(try_displacement(p, *index, 0.5, 1, 0.3, 0.0));   // right wall
  EXPECT_FALSE(try_displacement(p, *index, 0.5, 0, 0.0, -0.6));  // base
  EXPECT_TRUE(try_displacement(p, *index, 0.5, 0, -0.1, -0.5));  // touching wall and base exactly
  EXPECT_DOUBLE_EQ(p.x[0], 0.5);
  EXPECT_DOUBLE_EQ(p.y[0], 0.5);
}

TEST(Tapping, PeriodicDisplacementWrapsAndSeesImages) {
  Packing p;
  p.container.width = 5;
  p.container.periodic = true;
  p.add_disk(4.8, 1.0, 0.5);
  p.add_disk(2.0, 3.0, 0.5);
  p.add_disk(0.6, 3.0, 0.5);
  p.add_disk(4.5, 3.0, 0.5);  // 1.1 from disk 2 across the seam
  auto index = make_mc_index(p);
  EXPECT_TRUE(try_displacement(p, *index, 0.5, 0, 0.4, 0.0));
  EXPECT_NEAR(p.x[0], 0.2, 1e-15);
  EXPECT_FALSE(try_displacement(p, *index, 0.5, 2, -0.2, 0.0));  // would be 0.9 from disk 3's image
  EXPECT_FALSE(try_displacement(p, *index, 0.5, 3, 0.2, 0.0));
}

TEST(Tapping, PolydisperseQueryReachesTheLargestDisk) {
  Packing p;
  p.container.width = 10;
  p.add_disk(3.0, 1.0, 0.2);
  p.add_disk(4.5, 1.5, 1.0);
  auto index = make_mc_index(p);
  const double r_max = max_radius(p);
  EXPECT_EQ(r_max, 1.0);
  EXPECT_FALSE(try_displacement(p, *index, r_max, 0, 0.5, 0.0));  // 1.118 < 1.2
  EXPECT_TRUE(try_displacement(p, *index, r_max, 0, 0.39, 0.0));  // 1.2 < 1.2083
}

TEST(Tapping, MonteCarloPhaseCreatesNoOverlap) {
  for (const bool periodic : {false, true}) {
    Packing p = small_deposit(200, 8, 11, periodic, 0.35);
    const double before = max_penetration(p);
    EXPECT_LT(before, 1e-12);
    expand_vertically(p, 1.5);
    auto index = make_mc_index(p);
    Rng rng(3, 0);
    std::int64_t accepted = 0;
    for (int s = 0; s < 20; ++s) accepted += monte_carlo_sweep(p, *index, max_radius(p), 0.5, rng);
    EXPECT_GT(accepted, 1000);
    EXPECT_LE(max_penetration(p), before) << "periodic=" << periodic;
    EXPECT_EQ(p.size(), 200u);
  }
}

TEST(Tapping, TapKeepsEveryDiskAndEndsInAValidDeposit) {
  for (const double A : {1.05, 1.5, 2.0}) {
    Packing p = small_deposit(150, 8, 5);
    const std::vector<double> radii = p.r;
    Tap_options o;
    o.amplitude = A;
    Rng rng(9, 0);
    const Tap_stats s = tap(p, o, rng);
    EXPECT_EQ(p.size(), 150u);
    EXPECT_EQ(p.r, radii);
    EXPECT_EQ(s.mc_trials, 150 * 20);
    EXPECT_GT(s.mc_accepted, 0);
    const Check_report rep = check_packing(p);
    EXPECT_TRUE(rep.valid()) << "A=" << A << " overlap " << rep.max_overlap << " gap " << rep.max_support_gap
                             << " unstable " << rep.unstable.size();
  }
}

TEST(Tapping, SameRngStateGivesTheSameTap) {
  const Packing start = small_deposit(120, 7, 2);
  Tap_options o;
  o.amplitude = 1.3;
  Rng a(4, 0);
  Packing p = start;
  tap(p, o, a);
  Rng b;
  b.set_state(Rng(4, 0).state());
  Packing q = start;
  tap(q, o, b);
  EXPECT_EQ(io::format_packing(p), io::format_packing(q));
  EXPECT_EQ(a.state(), b.state());
}

TEST(Tapping, BadAmplitudeIsRejectedWithItsValue) {
  Packing p = small_deposit(20, 5, 1);
  Rng rng(1, 0);
  for (const double A :
       {1.0, 0.5, -2.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(), 1e15}) {
    Tap_options o;
    o.amplitude = A;
    const Packing before = p;
    try {
      tap(p, o, rng);
      ADD_FAILURE() << "amplitude " << A << " accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("amplitude"), std::string::npos) << e.what();
    }
    EXPECT_EQ(io::format_packing(p), io::format_packing(before));
  }
  Tap_options o;
  o.mc_sweeps = -1;
  EXPECT_THROW(tap(p, o, rng), Error);
}

}  // namespace
}  // namespace silo
