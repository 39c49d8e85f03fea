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
#include "core/filling.h"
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

// The pools of near lists and certificates collected from a few entries on
// (a large bed's collection, engine::Checks::pool_collect_min, on a small one):
// lists that can never serve again leave with their blocks, void and expired
// certificates leave, and nothing else changes: the deposit of 600 disks (the
// lock-step group wakes them from the top of a tall filling while the bottom
// rests), taps and a discharge give the same bits and the same work, with every
// candidate set checked against the index.
TEST(NearLists, CollectedPoolsChangeNothing) {
  engine::Checks small = verified();
  small.pool_collect_min = 16;
  Filling_spec spec;
  spec.n = 600;
  spec.width = 15;
  spec.seed = 8;
  Packing collected = make_filling(spec), kept = collected;
  Deposition_result a, b;
  {
    const engine::Scoped_checks set(small);
    ASSERT_NO_THROW(a = deposit(collected, {}));
  }
  b = deposit(kept, {});
  ASSERT_EQ(io::format_packing(collected), io::format_packing(kept));
  EXPECT_EQ(a.stats.moves, b.stats.moves);
  EXPECT_EQ(a.stats.rolls, b.stats.rolls);
  EXPECT_EQ(a.stats.certified_rolls, b.stats.certified_rolls);
  EXPECT_EQ(a.stats.lazy_moves, b.stats.lazy_moves);
  EXPECT_GT(a.stats.certified_rolls, 0);
  test::expect_checked_taps_match(collected, small, 2.0, 5, 2);
  test::expect_checked_discharge_matches(collected, small, 2.5);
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
