// Clearance certificates (docs/model.md): rolls of a disk provably clear of
// every disk but its support skip the event search. Scheduling only: with and
// without them the engine gives the same bytes and the same statistics, on taps
// (monodisperse, and polydisperse periodic where rolls cross the seam), on
// discharges, and when a member of the lock-step group is woken right next to
// a certified roller (the certificate must be voided: the woken disk was not
// in the index when it was made).
#include <gtest/gtest.h>

#include <cmath>

#include "core/check.h"
#include "core/deposition.h"
#include "core/discharge.h"
#include "core/engine/checks.h"
#include "core/io/packing_io.h"
#include "core/size_distributions.h"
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

}  // namespace
}  // namespace silo
