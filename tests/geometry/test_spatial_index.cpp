// The broad phase alone: both backends report exactly the points within the
// query radius, through inserts, moves and removals, also across a periodic seam.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "core/random.h"
#include "geometry/spatial_index.h"

namespace silo::geo {
namespace {

std::set<std::pair<int, double>> brute(const std::vector<Point>& pts, const std::vector<char>& alive, Point q,
                                       double radius, double width, bool periodic) {
  std::set<std::pair<int, double>> out;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (!alive[i]) continue;
    for (double shift : periodic ? std::vector<double>{-width, 0, width} : std::vector<double>{0}) {
      const double dx = pts[i].x + shift - q.x, dy = pts[i].y - q.y;
      if (dx * dx + dy * dy <= radius * radius) out.insert({static_cast<int>(i), shift});
    }
  }
  return out;
}

void exercise(Index_kind kind, bool periodic) {
  const double width = 12;
  const std::size_t n = 400;
  Rng rng(9);
  auto index = make_index(kind, width, periodic, 1.1, n);
  std::vector<Point> pts(n);
  std::vector<char> alive(n, 1);
  for (std::size_t i = 0; i < n; ++i) {
    pts[i] = {rng.uniform(0, width), rng.uniform(0, 30)};
    index->insert(static_cast<int>(i), pts[i]);
  }
  for (int round = 0; round < 300; ++round) {
    const int i = static_cast<int>(rng.below(n));
    if (alive[i] && rng.uniform() < 0.1) {
      index->remove(i);
      alive[i] = 0;
    } else if (alive[i]) {
      pts[i] = {std::clamp(pts[i].x + rng.uniform(-0.3, 0.3), 0.0, std::nextafter(width, 0.0)),
                std::max(0.0, pts[i].y + rng.uniform(-0.3, 0.3))};
      index->move(i, pts[i]);
    }
    const int probe = static_cast<int>(rng.below(n));
    const Point q = alive[probe] ? pts[probe] : Point{rng.uniform(0, width), rng.uniform(0, 30)};
    std::vector<Neighbor> got;
    index->query(q, 1.05, alive[probe] ? probe : -1, got);
    std::set<std::pair<int, double>> got_set;
    for (const auto& nb : got) got_set.insert({nb.id, nb.shift_x});
    EXPECT_EQ(got_set.size(), got.size()) << "duplicates";
    EXPECT_EQ(got_set, brute(pts, alive, q, 1.05, width, periodic)) << to_string(kind) << " round " << round;
  }
}

TEST(SpatialIndex, GridReportsExactlyThePointsInRange) { exercise(Index_kind::grid, false); }
TEST(SpatialIndex, DelaunayReportsExactlyThePointsInRange) { exercise(Index_kind::delaunay, false); }
TEST(SpatialIndex, PeriodicGridReportsImagesAcrossTheSeam) { exercise(Index_kind::grid, true); }
TEST(SpatialIndex, PeriodicDelaunayReportsImagesAcrossTheSeam) { exercise(Index_kind::delaunay, true); }

}  // namespace
}  // namespace silo::geo
