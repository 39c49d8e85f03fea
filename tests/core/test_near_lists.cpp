// Near lists (docs/model.md, "Near lists"): the candidates of a move are read
// from the mover's near list, which serves while its moves since the build plus
// the sweeps since the build bound how far any disk can have come. With
// verify_near_lists every candidate set is checked against a query of the
// index (a difference throws), on taps, a discharge (disks resting between
// moves keep their lists longest) and a polydisperse periodic bed (wraps make
// every list stale); the check itself must not change a bit.
#include <gtest/gtest.h>

#include "core/deposition.h"
#include "core/discharge.h"
#include "core/io/packing_io.h"
#include "core/scenes.h"
#include "core/tapping.h"
#include "support/deposits.h"

namespace silo {
namespace {

Deposition_options verified() {
  Deposition_options o;
  o.verify_near_lists = true;
  return o;
}

void expect_verified_taps_match(Packing checked, std::uint64_t seed, int taps) {
  Packing plain = checked;
  Tap_options on, off;
  on.amplitude = off.amplitude = 2.0;
  on.deposition = verified();
  Rng rng_on(seed, 0), rng_off(seed, 0);
  for (int k = 0; k < taps; ++k) {
    ASSERT_NO_THROW(tap(checked, on, rng_on)) << "tap " << k;
    tap(plain, off, rng_off);
    ASSERT_EQ(io::format_packing(checked), io::format_packing(plain)) << "tap " << k;
  }
}

TEST(NearLists, TapsAndADischargeGiveTheIndexQuerysCandidates) {
  Packing p = test::deposit_of(400, 12, 3);
  expect_verified_taps_match(p, 5, 2);
  Packing plain = p;
  Discharge_result a, b;
  ASSERT_NO_THROW(a = discharge(p, 2.5, verified()));
  b = discharge(plain, 2.5, {});
  EXPECT_GT(a.removed.size(), 0u);
  EXPECT_EQ(a.removed, b.removed);
  EXPECT_EQ(io::format_packing(p), io::format_packing(plain));
}

TEST(NearLists, PolydispersePeriodicTapsGiveTheIndexQuerysCandidates) {
  Packing p = test::polydisperse_periodic_filling();
  ASSERT_NO_THROW(deposit(p, verified()));
  expect_verified_taps_match(p, 6, 2);
}

}  // namespace
}  // namespace silo
