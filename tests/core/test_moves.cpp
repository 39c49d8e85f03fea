// Each move of docs/protocol.md section 2 against hand-computed positions, and the three
// traps, one step at a time through Single_stepper.
#include <gtest/gtest.h>

#include <cmath>

#include "core/check.h"
#include "core/deposition.h"
#include "geometry/equilibrium.h"
#include "geometry/motion.h"

namespace silo {
namespace {

constexpr double delta = 0.0062;

Deposition_options opts(std::uint64_t seed = 1) {
  Deposition_options o;
  o.delta = delta;
  o.seed = seed;
  return o;
}

Packing box(double width) {
  Packing p;
  p.container.width = width;
  return p;
}

double dist(const Packing& p, int a, int b) { return std::hypot(p.x[a] - p.x[b], p.y[a] - p.y[b]); }

TEST(Fall, FreeFallMovesDownByDelta) {
  Packing p = box(10);
  p.add_disk(5, 3, 0.5);
  Single_stepper s(p, opts());
  s.step(0);
  EXPECT_EQ(p.x[0], 5.0);
  EXPECT_DOUBLE_EQ(p.y[0], 3 - delta);
  EXPECT_EQ(p.s1[0], support_none);
}

TEST(Fall, OntoTheBaseStopsExactlyInContact) {
  Packing p = box(10);
  p.add_disk(5, 0.503, 0.5);
  Single_stepper s(p, opts());
  s.step(0);
  EXPECT_EQ(p.y[0], 0.5);
  EXPECT_EQ(p.s1[0], support_base);
}

TEST(Fall, OverTheApertureLeavesAndIsReportedRemoved) {
  Packing p = box(10);
  p.container.aperture = 2;
  p.add_disk(5, 0.503, 0.5);  // over the opening: the step below y = r leaves
  p.add_disk(2, 0.503, 0.5);  // beside it: lands on the base
  Single_stepper s(p, opts());
  s.step(0);
  s.step(1);
  EXPECT_TRUE(s.removed(0));
  EXPECT_EQ(p.y[0], 0.503);  // it left in its move: the packing keeps it where it was
  EXPECT_FALSE(s.removed(1));
  EXPECT_EQ(p.s1[1], support_base);
  s.step(0);  // no-op
  EXPECT_EQ(p.y[0], 0.503);
}

TEST(Fall, OntoADiskHitOffCenter) {
  Packing p = box(10);
  p.add_disk(5, 0.5, 0.5, support_base);
  p.add_disk(5.3, 2.0, 0.5);
  const double expected = 0.5 + std::sqrt(1.0 - 0.3 * 0.3);  // y_j + sqrt(R^2 - dx^2)
  Single_stepper s(p, opts());
  for (int k = 0; k < 1000 && p.s1[1] == support_none; ++k) s.step(1);
  EXPECT_EQ(p.s1[1], 0);
  EXPECT_EQ(p.x[1], 5.3);
  EXPECT_NEAR(p.y[1], expected, 1e-15);
}

TEST(Roll, EndsOnASecondDiskInEquilibrium) {
  // Base disks at x = 5 and 6.2; the rolling disk comes to rest touching both at
  // x = 5.6, y = 0.5 + sqrt(1 - 0.6^2) = 1.3.
  Packing p = box(10);
  p.add_disk(5, 0.5, 0.5, support_base);
  p.add_disk(6.2, 0.5, 0.5, support_base);
  const double phi = 1.4;  // start high on the right of disk 0
  p.add_disk(5 + std::cos(phi), 0.5 + std::sin(phi), 0.5, 0);
  Single_stepper s(p, opts());
  for (int k = 0; k < 10000 && p.s2[2] == support_none; ++k) s.step(2);
  EXPECT_EQ(p.s1[2], 0);
  EXPECT_EQ(p.s2[2], 1);
  EXPECT_NEAR(p.x[2], 5.6, 1e-14);
  EXPECT_NEAR(p.y[2], 1.3, 1e-14);
  EXPECT_TRUE(check_packing(p).valid());
}

TEST(Roll, EndsAgainstAWall) {
  // Right wall at x = 6: the roller stops at x = 5.5, touching the wall.
  Packing p = box(6);
  p.add_disk(5.2, 0.5, 0.5, support_base);
  p.add_disk(5.2 + std::cos(1.5), 0.5 + std::sin(1.5), 0.5, 0);
  Single_stepper s(p, opts());
  for (int k = 0; k < 10000 && p.s2[1] == support_none; ++k) s.step(1);
  EXPECT_EQ(p.s2[1], support_right);
  EXPECT_EQ(p.x[1], 5.5);
  EXPECT_NEAR(p.y[1], 0.5 + std::sqrt(1 - 0.3 * 0.3), 1e-14);
  EXPECT_TRUE(check_packing(p).valid());
}

TEST(Roll, ReachingTheSupportsCenterHeightDetaches) {
  // Support held high up (recorded as on the base so it never moves).
  Packing p = box(10);
  p.add_disk(5, 3, 0.5, support_base);
  const double phi = 0.2;
  p.add_disk(5 + std::cos(phi), 3 + std::sin(phi), 0.5, 0);
  Single_stepper s(p, opts());
  const int expected_steps = static_cast<int>(std::ceil(phi / delta));  // arc length delta per step, R = 1
  int steps = 0;
  while (p.s1[1] == 0 && steps < 1000) {
    s.step(1);
    ++steps;
  }
  EXPECT_EQ(steps, expected_steps);
  EXPECT_EQ(p.s1[1], support_none);
  EXPECT_EQ(p.x[1], 6.0);
  EXPECT_EQ(p.y[1], 3.0);
  s.step(1);  // and falls from the next move
  EXPECT_EQ(p.x[1], 6.0);
  EXPECT_DOUBLE_EQ(p.y[1], 3.0 - delta);
}

TEST(Roll, ArcStepHasLengthDelta) {
  Packing p = box(10);
  p.add_disk(5, 3, 0.5, support_base);
  const double phi = 1.0;
  p.add_disk(5 + std::cos(phi), 3 + std::sin(phi), 0.5, 0);
  Single_stepper s(p, opts());
  s.step(1);
  EXPECT_NEAR(p.x[1], 5 + std::cos(phi - delta), 1e-15);
  EXPECT_NEAR(p.y[1], 3 + std::sin(phi - delta), 1e-15);
  EXPECT_NEAR(dist(p, 0, 1), 1.0, 1e-15);
}

TEST(Roll, MeetingADiskThatCannotHoldItContinuesOnTheLowerOfTheTwo) {
  // The roller goes down the right side of a high support (0) and meets disk 2,
  // which lies below and to the left of the contact point: both supports on the
  // same side, no equilibrium; disk 2 is lower, so the roll continues on it.
  Packing p = box(10);
  p.add_disk(5, 3, 0.5, support_base);
  p.add_disk(5 + std::cos(0.3), 3 + std::sin(0.3), 0.5, 0);
  const double psi = -1.745;  // direction from the contact position (phi = 0.1) to disk 2
  p.add_disk(5 + std::cos(0.1) + std::cos(psi), 3 + std::sin(0.1) + std::sin(psi), 0.5, support_base);
  ASSERT_GT(dist(p, 0, 2), 1.0);
  ASSERT_GT(dist(p, 1, 2), 1.0);
  Single_stepper s(p, opts());
  for (int k = 0; k < 1000 && p.s1[1] == 0; ++k) s.step(1);
  EXPECT_EQ(p.s1[1], 2);
  EXPECT_EQ(p.s2[1], support_none);
  EXPECT_NEAR(dist(p, 1, 0), 1.0, 1e-14);
  EXPECT_NEAR(dist(p, 1, 2), 1.0, 1e-14);
  EXPECT_GT(p.x[1], p.x[2]);  // it is right of its new support: it will roll right
}

// find_roll_event skips a candidate not touching the roller whose center is
// farther than R_k + arc_pad from the point half a step along the tangent
// (arc_pad = delta / 2 (1 + a^2) + 1e-9, a = delta / R). A disk met at the very
// end of the step, approached head-on, sits at almost exactly that distance
// (R_k + |q(a) - m|): it must still be met, and one met just beyond the step not.
TEST(Roll, ADiskMetAtTheEndOfTheStepIsNotSkipped) {
  const double phi = 1.0;  // the roller starts right of its support: it rolls clockwise
  for (const double rk : {0.5, 0.3, 0.7}) {
    for (const double f : {1 - 1e-6, 1 - 1e-9, 1 + 1e-6}) {
      Packing p = box(10);
      p.add_disk(5, 3, 0.5, support_base);
      p.add_disk(5 + std::cos(phi), 3 + std::sin(phi), 0.5, 0);
      const double a = delta;  // R = 1
      const double qx = 5 + std::cos(phi - f * a), qy = 3 + std::sin(phi - f * a);
      const double mx = 5 + std::cos(phi) + 0.5 * delta * std::sin(phi);  // half a step along the tangent
      const double my = 3 + std::sin(phi) - 0.5 * delta * std::cos(phi);
      const double ux = qx - mx, uy = qy - my, ul = std::hypot(ux, uy);
      const double Rk = 0.5 + rk;
      p.add_disk(qx + Rk * ux / ul, qy + Rk * uy / ul, rk, support_base);
      // At the threshold distance from m, up to the bound's slack (a^2 delta / 2).
      const double from_m = std::hypot(p.x[2] - mx, p.y[2] - my) - Rk;
      ASSERT_GT(from_m, 0.5 * delta);
      ASSERT_LT(from_m, 0.5 * delta * (1 + a * a) + 1e-9);
      Single_stepper s(p, opts());
      s.step(1);
      const double moved = std::hypot(p.x[1] - 5 - std::cos(phi), p.y[1] - 3 - std::sin(phi));
      if (f < 1) {
        EXPECT_NEAR(dist(p, 1, 2), Rk, 1e-12) << "rk " << rk << " f " << f;
        EXPECT_TRUE(p.s1[1] == 2 || p.s2[1] == 2) << "rk " << rk << " f " << f;
        EXPECT_LT(moved, 2 * std::sin(a / 2));
      } else {
        EXPECT_GT(dist(p, 1, 2), Rk) << "rk " << rk;
        EXPECT_NEAR(moved, 2 * std::sin(a / 2), 1e-14) << "rk " << rk;
        EXPECT_EQ(p.s2[1], support_none);
      }
      EXPECT_NEAR(dist(p, 1, 0), 1.0, 1e-14);
    }
  }
}

// find_roll_event decides most crossings by their tangents, without atan2
// (Turn, turn_verdict in core/deposition.cpp), leaving to atan2 only the
// comparisons within a relative margin. Disks met within a few ulps of the end
// of the step, where the tangent and the rounded atan2 disagree unless the
// margin is kept: the roller must meet the disk exactly when atan2's angle
// (computed here as the engine does) is below the step's, and stop exactly at
// that crossing (in equilibrium on its support and the disk met).
TEST(Roll, ADiskMetWithinUlpsOfTheStepEndIsDecidedByAtan2) {
  int met = 0, missed = 0, near_ties = 0, ties = 0;
  // A long step (angle 0.3, R = 1): single ulps of the positions move the
  // crossing by about an ulp of the step's angle.
  Deposition_options o = opts();
  o.delta = 0.3;
  const double a_step = o.delta / (0.5 + 0.5);
  for (int n = 0; n < 40; ++n) {
    const double phi = 0.6 + 0.01 * n;  // right of its support: it rolls clockwise
    const double rk = 0.3 + 0.01 * n;
    const double Rk = 0.5 + rk;
    const double x0 = 0.7, y0 = 0.6;  // (small coordinates: fine rounding)
    const double xi = x0 + std::cos(phi), yi = y0 + std::sin(phi);
    // The disk met head-on (see the test above) at the end of the step, then
    // moved by single ulps around that place.
    const double qx = x0 + std::cos(phi - a_step), qy = y0 + std::sin(phi - a_step);
    const double mx = xi + 0.5 * o.delta * std::sin(phi), my = yi - 0.5 * o.delta * std::cos(phi);
    const double ux = qx - mx, uy = qy - my, ul = std::hypot(ux, uy);
    double xk = qx + Rk * ux / ul, yk = qy + Rk * uy / ul;
    for (int u = 0; u < 30; ++u) xk = std::nextafter(xk, -1.0);
    for (int u = 0; u < 60; ++u, xk = std::nextafter(xk, 10.0)) {
      for (int w = 0; w < 3; ++w) {
        const double yk_w = w == 0 ? yk : w == 1 ? std::nextafter(yk, 10.0) : std::nextafter(yk, -1.0);
        // The engine's crossings and angles (find_roll_event: R = r_i + r_j, v from the support).
        const geo::Vec<double> cj{x0, y0}, v{xi - x0, yi - y0};
        geo::Vec<double> P, Q;
        ASSERT_TRUE(geo::circle_intersections<double>(cj, 0.5 + 0.5, {xk, yk_w}, Rk, P, Q));
        const double aP = geo::swept_angle<double>(v, {P.x - cj.x, P.y - cj.y}, -1);
        const double aQ = geo::swept_angle<double>(v, {Q.x - cj.x, Q.y - cj.y}, -1);
        const double angle = std::min(aP, aQ);
        if (!(std::fabs(angle / a_step - 1) < 1e-14)) continue;
        if (std::fabs(angle / a_step - 1) <= 4.5e-16) ++near_ties;  // within two ulps
        if (angle == a_step) ++ties;
        const bool hit = angle < a_step;  // (equal: the step wins)
        Packing p = box(10);
        p.add_disk(x0, y0, 0.5, support_base);
        p.add_disk(xi, yi, 0.5, 0);
        p.add_disk(xk, yk_w, rk, support_base);
        Single_stepper s(p, o);
        s.step(1);
        // Met: in equilibrium on 0 and 2 (both below, on either side), at the crossing.
        ASSERT_EQ(hit, p.s2[1] == 2) << "n " << n << " u " << u << " w " << w
                                     << ": angle / step - 1 = " << angle / a_step - 1;
        const geo::Vec<double> at = aP <= aQ ? P : Q;
        EXPECT_TRUE(!hit || (p.x[1] == at.x && p.y[1] == at.y)) << "n " << n;
        (hit ? met : missed) += 1;
      }
    }
  }
  EXPECT_GT(met, 20);
  EXPECT_GT(missed, 20);
  EXPECT_GT(near_ties, 20);
  EXPECT_GT(ties, 5);
}

TEST(Roll, DiskExactlyAboveItsSupportPicksASideAtRandom) {
  bool went_left = false, went_right = false;
  for (std::uint64_t seed = 1; seed <= 16; ++seed) {
    Packing p = box(10);
    p.add_disk(5, 0.5, 0.5, support_base);
    p.add_disk(5, 1.5, 0.5, 0);
    Single_stepper s(p, opts(seed));
    s.step(1);
    EXPECT_NEAR(std::fabs(p.x[1] - 5), std::sin(delta), 1e-15);
    EXPECT_NEAR(p.y[1], 0.5 + std::cos(delta), 1e-15);
    (p.x[1] < 5 ? went_left : went_right) = true;
  }
  EXPECT_TRUE(went_left);
  EXPECT_TRUE(went_right);
}

TEST(Supports, AMovedDiskReleasesItsDependentsAndOnlyThose) {
  // 0 and 1 on the base; 2 rests on 0 and 1; 3 and 4 on the base, 5 on 3 and 4.
  Packing p = box(12);
  p.add_disk(2, 0.6, 0.5);  // 0: lifted slightly, falling
  p.add_disk(3.2, 0.5, 0.5, support_base);
  p.add_disk(2.6, 0.6 + 0.8, 0.5, 0, 1);  // touches 0 (dx 0.6, dy 0.8)
  p.add_disk(7, 0.5, 0.5, support_base);
  p.add_disk(8.2, 0.5, 0.5, support_base);
  p.add_disk(7.6, 1.3, 0.5, 3, 4);
  ASSERT_NEAR(dist(p, 0, 2), 1.0, 1e-15);
  Single_stepper s(p, opts());
  s.step(0);
  EXPECT_DOUBLE_EQ(p.y[0], 0.6 - delta);
  EXPECT_EQ(p.s1[2], 1);  // lost 0, now rolls on 1
  EXPECT_EQ(p.s2[2], support_none);
  EXPECT_EQ(p.s1[5], 3);
  EXPECT_EQ(p.s2[5], 4);
}

TEST(Traps, AStepThatEndsWhereItBeganReleasesNobody) {
  Packing p = box(12);
  p.add_disk(2, 0.5, 0.5);  // touching the base but not yet recorded on it
  p.add_disk(3.2, 0.5, 0.5, support_base);
  p.add_disk(2.6, 1.3, 0.5, 0, 1);
  Single_stepper s(p, opts());
  s.step(0);
  EXPECT_EQ(p.y[0], 0.5);
  EXPECT_EQ(p.s1[0], support_base);
  EXPECT_EQ(p.s1[2], 0);  // still held by both
  EXPECT_EQ(p.s2[2], 1);
}

TEST(Traps, ADiskOnASupportWhoseCenterIsNotBelowFallsInTheSameMove) {
  Packing p = box(12);
  p.add_disk(5, 2, 0.5, support_base);
  p.add_disk(6, 2, 0.5, 0);  // side by side: the support is level with it
  Single_stepper s(p, opts());
  s.step(1);
  EXPECT_EQ(p.s1[1], support_none);
  EXPECT_EQ(p.x[1], 6.0);
  EXPECT_DOUBLE_EQ(p.y[1], 2 - delta);
}

TEST(Traps, ARollBlockedAtOnceContinuesOnTheBlockingDisk) {
  // The roller touches disk 2 in its direction of motion, and {0, 2} cannot hold
  // it (both left of its center): one step makes 2 the support, without moving.
  Packing p = box(12);
  p.add_disk(5, 3, 0.5, support_base);
  const double phi = 0.3;
  p.add_disk(5 + std::cos(phi), 3 + std::sin(phi), 0.5, 0);
  // Disk 2 touches disk 1 below and slightly left of its center, within 90
  // degrees of the direction of motion (phi - 90 degrees).
  const double a = -1.693;  // direction from 1 to 2
  p.add_disk(p.x[1] + std::cos(a) * 1.0, p.y[1] + std::sin(a) * 1.0, 0.5, support_base);
  ASSERT_LT(p.x[2], p.x[1]);
  ASSERT_GT(dist(p, 0, 2), 1.0);
  const double x0 = p.x[1], y0 = p.y[1];
  Single_stepper s(p, opts());
  s.step(1);
  EXPECT_EQ(p.s1[1], 2);
  EXPECT_EQ(p.x[1], x0);
  EXPECT_EQ(p.y[1], y0);
  s.step(1);  // and now it makes progress, rolling on 2
  EXPECT_LT(p.y[1], y0);
  EXPECT_NEAR(dist(p, 1, 2), 1.0, 1e-14);
}

// A roll blocked at once by several touching disks: a disk in its way that can
// hold it with the support (A) makes it stable, whatever the ids; one that
// cannot (B) only when A is absent, and then B carries the roll on. A disk it
// touches but moves away from (C) changes nothing. Every order of the ids is
// tried (the search goes over the candidates for blockers first, in the index's
// order): a search that kept the first blocker found, or skipped a holder met
// after a non-holding blocker of lower id, fails here.
TEST(Traps, ABlockedRollTakesTheLowestHoldingBlockerInAnyOrder) {
  const double phi = 0.3;                                      // support 0 -> roller 1
  const double a_hold = -0.5, a_slide = -1.693, a_away = 1.0;  // roller -> A, B, C
  const int order[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (const bool with_holder : {true, false})
    for (const auto& o : order) {
      Packing p = box(12);
      p.add_disk(5, 3, 0.5, support_base);
      p.add_disk(5 + std::cos(phi), 3 + std::sin(phi), 0.5, 0);
      const double x1 = p.x[1], y1 = p.y[1];
      int id[3] = {-1, -1, -1};  // A, B, C
      for (const int which : o) {
        if (which == 0 && !with_holder) continue;
        const double a = which == 0 ? a_hold : which == 1 ? a_slide : a_away;
        id[which] = static_cast<int>(p.size());
        p.add_disk(x1 + std::cos(a), y1 + std::sin(a), 0.5, support_base);
      }
      for (int k = 2; k < static_cast<int>(p.size()); ++k) {
        ASSERT_GT(dist(p, 0, k), 1.0);
        for (int m = k + 1; m < static_cast<int>(p.size()); ++m) ASSERT_GT(dist(p, k, m), 1.0);
      }
      Single_stepper s(p, opts());
      s.step(1);
      SCOPED_TRACE(testing::Message() << "holder " << with_holder << " order " << o[0] << o[1] << o[2]);
      EXPECT_EQ(p.x[1], x1);
      EXPECT_EQ(p.y[1], y1);
      if (with_holder) {
        EXPECT_EQ(p.s1[1], 0);
        EXPECT_EQ(p.s2[1], id[0]);
      } else {
        EXPECT_EQ(p.s1[1], id[1]);
        EXPECT_EQ(p.s2[1], support_none);
      }
    }
}

// find_roll_event searches the crossings along the arc only when no candidate
// blocks the roll at once (a blocked roll does not move, whatever the arc would
// meet). The roller touches a blocker that, with its support, holds it, and a
// third disk lies on its path within the step, listed before or after the
// blocker; without the blocker the roll meets that disk.
TEST(Traps, ARollBlockedAtOnceIgnoresWhatItsArcWouldMeet) {
  const double phi = 0.3;  // right of the support: rolls clockwise, direction phi - pi / 2
  for (const bool with_blocker : {true, false})
    for (const bool blocker_first : {true, false}) {
      Packing p = box(12);
      p.add_disk(5, 3, 0.5, support_base);
      p.add_disk(5 + std::cos(phi), 3 + std::sin(phi), 0.5, 0);
      // On the path: met head-on half way along the step.
      const double qx = 5 + std::cos(phi - 0.5 * delta), qy = 3 + std::sin(phi - 0.5 * delta);
      const double path_x = qx + std::sin(phi), path_y = qy - std::cos(phi);
      // The blocker: touching, 70 degrees from the direction of motion, away from the support.
      const double b = phi - M_PI / 2 + 70 * M_PI / 180;
      const double block_x = p.x[1] + std::cos(b), block_y = p.y[1] + std::sin(b);
      int path = 2, blocker = -1;
      if (with_blocker && blocker_first) {
        blocker = 2;
        path = 3;
        p.add_disk(block_x, block_y, 0.5, support_base);
      }
      p.add_disk(path_x, path_y, 0.5, support_base);
      if (with_blocker && !blocker_first) {
        blocker = 3;
        p.add_disk(block_x, block_y, 0.5, support_base);
      }
      if (with_blocker) {
        ASSERT_GT(dist(p, blocker, path), 1.0);
        ASSERT_GT(dist(p, blocker, 0), 1.0);
      }
      ASSERT_GT(dist(p, 1, path), 1.0);
      ASSERT_LT(dist(p, 1, path), 1.0 + delta);
      const double x0 = p.x[1], y0 = p.y[1];
      Single_stepper s(p, opts());
      s.step(1);
      if (with_blocker) {
        EXPECT_EQ(p.s1[1], 0) << blocker_first;
        EXPECT_EQ(p.s2[1], blocker) << blocker_first;  // {0, blocker} hold it
        EXPECT_EQ(p.x[1], x0);
        EXPECT_EQ(p.y[1], y0);
      } else {
        EXPECT_TRUE(p.s1[1] == path || p.s2[1] == path);
        EXPECT_NEAR(dist(p, 1, path), 1.0, 1e-12);
        EXPECT_LT(p.y[1], y0);
      }
    }
}

TEST(Traps, StackedAgainstAWallIsHeldByTheClosedCone) {
  // Both centers at x = W - r exactly: the upper disk is balanced on top of the
  // lower one, and the wall blocks the side it would roll to.
  const double W = 3;
  EXPECT_TRUE(
      geo::is_in_equilibrium({2.5, 1.5}, geo::Contact_normal::disk({2.5, 0.5}), geo::Contact_normal::axis(-1, 0)));
  EXPECT_FALSE(
      geo::is_in_equilibrium({2.4, 1.5}, geo::Contact_normal::disk({2.5, 0.5}), geo::Contact_normal::axis(-1, 0)));
  int held = 0;
  for (std::uint64_t seed = 1; seed <= 16; ++seed) {
    Packing p = box(W);
    p.add_disk(W - 0.5, 0.5, 0.5, support_base);
    p.add_disk(W - 0.5, 1.5, 0.5, 0);
    Single_stepper s(p, opts(seed));
    s.step(1);
    if (p.s2[1] == support_right) {
      ++held;
      EXPECT_EQ(p.x[1], W - 0.5);  // blocked at once: no displacement
      EXPECT_EQ(p.y[1], 1.5);
      EXPECT_TRUE(check_packing(p).valid());
    }
  }
  EXPECT_GT(held, 0);
}

TEST(Deposition, StoppedProgressIsReportedNotLooped) {
  // A direction tolerance of -2 makes every touching obstacle block every move:
  // a disk touching two others takes and drops them as supports forever. The
  // engine must detect this and name the disk.
  Packing p = box(12);
  p.add_disk(5, 3, 0.5, support_base);
  p.add_disk(5 + std::cos(0.6), 3 + std::sin(0.6), 0.5, 0);
  p.add_disk(p.x[1] - 0.2, p.y[1] + std::sqrt(1 - 0.04), 0.5, support_base);
  Deposition_options o = opts();
  o.tolerances.direction = -2;
  o.max_idle_sweeps = 50;
  try {
    deposit(p, o);
    FAIL() << "expected an error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("stopped making progress"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("disks 1"), std::string::npos) << e.what();
  }
}

TEST(Deposition, UnequalRadiiRollIntoContactWithBoth) {
  // A small disk between two big base disks comes to rest touching both.
  Packing p = box(10);
  p.add_disk(4, 0.7, 0.7, support_base);
  p.add_disk(5.6, 0.7, 0.7, support_base);
  p.add_disk(4.3, 3, 0.3);
  deposit(p, opts());
  EXPECT_TRUE(check_packing(p).valid());
  EXPECT_NEAR(dist(p, 2, 0), 1.0, 1e-14);
  EXPECT_NEAR(dist(p, 2, 1), 1.0, 1e-14);
  EXPECT_NEAR(p.x[2], 4.8, 1e-14);
}

}  // namespace
}  // namespace silo
