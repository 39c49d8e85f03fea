// Runs of the engine with a check of core/engine/checks.h set, against the
// same runs without it: the checked run must throw nothing and give bit for
// bit the same packings (a check must not change a bit).
#pragma once
#include <gtest/gtest.h>

#include <cstdint>

#include "core/deposition.h"
#include "core/engine/checks.h"
#include "core/discharge.h"
#include "core/io/packing_io.h"
#include "core/tapping.h"

namespace silo::test {

inline void expect_checked_taps_match(Packing checked, const engine::Checks& checks, double amplitude,
                                      std::uint64_t seed, int taps) {
  Packing plain = checked;
  Tap_options on, off;
  on.amplitude = off.amplitude = amplitude;
  Rng rng_on(seed, 0), rng_off(seed, 0);
  for (int k = 0; k < taps; ++k) {
    {
      const engine::Scoped_checks set(checks);
      ASSERT_NO_THROW(tap(checked, on, rng_on)) << "tap " << k;
    }
    tap(plain, off, rng_off);
    ASSERT_EQ(io::format_packing(checked), io::format_packing(plain)) << "tap " << k;
  }
}

inline void expect_checked_discharge_matches(Packing checked, const engine::Checks& checks, double aperture) {
  Packing plain = checked;
  Discharge_result a, b;
  {
    const engine::Scoped_checks set(checks);
    ASSERT_NO_THROW(a = discharge(checked, aperture, {}));
  }
  b = discharge(plain, aperture, {});
  EXPECT_GT(a.removed.size(), 0u);
  EXPECT_EQ(a.removed, b.removed);
  EXPECT_EQ(io::format_packing(checked), io::format_packing(plain));
}

}  // namespace silo::test
