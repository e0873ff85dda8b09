// Design-parameter grids: exact end points without accumulated rounding.
#include "furrow/dse/parameter_range.h"

#include <gtest/gtest.h>

#include "furrow/core/error.h"

namespace furrow {
namespace {

TEST(ParameterRangeTest, ThesisSpeedGridHasSixValuesEndingAtTwo) {
  // ASuBot speeds 1-2 m/s in 0.2 m/s steps: 1.0, 1.2, ..., 2.0.
  const ParameterRange r{1.0, 2.0, 0.2};
  const auto v = r.Values();
  ASSERT_EQ(v.size(), 6u);
  EXPECT_EQ(v.front(), 1.0);
  EXPECT_EQ(v.back(), 2.0);
  EXPECT_NEAR(v[3], 1.6, 1e-15);
}

TEST(ParameterRangeTest, CgShiftGrid) {
  const auto v = ParameterRange{0.0, 0.4, 0.1}.Values();
  ASSERT_EQ(v.size(), 5u);
  EXPECT_EQ(v.back(), 0.4);
  // 0.1 * 3 is computed by one multiplication, not three additions.
  EXPECT_EQ(v[3], 3 * 0.1);
}

TEST(ParameterRangeTest, StepNotDividingTheRangeStopsBelowMax) {
  const auto v = ParameterRange{0.0, 1.0, 0.3}.Values();
  ASSERT_EQ(v.size(), 4u);
  EXPECT_NEAR(v.back(), 0.9, 1e-15);
}

TEST(ParameterRangeTest, InvalidRangesAreRejected) {
  std::string why;
  EXPECT_FALSE((ParameterRange{1.0, 0.0, 0.1}.IsValid(&why)));
  EXPECT_NE(why.find("max"), std::string::npos);
  EXPECT_FALSE((ParameterRange{0.0, 1.0, 0.0}.IsValid(&why)));
  EXPECT_NE(why.find("step"), std::string::npos);
  EXPECT_THROW((ParameterRange{0.0, 1.0, -1.0}.Values()), ArgumentError);
}

// Pins that Value(i) is Values()[i] bit for bit (the grid a study runs is
// made one value at a time), including the last value snapped to max.
TEST(ParameterRangeTest, ValueIsTheIthGridValue) {
  for (const ParameterRange& r : {ParameterRange{1.0, 2.0, 0.2}, ParameterRange{0.0, 0.4, 0.1},
                                  ParameterRange{0.0, 1.0, 0.3}, ParameterRange{-3.0, 7.0, 0.7}}) {
    const auto v = r.Values();
    ASSERT_EQ(v.size(), r.size());
    for (std::size_t i = 0; i < v.size(); ++i) EXPECT_EQ(r.Value(i), v[i]) << i;
    EXPECT_THROW(r.Value(v.size()), ArgumentError);
  }
}

// Pins the bound on a range's length: up to 1e15 grid values (the index
// stays exact in a double) is a valid range, whose values are computed on
// demand; more is invalid, naming the bound.
TEST(ParameterRangeTest, ARangeHasBelow1e15GridValues) {
  const ParameterRange r{0.0, 1.0, 1e-14};
  std::string why;
  EXPECT_TRUE(r.IsValid(&why)) << why;
  EXPECT_EQ(r.size(), 100000000000001u);
  EXPECT_EQ(r.Value(r.size() - 1), 1.0);
  EXPECT_FALSE((ParameterRange{0.0, 1.0, 1e-16}.IsValid(&why)));
  EXPECT_NE(why.find("below 1e15 grid values"), std::string::npos) << why;
  EXPECT_FALSE((ParameterRange{-1e300, 1e300, 1e-300}.IsValid(&why)));
}

TEST(ParameterRangeTest, CartesianProductOrder) {
  const auto p = CartesianProduct({{1, 2}, {10, 20, 30}});
  ASSERT_EQ(p.size(), 6u);
  EXPECT_EQ(p[0], (std::vector<double>{1, 10}));
  EXPECT_EQ(p[1], (std::vector<double>{1, 20}));
  EXPECT_EQ(p[5], (std::vector<double>{2, 30}));
  EXPECT_EQ(CartesianProduct({}).size(), 1u);
}

}  // namespace
}  // namespace furrow
