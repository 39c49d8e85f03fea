// The sweep's movers (docs/model.md, "The sweep's movers"): stability changes
// only by a disk's own move, by release (unstable) and by leave (its own move),
// so the disks unstable at the start of a sweep are still unstable and present
// at their turn, and the visit loop moves them without testing. With
// engine::Checks::sweep_sets every sweep's set is checked against a scan of all disks
// and every mover at its turn (a difference throws), on taps at a low and a
// high amplitude, discharges and a polydisperse periodic bed; the check itself
// must not change a bit.
#include <gtest/gtest.h>

#include "core/deposition.h"
#include "core/discharge.h"
#include "core/engine/checks.h"
#include "core/io/packing_io.h"
#include "core/tapping.h"
#include "support/checked_runs.h"
#include "support/deposits.h"

namespace silo {
namespace {

engine::Checks verified() {
  engine::Checks c;
  c.sweep_sets = true;
  return c;
}

TEST(SweepSets, TapsAndDischargesMoveExactlyTheUnstableDisks) {
  Packing p = test::deposit_of(400, 12, 3);
  test::expect_checked_taps_match(p, verified(), 1.1, 5, 2);
  test::expect_checked_taps_match(p, verified(), 2.0, 7, 2);
  test::expect_checked_discharge_matches(p, verified(), 2.5);
  test::expect_checked_discharge_matches(p, verified(), 5.0);
}

TEST(SweepSets, PolydispersePeriodicDepositAndTapsMoveExactlyTheUnstableDisks) {
  Packing p = test::polydisperse_periodic_filling();
  Packing plain = p;
  {
    const engine::Scoped_checks set(verified());
    ASSERT_NO_THROW(deposit(p, {}));
  }
  deposit(plain, {});
  ASSERT_EQ(io::format_packing(p), io::format_packing(plain));
  test::expect_checked_taps_match(p, verified(), 1.5, 6, 2);
}

}  // namespace
}  // namespace silo
