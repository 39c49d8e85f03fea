// Renumbering by position (core/engine/renumber.h, docs/model.md,
// "Renumbering"): a large bed's disks are renumbered for the engine's run and
// put back at the end, every tie broken by original id, so the run gives the
// same bits. engine::Checks::force_renumbering renumbers small beds too: their
// deposits (mono and polydisperse, periodic, a hopper, obstacles, rows of
// disks at equal heights), taps and discharges must match the plain runs
// bit for bit.
#include <gtest/gtest.h>

#include <vector>

#include "core/deposition.h"
#include "core/engine/checks.h"
#include "core/engine/renumber.h"
#include "core/filling.h"
#include "core/io/packing_io.h"
#include "core/random.h"
#include "support/checked_runs.h"
#include "support/deposits.h"

namespace silo {
namespace {

engine::Checks renumbered(bool sweep_sets = false) {
  engine::Checks c;
  c.force_renumbering = true;
  c.sweep_sets = sweep_sets;
  return c;
}

// Deposits the filling with the renumbering forced and without; the same bytes (and the same removed ids).
Packing expect_deposit_matches(const Packing& filling, bool sweep_sets = false) {
  Packing on = filling, off = filling;
  Deposition_result a, b;
  {
    const engine::Scoped_checks set(renumbered(sweep_sets));
    a = deposit(on, {});
  }
  b = deposit(off, {});
  EXPECT_EQ(io::format_packing(on), io::format_packing(off));
  EXPECT_EQ(a.removed, b.removed);
  EXPECT_EQ(a.stats.moves, b.stats.moves);
  return off;
}

TEST(Renumbering, OrdersByRowThenXAndRestoresTheOriginalNumbering) {
  Packing p;
  p.container.width = 10;
  // Rows of height 4 r_max = 2: disks 0 and 3 in row 1, 1 and 2 in row 0.
  p.add_disk(5, 2.5, 0.5, support_none, support_none);
  p.add_disk(3, 0.5, 0.5, support_base, support_none);
  p.add_disk(1, 1.5, 0.5, 1, support_none);
  p.add_disk(2, 3.5, 0.5, 2, 0);
  const Packing before = p;
  const engine::Renumbering rn(p);
  const std::vector<int> ord(rn.ord(), rn.ord() + 4), slot(rn.slot(), rn.slot() + 4);
  EXPECT_EQ(ord, (std::vector<int>{2, 1, 3, 0}));
  EXPECT_EQ(slot, (std::vector<int>{3, 1, 0, 2}));
  EXPECT_EQ(p.x, (std::vector<double>{1, 3, 2, 5}));
  // Supports read as run ids: disk 2 (now 0) on disk 1 (now 1), disk 3 (now 2) on 2 and 0 (now 0 and 3).
  EXPECT_EQ(p.s1, (std::vector<Support>{1, support_base, 0, support_none}));
  EXPECT_EQ(p.s2, (std::vector<Support>{support_none, support_none, 3, support_none}));
  std::vector<int> removed{0, 2};
  rn.restore(p, removed);
  EXPECT_EQ(io::format_packing(p), io::format_packing(before));
  EXPECT_EQ(removed, (std::vector<int>{2, 3}));
}

TEST(Renumbering, MonodisperseDepositTapsAndDischargesMatch) {
  Filling_spec spec;
  spec.n = 400;
  spec.width = 12;
  spec.seed = 3;
  const Packing p = expect_deposit_matches(make_filling(spec), true);
  test::expect_checked_taps_match(p, renumbered(), 1.1, 5, 2);
  test::expect_checked_taps_match(p, renumbered(true), 2.0, 7, 2);
  test::expect_checked_discharge_matches(p, renumbered(), 2.5);
  test::expect_checked_discharge_matches(p, renumbered(true), 5.0);
}

TEST(Renumbering, PolydispersePeriodicDepositAndTapsMatch) {
  const Packing p = expect_deposit_matches(test::polydisperse_periodic_filling(), true);
  test::expect_checked_taps_match(p, renumbered(), 1.5, 6, 2);
}

TEST(Renumbering, HopperDepositTapsAndDischargeMatch) {
  const Packing p = expect_deposit_matches(test::hopper_filling());
  test::expect_checked_taps_match(p, renumbered(), 2.0, 8, 2);
  test::expect_checked_discharge_matches(p, renumbered(), 2.5);
}

TEST(Renumbering, DepositAmongObstaclesAndItsTapsMatch) {
  Container c;
  c.width = 10;
  c.obstacles.push_back({3, 2, 0.8});
  c.obstacles.push_back({7, 3, 0.6});
  Rng rng(5, 0);
  Filling_options fo;
  const Packing p = expect_deposit_matches(random_filling(c, std::vector<double>(150, 0.5), fo, rng));
  test::expect_checked_taps_match(p, renumbered(), 1.5, 9, 2);
}

// Rows of disks at equal heights, numbered right to left, fall together: the
// sweep keys and the events tie, and the renumbering numbers each row left to
// right, so every tie must go by the original id.
TEST(Renumbering, RowsAtEqualHeightsNumberedAgainstTheRenumberingMatch) {
  Packing p;
  p.container.width = 12;
  for (int row = 0; row < 8; ++row)
    for (int k = 10; k >= 0; --k) p.add_disk(0.55 + k * 1.05 + (row % 2) * 0.4, 1.6 + row * 1.3, 0.5);
  p.add_disk(6, 0.5, 0.5);  // one on the base under the middle of the rows
  expect_deposit_matches(p, true);
}

}  // namespace
}  // namespace silo
