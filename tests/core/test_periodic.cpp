// Periodic lateral boundaries: a deposit checks with no overlap across the
// seam and is identical on the grid and on the periodic Delaunay index; a disk
// rolls across the seam into a pocket and keeps its supports through it.
#include <gtest/gtest.h>

#include <cmath>

#include "core/check.h"
#include "core/deposition.h"
#include "core/io/packing_io.h"
#include "core/size_distributions.h"

namespace silo {
namespace {

// Distance between the centers of i and j, nearest x-images.
double periodic_distance(const Packing& p, std::size_t i, std::size_t j) {
  const double dx = p.x[i] - p.container.nearest_image_x(p.x[j], p.x[i]);
  return std::hypot(dx, p.y[i] - p.y[j]);
}

Deposition_options with_index(geo::Index_kind kind) {
  Deposition_options o;
  o.index = kind;
  return o;
}

TEST(PeriodicDeposit, ChecksAcrossTheSeamAndMatchesOnEveryIndex) {
  Filling_spec spec;
  spec.n = 300;
  spec.width = 10;
  spec.periodic = true;
  spec.seed = 11;
  Packing grid = make_filling(spec), delaunay = grid;
  deposit(grid, with_index(geo::Index_kind::grid));
  deposit(delaunay, with_index(geo::Index_kind::delaunay));
  EXPECT_EQ(io::format_packing(grid), io::format_packing(delaunay));

  const auto rep = check_packing(grid);
  EXPECT_TRUE(rep.valid()) << rep.max_overlap << " " << rep.max_support_gap << " " << rep.unstable.size();
  ASSERT_EQ(grid.size(), 300u);
  // Brute force over all pairs and images, and the seam is really used: some
  // recorded supports touch through it.
  int through_seam = 0;
  for (std::size_t i = 0; i < grid.size(); ++i) {
    EXPECT_GE(grid.x[i], 0.0);
    EXPECT_LT(grid.x[i], spec.width);
    for (std::size_t j = i + 1; j < grid.size(); ++j)
      EXPECT_GE(periodic_distance(grid, i, j), grid.r[i] + grid.r[j] - 1e-9) << i << " " << j;
    for (Support s : {grid.s1[i], grid.s2[i]}) {
      if (!is_disk(s)) continue;
      EXPECT_FALSE(is_wall(s));
      if (std::abs(grid.x[i] - grid.x[s]) > 0.5 * spec.width) ++through_seam;
    }
  }
  EXPECT_GT(through_seam, 0);
}

TEST(PeriodicDeposit, BidisperseMatchesOnEveryIndex) {
  Filling_spec spec;
  spec.n = 250;
  spec.width = 7;
  spec.periodic = true;
  spec.distribution = Size_distribution::bidisperse;
  spec.radius2 = 0.65;
  spec.fraction2 = 0.4;
  Packing grid = make_filling(spec), delaunay = grid;
  deposit(grid, with_index(geo::Index_kind::grid));
  deposit(delaunay, with_index(geo::Index_kind::delaunay));
  EXPECT_EQ(io::format_packing(grid), io::format_packing(delaunay));
  EXPECT_TRUE(check_packing(grid).valid());
}

TEST(PeriodicDeposit, ADiskRollsAcrossTheSeamAndKeepsItsSupports) {
  // Base disks A (r 0.5 at x 0.5) and B (r 0.4 at x W - 0.4, image at -0.4):
  // a unit disk dropped at x 0.1 lands on A, rolls left over the seam and comes
  // to rest in the pocket between A and B's image, at x ~ -0.15, i.e. W - 0.15.
  for (const auto kind : {geo::Index_kind::grid, geo::Index_kind::delaunay}) {
    Packing p;
    p.container.width = 10;
    p.container.periodic = true;
    p.add_disk(0.5, 0.5, 0.5, support_base);
    p.add_disk(9.6, 0.4, 0.4, support_base);
    p.add_disk(0.1, 3.0, 0.5);
    deposit(p, with_index(kind));
    // The pocket, by hand: |c - A| = 1, |c - B'| = 0.9 with B' = (-0.4, 0.4);
    // subtracting the two circles gives x = -(0.01 + 0.2 y) / 1.8.
    EXPECT_GT(p.x[2], 9.0) << "the roller crossed the seam";
    const double x = p.x[2] - 10, y = p.y[2];
    EXPECT_NEAR(x, -(0.01 + 0.2 * y) / 1.8, 1e-9);
    EXPECT_NEAR(periodic_distance(p, 2, 0), 1.0, 1e-9);
    EXPECT_NEAR(periodic_distance(p, 2, 1), 0.9, 1e-9);
    const bool supports = (p.s1[2] == 0 && p.s2[2] == 1) || (p.s1[2] == 1 && p.s2[2] == 0);
    EXPECT_TRUE(supports) << p.s1[2] << " " << p.s2[2];
    EXPECT_TRUE(check_packing(p).valid());
  }
}

}  // namespace
}  // namespace silo
