// Design space and test set: exact decimal labels, snapping of grid values,
// value-set parameters (numbers, words, duplicates) and the test set's
// Cartesian product.
#include "furrow/dse/design_space.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "furrow/core/error.h"
#include "../argument_error_message.h"

namespace furrow {
namespace {

using ::testing::ContainsRegex;
using ::testing::ElementsAre;

std::vector<std::string> Labels(const std::vector<ParameterValue>& values) {
  std::vector<std::string> out;
  for (const auto& v : values) out.push_back(v.label);
  return out;
}

// Every grid value of a parameter, made one at a time.
std::vector<ParameterValue> Grid(const DesignParameter& p) {
  std::vector<ParameterValue> out;
  for (std::size_t i = 0; i < p.GridSize(); ++i) out.push_back(p.GridValue(i));
  return out;
}

// ---- FormatExact ------------------------------------------------------------

TEST(FormatExactTest, GivesTheShortestText) {
  EXPECT_EQ(FormatExact(0.1), "0.1");
  EXPECT_EQ(FormatExact(1.3), "1.3");
  EXPECT_EQ(FormatExact(2.0), "2");
  EXPECT_EQ(FormatExact(1e-300), "1e-300");
  EXPECT_EQ(FormatExact(-0.0), "-0");
  EXPECT_EQ(FormatExact(0.0), "0");
  EXPECT_EQ(FormatExact(-2.5), "-2.5");
  // 0.1 + 0.2 is not 0.3: the text keeps the difference.
  EXPECT_EQ(FormatExact(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(FormatExact(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(FormatExact(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(FormatExact(-std::numeric_limits<double>::infinity()), "-inf");
}

TEST(FormatExactTest, ReadsBackToTheSameBits) {
  for (double x : {0.1, 1.3, 1e-300, -0.0, 0.0, 0.1 + 0.2, 1.0 / 3.0, 5e-324,
                   1.7976931348623157e308, -123456.789, 6.02214076e23}) {
    SCOPED_TRACE(FormatExact(x));
    const double back = std::strtod(FormatExact(x).c_str(), nullptr);
    EXPECT_EQ(std::bit_cast<std::uint64_t>(back),
              std::bit_cast<std::uint64_t>(x));
  }
  EXPECT_TRUE(std::signbit(std::strtod(FormatExact(-0.0).c_str(), nullptr)));
}

// ---- range parameters -------------------------------------------------------

TEST(DesignParameterTest, RangeGridLabelsAreExactDecimals) {
  const DesignParameter p = MakeRangeParameter(
      "dcg_m", {"vehicle.dcg_m"}, ParameterRange{0.0, 0.4, 0.1}, "s.yaml:3");
  EXPECT_EQ(p.kind, ParameterKind::kRange);
  EXPECT_TRUE(p.IsNumeric());
  // 3 * 0.1 is 0.30000000000000004 in doubles; the grid says 0.3.
  const std::vector<ParameterValue> grid = Grid(p);
  EXPECT_THAT(Labels(grid), ElementsAre("0", "0.1", "0.2", "0.3", "0.4"));
  EXPECT_EQ(grid[3].number, 0.3);
  ASSERT_EQ(grid[3].settings.size(), 1u);
  EXPECT_EQ(grid[3].settings[0].path, "vehicle.dcg_m");
  EXPECT_EQ(grid[3].settings[0].yaml, "0.3");

  const DesignParameter speed =
      MakeRangeParameter("speed_mps", {"controller.cruise_speed_mps"},
                         ParameterRange{1.0, 2.0, 0.2});
  EXPECT_THAT(Labels(Grid(speed)),
              ElementsAre("1", "1.2", "1.4", "1.6", "1.8", "2"));
}

// Pins that a range's grid is not materialised: a trillion grid values
// cost nothing until one is asked for (a study counts them before making
// any; see CountRuns), and the last one is max exactly.
TEST(DesignParameterTest, ATrillionValueRangeIsMadeOneValueAtATime) {
  const DesignParameter p = MakeRangeParameter(
      "speed_mps", {"controller.cruise_speed_mps"}, ParameterRange{1.0, 2.0, 1e-12}, "s.yaml:3");
  EXPECT_TRUE(p.values.empty());
  EXPECT_EQ(p.GridSize(), 1000000000001u);
  EXPECT_EQ(p.GridValue(0).label, "1");
  EXPECT_EQ(p.GridValue(p.GridSize() - 1).number, 2.0);
  EXPECT_EQ(p.GridValue(500000000000).label, "1.5");
  EXPECT_THROW(p.GridValue(p.GridSize()), ArgumentError);
  const DesignParameter w = MakeValuesParameter("mode", {"m"}, {"a", "b"});
  EXPECT_EQ(w.GridSize(), 2u);
  EXPECT_EQ(w.GridValue(1).label, "b");
  EXPECT_THROW(w.GridValue(2), ArgumentError);
}

TEST(DesignParameterTest, NumericSnapsToTwelveSignificantDigits) {
  const DesignParameter p = MakeRangeParameter(
      "x", {"a.x", "b.x"}, ParameterRange{0.0, 1.0, 0.1}, "s.yaml:7");
  const ParameterValue v = p.Numeric(0.0 + 3 * 0.1);
  EXPECT_EQ(v.label, "0.3");
  EXPECT_EQ(v.number, 0.3);
  EXPECT_TRUE(v.numeric);
  // One setting per path, each with the label as its YAML.
  ASSERT_EQ(v.settings.size(), 2u);
  EXPECT_EQ(v.settings[0].path, "a.x");
  EXPECT_EQ(v.settings[1].path, "b.x");
  EXPECT_EQ(v.settings[0].yaml, "0.3");
  EXPECT_EQ(v.settings[1].yaml, "0.3");
  EXPECT_THAT(v.settings[0].origin, ContainsRegex("s\\.yaml:7.*'x'"));

  // Any x, not only grid points.
  EXPECT_EQ(p.Numeric(1.0 / 3.0).label, "0.333333333333");
  EXPECT_EQ(p.Numeric(0.6180339887498949).label, "0.61803398875");
  EXPECT_EQ(p.Numeric(1.75).label, "1.75");
  EXPECT_EQ(p.Numeric(-0.0).label, "-0");
}

TEST(DesignParameterTest, InvalidRangeNamesTheParameter) {
  EXPECT_THAT(
      ArgumentErrorMessage([] {
        MakeRangeParameter("speed_mps", {"a"}, ParameterRange{2.0, 1.0, 0.1});
      }),
      ContainsRegex("speed_mps"));
  EXPECT_THAT(
      ArgumentErrorMessage([] {
        MakeRangeParameter("speed_mps", {"a"}, ParameterRange{1.0, 2.0, 0.0});
      }),
      ContainsRegex("speed_mps"));
}

// ---- value-set parameters ---------------------------------------------------

TEST(DesignParameterTest, ValuesDetectNumbersAndWords) {
  const DesignParameter p =
      MakeValuesParameter("mode", {"estimation.radius.mode"},
                          {"0.3", "static", "1e3", "+2", "pre_calibration"});
  EXPECT_EQ(p.kind, ParameterKind::kValues);
  EXPECT_FALSE(p.IsNumeric());
  EXPECT_THAT(Labels(p.values),
              ElementsAre("0.3", "static", "1000", "2", "pre_calibration"));
  EXPECT_TRUE(p.values[0].numeric);
  EXPECT_EQ(p.values[0].number, 0.3);
  EXPECT_FALSE(p.values[1].numeric);
  EXPECT_TRUE(std::isnan(p.values[1].number));
  EXPECT_TRUE(p.values[2].numeric);
  EXPECT_EQ(p.values[2].number, 1000.0);
  EXPECT_TRUE(p.values[3].numeric);
  EXPECT_EQ(p.values[3].number, 2.0);
  EXPECT_FALSE(p.values[4].numeric);
  // The setting carries the YAML as written.
  ASSERT_EQ(p.values[2].settings.size(), 1u);
  EXPECT_EQ(p.values[2].settings[0].path, "estimation.radius.mode");
  EXPECT_EQ(p.values[2].settings[0].yaml, "1e3");
  EXPECT_EQ(p.values[1].settings[0].yaml, "static");

  // Non-finite texts are words, not numbers.
  const DesignParameter w = MakeValuesParameter("w", {"a"}, {"inf", "nan"});
  EXPECT_FALSE(w.values[0].numeric);
  EXPECT_FALSE(w.values[1].numeric);

  const DesignParameter n =
      MakeValuesParameter("tyre_m", {"a"}, {"0.001", "0.02", "0.04"});
  EXPECT_TRUE(n.IsNumeric());
  EXPECT_THAT(Labels(n.values), ElementsAre("0.001", "0.02", "0.04"));
}

TEST(DesignParameterTest, ValuesRejectDuplicatesAndEmptyLists) {
  // "1" and "1.0" are the same number.
  EXPECT_THAT(ArgumentErrorMessage([] {
                MakeValuesParameter("k", {"a"}, {"1", "2", "1.0"});
              }),
              ContainsRegex("'k' lists value '1' twice"));
  EXPECT_THAT(ArgumentErrorMessage([] {
                MakeValuesParameter("m", {"a"}, {"fast", "fast"});
              }),
              ContainsRegex("'m' lists value 'fast' twice"));
  EXPECT_THAT(ArgumentErrorMessage([] { MakeValuesParameter("e", {"a"}, {}); }),
              ContainsRegex("'e' has no values"));
}

// ---- test set ---------------------------------------------------------------

TestParameter MakeTest(const std::string& name, const std::string& path,
                       const std::vector<std::string>& values) {
  const DesignParameter p = MakeValuesParameter(name, {path}, values);
  return TestParameter{p.name, p.paths, p.values};
}

TEST(TestSetTest, ProductVariesTheLastParameterFastest) {
  const TestSet t = TestSet::Product(
      {MakeTest("load_kg", "vehicle.payload_kg", {"6", "300"}),
       MakeTest("friction", "world.friction", {"0.3", "0.5", "0.7"})});
  ASSERT_EQ(t.size(), 6u);
  const std::vector<std::vector<std::size_t>> expected = {
      {0, 0}, {0, 1}, {0, 2}, {1, 0}, {1, 1}, {1, 2}};
  EXPECT_EQ(t.instances, expected);

  const std::vector<ParameterSetting> s = t.Settings(4);  // 300 kg, 0.5
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].path, "vehicle.payload_kg");
  EXPECT_EQ(s[0].yaml, "300");
  EXPECT_EQ(s[1].path, "world.friction");
  EXPECT_EQ(s[1].yaml, "0.5");

  EXPECT_TRUE(t.Sets("world.friction"));
  EXPECT_FALSE(t.Sets("simulation.seed"));
}

TEST(TestSetTest, ProductOfNothingIsOneEmptyInstance) {
  const TestSet t = TestSet::Product({});
  ASSERT_EQ(t.size(), 1u);
  EXPECT_TRUE(t.instances[0].empty());
  EXPECT_TRUE(t.Settings(0).empty());
}

TEST(TestSetTest, ParameterWithoutValuesIsAnError) {
  EXPECT_THAT(
      ArgumentErrorMessage([] {
        TestSet::Product({TestParameter{"friction", {"world.friction"}, {}}});
      }),
      ContainsRegex("'friction' has no values"));
}

// Pins that the size of a test-set product is counted before it is made,
// saturating instead of wrapping when it overflows 64 bits.
TEST(TestSetTest, ProductSizeSaturates) {
  const DesignParameter p = MakeValuesParameter(
      "v", {"p"}, {"1", "2", "3", "4", "5", "6", "7", "8", "9", "10"});
  const TestParameter t{p.name, p.paths, p.values};
  EXPECT_EQ(TestSet::ProductSize({}), 1u);
  EXPECT_EQ(TestSet::ProductSize({t, t, t}), 1000u);
  EXPECT_EQ(TestSet::ProductSize(std::vector<TestParameter>(19, t)),
            10000000000000000000u);
  EXPECT_EQ(TestSet::ProductSize(std::vector<TestParameter>(20, t)),
            std::numeric_limits<std::uint64_t>::max());
}

}  // namespace
}  // namespace furrow
