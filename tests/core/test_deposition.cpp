// Whole depositions: the reference deposit passes check, unequal radii, the
// same seed gives the same bytes, both index backends and the lazy and eager
// sweeps give identical packings, and a golden hash catches regressions.
#include <gtest/gtest.h>

#include "core/check.h"
#include "core/deposition.h"
#include "core/io/packing_io.h"
#include "core/size_distributions.h"
#include "support/test_util.h"

namespace silo {
namespace {

Packing deposited(Filling_spec spec, Deposition_options o) {
  Packing p = make_filling(spec);
  deposit(p, o);
  return p;
}

TEST(ReferenceDeposit, PassesCheckWellInsideTheTolerance) {
  Filling_spec spec;  // N = 1500, W = 24.78, delta = 0.0062
  Deposition_options o;
  Packing p = make_filling(spec);
  const auto res = deposit(p, o);
  const Check_report rep = check_packing(p);
  EXPECT_TRUE(rep.valid());
  EXPECT_EQ(p.size(), 1500u);
  EXPECT_TRUE(rep.unstable.empty());
  // Constructions in double put disks in contact to within rounding.
  EXPECT_LT(rep.max_overlap, 1e-12);
  EXPECT_LT(rep.max_support_gap, 1e-12);
  EXPECT_GT(res.stats.total_moves(), 5'000'000);
  const double phi = global_packing_fraction(p);
  EXPECT_GT(phi, 0.70);
  EXPECT_LT(phi, 0.80);
}

TEST(Deposit, TwoRadiiDepositAndCheckCleanly) {
  Filling_spec spec;
  spec.n = 600;
  spec.width = 20;
  spec.radius = 0.5;
  spec.radius2 = 0.7;
  spec.fraction2 = 0.5;
  Packing p = deposited(spec, {});
  const auto rep = check_packing(p);
  EXPECT_TRUE(rep.valid()) << rep.max_overlap << " " << rep.max_support_gap << " " << rep.unstable.size();
  int big = 0;
  for (double r : p.r) big += r == 0.7;
  EXPECT_EQ(big, 300);
}

TEST(Deposit, SameSeedGivesIdenticalBytes) {
  Filling_spec spec;
  spec.n = 300;
  spec.width = 12;
  spec.seed = 42;
  const auto a = io::format_packing(deposited(spec, {}));
  const auto b = io::format_packing(deposited(spec, {}));
  EXPECT_EQ(a, b);
  spec.seed = 43;
  EXPECT_NE(a, io::format_packing(deposited(spec, {})));
}

TEST(Deposit, GoldenHashOfASmallDeposit) {
  // Changes to the dynamics show up here; update the value only on purpose.
  Filling_spec spec;
  spec.n = 200;
  spec.width = 10;
  spec.seed = 7;
  const auto text = io::format_packing(deposited(spec, {}));
  EXPECT_EQ(test::fnv1a(text), 1049238405149048775ull) << "golden hash changed: " << test::fnv1a(text);
}

class Equivalence : public ::testing::TestWithParam<std::uint64_t> {};

TEST_P(Equivalence, GridAndDelaunayAndEagerGiveIdenticalDeposits) {
  Filling_spec spec;
  spec.n = 400;
  spec.width = 15;
  spec.seed = GetParam();
  Deposition_options grid, delaunay, eager;
  delaunay.index = geo::Index_kind::delaunay;
  eager.lazy_free_fall = false;
  const auto a = io::format_packing(deposited(spec, grid));
  EXPECT_EQ(a, io::format_packing(deposited(spec, delaunay)));
  EXPECT_EQ(a, io::format_packing(deposited(spec, eager)));
}

INSTANTIATE_TEST_SUITE_P(Seeds, Equivalence, ::testing::Values(1, 2, 3, 4));

TEST(Deposit, NearlyTouchingFallingDisksStayEagerAndMatch) {
  // Two falling disks 1e-3 apart (closer than two steps) cannot fall in lock-step:
  // the lazy run must treat them individually and agree with the eager run.
  Packing p;
  p.container.width = 6;
  p.add_disk(3, 5, 0.5);
  p.add_disk(3.3, 5 + std::sqrt(1 - 0.09) + 1e-3, 0.5);
  p.add_disk(1, 9, 0.5);
  Packing q = p;
  Deposition_options lazy, eager;
  eager.lazy_free_fall = false;
  deposit(p, lazy);
  deposit(q, eager);
  EXPECT_EQ(io::format_packing(p), io::format_packing(q));
  EXPECT_TRUE(check_packing(p).valid());
}

TEST(Deposit, DiskCountIsConservedWithoutAperture) {
  Filling_spec spec;
  spec.n = 250;
  spec.width = 8;
  Packing p = make_filling(spec);
  const auto res = deposit(p, {});
  EXPECT_EQ(p.size(), 250u);
  EXPECT_TRUE(res.removed.empty());
}

}  // namespace
}  // namespace silo
