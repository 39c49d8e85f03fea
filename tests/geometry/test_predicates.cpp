// Filtered predicates agree with exact rational arithmetic on near-degenerate
// input; constructions agree across number types (double, long double, 50-digit).
#include <gtest/gtest.h>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <boost/multiprecision/cpp_bin_float.hpp>
#include <cmath>

#include "core/random.h"
#include "geometry/equilibrium.h"
#include "geometry/motion.h"
#include "geometry/predicates.h"

namespace silo::geo {
namespace {

using Exact = CGAL::Exact_predicates_exact_constructions_kernel;
using Big = boost::multiprecision::cpp_bin_float_50;

int exact_orientation(Point p, Point q, Point r) {
  return static_cast<int>(CGAL::orientation(Exact::Point_2(p.x, p.y), Exact::Point_2(q.x, q.y), Exact::Point_2(r.x, r.y)));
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
  EXPECT_TRUE(is_in_equilibrium({xc, 1.7}, Contact_normal::disk({xc - 0.6, 0.9}), Contact_normal::disk({xc + 0.6, 0.9})));
  // Both supports one ulp to the right of the center: both on one side.
  const double right = std::nextafter(xc, 1.0);
  EXPECT_FALSE(is_in_equilibrium({xc, 1.7}, Contact_normal::disk({right, 0.7}), Contact_normal::disk({xc + 0.6, 0.9})));
  EXPECT_TRUE(is_in_equilibrium({xc, 1.7}, Contact_normal::disk({xc, 0.7}), Contact_normal::disk({xc + 0.6, 0.9})));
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

TEST(Constructions, RotationPreservesTheRadius) {
  const Vec<double> v{0.6, 0.8};
  const auto w = rotate<double>(v, 0.0062, -1);
  EXPECT_NEAR(std::hypot(w.x, w.y), 1.0, 1e-15);
  EXPECT_NEAR(swept_angle<double>(v, w, -1), 0.0062, 1e-15);
  EXPECT_GT(w.x, v.x);  // clockwise from the upper right moves right
}

}  // namespace
}  // namespace silo::geo
