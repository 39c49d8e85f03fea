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

// Bounds shared by every flag and scene key (issue #14, class 2).
TEST(Validate, CountsThreadsStepsAndTolerancesAreBounded) {
  EXPECT_EQ(require_count(max_count, "--taps"), max_count);
  EXPECT_EQ(error_message([] { require_non_negative_count(INT64_MAX, "--taps"); }),
            "--taps = 9223372036854775807 must be <= 1000000000");
  EXPECT_EQ(error_message([] { require_count(max_count + 1, "--production"); }),
            "--production = 1000000001 must be <= 1000000000");
  EXPECT_EQ(require_thread_count(1024, "--threads"), 1024);
  EXPECT_EQ(require_thread_count(0, "--threads"), 0);
  EXPECT_EQ(error_message([] { require_thread_count(100000, "s.toml: run.threads"); }),
            "s.toml: run.threads = 100000 must be an integer in [0, 1024] (0 = all cores)");
  EXPECT_EQ(error_message([] { require_thread_count(-1, "--threads"); }),
            "--threads = -1 must be an integer in [0, 1024] (0 = all cores)");
  EXPECT_EQ(require_delta(1.0, "--delta"), 1.0);
  EXPECT_EQ(error_message([] { require_delta(1.5, "--delta"); }), "--delta = 1.5 must be <= 1 (diameter)");
  EXPECT_EQ(error_message([] { require_delta(0, "--delta"); }), "--delta = 0 must be > 0");
  EXPECT_EQ(require_check_tolerance(0, "--tolerance"), 0);
  EXPECT_EQ(error_message([] { require_check_tolerance(nan, "--tolerance"); }),
            "--tolerance = nan must be a finite number");
  EXPECT_THAT(error_message([] { require_check_tolerance(0.01, "--tolerance"); }),
              StartsWith("--tolerance = 0.01 must be in [0, 0.001]"));
  EXPECT_EQ(error_message([] { require_replicas(max_replicas + 1, "--replicas"); }),
            "--replicas = 100001 must be <= 100000");
  EXPECT_EQ(require_seed(INT64_MAX, "--seed"), INT64_MAX);
  EXPECT_EQ(error_message([] { require_seed(-1, "--seed"); }), "--seed = -1 must be an integer >= 0");
  EXPECT_NO_THROW(require_stored_deposits(3, 3, "--production", "--save-every"));
  EXPECT_EQ(error_message([] { require_stored_deposits(2, 3, "--production", "--save-every"); }),
            "--save-every = 3 must be <= --production = 2 (no deposit would be stored)");
  EXPECT_EQ(error_message([] { require_stored_deposits(0, 1, "--production", "--save-every"); }),
            "--production = 0 must be an integer >= 1");
}

TEST(Validate, IntegersAreDecimalAndWithinInt64) {
  EXPECT_EQ(parse_decimal_integer("010", "--seed"), 10);  // never octal
  EXPECT_EQ(parse_decimal_integer("0", "--seed"), 0);
  EXPECT_EQ(parse_decimal_integer("+7", "--seed"), 7);
  EXPECT_EQ(parse_decimal_integer("-12", "--x"), -12);
  EXPECT_EQ(parse_decimal_integer("9223372036854775807", "--x"), INT64_MAX);
  EXPECT_EQ(parse_decimal_integer("-9223372036854775808", "--x"), INT64_MIN);
  EXPECT_THAT(error_message([] { parse_decimal_integer("9223372036854775808", "--seed"); }),
              StartsWith("--seed = 9223372036854775808 must be within"));
  EXPECT_THAT(error_message([] { parse_decimal_integer("18446744073709551615", "--seed"); }),
              StartsWith("--seed = 18446744073709551615 must be within"));
  for (const char* bad : {"0x10", "", "-", "1e3", "12abc", " 5", "0b1"})
    EXPECT_THAT(error_message([&] { parse_decimal_integer(bad, "--taps"); }),
                StartsWith("--taps = '" + std::string(bad) + "' must be an integer written in decimal digits"))
        << bad;
}

}  // namespace
