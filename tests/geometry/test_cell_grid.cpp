// Cell_grid: queries report exactly the points within the radius (checked
// against brute force) for ordinary, very wide, very tall and periodic layouts,
// so that the sparse part (cells beyond the dense budget) and the scan of all
// points (a radius covering more cells than points) are exercised.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "geometry/cell_grid.h"

namespace silo::geo {
namespace {

using Found = std::set<std::pair<int, double>>;

Found brute_force(const std::vector<Point>& pts, const std::vector<char>& alive, double width, bool periodic, Point q,
                  double radius) {
  Found out;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (!alive[i]) continue;
    const int k_lo = periodic ? static_cast<int>(std::floor((q.x - radius - pts[i].x) / width)) - 1 : 0;
    const int k_hi = periodic ? static_cast<int>(std::ceil((q.x + radius - pts[i].x) / width)) + 1 : 0;
    for (int k = k_lo; k <= k_hi; ++k) {
      const double shift = k * width;
      const double dx = pts[i].x + shift - q.x, dy = pts[i].y - q.y;
      if (dx * dx + dy * dy <= radius * radius) out.insert({static_cast<int>(i), shift});
    }
  }
  return out;
}

void check_layout(double width, bool periodic, double y_scale, double radius) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> ux(0, width), uy(0, 1);
  const int n = 200;
  Cell_grid grid(width, periodic, 1.0, n);
  std::vector<Point> pts(n);
  std::vector<char> alive(n, 1);
  for (int i = 0; i < n; ++i) {
    // Half the points in a small bed near the origin, half spread over the layout.
    pts[i] = i % 2 ? Point{ux(rng), uy(rng) * y_scale} : Point{std::fmod(ux(rng), 20.0), uy(rng) * 20};
    grid.insert(i, pts[i]);
  }
  for (int step = 0; step < 400; ++step) {
    const int i = static_cast<int>(rng() % n);
    if (step % 7 == 0 && alive[i]) {
      grid.remove(i);
      alive[i] = 0;
    } else if (alive[i]) {
      pts[i] = {std::clamp(pts[i].x + uy(rng) - 0.5, 0.0, std::nextafter(width, 0.0)), pts[i].y + uy(rng) - 0.5};
      grid.move(i, pts[i]);
    }
    const Point q = pts[static_cast<std::size_t>(rng() % n)];
    Found got;
    grid.for_each_within(q, radius, [&](int id, double shift) { EXPECT_TRUE(got.insert({id, shift}).second); });
    ASSERT_EQ(got, brute_force(pts, alive, width, periodic, q, radius)) << "width " << width << " step " << step;
  }
}

TEST(Cell_grid, OrdinaryBed) { check_layout(24.78, false, 60, 1.5); }
TEST(Cell_grid, VeryWideContainerUsesSparseCells) { check_layout(1e9, false, 60, 2.0); }
TEST(Cell_grid, VeryTallLayoutUsesSparseRows) { check_layout(12, false, 1e13, 1.5); }
TEST(Cell_grid, PeriodicNarrowStripReportsEveryImage) { check_layout(3.0, true, 40, 2.5); }
TEST(Cell_grid, HugeRadiusScansThePoints) { check_layout(24.78, false, 1e6, 1e7); }

}  // namespace
}  // namespace silo::geo
