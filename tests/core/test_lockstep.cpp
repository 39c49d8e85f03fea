// The lock-step free fall (docs/model.md): lazy and eager runs give the same
// bytes for deposits, taps at every reference amplitude and discharges, also
// when falling disks are packed closer than two steps (lock-step clusters),
// and a lone disk far above everything costs a handful of examinations, not
// height / delta sweeps of work.
#include <gtest/gtest.h>

#include <cmath>

#include "core/check.h"
#include "core/deposition.h"
#include "core/discharge.h"
#include "core/filling.h"
#include "core/io/packing_io.h"
#include "core/size_distributions.h"
#include "core/tapping.h"
#include "support/deposits.h"

namespace silo {
namespace {

Deposition_options eager_options() {
  Deposition_options o;
  o.lazy_free_fall = false;
  return o;
}

using test::deposit_of;

class Tap_equivalence : public ::testing::TestWithParam<double> {};

// After the Monte Carlo shake most disks sit within two steps of another disk
// that falls too: they fall as lock-step clusters in the lazy run.
TEST_P(Tap_equivalence, LazyAndEagerTapsGiveIdenticalBytes) {
  const double A = GetParam();
  Packing lazy = deposit_of(300, 10, 3), eager = lazy;
  Tap_options lo, eo;
  lo.amplitude = eo.amplitude = A;
  eo.deposition = eager_options();
  Rng lr(11, 0), er(11, 0);
  std::int64_t lazy_eager_moves = 0, eager_moves = 0;
  for (int k = 0; k < 3; ++k) {
    lazy_eager_moves += tap(lazy, lo, lr).deposition.moves;
    eager_moves += tap(eager, eo, er).deposition.moves;
    ASSERT_EQ(io::format_packing(lazy), io::format_packing(eager)) << "tap " << k << " at A = " << A;
  }
  // The group did the free falls: fewer moves made one by one.
  EXPECT_LT(lazy_eager_moves, eager_moves);
  EXPECT_TRUE(check_packing(lazy).valid());
}

INSTANTIATE_TEST_SUITE_P(Amplitudes, Tap_equivalence, ::testing::Values(1.05, 1.1, 1.5, 2.0));

TEST(Lockstep, TapsOfAPolydispersePeriodicBedMatch) {
  Filling_spec spec;
  spec.n = 250;
  spec.width = 9;
  spec.periodic = true;
  spec.distribution = Size_distribution::bidisperse;
  spec.radius2 = 0.7;
  spec.fraction2 = 0.3;
  spec.seed = 5;
  Packing lazy = make_filling(spec);
  deposit(lazy, {});
  Packing eager = lazy;
  Tap_options lo, eo;
  lo.amplitude = eo.amplitude = 1.3;
  eo.deposition = eager_options();
  Rng lr(2, 0), er(2, 0);
  for (int k = 0; k < 2; ++k) {
    tap(lazy, lo, lr);
    tap(eager, eo, er);
  }
  EXPECT_EQ(io::format_packing(lazy), io::format_packing(eager));
}

// A block of disks in a triangular arrangement with gaps of 1e-3 (a sixth of a
// step) falls onto a bed: every member is within two steps of others, so only
// lock-step clusters keep them lazy; waking must follow the landing disk by disk.
TEST(Lockstep, CloselyPackedFallingBlockMatchesEager) {
  Packing bed = deposit_of(120, 8, 4);
  double top = 0;
  for (std::size_t i = 0; i < bed.size(); ++i) top = std::max(top, bed.y[i]);
  const double spacing = 1.0 + 1e-3;
  for (int row = 0; row < 6; ++row)
    for (int c = 0; c < 7; ++c)
      bed.add_disk(0.6 + c * spacing + (row % 2) * 0.5 * spacing, top + 3 + row * spacing * std::sqrt(0.75), 0.5);
  Packing eager = bed;
  const auto lazy_res = deposit(bed, {});
  const auto eager_res = deposit(eager, eager_options());
  EXPECT_EQ(io::format_packing(bed), io::format_packing(eager));
  EXPECT_LT(lazy_res.stats.moves, eager_res.stats.moves / 2);
  EXPECT_TRUE(check_packing(bed).valid());
}

TEST(Lockstep, DischargesMatchEagerAfterTaps) {
  Packing p = deposit_of(300, 10, 6);
  Tap_options o;
  o.amplitude = 1.5;
  Rng rng(3, 0);
  tap(p, o, rng);
  for (const double aperture : {2.0, 2.75}) {
    Packing lazy = p, eager = p;
    const auto lr = discharge(lazy, aperture, {});
    const auto er = discharge(eager, aperture, eager_options());
    EXPECT_EQ(lr.removed, er.removed) << aperture;
    EXPECT_EQ(io::format_packing(lazy), io::format_packing(eager)) << aperture;
  }
}

// docs/protocol.md section 8 (very tall packings): a lone disk at y = 1e13 over a small bed.
// Its fall takes 1.6e15 sweeps; the lazy run examines it a few dozen times
// (each examination halves its distance) instead of moving it.
TEST(Lockstep, LoneDiskFarAboveCostsFewExaminations) {
  Packing p = deposit_of(60, 6, 7);
  p.add_disk(3.0, 1e13, 0.5);
  const auto res = deposit(p, {});
  EXPECT_LT(res.stats.moves, 20'000);  // the eager moves are the landing, not the fall
  EXPECT_GT(res.stats.sweeps, 1e14);
  const Check_report rep = check_packing(p);
  EXPECT_TRUE(rep.unstable.empty());
  EXPECT_LT(rep.max_overlap, 1e-9);
  EXPECT_LT(p.y.back(), 30.0);
}

}  // namespace
}  // namespace silo

namespace silo {
namespace {

// Issue 14: memory follows the number of disks, not the container's area.
TEST(Lockstep, HundredDisksInAContainerAThousandKilometresWide) {
  Packing p;
  p.container.width = 1e9;
  for (int i = 0; i < 100; ++i) p.add_disk(1e7 * (i + 0.5), 3.0 + (i % 3), 0.5);
  p.add_disk(1e7 * 0.5 + 0.3, 5.5, 0.5);  // lands on disk 0 and rolls off it
  deposit(p, {});
  EXPECT_TRUE(check_packing(p).valid());
  for (std::size_t i = 0; i < p.size(); ++i) EXPECT_EQ(p.s1[i], support_base) << i;
}

}  // namespace
}  // namespace silo

namespace silo {
namespace {

// A disk rolls off the top of its support on the base, from angle t off its top,
// toward a disk falling onto its path from angle phi to the vertical above it and a
// gap of at least first_gap: lazy and eager must give the same bytes (324 cases).
void expect_falling_member_wakes_for_a_rolling_disk(double first_gap) {
  int cases = 0;
  for (const double t : {0.03, 0.1, 0.2})
    for (int a = 0; a < 9; ++a)
      for (int b = 0; b < 12; ++b) {
        Packing p;
        p.container.width = 12;
        p.add_disk(5.0, 0.5, 0.5);  // on the base
        p.s1[0] = support_base;
        // Rolling down the right side of disk 0 (given as its support).
        const double xk = 5.0 + std::sin(t), yk = 0.5 + std::cos(t);
        p.add_disk(xk, yk, 0.5);
        p.s1[1] = 0;
        // Falling, at angle phi from the vertical above disk 1 and gap g to it.
        const double phi = 0.35 + 0.1 * a, g = first_gap + 0.04 * b;
        p.add_disk(xk + (1 + g) * std::sin(phi), yk + (1 + g) * std::cos(phi), 0.5);
        Packing eager = p;
        deposit(p, {});
        deposit(eager, eager_options());
        ASSERT_EQ(io::format_packing(p), io::format_packing(eager)) << "t = " << t << ", a = " << a << ", b = " << b;
        ++cases;
      }
  EXPECT_EQ(cases, 324);
}

// An examination bounds how fast a member's gap to a disk that is not in
// lock-step closes: the disk moves at most a step per sweep, and the member's
// distance to the disk's start, convex along the fall, shrinks by at most a step
// times the cosine to the vertical per sweep (docs/model.md, "Lock-step free
// fall", point 4). A disk rolls off the top of its support, moving sideways
// toward a member that falls onto its path from above and to the side (both
// terms of the rate count there): lazy and eager must give the same bytes, from
// many directions and gaps. (Fails if either term of the rate is dropped.)
TEST(Lockstep, MemberFallingOntoARollingDiskWakesInTime) { expect_falling_member_wakes_for_a_rolling_disk(0.02); }

// The same with the member beyond wake_reach (0.5) of the rolling disk at the
// start: an examination counts every disk beyond its query as closing by at most
// sqrt(2) steps per sweep (no disk moves up: docs/model.md, "Lock-step free
// fall", points 4 and 5), and the roll toward a member falling onto its path must
// still wake it in time. (Fails with that cap taken as 0.8 steps per sweep.)
TEST(Lockstep, MemberBeyondTheQueryWakesInTime) { expect_falling_member_wakes_for_a_rolling_disk(0.51); }

}  // namespace
}  // namespace silo

namespace silo {
namespace {

// Dormant members are not examined while their bottom is more than zone_reach
// above the landing front; a sweep can close 2 steps, so zone_reach grows with
// delta (it was a fixed 0.5, and the lazy run differed from the eager one from
// delta of about 0.5 on, up to the largest delta accepted, 1).
TEST(Lockstep, LargeStepsGiveTheEagerBytes) {
  for (const double delta : {0.6, 0.9, 1.0})
    for (const std::uint64_t seed : {1u, 3u}) {
      Filling_spec spec;
      spec.n = 300;
      spec.width = 12;
      spec.seed = seed;
      spec.delta = delta;
      Packing lazy = make_filling(spec), eager = lazy;
      Deposition_options lo, eo = eager_options();
      lo.delta = eo.delta = delta;
      deposit(lazy, lo);
      deposit(eager, eo);
      EXPECT_EQ(io::format_packing(lazy), io::format_packing(eager)) << "delta " << delta << ", seed " << seed;
    }
}

}  // namespace
}  // namespace silo
