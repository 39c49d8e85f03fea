// Cell_grid: queries report exactly the points within the radius (checked
// against brute force) for ordinary, very wide, very tall and periodic layouts,
// so that the sparse part (cells beyond the dense budget) and the scan of all
// points (a radius covering more cells than points) are exercised.
// for_each_within_clear reports the same points, and every point (every
// periodic image) it does not report is at least the distance it returns.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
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

// The least distance from q of an image of a live point not in `found`.
double least_unreported(const std::vector<Point>& pts, const std::vector<char>& alive, double width, bool periodic,
                        Point q, double radius, const Found& found) {
  double least = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (!alive[i]) continue;
    const int k_lo = periodic ? static_cast<int>(std::floor((q.x - 4 * radius - pts[i].x) / width)) - 1 : 0;
    const int k_hi = periodic ? static_cast<int>(std::ceil((q.x + 4 * radius - pts[i].x) / width)) + 1 : 0;
    for (int k = k_lo; k <= k_hi; ++k) {
      const double shift = k * width;
      if (found.count({static_cast<int>(i), shift})) continue;
      least = std::min(least, std::hypot(pts[i].x + shift - q.x, pts[i].y - q.y));
    }
  }
  return least;
}

// The query with clearance at q: the same points as brute force, and nothing
// else closer than the clearance returned (within rounding); returns it.
double check_clear(const Cell_grid& grid, const std::vector<Point>& pts, const std::vector<char>& alive, double width,
                   bool periodic, Point q, double radius) {
  Found got;
  const double clear =
      grid.for_each_within_clear(q, radius, [&](int id, double shift) { EXPECT_TRUE(got.insert({id, shift}).second); });
  EXPECT_EQ(got, brute_force(pts, alive, width, periodic, q, radius));
  EXPECT_GE(clear, radius);
  const double least = least_unreported(pts, alive, width, periodic, q, radius, got);
  EXPECT_GE(least, clear - 1e-12 * (1 + clear + std::fabs(q.x) + std::fabs(q.y)))
      << "q " << q.x << " " << q.y << " radius " << radius;
  return clear;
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
    check_clear(grid, pts, alive, width, periodic, q, radius);
  }
}

TEST(Cell_grid, OrdinaryBed) { check_layout(24.78, false, 60, 1.5); }
TEST(Cell_grid, VeryWideContainerUsesSparseCells) { check_layout(1e9, false, 60, 2.0); }
TEST(Cell_grid, VeryTallLayoutUsesSparseRows) { check_layout(12, false, 1e13, 1.5); }
TEST(Cell_grid, PeriodicNarrowStripReportsEveryImage) { check_layout(3.0, true, 40, 2.5); }
TEST(Cell_grid, HugeRadiusScansThePoints) { check_layout(24.78, false, 1e6, 1e7); }

// Points on the cell edges (cells of side 1: whole coordinates and their
// neighbouring doubles) and queries about them: the clearance must not count
// a cell's edge as farther than it is, and must use every point scanned
// beyond the radius. It is informative too: often more than the radius.
void check_edges(bool periodic) {
  const double width = 12;
  Cell_grid grid(width, periodic, 1.0, 2000);
  std::vector<Point> pts;
  for (int c = 0; c < 12; ++c)
    for (int r = 0; r < 12; ++r) {
      const double x = c, y = r;
      for (const Point p : {Point{x, y + 0.5}, Point{std::nextafter(x, -1.0), y + 0.25}, Point{x + 0.5, y},
                            Point{x + 0.75, std::nextafter(y, -1.0)}}) {
        if (p.x < 0 || p.y < 0 || !(p.x < width)) continue;
        grid.insert(static_cast<int>(pts.size()), p);
        pts.push_back(p);
      }
    }
  const std::vector<char> alive(pts.size(), 1);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  int beyond = 0;
  for (int q = 0; q < 3000; ++q) {
    const Point p{u(rng) * width, u(rng) * 12};
    const double radius = 0.3 + 1.2 * u(rng);
    if (check_clear(grid, pts, alive, width, periodic, p, radius) > radius + 0.05) ++beyond;
  }
  EXPECT_GT(beyond, 300);
}
TEST(Cell_grid, ClearanceRespectsTheCellEdges) { check_edges(false); }
TEST(Cell_grid, ClearanceRespectsThePeriodicCellEdges) { check_edges(true); }

