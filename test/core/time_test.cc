// Time conversions: nanosecond rounding and rejection of bad values.
#include "furrow/core/time.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "furrow/core/error.h"

namespace furrow {
namespace {

TEST(TimeTest, SecondsRoundTripToNearestNanosecond) {
  EXPECT_EQ(FromSeconds(0.05), 50'000'000);
  EXPECT_EQ(FromSeconds(0.1), 100'000'000);
  EXPECT_EQ(FromSeconds(1e-9), 1);
  EXPECT_EQ(FromSeconds(0.4e-9), 0);
  EXPECT_EQ(FromSeconds(-2.5), -2'500'000'000);
  EXPECT_EQ(FromSeconds(3600.0), 3600 * kNsPerSec);
  EXPECT_DOUBLE_EQ(ToSeconds(1'500'000'000), 1.5);
}

TEST(TimeTest, RejectsNonFiniteAndHugeValues) {
  EXPECT_THROW(FromSeconds(std::nan("")), ArgumentError);
  EXPECT_THROW(FromSeconds(std::numeric_limits<double>::infinity()),
               ArgumentError);
  try {
    FromSeconds(1e10);
    ADD_FAILURE() << "1e10 s converted";
  } catch (const ArgumentError& e) {
    EXPECT_STREQ(e.what(),
                 "time 10000000000.000000 s is not finite or out of range");
  }
}

}  // namespace
}  // namespace furrow
