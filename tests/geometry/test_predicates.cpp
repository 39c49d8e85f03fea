// Filtered predicates agree with exact rational arithmetic on near-degenerate
// input; constructions agree across number types (double, long double, 50-digit).
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_rational.h>
#include <gtest/gtest.h>

#include <boost/multiprecision/cpp_bin_float.hpp>
#include <cmath>
#include <limits>

#include "core/random.h"
#include "geometry/equilibrium.h"
#include "geometry/motion.h"
#include "geometry/predicates.h"

namespace silo::geo {
namespace {

using Exact = CGAL::Exact_predicates_exact_constructions_kernel;
using Big = boost::multiprecision::cpp_bin_float_50;

int exact_orientation(Point p, Point q, Point r) {
  return static_cast<int>(
      CGAL::orientation(Exact::Point_2(p.x, p.y), Exact::Point_2(q.x, q.y), Exact::Point_2(r.x, r.y)));
}

TEST(Predicates, OrientationIsExactOnNearlyCollinearPoints) {
  // The classic grid of points nudged by ulps around a line (Kettner et al.).
  const Point q{12, 12}, r{24, 24};
  int disagreements_with_naive = 0;
  for (int i = 0; i < 64; ++i)
    for (int j = 0; j < 64; ++j) {
      const Point p{0.5 + i * 0x1p-53, 0.5 + j * 0x1p-53};
      const int got = orientation(p, q, r);
      EXPECT_EQ(got, exact_orientation(p, q, r));
      const double naive = (q.x - p.x) * (r.y - p.y) - (q.y - p.y) * (r.x - p.x);
      disagreements_with_naive += (naive > 0) - (naive < 0) != got;
    }
  EXPECT_GT(disagreements_with_naive, 0);  // the plain double evaluation does get some wrong
}

// The cross and dot products of two differences (the equilibrium test with an
// inclined wall's normal vector): the filtered signs are the exact ones, on a grid
// of ulp-nudged nearly parallel (and nearly orthogonal) pairs where the plain
// double evaluation is sometimes wrong, and on a hand-computed case: (1 + 2^-52)^2
// - (1 + 2^-51) = 2^-104 rounds to 0 in double.
TEST(Predicates, CrossAndDotOfDifferencesAreExact) {
  using detail::cross_of_differences, detail::dot_of_differences;
  const Point o{0, 0}, a{1 + 0x1p-52, 1}, b{1 + 0x1p-51, 1 + 0x1p-52};
  EXPECT_EQ(a.x * b.y - a.y * b.x, 0.0);
  EXPECT_EQ(cross_of_differences(a, o, b, o), 1);
  EXPECT_EQ(cross_of_differences(b, o, a, o), -1);
  EXPECT_EQ(cross_of_differences({3, 3}, {1, 1}, {7, 7}, {4, 4}), 0);  // parallel: exactly 0
  EXPECT_EQ(dot_of_differences({1, 0}, o, {0, 5}, o), 0);
  EXPECT_EQ(dot_of_differences(a, o, {b.y, -b.x}, o), 1);  // = cross(a, b) = 2^-104
  EXPECT_EQ(dot_of_differences({-b.y, b.x}, o, a, o), -1);
  // p - tail nearly parallel to q (and to (q.y, -q.x) nearly orthogonal), within ulps.
  int wrong = 0;
  const Point tail{0.1, 0.3};
  for (int i = 0; i < 48; ++i)
    for (int j = 0; j < 48; ++j) {
      const Point p{12.1 + i * 0x1p-49, 24.5 + j * 0x1p-48}, q{1 + j * 0x1p-52, (24.5 - 0.3) / (12.1 - 0.1) + i * 0x1p-52};
      using Q = CGAL::Exact_rational;
      const Q cross = (Q(p.x) - Q(tail.x)) * Q(q.y) - (Q(p.y) - Q(tail.y)) * Q(q.x);
      const int exact = static_cast<int>(CGAL::sign(cross));
      EXPECT_EQ(cross_of_differences(p, tail, q, o), exact);
      EXPECT_EQ(dot_of_differences(p, tail, {q.y, -q.x}, o), exact);
      wrong += detail::sign((p.x - tail.x) * q.y - (p.y - tail.y) * q.x) != exact;
    }
  EXPECT_GT(wrong, 0);  // the plain double evaluation does get some wrong
}

TEST(Predicates, CompareSquaredDistanceIsExact) {
  Rng rng(3);
  for (int k = 0; k < 2000; ++k) {
    const Point p{rng.uniform(0, 30), rng.uniform(0, 60)};
    const double a = rng.uniform(0, 6.3);
    const Point q{p.x + std::cos(a), p.y + std::sin(a)};
    const int got = compare_squared_distance(p, q, 1.0);
    const int exact = static_cast<int>(
        CGAL::compare_squared_distance(Exact::Point_2(p.x, p.y), Exact::Point_2(q.x, q.y), Exact::FT(1)));
    EXPECT_EQ(got, exact);
  }
}

// within_squared_distance is compare_squared_distance <= 0: on circles of
// radius 1 (many exactly at distance 1, decided by the exact fallback), one
// ulp inside and outside, with and without the exact fallback, and for a NaN (sign 0: within).
TEST(Predicates, WithinSquaredDistanceIsCompareAtMostZero) {
  Rng rng(5);
  int inside = 0, outside = 0;
  for (int k = 0; k < 3000; ++k) {
    const Point p{rng.uniform(0, 30), rng.uniform(0, 60)};
    const double a = rng.uniform(0, 6.3);
    Point q{p.x + std::cos(a), p.y + std::sin(a)};
    if (k % 3 == 1) q.x = std::nextafter(q.x, q.x + 1);
    if (k % 3 == 2) q.y = std::nextafter(q.y, q.y - 1);
    for (const double d2 : {1.0, std::nextafter(1.0, 2.0), std::nextafter(1.0, 0.0)}) {
      const bool want = compare_squared_distance(p, q, d2) <= 0;
      EXPECT_EQ(within_squared_distance(p, q, d2), want) << p.x << " " << p.y << " " << q.x << " " << q.y;
      EXPECT_EQ(within_squared_distance<false>(p, q, d2), compare_squared_distance<false>(p, q, d2) <= 0);
      (want ? inside : outside) += 1;
    }
  }
  EXPECT_GT(inside, 2000);
  EXPECT_GT(outside, 2000);
  // Exactly at the distance: within (the axis-aligned unit offset is exact).
  EXPECT_TRUE(within_squared_distance({1.5, 2.0}, {2.5, 2.0}, 1.0));
  EXPECT_FALSE(within_squared_distance({1.5, 2.0}, {std::nextafter(2.5, 3.0), 2.0}, 1.0));
  const double nan = std::numeric_limits<double>::quiet_NaN();  // (without the fallback, which takes no NaN)
  EXPECT_EQ(within_squared_distance<false>({nan, 0.0}, {0.0, 0.0}, 1.0),
            compare_squared_distance<false>({nan, 0.0}, {0.0, 0.0}, 1.0) <= 0);
}

TEST(Equilibrium, ClosedConeCases) {
  const Point c{0, 0};
  // Two supports below, one on each side: held.
  EXPECT_TRUE(is_in_equilibrium(c, Contact_normal::disk({-0.5, -0.8}), Contact_normal::disk({0.5, -0.8})));
  // Both on the same side: not held.
  EXPECT_FALSE(is_in_equilibrium(c, Contact_normal::disk({-0.5, -0.8}), Contact_normal::disk({-0.9, -0.1})));
  // Exactly on top of one support, the other anywhere: held (closed cone).
  EXPECT_TRUE(is_in_equilibrium(c, Contact_normal::disk({0, -1}), Contact_normal::disk({-0.9, 0.4})));
  // Support at the side and a wall on the other side, contact below the center.
  EXPECT_TRUE(is_in_equilibrium(c, Contact_normal::disk({-0.6, -0.8}), Contact_normal::axis(-1, 0)));
  EXPECT_FALSE(is_in_equilibrium(c, Contact_normal::disk({0.6, -0.8}), Contact_normal::axis(-1, 0)));
  // Three collinear centers, horizontally: the cone is a horizontal line.
  EXPECT_FALSE(is_in_equilibrium(c, Contact_normal::disk({-1, 0}), Contact_normal::disk({1, 0})));
  // Supports above: never.
  EXPECT_FALSE(is_in_equilibrium(c, Contact_normal::disk({-0.5, 0.8}), Contact_normal::disk({0.5, 0.8})));
}

TEST(Equilibrium, ExactlySymmetricSupportsAreDecidedExactly) {
  // Supports mirror images about x = xc, at coordinates that are not exact in
  // binary: the vertical through the center is exactly on the cone's axis.
  const double xc = 0.1 + 0.2;
  EXPECT_TRUE(
      is_in_equilibrium({xc, 1.7}, Contact_normal::disk({xc - 0.6, 0.9}), Contact_normal::disk({xc + 0.6, 0.9})));
  // Both supports one ulp to the right of the center: both on one side.
  const double right = std::nextafter(xc, 1.0);
  EXPECT_FALSE(is_in_equilibrium({xc, 1.7}, Contact_normal::disk({right, 0.7}), Contact_normal::disk({xc + 0.6, 0.9})));
  EXPECT_TRUE(is_in_equilibrium({xc, 1.7}, Contact_normal::disk({xc, 0.7}), Contact_normal::disk({xc + 0.6, 0.9})));
}

// is_held_by_disks (the inline two-disk case) decides as is_in_equilibrium, on
// grids of centers a few ulps around the degenerate cases: a support exactly
// below the center, collinear or parallel normals, supports level with it.
TEST(Equilibrium, TwoDiskCaseAgreesWithTheGeneralTest) {
  const Point c{0.1 + 0.2, 1.7};
  const double ax[] = {c.x - 0.6, c.x, c.x + 0.6, c.x - 1.0, c.x + 1.0};
  const double ay[] = {c.y - 0.8, c.y, c.y + 0.8, c.y - 1.0};
  int held = 0, cases = 0;
  for (const double xa : ax)
    for (const double ya : ay)
      for (const double xb : ax)
        for (const double yb : ay)
          for (int i = -2; i <= 2; ++i)
            for (int k = -2; k <= 2; ++k) {
              const Point a{xa, std::nextafter(ya, ya + i)}, b{xb + k * 0x1p-52, yb};
              const bool want = is_in_equilibrium(c, Contact_normal::disk(a), Contact_normal::disk(b));
              EXPECT_EQ(is_held_by_disks(c, a, b), want) << a.x << " " << a.y << " " << b.x << " " << b.y;
              held += want;
              ++cases;
            }
  EXPECT_GT(held, cases / 10);
  EXPECT_LT(held, cases / 2);
}

template <class Real>
class Constructions : public ::testing::Test {};
using Number_types = ::testing::Types<double, long double>;
TYPED_TEST_SUITE(Constructions, Number_types);

TYPED_TEST(Constructions, FallContactAgreesWithHighPrecision) {
  using Real = TypeParam;
  Rng rng(11);
  for (int k = 0; k < 1000; ++k) {
    const double R = rng.uniform(0.6, 1.4);
    const double xj = rng.uniform(0, 20), yj = rng.uniform(0, 50);
    // Include nearly side-by-side contacts, where the naive formula cancels.
    const double dx = k % 2 ? rng.uniform(-R, R) : R * (1 - std::ldexp(1.0, -static_cast<int>(rng.below(40))));
    const double xi = xj + dx;
    const Real got = fall_contact_y<Real>(xi, xj, yj, R);
    const Big exact = fall_contact_y<Big>(Big(xi), Big(xj), Big(yj), Big(R));
    const double err = static_cast<double>(abs(Big(got) - exact));
    EXPECT_LE(err, 4 * std::numeric_limits<Real>::epsilon() * std::max(1.0, static_cast<double>(abs(exact))));
  }
}

TYPED_TEST(Constructions, CircleIntersectionsLieOnBothCircles) {
  using Real = TypeParam;
  Rng rng(5);
  for (int k = 0; k < 1000; ++k) {
    const Vec<Real> c0{Real(rng.uniform(0, 20)), Real(rng.uniform(0, 40))};
    const Real R0 = Real(rng.uniform(0.8, 1.2)), R1 = Real(rng.uniform(0.8, 1.2));
    const double a = rng.uniform(0, 6.28), d = rng.uniform(0.05, 2.3);
    const Vec<Real> c1{c0.x + Real(d * std::cos(a)), c0.y + Real(d * std::sin(a))};
    Vec<Real> p, q;
    if (!circle_intersections<Real>(c0, R0, c1, R1, p, q)) continue;
    for (const auto& s : {p, q}) {
      const Real e0 = std::hypot(s.x - c0.x, s.y - c0.y) - R0;
      const Real e1 = std::hypot(s.x - c1.x, s.y - c1.y) - R1;
      EXPECT_LE(std::fabs(static_cast<double>(e0)), 1e-13);
      EXPECT_LE(std::fabs(static_cast<double>(e1)), 1e-13);
    }
  }
}

// crossings_apart (find_roll_event's pre-test for touching candidates): where it
// holds, circle_intersections gives one crossing within a quarter of the step's
// chord of the start and the other farther than 7 / 4 of it, for starts
// touching within 1e-10 and distances h0 from the start to the line of centers
// around the threshold; it refuses h0 below 1.01 chord (at h0 = chord / 2 the
// far crossing is one chord away) and starts off either circle by more than e.
TEST(Constructions, CrossingsApartBoundsWhereTheCrossingsLie) {
  Rng rng(11);
  const double e = 1e-9;
  int accepted = 0;
  for (const double delta : {0.0062, 0.05, 0.3})
    for (int k = 0; k < 3000; ++k) {
      const double R = rng.uniform(0.6, 1.4), Rk = rng.uniform(0.6, 1.4);
      const double chord = 2 * R * std::sin(delta / (2 * R));
      ASSERT_TRUE(crossings_apart_usable(R, 1.4, chord, e, 1e-9));
      const Vec<double> c{rng.uniform(0, 30), rng.uniform(0, 30)};
      const double th = rng.uniform(0, 6.28);
      const Vec<double> s{c.x + R * std::cos(th), c.y + R * std::sin(th)};
      // c_k at distance Rk + gap from s, at the angle pi - x at s from c (x = 0:
      // on the line through c and s, beyond s); x around the threshold h0 = chord.
      const double x = k % 3 == 0 ? rng.uniform(0, 6 * chord) : rng.uniform(0, 2.1);
      const double gap = k % 7 == 0 ? rng.uniform(-1e-6, 1e-6) : rng.uniform(-1e-14, 1e-10);
      const double ang = th + (k % 2 ? x : -x);  // direction from s to c_k
      const Vec<double> ck{s.x + (Rk + gap) * std::cos(ang), s.y + (Rk + gap) * std::sin(ang)};
      const Vec<double> v{s.x - c.x, s.y - c.y}, w{ck.x - s.x, ck.y - s.y};
      const bool apart = crossings_apart(v, w, R, Rk, e, chord);
      const double d = std::hypot(ck.x - c.x, ck.y - c.y);
      const double h_true = std::fabs(v.x * w.y - v.y * w.x) / d;
      if (h_true < chord || std::fabs(gap) > 2 * e) {
        EXPECT_FALSE(apart) << h_true / chord << " gap " << gap;
      }
      if (!apart) continue;
      ++accepted;
      Vec<double> p, q;
      ASSERT_TRUE(circle_intersections<double>(c, R, ck, Rk, p, q));
      const double dp = std::hypot(p.x - s.x, p.y - s.y), dq = std::hypot(q.x - s.x, q.y - s.y);
      EXPECT_LE(std::min(dp, dq), chord / 4) << h_true / chord;
      EXPECT_GT(std::max(dp, dq), 1.75 * chord) << h_true / chord;
    }
  EXPECT_GT(accepted, 3000);
}

TEST(Constructions, RotationPreservesTheRadius) {
  const Vec<double> v{0.6, 0.8};
  const auto w = rotate<double>(v, 0.0062, -1);
  EXPECT_NEAR(std::hypot(w.x, w.y), 1.0, 1e-15);
  EXPECT_NEAR(swept_angle<double>(v, w, -1), 0.0062, 1e-15);
  EXPECT_GT(w.x, v.x);  // clockwise from the upper right moves right
}

}  // namespace
}  // namespace silo::geo
