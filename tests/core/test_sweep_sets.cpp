// The sweep's movers (docs/model.md, "The sweep's movers"): stability changes
// only by a disk's own move, by release (unstable) and by leave (its own move),
// so the disks unstable at the start of a sweep are still unstable and present
// at their turn, and the visit loop moves them without testing. With
// verify_sweep_sets every sweep's set is checked against a scan of all disks
// and every mover at its turn (a difference throws), on taps at a low and a
// high amplitude, discharges and a polydisperse periodic bed; the check itself
// must not change a bit.
#include <gtest/gtest.h>

#include "core/deposition.h"
#include "core/discharge.h"
#include "core/io/packing_io.h"
#include "core/tapping.h"
#include "support/deposits.h"

namespace silo {
namespace {

Deposition_options verified() {
  Deposition_options o;
  o.verify_sweep_sets = true;
  return o;
}

void expect_verified_taps_match(Packing checked, double amplitude, std::uint64_t seed, int taps) {
  Packing plain = checked;
  Tap_options on, off;
  on.amplitude = off.amplitude = amplitude;
  on.deposition = verified();
  Rng rng_on(seed, 0), rng_off(seed, 0);
  for (int k = 0; k < taps; ++k) {
    ASSERT_NO_THROW(tap(checked, on, rng_on)) << "tap " << k;
    tap(plain, off, rng_off);
    ASSERT_EQ(io::format_packing(checked), io::format_packing(plain)) << "tap " << k;
  }
}

void expect_verified_discharge_matches(Packing checked, double aperture) {
  Packing plain = checked;
  Discharge_result a, b;
  ASSERT_NO_THROW(a = discharge(checked, aperture, verified()));
  b = discharge(plain, aperture, {});
  EXPECT_GT(a.removed.size(), 0u);
  EXPECT_EQ(a.removed, b.removed);
  EXPECT_EQ(io::format_packing(checked), io::format_packing(plain));
}

TEST(SweepSets, TapsAndDischargesMoveExactlyTheUnstableDisks) {
  Packing p = test::deposit_of(400, 12, 3);
  expect_verified_taps_match(p, 1.1, 5, 2);
  expect_verified_taps_match(p, 2.0, 7, 2);
  expect_verified_discharge_matches(p, 2.5);
  expect_verified_discharge_matches(p, 5.0);
}

TEST(SweepSets, PolydispersePeriodicDepositAndTapsMoveExactlyTheUnstableDisks) {
  Packing p = test::polydisperse_periodic_filling();
  Packing plain = p;
  ASSERT_NO_THROW(deposit(p, verified()));
  deposit(plain, {});
  ASSERT_EQ(io::format_packing(p), io::format_packing(plain));
  expect_verified_taps_match(p, 1.5, 6, 2);
}

}  // namespace
}  // namespace silo
