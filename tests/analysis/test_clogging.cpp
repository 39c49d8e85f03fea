// Clogging statistics (analysis/clogging.h): the geometry of a hand-built arch,
// the statistics of synthetic avalanche sequences, the fits over apertures.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/clogging.h"
#include "core/check.h"

namespace silo::analysis {
namespace {

// Two disks on the base beside a 2.6 d outlet (x 3.6 and 6.4; the outlet is
// (3.7, 6.3)) and a three-disk arch on them: C = A + (cos 60, sin 60), E on the
// axis touching C, D the mirror image of C. Its only arch is C, E, D.
Packing hand_built_arch() {
  Packing p;
  p.container.width = 10;
  p.container.aperture = 2.6;
  const double s3 = std::sqrt(0.75), h = std::sqrt(0.19);
  p.add_disk(3.6, 0.5, 0.5, support_base);        // 0 A
  p.add_disk(6.4, 0.5, 0.5, support_base);        // 1 B
  p.add_disk(4.1, 0.5 + s3, 0.5, 0, 3);           // 2 C on A and E
  p.add_disk(5.0, 0.5 + s3 + h, 0.5, 2, 4);       // 3 E on C and D
  p.add_disk(5.9, 0.5 + s3, 0.5, 3, 1);           // 4 D on E and B
  return p;
}

TEST(ArchGeometry, HandBuiltArchGivesItsSizeSpanAndMaxAngle) {
  const Packing p = hand_built_arch();
  ASSERT_TRUE(check_packing(p).valid());
  const Arch_report report = analyse_arches(p);
  ASSERT_EQ(report.arches.size(), 1u);
  ASSERT_TRUE(report.blocking.has_value());
  const std::vector<double> angles = arch_angles(p, report.arches[0]);
  // At C: to A at 240 degrees, to E at atan2(h, 0.9); measured below: 120 + atan2(h, 0.9).
  const double at_c = 120.0 + std::atan2(std::sqrt(0.19), 0.9) * 180.0 / M_PI;  // 145.84
  const double at_e = 180.0 - 2.0 * std::atan2(std::sqrt(0.19), 0.9) * 180.0 / M_PI;  // 128.32
  ASSERT_EQ(angles.size(), 3u);
  EXPECT_NEAR(angles[0], at_c, 1e-9);
  EXPECT_NEAR(angles[1], at_e, 1e-9);
  EXPECT_NEAR(angles[2], at_c, 1e-9);
  const Arch_geometry g = blocking_arch_geometry(p);
  EXPECT_EQ(g.disks, 3u);
  EXPECT_NEAR(g.span, 1.8, 1e-12);
  EXPECT_NEAR(g.height, std::sqrt(0.19), 1e-12);
  EXPECT_NEAR(g.max_angle, at_c, 1e-9);
  EXPECT_NEAR(at_c, 145.8419, 1e-4);
}

TEST(ArchGeometry, StraightChainIs180AndNoBlockingArchGivesNone) {
  Packing p;
  p.container.width = 10;
  p.container.aperture = 1.8;  // (4.1, 5.9)
  p.add_disk(4.0, 0.5, 0.5, support_base);
  p.add_disk(6.0, 0.5, 0.5, support_base);
  p.add_disk(5.0, 0.5, 0.5, 0, 1);  // held by two base disks: no pair of mutual supports, no arch
  EXPECT_EQ(blocking_arch_geometry(p).disks, 0u);
  EXPECT_TRUE(std::isnan(blocking_arch_geometry(p).max_angle));
  // Two level disks between two walls: angles 180 at both (the walls' contact points are level).
  Packing q;
  q.container.width = 2;
  q.container.aperture = 1;
  q.add_disk(0.5, 3.0, 0.5, support_left, 1);
  q.add_disk(1.5, 3.0, 0.5, 0, support_right);
  const Arch_report r = analyse_arches(q);
  ASSERT_EQ(r.arches.size(), 1u);
  const auto angles = arch_angles(q, r.arches[0]);
  ASSERT_EQ(angles.size(), 2u);
  EXPECT_NEAR(angles[0], 180.0, 1e-12);
  EXPECT_NEAR(angles[1], 180.0, 1e-12);
}

}  // namespace
}  // namespace silo::analysis
