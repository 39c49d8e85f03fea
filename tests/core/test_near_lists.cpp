// Near lists (docs/model.md, "Near lists"): the candidates of a move are read
// from the mover's near list, which serves while its moves since the build plus
// the sweeps since the build bound how far any disk can have come. With
// engine::Checks::near_lists every candidate set is checked against a query of the
// index (a difference throws), on taps, a discharge (disks resting between
// moves keep their lists longest) and a polydisperse periodic bed (wraps make
// every list stale); the check itself must not change a bit.
#include <gtest/gtest.h>

#include "core/deposition.h"
#include "core/discharge.h"
#include "core/engine/checks.h"
#include "core/io/packing_io.h"
#include "core/size_distributions.h"
#include "core/tapping.h"
#include "support/checked_runs.h"
#include "support/deposits.h"

namespace silo {
namespace {

engine::Checks verified() {
  engine::Checks c;
  c.near_lists = true;
  return c;
}

TEST(NearLists, TapsAndADischargeGiveTheIndexQuerysCandidates) {
  Packing p = test::deposit_of(400, 12, 3);
  test::expect_checked_taps_match(p, verified(), 2.0, 5, 2);
  test::expect_checked_discharge_matches(p, verified(), 2.5);
}

TEST(NearLists, PolydispersePeriodicTapsGiveTheIndexQuerysCandidates) {
  Packing p = test::polydisperse_periodic_filling();
  {
    const engine::Scoped_checks set(verified());
    ASSERT_NO_THROW(deposit(p, {}));
  }
  test::expect_checked_taps_match(p, verified(), 2.0, 6, 2);
}

}  // namespace
}  // namespace silo
