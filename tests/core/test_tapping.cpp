// Tapping (docs/protocol.md section 3): expansion from the base, Monte Carlo moves that never
// create overlaps, a tap that keeps every disk and ends in a valid deposit.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/check.h"
#include "core/deposition.h"
#include "core/error.h"
#include "core/filling.h"
#include "core/io/packing_io.h"
#include "core/mc_index.h"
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
  Mc_index index(p);
  EXPECT_FALSE(try_displacement(p, index, 0, 0.3, 0.0));  // centers 0.9 apart
  EXPECT_EQ(p.x[0], 2.0);
  EXPECT_EQ(p.y[0], 1.0);
  EXPECT_TRUE(try_displacement(p, index, 0, 0.2, 0.0));  // exactly in contact is allowed
  EXPECT_DOUBLE_EQ(p.x[0], 2.2);
  EXPECT_FALSE(try_displacement(p, index, 0, 0.01, 0.0));
  EXPECT_TRUE(try_displacement(p, index, 0, -0.5, 0.1));
}

TEST(Tapping, DisplacementThroughWallOrBaseIsRejected) {
  Packing p;
  p.container.width = 4;
  p.add_disk(0.6, 1.0, 0.5);
  p.add_disk(3.3, 2.0, 0.5);
  Mc_index index(p);
  EXPECT_FALSE(try_displacement(p, index, 0, -0.2, 0.0));  // left wall
  EXPECT_FALSE(try_displacement(p, index, 1, 0.3, 0.0));   // right wall
  EXPECT_FALSE(try_displacement(p, index, 0, 0.0, -0.6));  // base
  EXPECT_TRUE(try_displacement(p, index, 0, -0.1, -0.5));  // touching wall and base exactly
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
  Mc_index index(p);
  EXPECT_TRUE(try_displacement(p, index, 0, 0.4, 0.0));
  EXPECT_NEAR(p.x[0], 0.2, 1e-15);
  EXPECT_FALSE(try_displacement(p, index, 2, -0.2, 0.0));  // would be 0.9 from disk 3's image
  EXPECT_FALSE(try_displacement(p, index, 3, 0.2, 0.0));
}

TEST(Tapping, PolydisperseQueryReachesTheLargestDisk) {
  Packing p;
  p.container.width = 10;
  p.add_disk(3.0, 1.0, 0.2);
  p.add_disk(4.5, 1.5, 1.0);
  Mc_index index(p);
  EXPECT_EQ(index.r_max(), 1.0);
  EXPECT_FALSE(try_displacement(p, index, 0, 0.5, 0.0));  // 1.118 < 1.2
  EXPECT_TRUE(try_displacement(p, index, 0, 0.39, 0.0));  // 1.2 < 1.2083
}

TEST(Tapping, MonteCarloPhaseCreatesNoOverlap) {
  for (const bool periodic : {false, true}) {
    Packing p = small_deposit(200, 8, 11, periodic, 0.35);
    const double before = max_penetration(p);
    EXPECT_LT(before, 1e-12);
    expand_vertically(p, 1.5);
    Mc_index index(p);
    Rng rng(3, 0);
    std::int64_t accepted = 0;
    for (int s = 0; s < 20; ++s) accepted += monte_carlo_sweep(p, index, 0.5, rng);
    EXPECT_GT(accepted, 1000);
    EXPECT_LE(max_penetration(p), before) << "periodic=" << periodic;
    EXPECT_EQ(p.size(), 200u);
  }
}

