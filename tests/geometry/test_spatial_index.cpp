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

void exercise(std::unique_ptr<Spatial_index> index, const char* name, bool periodic, double width = 12,
              double height = 30, std::size_t n = 400) {
  Rng rng(9);
  std::vector<Point> pts(n);
  std::vector<char> alive(n, 1);
  for (std::size_t i = 0; i < n; ++i) {
    pts[i] = {rng.uniform(0, width), rng.uniform(0, height)};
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
    const Point q = alive[probe] ? pts[probe] : Point{rng.uniform(0, width), rng.uniform(0, height)};
    std::vector<Neighbor> got;
    index->query(q, 1.05, alive[probe] ? probe : -1, got);
    std::set<std::pair<int, double>> got_set;
    for (const auto& nb : got) got_set.insert({nb.id, nb.shift_x});
    EXPECT_EQ(got_set.size(), got.size()) << "duplicates";
    EXPECT_EQ(got_set, brute(pts, alive, q, 1.05, width, periodic)) << name << " round " << round;
  }
}

void exercise(Index_kind kind, bool periodic) {
  exercise(make_index(kind, 12, periodic, 1.1, 400), to_string(kind), periodic);
}

TEST(SpatialIndex, GridReportsExactlyThePointsInRange) { exercise(Index_kind::grid, false); }
TEST(SpatialIndex, DelaunayReportsExactlyThePointsInRange) { exercise(Index_kind::delaunay, false); }
TEST(SpatialIndex, PeriodicGridReportsImagesAcrossTheSeam) { exercise(Index_kind::grid, true); }
TEST(SpatialIndex, PeriodicDelaunayReportsImagesAcrossTheSeam) { exercise(Index_kind::delaunay, true); }
TEST(SpatialIndex, ImageWalkDelaunayReportsImagesAcrossTheSeam) {
  exercise(make_delaunay_index(12, true, 400), "image-walk delaunay", true);
}
// Tall and narrow: many centers wrap onto nearby torus sites (y mod W), few
// points (CGAL's 9-sheeted covering), and a query radius near W / 2.
TEST(SpatialIndex, PeriodicDelaunayOnATallNarrowTorus) {
  exercise(make_periodic_delaunay_index(2.5, 200), "periodic delaunay narrow", true, 2.5, 60, 200);
  exercise(make_periodic_delaunay_index(12, 5), "periodic delaunay sparse", true, 12, 30, 5);
}
// Centers exactly W apart in y wrap onto the same torus site.
TEST(SpatialIndex, PeriodicDelaunayKeepsCentersThatCoincideAfterWrapping) {
  const double w = 4;
  auto index = make_periodic_delaunay_index(w, 4);
  index->insert(0, {1, 1});
  index->insert(1, {1, 1 + w});
  index->insert(2, {1, 1 + 2 * w});
  index->insert(3, {3.9, 5.1});
  auto ids = [&](Point q, double radius) {
    std::vector<Neighbor> got;
    index->query(q, radius, -1, got);
    std::set<std::pair<int, double>> s;
    for (const auto& nb : got) s.insert({nb.id, nb.shift_x});
    return s;
  };
  EXPECT_EQ(ids({1, 5}, 0.5), (std::set<std::pair<int, double>>{{1, 0.0}}));
  EXPECT_EQ(ids({0.2, 5}, 1.0), (std::set<std::pair<int, double>>{{1, 0.0}, {3, -w}}));
  index->remove(1);  // the head of the chain at the shared site
  EXPECT_EQ(ids({1, 5}, 0.5), (std::set<std::pair<int, double>>{}));
  EXPECT_EQ(ids({1, 9}, 0.5), (std::set<std::pair<int, double>>{{2, 0.0}}));
  index->move(2, {1, 1.2});
  EXPECT_EQ(ids({1, 1.1}, 0.5), (std::set<std::pair<int, double>>{{0, 0.0}, {2, 0.0}}));
  index->remove(0);
  index->remove(2);
  EXPECT_EQ(ids({1, 1.1}, 0.5), (std::set<std::pair<int, double>>{}));
  EXPECT_EQ(index->size(), 1u);
}

}  // namespace
}  // namespace silo::geo