// A grid reset (Cell_grid::reset) after use in another layout reports what a
// new grid with the same arguments reports, in the same order, after the same
// inserts, moves and removes (the deposition engine reuses its grids tap after tap).
void check_reset_like_new(Cell_grid& reused, double width, bool periodic, double cell, double y_scale, double radius) {
  const int n = 300;
  reused.reset(width, periodic, cell, n);
  Cell_grid fresh(width, periodic, cell, n);
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> ux(0, width), uy(0, 1);
  std::vector<Point> pts(n);
  std::vector<char> alive(n, 1);
  for (int i = 0; i < n; ++i) {
    pts[i] = i % 2 ? Point{ux(rng), uy(rng) * y_scale} : Point{std::fmod(ux(rng), 20.0), uy(rng) * 20};
    reused.insert(i, pts[i]);
    fresh.insert(i, pts[i]);
  }
  for (int step = 0; step < 300; ++step) {
    const int i = static_cast<int>(rng() % n);
    if (step % 7 == 0 && alive[i]) {
      reused.remove(i);
      fresh.remove(i);
      alive[i] = 0;
    } else if (alive[i]) {
      pts[i] = {std::clamp(pts[i].x + uy(rng) - 0.5, 0.0, std::nextafter(width, 0.0)), pts[i].y + uy(rng) - 0.5};
      reused.move(i, pts[i]);
      fresh.move(i, pts[i]);
    }
    const Point q = pts[static_cast<std::size_t>(rng() % n)];
    std::vector<std::pair<int, double>> a, b;
    const double ca = reused.for_each_within_clear(q, radius, [&](int id, double shift) { a.push_back({id, shift}); });
    const double cb = fresh.for_each_within_clear(q, radius, [&](int id, double shift) { b.push_back({id, shift}); });
    ASSERT_EQ(a, b) << "width " << width << " step " << step;
    ASSERT_EQ(ca, cb);
    a.clear();
    b.clear();
    reused.for_each_within(q, radius, [&](int id, double shift) { a.push_back({id, shift}); });
    fresh.for_each_within(q, radius, [&](int id, double shift) { b.push_back({id, shift}); });
    ASSERT_EQ(a, b);
    ASSERT_EQ(Found(a.begin(), a.end()), brute_force(pts, alive, width, periodic, q, radius));
  }
}
TEST(Cell_grid, ResetGridReportsWhatANewOneDoes) {
  Cell_grid g(24.78, false, 1.0, 50);
  for (int i = 0; i < 50; ++i) g.insert(i, {0.4 * i, 1e12 * (i % 3)});  // dense and sparse rows in use
  check_reset_like_new(g, 24.78, false, 1.0, 60, 1.5);
  check_reset_like_new(g, 3.0, true, 0.7, 40, 2.5);
  check_reset_like_new(g, 12, false, 1.3, 1e13, 1.5);
  check_reset_like_new(g, 1e9, false, 1.0, 60, 2.0);
  check_reset_like_new(g, 24.78, false, 1.006, 60, 1.106);
}

// Crowded cells (up to about a dozen points in a cell of side 1, in dense and
// in sparse rows): queries report exactly the points a vector per cell
// (push_back, removal by moving the last entry into the hole) would, in the
// same order (the order a change of the cells' storage must keep: the
// engine's outputs are compared byte for byte), through inserts, moves within
// and across cells, and removes; any_offset_within gives each point's offset
// from the query.
TEST(Cell_grid, CrowdedCellsReportInVectorOrder) {
  for (const double y0 : {0.0, 1e13}) {  // dense rows, then a sparse row
    const int n = 120;
    const double width = 3;
    Cell_grid grid(width, false, 1.0, n);
    std::map<std::pair<long long, long long>, std::vector<int>> model;  // cell -> ids in slot order
    std::vector<Point> pts(n);
    std::vector<char> alive(n, 0);
    const auto key = [](Point p) {
      return std::pair<long long, long long>{static_cast<long long>(p.y), static_cast<long long>(p.x)};
    };
    const auto model_remove = [&](int i) {
      auto& v = model[key(pts[i])];
      const auto it = std::find(v.begin(), v.end(), i);
      *it = v.back();
      v.pop_back();
    };
    std::mt19937_64 rng(23);
    std::uniform_real_distribution<double> u(0, 1);
    const auto random_point = [&] { return Point{u(rng) * width, y0 + std::floor(u(rng) * 3) + u(rng) * 0.99}; };
    std::size_t crowded = 0;
    for (int step = 0; step < 3000; ++step) {
      const int i = static_cast<int>(rng() % n);
      if (!alive[i]) {
        pts[i] = random_point();
        grid.insert(i, pts[i]);
        model[key(pts[i])].push_back(i);
        alive[i] = 1;
      } else if (step % 5 == 0) {
        grid.remove(i);
        model_remove(i);
        alive[i] = 0;
      } else {
        const Point p = step % 3 ? random_point() : Point{pts[i].x, std::floor(pts[i].y) + u(rng) * 0.99};
        if (key(p) != key(pts[i])) {
          model_remove(i);
          model[key(p)].push_back(i);
        }
        pts[i] = p;
        grid.move(i, p);
      }
      for (const auto& [k, v] : model) crowded = std::max(crowded, v.size());
      // A query covering one cell's row block: its cells in scan order (rows, then columns).
      const Point q{1.5, y0 + 1.5};
      std::vector<int> got, want;
      grid.for_each_within(q, 2.2, [&](int id, double) { got.push_back(id); });
      for (long long row = static_cast<long long>(y0); row < static_cast<long long>(y0) + 3; ++row)
        for (long long col = 0; col < 3; ++col)
          for (const int id : model[{row, col}])
            if (std::hypot(pts[id].x - q.x, pts[id].y - q.y) <= 2.2) want.push_back(id);
      ASSERT_EQ(got, want) << "step " << step;
      std::size_t offsets = 0;
      EXPECT_FALSE(grid.any_offset_within(q, 2.2, [&](int id, double dx, double dy) {
        EXPECT_EQ(dx, pts[id].x - q.x);
        EXPECT_EQ(dy, pts[id].y - q.y);
        ++offsets;
        return false;
      }));
      EXPECT_EQ(offsets, want.size());
    }
    EXPECT_GE(crowded, 8u);  // (the cells are crowded indeed)
  }
}

}  // namespace
}  // namespace silo::geo
