// Clearance certificates (docs/model.md): rolls of a disk provably clear of
// every disk but its support skip the event search. Scheduling only: with and
// without them the engine gives the same bytes and the same statistics, on taps
// (monodisperse, and polydisperse periodic where rolls cross the seam), on
// discharges, and when a member of the lock-step group is woken right next to
// a certified roller (the certificate must be voided: the woken disk was not
// in the index when it was made). With hopper walls: the certificate's bound
// from the walls' lines at its boundary cases, and rolls that meet a wall.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/check.h"
#include "core/deposition.h"
#include "core/discharge.h"
#include "core/engine/certificates.h"
#include "core/engine/checks.h"
#include "core/engine/policies.h"
#include "core/engine/walls.h"
#include "core/filling.h"
#include "core/io/packing_io.h"
#include "core/size_distributions.h"
#include "core/random.h"
#include "core/tapping.h"
#include "support/deposits.h"

namespace silo {
namespace {

// f() run with the certificates off (core/engine/checks.h).
template <class F>
auto without_certificates(F&& f) {
  engine::Checks off;
  off.certificates = false;
  const engine::Scoped_checks set(off);
  return f();
}

void expect_same_work(const Deposition_stats& a, const Deposition_stats& b) {
  EXPECT_EQ(a.sweeps, b.sweeps);
  EXPECT_EQ(a.moves, b.moves);
  EXPECT_EQ(a.falls, b.falls);
  EXPECT_EQ(a.rolls, b.rolls);
  EXPECT_EQ(a.lazy_moves, b.lazy_moves);
}

// Taps at A = 2.0 (the amplitude with most certified rolls); then a discharge.
void expect_taps_and_discharge_match(Packing with, std::uint64_t seed, bool discharge_too) {
  Packing without = with;
  Tap_options on, off;
  on.amplitude = off.amplitude = 2.0;
  Rng rng_on(seed, 0), rng_off(seed, 0);
  std::int64_t certified = 0;
  for (int k = 0; k < 3; ++k) {
    const Tap_stats a = tap(with, on, rng_on), b = without_certificates([&] { return tap(without, off, rng_off); });
    ASSERT_EQ(io::format_packing(with), io::format_packing(without)) << "tap " << k;
    expect_same_work(a.deposition, b.deposition);
    EXPECT_EQ(b.deposition.certified_rolls, 0);
    EXPECT_LE(a.deposition.certified_rolls, a.deposition.rolls);
    certified += a.deposition.certified_rolls;
  }
  EXPECT_GT(certified, 0);  // the fast path was taken
  if (!discharge_too) return;
  const Discharge_result a = discharge(with, 2.5, {}),
                         b = without_certificates([&] { return discharge(without, 2.5, {}); });
  EXPECT_EQ(a.removed, b.removed);
  EXPECT_EQ(io::format_packing(with), io::format_packing(without));
  expect_same_work(a.stats, b.stats);
  EXPECT_GT(a.stats.certified_rolls, 0);
}

TEST(Certificates, TapsAndADischargeMatchWithoutThem) {
  expect_taps_and_discharge_match(test::deposit_of(400, 12, 3), 5, true);
}

TEST(Certificates, PolydispersePeriodicTapsMatchWithoutThem) {
  Packing p = test::polydisperse_periodic_filling();
  deposit(p, {});
  expect_taps_and_discharge_match(p, 6, false);
}

// A disk rolls down the right side of a disk resting on the base, certified
// (nothing but its support nearby); a disk falls from above onto its path. The
// falling disk is a member of the lock-step group, outside the index when the
// roller's certificates are made, and is woken only when it comes within two
// steps of the roller: waking it must void the roller's certificate, or the
// roller would step into it. Several drop points, so some land on the roller
// during its roll.
TEST(Certificates, WokenMemberLandingNextToACertifiedRoller) {
  int met = 0;
  for (int k = 0; k < 12; ++k) {
    Packing p;
    p.container.width = 12;
    p.add_disk(5.0, 0.5, 0.5, support_base);
    p.add_disk(5.2, 0.5 + std::sqrt(1.0 - 0.04), 0.5, 0);
    p.add_disk(5.9 + 0.04 * k, 2.6 + 0.05 * k, 0.5);
    Packing without = p;
    const Deposition_result a = deposit(p, {}), b = without_certificates([&] { return deposit(without, {}); });
    ASSERT_EQ(io::format_packing(p), io::format_packing(without)) << "drop " << k;
    expect_same_work(a.stats, b.stats);
    EXPECT_GT(a.stats.certified_rolls, 0) << "drop " << k;
    EXPECT_TRUE(check_packing(p).valid()) << "drop " << k;
    // The dropped disk came to rest on the roller (or on a disk the roller rests on).
    if (p.s1[2] == 1 || p.s2[2] == 1) ++met;
  }
  EXPECT_GT(met, 0);
}

// Certificates that watch the disks near the roller (docs/model.md): a disk
// within four steps of the roller is checked at every certified step by the
// search's own tests instead of being counted in the clearance. A disk resting
// on the base in the roller's path (the roll must stop against it: it fails if
// the watched disks are not checked), a disk dropped from above behind the
// roller, and one starting a little more than a step behind it (too near for
// the lock-step group: it falls eagerly onto the roller as the roller rolls
// away, and rests on it at its next certified steps; it fails if the certified
// step does not release a watched disk that rests on the roller).
TEST(Certificates, WatchedDisksNextToACertifiedRoller) {
  std::int64_t watched = 0;
  int stopped = 0, landed = 0;
  for (int k = 0; k < 36; ++k) {
    Packing p;
    p.container.width = 12;
    p.add_disk(5.0, 0.5, 0.5, support_base);
    const double xi = 5.2, yi = 0.5 + std::sqrt(1.0 - 0.04);
    p.add_disk(xi, yi, 0.5, 0);
    if (k < 12) {
      p.add_disk(6.6 + 0.04 * k, 0.5, 0.5, support_base);  // in the path
    } else if (k < 24) {
      p.add_disk(4.9 + 0.05 * (k - 12), 2.2 + 0.03 * (k - 12), 0.5);  // dropped behind, above
    } else {
      const double phi = 0.05 * (k - 24), d = 1.0 + 0.008 + 0.0005 * (k - 24);  // behind, near
      p.add_disk(xi - d * std::sin(phi), yi + d * std::cos(phi), 0.5);
    }
    Packing without = p;
    const Deposition_result a = deposit(p, {}), b = without_certificates([&] { return deposit(without, {}); });
    ASSERT_EQ(io::format_packing(p), io::format_packing(without)) << "case " << k;
    expect_same_work(a.stats, b.stats);
    EXPECT_TRUE(check_packing(p).valid()) << "case " << k;
    EXPECT_LE(a.stats.watched_rolls, a.stats.certified_rolls);
    watched += a.stats.watched_rolls;
    if (k < 12 && (p.s1[1] == 2 || p.s2[1] == 2)) ++stopped;
    if (k >= 12 && (p.s1[2] == 1 || p.s2[2] == 1)) ++landed;
  }
  EXPECT_GT(watched, 0);  // the watched path was taken
  EXPECT_GT(stopped, 0);
  EXPECT_GT(landed, 0);
}

// The certificate's bound from the hopper walls (docs/model.md, "Clearance
// certificates"): made in sweep s0 with the least gap `walls` from the roller
// to the walls' lines, it covers the sweeps s > s0 with walls - (s - s0) step >
// step + tol + margin. Dyadic bounds, so every value is exact: at walls = (k + 1)
// step + tol + margin exactly it covers k - 1 sweeps (after k moves the gap may
// be exactly step + tol + margin), a hair farther k sweeps, a hair nearer k - 1;
// at k = 1 exactly it is not made at all. No walls (infinite) leaves the disks'
// bound as it was; the lower of the two bounds wins.
TEST(Certificates, TheWallBoundAtItsBoundaryCases) {
  Packing p;
  p.container.width = 12;
  p.add_disk(5.0, 0.5, 0.5, support_base);
  p.add_disk(5.2, 0.5 + std::sqrt(1.0 - 0.04), 0.5, 0);
  const char removed[2] = {0, 0};
  const engine::Clearance_bounds b{0x1p-6, 0x1p-10, 0x1p-9};  // step, tol, margin
  const double hair = 0x1p-30, far = 100, inf = std::numeric_limits<double>::infinity();
  const std::int64_t s0 = 10;
  // The sweep up to which the certificate of disk 1 (on 0) holds; stale_sweep: none made.
  const auto until = [&](double outside, double walls) {
    engine::Certificates c;
    c.start(2, 4096);
    c.make(1, 0, 0.0, {}, outside, walls, p, removed, b, s0);
    EXPECT_EQ(c.stored(), c[1].until == engine::stale_sweep ? 0u : 1u);
    return c[1].until;
  };
  const double edge = b.tol + b.margin;
  for (int k = 1; k <= 4; ++k) {
    const double w = (k + 1) * b.step_bound + edge;  // exact
    EXPECT_EQ(until(far, w), k == 1 ? engine::stale_sweep : s0 + k - 1) << k;
    EXPECT_EQ(until(far, w + hair), s0 + k) << k;
    EXPECT_EQ(until(far, w - hair), k == 1 ? engine::stale_sweep : s0 + k - 1) << k;
  }
  // The disks' bound: clear - (2 (s - s0) + 1) step > step + tol + margin; clear = 7 step + edge covers 2.
  const double clear = 7 * b.step_bound + edge;
  EXPECT_EQ(until(clear, inf), s0 + 2);
  EXPECT_EQ(until(clear, 4 * b.step_bound + edge), s0 + 2);  // the walls allow 3, the disks 2
  EXPECT_EQ(until(clear, 3 * b.step_bound + edge + hair), s0 + 2);  // both 2
  EXPECT_EQ(until(clear, 3 * b.step_bound + edge), s0 + 1);  // the walls 1
  EXPECT_EQ(until(clear, clear), s0 + 2);  // walls >= clear: the disks' bound
}

// The certificates are stored only for the disks that have one: a pool whose
// expired entries (until before the current sweep) are collected before it
// grows (once it holds 4096). 20000 disks certified 200 per sweep for two
// sweeps each (clear = 7 steps + edge: until s0 + 2, as above): at most 600
// hold one at a time, so far fewer than the 20000 made stay stored, and the
// live ones are intact; a void one covers no sweep.
TEST(Certificates, OnlyTheLiveOnesAreStored) {
  constexpr int n = 20000, per_sweep = 200;
  Packing p;
  p.container.width = 12;
  for (int i = 0; i < n; ++i) p.add_disk(6.0, 0.5, 0.5, support_base);
  const std::vector<char> removed(n, 0);
  const engine::Clearance_bounds b{0x1p-6, 0x1p-10, 0x1p-9};
  const double clear = 7 * b.step_bound + b.tol + b.margin, inf = std::numeric_limits<double>::infinity();
  engine::Certificates c;
  c.start(n, 4096);
  std::size_t most = 0;
  for (std::int64_t s = 0; s < n / per_sweep; ++s) {
    for (int k = 0; k < per_sweep; ++k)
      c.make(static_cast<int>(per_sweep * s + k), 0, 0.0, {}, clear, inf, p, removed.data(), b, s);
    most = std::max(most, c.stored());
    for (std::int64_t t = std::max<std::int64_t>(0, s - 2); t <= s; ++t)
      for (int k = 0; k < per_sweep; ++k) {
        const engine::Certificate& f = c[static_cast<int>(per_sweep * t + k)];
        EXPECT_EQ(f.until, t + 2) << s;
        EXPECT_EQ(f.built, t) << s;
      }
  }
  EXPECT_LE(most, 4096u);
  EXPECT_GE(c.stored(), 600u);
  const std::size_t stored = c.stored();
  c.void_one(n - 1);
  c.void_one(n - 1);
  EXPECT_EQ(c[n - 1].until, engine::stale_sweep);  // void: it covers no sweep
  EXPECT_EQ(c[0].until, engine::stale_sweep);      // expired and collected (the sink's)
  EXPECT_EQ(c.stored(), stored);                   // (the void one collected later)
  c.void_one(0);                                   // (the sink stays stale)
  EXPECT_EQ(c[1].until, engine::stale_sweep);
}

// The least gap from a disk to the walls' lines (hand-computed: the left wall of
// a 45-degree hopper with the flat bottom (3, 7) in width 10 is x + y = 3, the
// right one y - x = -7, their distances (x + y - 3) / sqrt 2 and (y - x + 7) / sqrt 2).
TEST(Certificates, TheGapToTheWallsLines) {
  Packing h;
  h.container.width = 10;
  h.container.wall_angle = 45;
  h.container.hopper_outlet = 4;
  const engine::Slope_rule<engine::Filtered_policy> walls(h, Deposition_options{});
  EXPECT_NEAR(walls.wall_gap(5, 2, 0.5), 4 / std::sqrt(2.0) - 0.5, 1e-14);
  EXPECT_NEAR(walls.wall_gap(6, 1, 0.5), 2 / std::sqrt(2.0) - 0.5, 1e-14);
  EXPECT_NEAR(walls.wall_gap(1, 2.5, 0.5), 0.5 / std::sqrt(2.0) - 0.5, 1e-14);
  const Packing box;
  const engine::Slope_rule<engine::Filtered_policy> none(box, Deposition_options{});
  EXPECT_EQ(none.wall_gap(5, 2, 0.5), std::numeric_limits<double>::infinity());
}

// A disk rolls down the right side of a disk resting on the flat bottom (6, 8)
// of a 45-degree hopper in width 14, certified while far from the right wall,
// until it meets the wall's contact line y = x - 8 + sqrt(2) / 2 and rests on
// the disk and the wall. Hand-computed: on the circle of radius 1 about (7, 0.5),
// with u = x - 7, u^2 + (u - c)^2 = 1 for c = 1.5 - sqrt(2) / 2, so u = (c +
// sqrt(2 - c^2)) / 2. Several starts, so the certificates end at different
// distances from the wall; it fails if the certificate ignores the wall (the
// roller steps across the contact line) or if it does not count the roller's own
// steps toward the wall.
TEST(Certificates, ARollerMeetingAHopperWall) {
  const double c = 1.5 - std::sqrt(0.5), u = (c + std::sqrt(2 - c * c)) / 2;
  for (int k = 0; k < 8; ++k) {
    Packing p;
    p.container.width = 14;
    p.container.wall_angle = 45;
    p.container.hopper_outlet = 2;
    p.add_disk(7.0, 0.5, 0.5, support_base);
    const double a = 0.15 + 0.013 * k;  // the start's angle from the vertical
    p.add_disk(7 + std::sin(a), 0.5 + std::cos(a), 0.5, 0);
    Packing without = p;
    const Deposition_result on = deposit(p, {}), off = without_certificates([&] { return deposit(without, {}); });
    ASSERT_EQ(io::format_packing(p), io::format_packing(without)) << "start " << k;
    expect_same_work(on.stats, off.stats);
    EXPECT_GT(on.stats.certified_rolls, 0) << "start " << k;
    EXPECT_NEAR(p.x[1], 7 + u, 1e-9) << "start " << k;
    EXPECT_NEAR(p.y[1], 0.5 + u - c, 1e-9) << "start " << k;
    EXPECT_EQ(p.s1[1], 0);
    EXPECT_EQ(p.s2[1], support_hopper_right);
    EXPECT_TRUE(check_packing(p).valid()) << "start " << k;
  }
}

// Taps and a discharge of a 60-degree hopper bed: the same bytes and work with and without certificates.
TEST(Certificates, HopperTapsAndADischargeMatchWithoutThem) {
  Packing p = test::hopper_filling();
  Packing without = p;
  const Deposition_result a = deposit(p, {}), b = without_certificates([&] { return deposit(without, {}); });
  ASSERT_EQ(io::format_packing(p), io::format_packing(without));
  expect_same_work(a.stats, b.stats);
  EXPECT_GT(a.stats.certified_rolls, 0);
  expect_taps_and_discharge_match(p, 8, true);
}

}  // namespace
}  // namespace silo
