// The shared validation helpers: accepted values pass through unchanged, and each
// rejection is one line "NAME = VALUE must be ...".
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/validate.h"
#include "support/error_message.h"

namespace {

using namespace silo;
using silo::test::error_message;
using testing::StartsWith;

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
constexpr double inf = std::numeric_limits<double>::infinity();

TEST(Validate, AcceptedValuesPassThrough) {
  EXPECT_EQ(require_positive(0.0062, "--delta"), 0.0062);
  EXPECT_EQ(require_amplitude(1.05, "--amplitude"), 1.05);
  EXPECT_EQ(require_aperture(2.5, 24.78, "--aperture"), 2.5);
  EXPECT_EQ(require_fraction(0.0, "f"), 0.0);
  EXPECT_EQ(require_fraction(1.0, "f"), 1.0);
  EXPECT_EQ(require_count(1, "--n"), 1);
  EXPECT_EQ(require_non_negative_count(0, "--taps"), 0);
  EXPECT_EQ(require_disk_count(max_disk_count, "--n"), max_disk_count);
  EXPECT_NO_THROW(require_fillable(10, 1.0, 0.5, "--n", "--width"));  // a single column, exactly one diameter
}

TEST(Validate, MessagesNameTheFlagAndTheValue) {
  EXPECT_EQ(error_message([] { require_positive(-1, "--delta"); }), "--delta = -1 must be > 0");
  EXPECT_EQ(error_message([] { require_positive(0, "--delta"); }), "--delta = 0 must be > 0");
  EXPECT_EQ(error_message([] { require_positive(nan, "--delta"); }), "--delta = nan must be a finite number");
  EXPECT_EQ(error_message([] { require_finite(-inf, "--x"); }), "--x = -inf must be a finite number");
  EXPECT_THAT(error_message([] { require_amplitude(1.0, "--amplitude"); }), StartsWith("--amplitude = 1 must be > 1"));
  EXPECT_EQ(require_amplitude(max_tap_amplitude, "--amplitude"), max_tap_amplitude);
  EXPECT_THAT(error_message([] { require_amplitude(1e15, "--amplitude"); }),
              StartsWith("--amplitude = 1e+15 must be <= 100"));
  EXPECT_THAT(error_message([] { require_amplitude(nan, "--amplitude"); }),
              StartsWith("--amplitude = nan must be a finite number"));
  EXPECT_THAT(error_message([] { require_aperture(24.78, 24.78, "--aperture"); }),
              StartsWith("--aperture = 24.78 must be > 0 and < the container width 24.78"));
  EXPECT_THAT(error_message([] { require_aperture(0, 24.78, "--aperture"); }), StartsWith("--aperture = 0 must be"));
  EXPECT_EQ(error_message([] { require_fraction(1.5, "f"); }), "f = 1.5 must be in [0, 1]");
  EXPECT_EQ(error_message([] { require_count(0, "--n"); }), "--n = 0 must be an integer >= 1");
  EXPECT_EQ(error_message([] { require_non_negative_count(-2, "--taps"); }), "--taps = -2 must be an integer >= 0");
  EXPECT_EQ(error_message([] { require_disk_count(max_disk_count + 1, "--n"); }), "--n = 10000001 must be <= 10000000");
  EXPECT_THAT(error_message([] { require_fill_fraction(0.6, "phi"); }), StartsWith("phi = 0.6 must be > 0 and <= 0.5"));
}

TEST(Validate, FillingNeedsOneDiameterOfWidth) {
  EXPECT_THAT(error_message([] { require_fillable(10, 0.99, 0.5, "--n", "--width"); }),
              StartsWith("--width = 0.99 must be >= the largest disk diameter 1"));
  EXPECT_THAT(error_message([] { require_fillable(0, 10, 0.5, "--n", "--width"); }), StartsWith("--n = 0"));
}

TEST(Validate, FillingHeightHoldsTheDisksAtTheFillFraction) {
  // 1500 unit disks (area pi/4) at phi = 0.3 in width 24.78.
  const double h = filling_height(1500, 24.78, M_PI / 4, 0.3);
  EXPECT_NEAR(h * 24.78 * 0.3, 1500 * M_PI / 4, 1e-9);
}

}  // namespace
