// Power cells (geometry/power_cells.h) against hand-computed cells and against brute-force
// half-plane clipping in exact arithmetic (tests/support/exact_power_cells.h).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <set>
#include <stdexcept>
#include <utility>
#include <vector>

#include "geometry/power_cells.h"
#include "support/exact_power_cells.h"

namespace silo::geo {
namespace {

struct Disks {
  std::vector<double> x, y, r;
  void add(double xi, double yi, double ri) {
    x.push_back(xi);
    y.push_back(yi);
    r.push_back(ri);
  }
};

// Random non-overlapping disks of radii 0.5 and 0.35 (random sequential addition, half of
// each) in [0, w] x [0, h], keeping clear of the walls unless periodic; at most `n` disks.
Disks random_bidisperse(std::size_t n, double w, double h, bool periodic, std::uint64_t seed) {
  std::mt19937_64 gen(seed);
  auto uniform = [&] { return static_cast<double>(gen() >> 11) * 0x1.0p-53; };
  Disks d;
  for (int attempt = 0; attempt < 200000 && d.x.size() < n; ++attempt) {
    const double r = d.x.size() % 2 ? 0.35 : 0.5;
    const double x = periodic ? uniform() * w : r + uniform() * (w - 2 * r);
    const double y = r + uniform() * (h - 2 * r);
    bool free = true;
    for (std::size_t j = 0; j < d.x.size() && free; ++j)
      for (int k = -1; k <= 1 && free; ++k) {
        if (!periodic && k != 0) continue;
        const double dx = x - d.x[j] - k * w, dy = y - d.y[j];
        free = dx * dx + dy * dy > (r + d.r[j]) * (r + d.r[j]);
      }
    if (free) d.add(x, y, r);
  }
  return d;
}

// Every cell agrees with the exact brute-force cell: area and vertices to 1e-12, and the same
// disks and sides bound its edges; the exact areas tile the region exactly, the computed ones
// to 1e-12 relative.
void expect_agrees_with_exact(const Disks& d, const Power_region& region) {
  const Power_cells cells = power_cells(d.x, d.y, d.r, region);
  ASSERT_EQ(cells.size(), d.x.size());
  test::Exact exact_sum = 0;
  double sum = 0;
  for (std::size_t k = 0; k < d.x.size(); ++k) {
    const test::Exact_cell e = test::exact_power_cell(cells.center_x, d.y, d.r, k, region.x_lo, region.x_hi,
                                                      region.y_lo, region.y_hi, region.periodic_x);
    const test::Exact area = e.area();
    exact_sum += area;
    sum += cells.area[k];
    EXPECT_NEAR(cells.area[k], CGAL::to_double(area), 1e-12) << "cell " << k;
    EXPECT_LE(test::hausdorff_vertices(cells, k, e), 1e-12) << "cell " << k;
    EXPECT_EQ(test::bounds_of(cells, k), test::bounds_of(e)) << "cell " << k;
  }
  const test::Exact region_area =
      (test::Exact(region.x_hi) - test::Exact(region.x_lo)) * (test::Exact(region.y_hi) - test::Exact(region.y_lo));
  EXPECT_TRUE(exact_sum == region_area);
  const double w = region.x_hi - region.x_lo, h = region.y_hi - region.y_lo;
  EXPECT_NEAR(sum / (w * h), 1.0, 1e-12);
}

TEST(Power_cells, RandomBidisperseBedAgreesWithExactClipping) {
  for (std::uint64_t seed : {1u, 2u}) {
    const Disks d = random_bidisperse(200, 12.0, 12.0, false, seed);
    ASSERT_GT(d.x.size(), 100u);
    expect_agrees_with_exact(d, {0, 12.0, 0, 12.0, false});
  }
}

TEST(Power_cells, RandomBidispersePeriodicBedAgreesWithExactClipping) {
  for (std::uint64_t seed : {4u}) {
    const Disks d = random_bidisperse(100, 8.0, 10.0, true, seed);
    ASSERT_GT(d.x.size(), 60u);
    expect_agrees_with_exact(d, {0, 8.0, 0, 10.0, true});
  }
}

TEST(Power_cells, NarrowPeriodicColumnIsBoundedByItsOwnImages) {
  // W barely above a diameter: every disk is its own neighbour through the seam.
  Disks d;
  for (int k = 0; k < 6; ++k) d.add(0.3 + 0.02 * k, 0.5 + 1.0 * k, 0.5);
  expect_agrees_with_exact(d, {0, 1.05, 0, 6.0, true});
  const Power_cells c = power_cells(d.x, d.y, d.r, {0, 1.05, 0, 6.0, true});
  EXPECT_TRUE(test::bounds_of(c, 2).count({2, 1.05}));
  EXPECT_TRUE(test::bounds_of(c, 2).count({2, -1.05}));
}

TEST(Power_cells, MonodisperseCellsAreVoronoiCells) {
  // Equal radii: the power bisector is the perpendicular bisector, so the cells are the
  // Voronoi cells of the centers (the exact cells of points, r = 0).
  Disks d = random_bidisperse(100, 8.0, 8.0, false, 7);
  std::fill(d.r.begin(), d.r.end(), 0.35);
  const Power_cells cells = power_cells(d.x, d.y, d.r, {0, 8, 0, 8, false});
  const std::vector<double> zero(d.x.size(), 0.0);
  for (std::size_t k = 0; k < d.x.size(); ++k) {
    const test::Exact_cell voronoi = test::exact_power_cell(d.x, d.y, zero, k, 0, 8, 0, 8, false);
    EXPECT_NEAR(cells.area[k], CGAL::to_double(voronoi.area()), 1e-12);
    EXPECT_LE(test::hausdorff_vertices(cells, k, voronoi), 1e-12);
  }
}

TEST(Power_cells, MonodisperseBedAgreesWithExactClipping) {
  // Equal radii take the Delaunay triangulation (power_cells.cpp): the same cells and bounds.
  for (const bool periodic : {false, true}) {
    Disks d = random_bidisperse(150, 9.0, 9.0, periodic, 11);
    std::fill(d.r.begin(), d.r.end(), 0.35);
    expect_agrees_with_exact(d, {0, 9.0, 0, 9.0, periodic});
  }
}

TEST(Power_cells, CocircularSquareLatticeGivesUnitSquares) {
  // Four cocircular centers in every square: the Delaunay test meets the degeneracy and the
  // regular triangulation decides; the cells are the unit squares either way.
  Disks d;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 3; ++j) d.add(0.5 + i, 0.5 + j, 0.5);
  const Power_cells c = power_cells(d.x, d.y, d.r, {0, 4, 0, 3, false});
  for (std::size_t k = 0; k < d.x.size(); ++k) EXPECT_NEAR(c.area[k], 1.0, 1e-14) << k;
  expect_agrees_with_exact(d, {0, 4, 0, 3, false});
}

TEST(Power_cells, CoincidingEqualDisksAreRefusedByName) {
  Disks d;
  d.add(1.0, 1.0, 0.5);
  d.add(2.0, 1.2, 0.5);
  d.add(1.5, 2.0, 0.5);
  d.add(2.0, 1.2, 0.5);  // the same center as disk 1: one of them has no cell
  try {
    power_cells(d.x, d.y, d.r, {0, 4, 0, 3, false});
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("empty power cell"), std::string::npos) << e.what();
  }
}

