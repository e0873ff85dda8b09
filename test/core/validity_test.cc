// The IsValid failure helpers: the message they write, that they tolerate a
// null error pointer, and that they always return false.
#include "furrow/core/validity.h"

#include <gtest/gtest.h>

#include <string>

namespace furrow {
namespace {

TEST(ValidityTest, InvalidFieldWritesFieldValueAndExpectation) {
  std::string error = "stale";
  EXPECT_FALSE(InvalidField(&error, "wheelbase_m", -0.5, "> 0"));
  EXPECT_EQ(error, "wheelbase_m = -0.500000, expected > 0");
}

TEST(ValidityTest, InvalidFieldFormatsIntegersAsDoubles) {
  std::string error;
  EXPECT_FALSE(InvalidField(&error, "tyres_per_axle", 3, "1 or 2"));
  EXPECT_EQ(error, "tyres_per_axle = 3.000000, expected 1 or 2");
}

TEST(ValidityTest, InvalidWritesTheMessageAsGiven) {
  std::string error;
  EXPECT_FALSE(Invalid(&error, "window_passes must be >= 1"));
  EXPECT_EQ(error, "window_passes must be >= 1");
}

TEST(ValidityTest, NullErrorOnlyReturnsFalse) {
  EXPECT_FALSE(InvalidField(nullptr, "x_m", 1.0, "> 2"));
  EXPECT_FALSE(Invalid(nullptr, "bad"));
}

}  // namespace
}  // namespace furrow
