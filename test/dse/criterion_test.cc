// Criterion: constraints, costs (weighted sum, the thesis' feeding cost),
// min-mean-max statistics with quartiles, and aggregation over a test set.
#include "furrow/dse/criterion.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "furrow/core/error.h"
#include "../argument_error_message.h"

namespace furrow {
namespace {

using ::testing::ContainsRegex;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// ---- constraints ------------------------------------------------------------

TEST(ConstraintTest, OperatorsAtAndAroundTheBound) {
  const Constraint le{"xte_max_m", Constraint::Op::kLe, 0.3};
  const Constraint lt{"xte_max_m", Constraint::Op::kLt, 0.3};
  const Constraint ge{"xte_max_m", Constraint::Op::kGe, 0.3};
  const Constraint gt{"xte_max_m", Constraint::Op::kGt, 0.3};
  const MetricMap at{{"xte_max_m", 0.3}}, below{{"xte_max_m", 0.29}},
      above{{"xte_max_m", 0.31}};
  EXPECT_TRUE(le.Holds(at));
  EXPECT_TRUE(le.Holds(below));
  EXPECT_FALSE(le.Holds(above));
  EXPECT_FALSE(lt.Holds(at));
  EXPECT_TRUE(lt.Holds(below));
  EXPECT_TRUE(ge.Holds(at));
  EXPECT_FALSE(ge.Holds(below));
  EXPECT_TRUE(ge.Holds(above));
  EXPECT_FALSE(gt.Holds(at));
  EXPECT_TRUE(gt.Holds(above));
}

TEST(ConstraintTest, MissingOrNonFiniteMetricFails) {
  const Constraint le{"xte_max_m", Constraint::Op::kLe, 0.3};
  const Constraint ge{"b_suc", Constraint::Op::kGe, 0.0};
  EXPECT_FALSE(le.Holds({}));
  EXPECT_FALSE(le.Holds({{"other", 0.0}}));
  EXPECT_FALSE(le.Holds({{"xte_max_m", kNan}}));
  EXPECT_FALSE(le.Holds({{"xte_max_m", -kInf}}));
  EXPECT_FALSE(ge.Holds({{"b_suc", kInf}}));
}

TEST(ConstraintTest, Describe) {
  EXPECT_EQ((Constraint{"xte_max_m", Constraint::Op::kLe, 0.3}).Describe(),
            "xte_max_m <= 0.3");
  EXPECT_EQ((Constraint{"b_suc", Constraint::Op::kGt, 10}).Describe(),
            "b_suc > 10");
  EXPECT_EQ((Constraint{"v", Constraint::Op::kLt, -1.5}).Describe(),
            "v < -1.5");
  EXPECT_EQ((Constraint{"v", Constraint::Op::kGe, 0.1}).Describe(), "v >= 0.1");
}

// ---- costs ------------------------------------------------------------------

TEST(WeightedSumCostTest, SumsWeightedMetrics) {
  const WeightedSumCost c({{"a", 2.0}, {"b", -1.0}, {"c", 0.5}});
  // 2 * 3 - 5 + 0.5 * 4 = 3.
  EXPECT_EQ(c.Evaluate({{"a", 3.0}, {"b", 5.0}, {"c", 4.0}}), 3.0);
  EXPECT_TRUE(std::isnan(c.Evaluate({{"a", 3.0}, {"b", 5.0}})));
  EXPECT_EQ(c.Describe(), "2 * a + -b + 0.5 * c");
  EXPECT_EQ(WeightedSumCost({{"xte_max_m", 1.0}}).Describe(), "xte_max_m");
}

TEST(WeightedSumCostTest, RejectsNoTermsAndNonFiniteWeights) {
  EXPECT_THAT(ArgumentErrorMessage([] { WeightedSumCost({}); }),
              ContainsRegex("at least one term"));
  EXPECT_THAT(ArgumentErrorMessage([] {
                WeightedSumCost({{"xte_max_m", kInf}});
              }),
              ContainsRegex("'xte_max_m' is inf"));
}

TEST(FeedingSuccessCostTest, ThesisCost) {
  const FeedingSuccessCost f(false);
  // -30^2 / 40.
  EXPECT_DOUBLE_EQ(f.Evaluate({{"b_tot", 40}, {"b_suc", 30}}), -22.5);
  // Every portion placed: -b_tot.
  EXPECT_DOUBLE_EQ(f.Evaluate({{"b_tot", 12}, {"b_suc", 12}}), -12.0);
  EXPECT_EQ(f.Evaluate({{"b_tot", 12}, {"b_suc", 0}}), 0.0);
  EXPECT_TRUE(std::isnan(f.Evaluate({{"b_tot", 0}, {"b_suc", 0}})));
  EXPECT_TRUE(std::isnan(f.Evaluate({{"b_tot", 12}})));
  EXPECT_TRUE(std::isnan(f.Evaluate({{"b_suc", 12}})));
  EXPECT_EQ(f.Describe(), "-b_suc^2 / b_tot");
}

TEST(FeedingSuccessCostTest, PerTagInterval) {
  const FeedingSuccessCost f(true);
  // -(30^2 / 40) * 5 / 20 = -5.625.
  EXPECT_DOUBLE_EQ(f.Evaluate({{"b_tot", 40},
                               {"b_suc", 30},
                               {"tag_spacing_m", 5},
                               {"row_length_m", 20}}),
                   -5.625);
  // All portions land: a larger spacing is cheaper (-1 at 2 m, -2 at 4 m).
  EXPECT_DOUBLE_EQ(f.Evaluate({{"b_tot", 10},
                               {"b_suc", 10},
                               {"tag_spacing_m", 2},
                               {"row_length_m", 20}}),
                   -1.0);
  EXPECT_DOUBLE_EQ(f.Evaluate({{"b_tot", 10},
                               {"b_suc", 10},
                               {"tag_spacing_m", 4},
                               {"row_length_m", 20}}),
                   -2.0);
  // A spacing beyond the row counts as the whole row.
  EXPECT_DOUBLE_EQ(f.Evaluate({{"b_tot", 40},
                               {"b_suc", 30},
                               {"tag_spacing_m", 30},
                               {"row_length_m", 20}}),
                   -22.5);
  EXPECT_TRUE(std::isnan(
      f.Evaluate({{"b_tot", 40}, {"b_suc", 30}, {"row_length_m", 20}})));
  EXPECT_TRUE(std::isnan(
      f.Evaluate({{"b_tot", 40}, {"b_suc", 30}, {"tag_spacing_m", 5}})));
  EXPECT_TRUE(std::isnan(f.Evaluate({{"b_tot", 40},
                                     {"b_suc", 30},
                                     {"tag_spacing_m", 5},
                                     {"row_length_m", 0}})));
}

// ---- aggregation ------------------------------------------------------------

TEST(AggregateTest, ParseAndName) {
  for (Aggregate a :
       {Aggregate::kMean, Aggregate::kMax, Aggregate::kMin, Aggregate::kSum}) {
    Aggregate back = Aggregate::kMean;
    ASSERT_TRUE(ParseAggregate(AggregateName(a), &back)) << AggregateName(a);
    EXPECT_EQ(back, a);
  }
  EXPECT_STREQ(AggregateName(Aggregate::kMax), "max");
  Aggregate unchanged = Aggregate::kSum;
  EXPECT_FALSE(ParseAggregate("median", &unchanged));
  EXPECT_FALSE(ParseAggregate("Mean", &unchanged));
  EXPECT_EQ(unchanged, Aggregate::kSum);
}

TEST(AggregateTest, Values) {
  const std::vector<double> v = {1.0, 2.0, 6.0};
  EXPECT_EQ(AggregateValues(v, Aggregate::kMean), 3.0);
  EXPECT_EQ(AggregateValues(v, Aggregate::kMax), 6.0);
  EXPECT_EQ(AggregateValues(v, Aggregate::kMin), 1.0);
  EXPECT_EQ(AggregateValues(v, Aggregate::kSum), 9.0);
  EXPECT_EQ(AggregateValues({-4.0}, Aggregate::kMax), -4.0);
  EXPECT_EQ(AggregateValues({1.0, kInf}, Aggregate::kMax), kInf);
}

TEST(AggregateTest, AnyNanOrNoValueGivesNan) {
  for (Aggregate a :
       {Aggregate::kMean, Aggregate::kMax, Aggregate::kMin, Aggregate::kSum}) {
    SCOPED_TRACE(AggregateName(a));
    EXPECT_TRUE(std::isnan(AggregateValues({1.0, kNan, 3.0}, a)));
    EXPECT_TRUE(std::isnan(AggregateValues({kNan}, a)));
    EXPECT_TRUE(std::isnan(AggregateValues({}, a)));
  }
}

// ---- statistics -------------------------------------------------------------

TEST(ComputeStatsTest, QuartilesInterpolateBetweenOrderStatistics) {
  // Finite values sorted: 1 2 4 6 8 10 (n = 6, positions 0..5).
  const Stats s =
      ComputeStats({10.0, 2.0, 4.0, kNan, 8.0, 6.0, kInf, 1.0, -kInf});
  EXPECT_EQ(s.count, 6);
  EXPECT_EQ(s.min, 1.0);
  EXPECT_EQ(s.max, 10.0);
  EXPECT_DOUBLE_EQ(s.mean, 31.0 / 6.0);
  EXPECT_DOUBLE_EQ(s.q1, 2.5);      // position 1.25: 2 + 0.25 * (4 - 2)
  EXPECT_DOUBLE_EQ(s.median, 5.0);  // position 2.5: 4 + 0.5 * (6 - 4)
  EXPECT_DOUBLE_EQ(s.q3, 7.5);      // position 3.75: 6 + 0.75 * (8 - 6)

  // Odd count: the quartiles fall on values.
  const Stats o = ComputeStats({9.0, 1.0, 5.0, 3.0, 7.0});
  EXPECT_EQ(o.q1, 3.0);
  EXPECT_EQ(o.median, 5.0);
  EXPECT_EQ(o.q3, 7.0);
  EXPECT_EQ(o.mean, 5.0);
}

TEST(ComputeStatsTest, OneValueAndNone) {
  const Stats one = ComputeStats({0.25});
  EXPECT_EQ(one.count, 1);
  EXPECT_EQ(one.min, 0.25);
  EXPECT_EQ(one.q1, 0.25);
  EXPECT_EQ(one.median, 0.25);
  EXPECT_EQ(one.q3, 0.25);
  EXPECT_EQ(one.max, 0.25);

  for (const std::vector<double>& v :
       {std::vector<double>{}, std::vector<double>{kNan, kInf}}) {
    const Stats none = ComputeStats(v);
    EXPECT_EQ(none.count, 0);
    EXPECT_TRUE(std::isnan(none.min));
    EXPECT_TRUE(std::isnan(none.mean));
    EXPECT_TRUE(std::isnan(none.max));
    EXPECT_TRUE(std::isnan(none.median));
  }
}

// ---- criterion --------------------------------------------------------------

TEST(CriterionTest, ViableWhenEveryConstraintHolds) {
  Criterion c;
  c.constraints = {{"xte_max_m", Constraint::Op::kLe, 0.3},
                   {"b_suc", Constraint::Op::kGe, 10}};
  c.cost = std::make_shared<WeightedSumCost>(
      std::vector<WeightedSumCost::Term>{{"xte_max_m", 1.0}});
  EXPECT_TRUE(c.Viable({{"xte_max_m", 0.3}, {"b_suc", 10}}));
  EXPECT_FALSE(c.Viable({{"xte_max_m", 0.31}, {"b_suc", 10}}));
  EXPECT_FALSE(c.Viable({{"xte_max_m", 0.1}, {"b_suc", 9}}));
  EXPECT_FALSE(c.Viable({{"xte_max_m", 0.1}}));
  EXPECT_EQ(c.RunCost({{"xte_max_m", 0.125}}), 0.125);
  EXPECT_TRUE(Criterion{}.Viable({}));  // no constraints

  EXPECT_THAT(ArgumentErrorMessage([] { Criterion{}.RunCost({}); }),
              ContainsRegex("no cost"));
}

}  // namespace
}  // namespace furrow