TEST(Power_cells, TwoUnequalDisksSplitAtTheRadicalAxis) {
  Disks d;
  d.add(1.0, 1.0, 0.8);
  d.add(3.0, 1.2, 0.3);
  const Power_cells c = power_cells(d.x, d.y, d.r, {0, 5, 0, 3, false});
  // Radical axis: 2 (c2 - c1).p = |c2|^2 - |c1|^2 - r2^2 + r1^2, i.e. 4x + 0.4y = 10.44 - 2 - 0.09 + 0.64.
  const double c0 = 8.99;
  const double x_at_0 = c0 / 4.0, x_at_3 = (c0 - 0.4 * 3) / 4.0;
  EXPECT_NEAR(c.area[0], 0.5 * (x_at_0 + x_at_3) * 3, 1e-13);
  EXPECT_NEAR(c.area[0], 6.2925, 1e-13);
  EXPECT_NEAR(c.area[0] + c.area[1], 15, 1e-13);
  EXPECT_EQ(test::bounds_of(c, 0),
            (std::set<std::pair<int, double>>{{1, 0.0}, {side_left, 0.0}, {side_bottom, 0.0}, {side_top, 0.0}}));
  ASSERT_EQ(c.neighbor_offset[1] - c.neighbor_offset[0], 1u);
  EXPECT_EQ(c.neighbor[0].id, 1);
}

TEST(Power_cells, CollinearRowGivesStrips) {
  // All centers on one line: the triangulation has dimension 1.
  Disks d;
  for (int k = 0; k < 5; ++k) d.add(0.5 + k, 0.5, 0.5);
  const Power_cells c = power_cells(d.x, d.y, d.r, {0, 5, 0, 2, false});
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(c.area[k], 2.0, 1e-14) << k;
  const Power_cells p = power_cells(d.x, d.y, d.r, {0, 5, 0, 2, true});
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(p.area[k], 2.0, 1e-14) << k;
  EXPECT_EQ(test::bounds_of(p, 0),
            (std::set<std::pair<int, double>>{{4, -5.0}, {1, 0.0}, {side_bottom, 0.0}, {side_top, 0.0}}));
}

TEST(Power_cells, SingleDiskOwnsTheRegion) {
  Disks d;
  d.add(2.0, 1.0, 0.5);
  EXPECT_NEAR(power_cells(d.x, d.y, d.r, {0, 4, 0, 3, false}).area[0], 12.0, 1e-14);
  // Periodic: x is wrapped; the cell is bounded by the disk's own images.
  d.x[0] = 9.0;
  const Power_cells p = power_cells(d.x, d.y, d.r, {0, 4, 0, 3, true});
  EXPECT_NEAR(p.area[0], 12.0, 1e-14);
  EXPECT_DOUBLE_EQ(p.center_x[0], 1.0);
}

TEST(Power_cells, HiddenDiskIsRefusedByName) {
  Disks d;
  d.add(1.0, 1.0, 0.5);
  d.add(2.0, 1.0, 0.9);
  d.add(2.0, 1.0, 0.1);  // concentric with the larger disk 1: no point is nearer to it in power
  try {
    power_cells(d.x, d.y, d.r, {0, 4, 0, 3, false});
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("disk 2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(power_cells(d.x, d.y, d.r, {0, 0, 0, 3, false}), std::invalid_argument);
  d.y[0] = NAN;
  EXPECT_THROW(power_cells(d.x, d.y, d.r, {0, 4, 0, 3, false}), std::invalid_argument);
}

}  // namespace
}  // namespace silo::geo
