// require_inside_and_disjoint: exact contacts pass, every violation beyond the
// tolerance is named with its disk ids and the file, and the cell grid finds
// overlaps across cell boundaries and across the periodic seam.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/io/packing_checks.h"
#include "support/error_message.h"

namespace {

using namespace silo;
using silo::io::require_inside_and_disjoint;
using silo::test::error_message;
using testing::HasSubstr;
using testing::StartsWith;

Packing box(double width, bool periodic = false) {
  Packing p;
  p.container = {width, 0.0, periodic};
  return p;
}

std::string check_error(const Packing& p, double tolerance = 1e-9) {
  return error_message([&] { require_inside_and_disjoint(p, "deposit.csv", tolerance); });
}

TEST(InsideAndDisjoint, TouchingDisksAgainstWallsAndBasePass) {
  Packing p = box(2.0);
  p.add_disk(0.5, 0.5, 0.5);                          // corner: touches the base and the left wall
  p.add_disk(1.5, 0.5, 0.5);                          // touches the right wall and disk 0
  p.add_disk(1.0, 0.5 + std::sqrt(0.75), 0.5);        // resting on both
  p.add_disk(1.0, 0.5 + std::sqrt(0.75) + 1.0, 0.5);  // stacked exactly on top
  EXPECT_NO_THROW(require_inside_and_disjoint(p, "deposit.csv"));
}

TEST(InsideAndDisjoint, ToleranceIsTheEdge) {
  Packing p = box(10.0);
  p.add_disk(1.0, 0.5 - 0.5e-9, 0.5);  // crosses the base by 5e-10 < 1e-9
  p.add_disk(2.0 - 0.5e-9, 0.5, 0.5);  // overlaps disk 0 by about 5e-10
  EXPECT_NO_THROW(require_inside_and_disjoint(p, "deposit.csv"));
  p.y[0] = 0.5 - 2e-9;
  EXPECT_THAT(check_error(p), StartsWith("deposit.csv: disk 0 crosses the base by 2"));
  EXPECT_NO_THROW(require_inside_and_disjoint(p, "deposit.csv", 1e-8));
}

TEST(InsideAndDisjoint, TouchingRowsNameTheFirstPairBeyondTheTolerance) {
  // Rows of touching disks (the dense grid's case): gaps of the tolerance's size either side
  // of it decide as hypot does, and the first overlapping pair (by the lower id) is named.
  Packing p = box(12.0);
  for (int row = 0; row < 4; ++row)
    for (int k = 0; k < 12; ++k) p.add_disk(0.5 + k, 0.5 + row, 0.5);
  EXPECT_NO_THROW(require_inside_and_disjoint(p, "deposit.csv"));
  p.x[30] -= 0.9e-9;  // overlaps disk 29 by 0.9e-9: within the tolerance
  EXPECT_NO_THROW(require_inside_and_disjoint(p, "deposit.csv"));
  p.x[40] -= 1.5e-9;  // overlaps disk 39 by 1.5e-9
  p.y[44] -= 3e-9;    // and disk 32 below it by 3e-9
  EXPECT_THAT(check_error(p), StartsWith("deposit.csv: disks 32 and 44 overlap by 3e-09"));
  p.y[44] += 3e-9;
  EXPECT_THAT(check_error(p), StartsWith("deposit.csv: disks 39 and 40 overlap by 1.5e-09"));
}

TEST(InsideAndDisjoint, WallCrossingsNameTheDiskAndWall) {
  Packing p = box(5.0);
  p.add_disk(2.0, 0.5, 0.5);
  p.add_disk(0.4, 3.0, 0.5);
  EXPECT_THAT(check_error(p), StartsWith("deposit.csv: disk 1 crosses the left wall by 0.1"));
  p.x[1] = 4.6;
  EXPECT_THAT(check_error(p), StartsWith("deposit.csv: disk 1 crosses the right wall by 0.1"));
}

TEST(InsideAndDisjoint, OverlapNamesBothDisks) {
  Packing p = box(10.0);
  p.add_disk(1.0, 0.5, 0.5);
  p.add_disk(5.0, 0.5, 0.5);
  p.add_disk(5.9, 0.5, 0.5);
  EXPECT_THAT(check_error(p), StartsWith("deposit.csv: disks 1 and 2 overlap by 0.1"));
}

TEST(InsideAndDisjoint, PolydisperseOverlapAcrossCells) {
  // A big disk and a small one whose centers are several small diameters apart.
  Packing p = box(20.0);
  for (int i = 0; i < 19; ++i) p.add_disk(0.5 + i, 0.5, 0.1);
  p.add_disk(10.0, 4.0, 3.0);
  p.add_disk(10.0, 6.95, 0.1);  // overlaps the big disk by 0.15
  EXPECT_THAT(check_error(p), HasSubstr("disks 19 and 20 overlap by 0.15 (tolerance 1e-09)"));
}

TEST(InsideAndDisjoint, PeriodicSeamAndNoWallCheck) {
  Packing p = box(10.0, true);
  p.add_disk(0.2, 0.5, 0.5);  // crosses x = 0: fine, the box wraps
  p.add_disk(9.5, 0.5, 0.5);  // 0.7 away from disk 0 through the seam
  EXPECT_THAT(check_error(p), StartsWith("deposit.csv: disks 0 and 1 overlap by 0.3"));
  p.x[1] = 9.2;  // exactly touching through the seam
  EXPECT_NO_THROW(require_inside_and_disjoint(p, "deposit.csv"));
  p.x[1] = -0.8 + 20.0;  // same point, given outside [0, W)
  EXPECT_NO_THROW(require_inside_and_disjoint(p, "deposit.csv"));
}

TEST(InsideAndDisjoint, PeriodicNarrowBoxes) {
  for (double width : {1.0, 2.5, 3.5}) {
    SCOPED_TRACE(width);
    Packing p = box(width, true);
    p.add_disk(0.5, 0.5, 0.5);
    p.add_disk(0.5, 1.5, 0.5);
    EXPECT_NO_THROW(require_inside_and_disjoint(p, "deposit.csv"));
    p.add_disk(width - 0.2, 1.0, 0.5);
    EXPECT_THAT(check_error(p), HasSubstr("overlap"));
  }
  Packing self = box(0.9, true);
  self.add_disk(0.5, 0.5, 0.5);
  EXPECT_THAT(check_error(self), HasSubstr("its own periodic image"));
}

TEST(InsideAndDisjoint, AgreesWithAllPairsOnRandomPackings) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ux(0.5, 19.5), uy(0.5, 30.0), ur(0.2, 0.5);
  int with_overlap = 0, without_overlap = 0;
  for (int trial = 0; trial < 200; ++trial) {
    Packing p = box(20.0, trial % 2 == 1);
    for (int i = 0; i < 2 + trial % 40; ++i) {
      const double r = ur(rng);
      p.add_disk(std::clamp(ux(rng), r, 20.0 - r), uy(rng) + r, r);
    }
    bool brute_overlap = false;
    for (std::size_t i = 0; i < p.size(); ++i)
      for (std::size_t j = i + 1; j < p.size(); ++j) {
        const double dx = p.x[i] - p.container.nearest_image_x(p.x[j], p.x[i]);
        if (p.r[i] + p.r[j] - std::hypot(dx, p.y[i] - p.y[j]) > 1e-9) brute_overlap = true;
      }
    const std::string msg = check_error(p);
    EXPECT_EQ(brute_overlap, msg != "<no exception>") << msg;
    ++(brute_overlap ? with_overlap : without_overlap);
  }
  EXPECT_GT(with_overlap, 20);  // both outcomes are exercised
  EXPECT_GT(without_overlap, 20);
}

TEST(InsideAndDisjoint, FarButResolvableCoordinatesDoNotBreakTheGrid) {
  Packing p = box(10.0);
  p.add_disk(5.0, 9e14, 0.5);
  p.add_disk(5.0, 0.5, 1e-300);
  p.add_disk(5.0, 9e14 + 0.0, 0.5);  // same center as disk 0
  EXPECT_THAT(check_error(p), HasSubstr("disks 0 and 2 overlap"));
  p.y[0] = p.y[2] = 1e300;  // beyond io::max_coordinate: refused before any grid is built
  EXPECT_THAT(check_error(p), HasSubstr("disk 0 at (5, 1e+300) radius 0.5 lies beyond 1e+15 diameters"));
}

}  // namespace