// Exclusive cells (core/mc_index.h) take every decision the Cell_grid takes:
// the same trials accepted, bit for bit the same positions, over beds whose
// disks are equal (with the rows four and two cells at a time), unequal (a
// block of 6 cells per side) and periodic, loose (A = 2) and dense (A = 1.05).
TEST(Tapping, ExclusiveCellsDecideAsTheCellGrid) {
  struct Bed {
    bool periodic;
    double second_radius;
  };
  for (const Bed bed : {Bed{false, 0.5}, Bed{true, 0.5}, Bed{false, 0.35}, Bed{true, 0.35}}) {
    for (const double A : {1.05, 2.0}) for (const bool wide : {true, false}) {
      Packing start = small_deposit(200, 8, 13, bed.periodic, bed.second_radius);
      expand_vertically(start, A);
      Packing a = start, b = start;
      Mc_index cells(a), grid(b, Mc_index::Kind::cell_grid);
      cells.set_wide(wide);  // four cells at a time (AVX, where the CPU has it) and two (SSE2)
      ASSERT_EQ(cells.wide(), wide && Mc_index::cpu_has_wide());
      ASSERT_EQ(cells.kind(), Mc_index::Kind::exclusive_cells);
      ASSERT_EQ(grid.kind(), Mc_index::Kind::cell_grid);
      Rng rng_a(5, 0), rng_b(5, 0);
      std::int64_t accepted_a = 0, accepted_b = 0;
      for (int s = 0; s < 20; ++s) {
        accepted_a += monte_carlo_sweep(a, cells, A - 1, rng_a);
        accepted_b += monte_carlo_sweep(b, grid, A - 1, rng_b);
      }
      EXPECT_GT(accepted_a, 500);
      EXPECT_EQ(accepted_a, accepted_b);
      EXPECT_EQ(a.x, b.x) << "periodic " << bed.periodic << " radius " << bed.second_radius << " A " << A
                          << " wide " << wide;
      EXPECT_EQ(a.y, b.y);
    }
  }
}

// Disks held at contact distance, moved one after the other to just beyond,
// exactly at and just inside contact along many directions: both indexes agree.
TEST(Tapping, ExclusiveCellsFindEveryDiskAtContact) {
  int exclusive = 0;
  for (const bool periodic : {false, true}) {
    Packing p;
    p.container.width = 6;
    p.container.periodic = periodic;
    p.add_disk(0.7, 3.0, 0.5);
    p.add_disk(5.4, 3.0, 0.5);  // across the seam of the periodic container
    for (int k = 0; k < 200; ++k) {
      const double angle = 2 * M_PI * k / 200.0;
      for (const double d : {1.0 + 1e-12, 1.0, 1.0 - 1e-12, 0.8}) {
        Packing a = p;
        a.add_disk(0.7 + d * std::cos(angle), 3.0 + d * std::sin(angle) + 0.3, 0.5);
        if (a.x.back() - 0.5 < 0 && !periodic) continue;
        if (periodic) a.x.back() -= 6 * std::floor(a.x.back() / 6);
        Packing b = a;
        Mc_index cells(a), grid(b, Mc_index::Kind::cell_grid);
        ASSERT_EQ(grid.kind(), Mc_index::Kind::cell_grid);
        exclusive += cells.kind() == Mc_index::Kind::exclusive_cells;
        EXPECT_EQ(try_displacement(a, cells, 2, 0, -0.3), try_displacement(b, grid, 2, 0, -0.3))
            << "angle " << angle << " distance " << d;
        EXPECT_EQ(a.y, b.y);
      }
    }
  }
  EXPECT_GT(exclusive, 1000);
}

// A disk moved far above the others: the cells grow, then turn into a Cell_grid.
TEST(Tapping, ExclusiveCellsGrowAndGiveWayToTheGrid) {
  Packing p;
  p.container.width = 4;
  p.add_disk(1.0, 0.5, 0.5);
  p.add_disk(3.0, 0.5, 0.5);
  Mc_index index(p);
  ASSERT_EQ(index.kind(), Mc_index::Kind::exclusive_cells);
  EXPECT_TRUE(try_displacement(p, index, 0, 0.0, 50.0));
  EXPECT_EQ(index.kind(), Mc_index::Kind::exclusive_cells);
  EXPECT_TRUE(try_displacement(p, index, 1, 0.0, 50.2));
  EXPECT_FALSE(try_displacement(p, index, 1, -1.5, -0.1));  // onto disk 0, now up there
  EXPECT_TRUE(try_displacement(p, index, 0, 0.0, 1e7));
  EXPECT_EQ(index.kind(), Mc_index::Kind::cell_grid);
  EXPECT_FALSE(try_displacement(p, index, 1, -1.5, 1e7 - 0.1));
  EXPECT_TRUE(try_displacement(p, index, 1, -1.0, 1e7 - 0.2));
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
