// The sweep's movers (docs/model.md, "The sweep's movers"): stability changes
// only by a disk's own move, by release (unstable) and by leave (its own move),
// so the disks unstable at the start of a sweep are still unstable and present
// at their turn, and the visit loop moves them without testing. With
// engine::Checks::sweep_sets every sweep's set is checked against a scan of all disks
// and every mover at its turn (a difference throws), on taps at a low and a
// high amplitude, discharges and a polydisperse periodic bed; the check itself
// must not change a bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <tuple>
#include <utility>
#include <vector>

#include "core/deposition.h"
#include "core/discharge.h"
#include "core/engine/checks.h"
#include "core/engine/types.h"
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

// The sweep order's sorts (core/engine/types.h) give std::sort's sequence: keys
// with equal heights go by original id (ord), not by id.
std::vector<engine::Sweep_key> keys_of(const std::vector<std::pair<double, int>>& yo) {
  std::vector<engine::Sweep_key> v;
  for (const auto& [y, o] : yo) v.push_back({y, static_cast<int>(v.size()), o});
  return v;
}
std::vector<int> ids_in_order(std::vector<engine::Sweep_key> v) {
  std::sort(v.begin(), v.end(), [](const auto& a, const auto& b) { return engine::key_less(a, b); });
  std::vector<int> ids;
  for (const auto& k : v) ids.push_back(k.id);
  return ids;
}
std::vector<int> ids(const std::vector<engine::Sweep_key>& v) {
  std::vector<int> out;
  for (const auto& k : v) out.push_back(k.id);
  return out;
}

TEST(SweepOrder, NearlySortedKeysSortAsStdSort) {
  // By hand: heights 1 2 2 0 with original ids 0 5 3 9: 0 (y 0), then 1 (y 1), then y 2 by ord: 3, then 5.
  std::vector<engine::Sweep_key> v = keys_of({{1, 0}, {2, 5}, {2, 3}, {0, 9}});
  engine::sort_nearly_sorted(v.data(), v.data() + v.size());
  EXPECT_EQ(ids(v), (std::vector<int>{3, 0, 2, 1}));
  // Nearly in order (each key within 3 places of its own), and reversed (the std::sort fallback).
  std::mt19937 rng(7);
  std::vector<std::pair<double, int>> yo;
  for (int k = 0; k < 300; ++k) yo.push_back({0.1 * k + 0.35 * std::uniform_real_distribution<>(0, 1)(rng), (7 * k) % 300});
  for (int k = 0; k < 300; k += 50) yo[static_cast<std::size_t>(k + 1)].first = yo[static_cast<std::size_t>(k)].first;  // equal heights
  for (const bool reversed : {false, true}) {
    if (reversed) std::reverse(yo.begin(), yo.end());
    std::vector<engine::Sweep_key> w = keys_of(yo);
    const std::vector<int> expected = ids_in_order(w);
    engine::sort_nearly_sorted(w.data(), w.data() + w.size());
    EXPECT_EQ(ids(w), expected) << (reversed ? "reversed" : "nearly sorted");
  }
  std::vector<engine::Sweep_key> one = keys_of({{4, 1}});
  engine::sort_nearly_sorted(one.data(), one.data() + 1);
  engine::sort_nearly_sorted(one.data(), one.data());
  EXPECT_EQ(ids(one), (std::vector<int>{0}));
}

TEST(SweepOrder, MergeOfSortedPartsIsTheSortedWhole) {
  std::mt19937 rng(11);
  std::vector<engine::Sweep_key> buf;
  // mid: the old part's size; the new part all below, all above, interleaved, empty, alone.
  for (const auto& [n_old, n_new, shift] : std::vector<std::tuple<int, int, double>>{
           {40, 10, -100}, {40, 10, 100}, {40, 25, 0}, {40, 0, 0}, {0, 12, 0}, {1, 1, 0}, {3, 30, 0}}) {
    std::vector<std::pair<double, int>> yo;
    for (int k = 0; k < n_old + n_new; ++k)
      yo.push_back({std::uniform_int_distribution<>(0, 20)(rng) + (k >= n_old ? shift : 0.0), k});
    std::vector<engine::Sweep_key> v = keys_of(yo);
    const std::vector<int> expected = ids_in_order(v);
    const auto less = [](const auto& a, const auto& b) { return engine::key_less(a, b); };
    std::sort(v.begin(), v.begin() + n_old, less);
    std::sort(v.begin() + n_old, v.end(), less);
    engine::merge_sorted_parts(v.data(), static_cast<std::size_t>(n_old), v.size(), buf);
    EXPECT_EQ(ids(v), expected) << n_old << " old, " << n_new << " new, shift " << shift;
  }
}

}  // namespace
}  // namespace silo
