// Golden-section and NLopt searches: accuracy, evaluation counts, tie rules,
// bounds, non-finite costs, exceptions from the cost and determinism.
#include "furrow/dse/search.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "furrow/core/error.h"
#include "../argument_error_message.h"

namespace furrow {
namespace {

using ::testing::ContainsRegex;
using ::testing::HasSubstr;

struct CostError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// ---- golden section ---------------------------------------------------------

GoldenSectionOptions Golden(double lower, double upper, double tolerance,
                            int max_evaluations = 100) {
  GoldenSectionOptions o;
  o.lower = lower;
  o.upper = upper;
  o.tolerance = tolerance;
  o.max_evaluations = max_evaluations;
  return o;
}

TEST(GoldenSectionSearchTest, FindsQuadraticMinimumWithinTolerance) {
  const auto f = [](double x) { return (x - 1.234) * (x - 1.234); };
  for (double tol : {1e-2, 1e-4, 1e-6}) {
    SCOPED_TRACE(tol);
    const GoldenSectionOptions o = Golden(0.0, 5.0, tol);
    const GoldenSectionResult r = GoldenSectionSearch(f, o);
    EXPECT_TRUE(r.converged) << r.message;
    EXPECT_NEAR(r.x_best, 1.234, tol);
    EXPECT_EQ(r.f_best, f(r.x_best));
    EXPECT_EQ(r.evaluations, GoldenSectionEvaluations(o));
    EXPECT_EQ(r.evaluated.size(), static_cast<std::size_t>(r.evaluations));
    EXPECT_THAT(r.message, HasSubstr("<= tolerance"));
    for (const auto& [x, v] : r.evaluated) {
      // Only interior points are evaluated.
      EXPECT_GT(x, 0.0);
      EXPECT_LT(x, 5.0);
      EXPECT_EQ(v, f(x));
    }
  }
}

TEST(GoldenSectionSearchTest, EvaluationCountFollowsTheBracketWidth) {
  // Smallest n with 5 r^(n-1) <= 0.01: r^13 = 0.0019 (width 0.0095).
  EXPECT_EQ(GoldenSectionEvaluations(Golden(0.0, 5.0, 1e-2)), 14);
  // A tolerance wider than r (upper - lower) needs only the first two points.
  EXPECT_EQ(GoldenSectionEvaluations(Golden(0.0, 1.0, 0.7)), 2);
  // Capped by max_evaluations.
  EXPECT_EQ(GoldenSectionEvaluations(Golden(0.0, 5.0, 1e-12, 10)), 10);
}

TEST(GoldenSectionSearchTest, OneNewEvaluationPerIterationReusingAPoint) {
  // Each new bracket contains one previously evaluated interior point at
  // a + r^2 (b - a) or a + r (b - a); check via the x sequence: every point
  // after the first two lies strictly between earlier points.
  const auto f = [](double x) { return std::fabs(x - 0.77); };
  const GoldenSectionResult r = GoldenSectionSearch(f, Golden(0.0, 1.0, 1e-5));
  ASSERT_GE(r.evaluated.size(), 3u);
  const double kR = (std::sqrt(5.0) - 1.0) / 2.0;
  EXPECT_DOUBLE_EQ(r.evaluated[0].first, 1.0 - kR);
  EXPECT_DOUBLE_EQ(r.evaluated[1].first, kR);
  // No point is evaluated twice.
  for (std::size_t i = 0; i < r.evaluated.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      EXPECT_NE(r.evaluated[i].first, r.evaluated[j].first);
    }
  }
}

TEST(GoldenSectionSearchTest, FindsTheLowestStepOfAPiecewiseConstantCost) {
  // Unimodal staircase: 0 on (1.95, 2.45), rising by 1 every 0.25 away.
  const auto f = [](double x) { return std::floor(4.0 * std::fabs(x - 2.2)); };
  const GoldenSectionResult r = GoldenSectionSearch(f, Golden(0.0, 5.0, 1e-4));
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.f_best, 0.0);
  EXPECT_GT(r.x_best, 1.95);
  EXPECT_LT(r.x_best, 2.45);
}

TEST(GoldenSectionSearchTest, TiesPreferTheLargerX) {
  // Flat bottom on [1, 3]: the search keeps [c, b] on ties and ends at the
  // right edge of the plateau.
  const auto flat = [](double x) {
    return std::max(0.0, std::fabs(x - 2.0) - 1.0);
  };
  const GoldenSectionResult r =
      GoldenSectionSearch(flat, Golden(0.0, 5.0, 1e-4));
  EXPECT_EQ(r.f_best, 0.0);
  EXPECT_LE(r.x_best, 3.0);
  EXPECT_NEAR(r.x_best, 3.0, 1e-4);

  // A constant cost: every comparison is a tie, the bracket moves right and
  // x_best is the largest evaluated x.
  const GoldenSectionResult c =
      GoldenSectionSearch([](double) { return 7.0; }, Golden(0.0, 1.0, 1e-3));
  double largest = 0.0;
  for (const auto& [x, v] : c.evaluated) largest = std::max(largest, x);
  EXPECT_EQ(c.x_best, largest);
  EXPECT_NEAR(c.x_best, 1.0, 1e-3);
}

TEST(GoldenSectionSearchTest, TiesCanPreferTheSmallerX) {
  // The same flat bottom on [1, 3] ends at its left edge.
  const auto flat = [](double x) {
    return std::max(0.0, std::fabs(x - 2.0) - 1.0);
  };
  GoldenSectionOptions o = Golden(0.0, 5.0, 1e-4);
  o.ties_prefer_larger = false;
  const GoldenSectionResult r = GoldenSectionSearch(flat, o);
  EXPECT_EQ(r.f_best, 0.0);
  EXPECT_GE(r.x_best, 1.0);
  EXPECT_NEAR(r.x_best, 1.0, 1e-4);

  // A cost falling linearly to x = 12 and flat (0) beyond, like the
  // per-tag-interval feeding cost where every placement fails: both first
  // probes (15.5 and 24.8) lie on the plateau; a right-going tie loses the
  // minimum, a left-going one finds it.
  const auto cliff = [](double x) { return x <= 12.0 ? -x : 0.0; };
  GoldenSectionOptions c = Golden(0.3, 40.0, 1e-3);
  c.ties_prefer_larger = false;
  EXPECT_NEAR(GoldenSectionSearch(cliff, c).x_best, 12.0, 1e-3);
  c.ties_prefer_larger = true;
  EXPECT_GT(GoldenSectionSearch(cliff, c).x_best, 20.0);  // lost on the plateau
}

TEST(GoldenSectionSearchTest, RespectsMaxEvaluations) {
  int calls = 0;
  const auto f = [&calls](double x) {
    ++calls;
    return (x - 0.4) * (x - 0.4);
  };
  const GoldenSectionResult r = GoldenSectionSearch(f, Golden(0, 1, 1e-12, 10));
  EXPECT_EQ(calls, 10);
  EXPECT_EQ(r.evaluations, 10);
  EXPECT_EQ(r.evaluated.size(), 10u);
  EXPECT_FALSE(r.converged);
  EXPECT_THAT(r.message, HasSubstr("max_evaluations = 10 reached"));
  // Still the best of what was evaluated.
  for (const auto& [x, v] : r.evaluated) EXPECT_LE(r.f_best, v);
}

TEST(GoldenSectionSearchTest, IsDeterministic) {
  const auto f = [](double x) { return std::sin(3.0 * x) + 0.1 * x; };
  const auto a = GoldenSectionSearch(f, Golden(0.0, 2.0, 1e-6));
  const auto b = GoldenSectionSearch(f, Golden(0.0, 2.0, 1e-6));
  EXPECT_EQ(a.evaluated, b.evaluated);
  EXPECT_EQ(a.x_best, b.x_best);
}

TEST(GoldenSectionSearchTest, InvalidOptionsThrowNamingTheField) {
  const auto f = [](double x) { return x; };
  EXPECT_THAT(ArgumentErrorMessage(
                  [&] { GoldenSectionSearch(f, Golden(2.0, 1.0, 1e-3)); }),
              HasSubstr("upper = 1, expected > lower = 2"));
  EXPECT_THAT(ArgumentErrorMessage(
                  [&] { GoldenSectionSearch(f, Golden(0.0, 1.0, 0.0)); }),
              ContainsRegex("tolerance = 0, expected .*> 0"));
  EXPECT_THAT(ArgumentErrorMessage(
                  [&] { GoldenSectionSearch(f, Golden(0.0, 1.0, -1e-3)); }),
              HasSubstr("tolerance = -0.001"));
  EXPECT_THAT(ArgumentErrorMessage(
                  [&] { GoldenSectionSearch(f, Golden(0.0, 1.0, 1e-3, 2)); }),
              HasSubstr("max_evaluations = 2, expected >= 3"));
  EXPECT_THAT(ArgumentErrorMessage([&] {
                GoldenSectionSearch(
                    f, Golden(std::numeric_limits<double>::quiet_NaN(), 1.0,
                              1e-3));
              }),
              ContainsRegex("lower = -?nan, expected finite"));
  EXPECT_THAT(ArgumentErrorMessage(
                  [&] { GoldenSectionEvaluations(Golden(1.0, 1.0, 1e-3)); }),
              ContainsRegex("^GoldenSectionEvaluations: upper = 1"));
  std::string why;
  EXPECT_TRUE(Golden(0.0, 1.0, 1e-3).IsValid(&why));
  EXPECT_FALSE(Golden(0.0, 1.0, 1e-3, 0).IsValid(nullptr));
}

TEST(GoldenSectionSearchTest, ExceptionsFromTheCostPropagate) {
  int calls = 0;
  const auto f = [&calls](double x) -> double {
    if (++calls == 4) throw CostError("simulation failed");
    return x * x;
  };
  EXPECT_THROW(GoldenSectionSearch(f, Golden(-1.0, 1.0, 1e-6)), CostError);
  EXPECT_EQ(calls, 4);
}

// ---- NLopt --------------------------------------------------------------

double Bowl(const std::vector<double>& x) {
  return 3.0 * (x[0] - 0.3) * (x[0] - 0.3) + (x[1] + 0.7) * (x[1] + 0.7) + 2.0;
}

NloptOptions Box2(NloptAlgorithm a, int max_evaluations = 200) {
  NloptOptions o;
  o.algorithm = a;
  o.lower = {-2.0, -2.0};
  o.upper = {2.0, 2.0};
  o.max_evaluations = max_evaluations;
  return o;
}

const std::vector<NloptAlgorithm> kAllAlgorithms = {
    NloptAlgorithm::kBobyqa,  NloptAlgorithm::kSbplx,
    NloptAlgorithm::kNelderMead, NloptAlgorithm::kCobyla,
    NloptAlgorithm::kDirect,  NloptAlgorithm::kDirectL,
    NloptAlgorithm::kCrs2};

TEST(NloptAlgorithmTest, NamesRoundTrip) {
  for (NloptAlgorithm a : kAllAlgorithms) {
    const auto parsed = ParseNloptAlgorithm(NloptAlgorithmName(a));
    ASSERT_TRUE(parsed.has_value()) << NloptAlgorithmName(a);
    EXPECT_EQ(*parsed, a);
  }
  EXPECT_EQ(ParseNloptAlgorithm("direct_l"), NloptAlgorithm::kDirectL);
  EXPECT_EQ(ParseNloptAlgorithm("neldermead"), NloptAlgorithm::kNelderMead);
  EXPECT_FALSE(ParseNloptAlgorithm("newuoa").has_value());
  EXPECT_FALSE(ParseNloptAlgorithm("").has_value());
  EXPECT_FALSE(ParseNloptAlgorithm("BOBYQA").has_value());
}

TEST(NloptAlgorithmTest, GlobalMethods) {
  EXPECT_TRUE(IsGlobal(NloptAlgorithm::kDirect));
  EXPECT_TRUE(IsGlobal(NloptAlgorithm::kDirectL));
  EXPECT_TRUE(IsGlobal(NloptAlgorithm::kCrs2));
  EXPECT_FALSE(IsGlobal(NloptAlgorithm::kBobyqa));
  EXPECT_FALSE(IsGlobal(NloptAlgorithm::kSbplx));
  EXPECT_FALSE(IsGlobal(NloptAlgorithm::kNelderMead));
  EXPECT_FALSE(IsGlobal(NloptAlgorithm::kCobyla));
}

TEST(NloptMinimizeTest, LocalMethodsFindTheBowlMinimum) {
  for (NloptAlgorithm a : {NloptAlgorithm::kBobyqa, NloptAlgorithm::kSbplx}) {
    SCOPED_TRACE(NloptAlgorithmName(a));
    NloptOptions o = Box2(a, 500);
    o.xtol_rel = 1e-6;
    const NloptResult r = NloptMinimize(Bowl, o);
    EXPECT_TRUE(r.success) << r.termination;
    ASSERT_EQ(r.x_best.size(), 2u);
    EXPECT_NEAR(r.x_best[0], 0.3, 1e-3);
    EXPECT_NEAR(r.x_best[1], -0.7, 1e-3);
    EXPECT_NEAR(r.f_best, 2.0, 1e-5);
    EXPECT_EQ(r.evaluations, static_cast<int>(r.evaluated.size()));
    EXPECT_LE(r.evaluations, 500);
    EXPECT_EQ(r.nonfinite, 0);
    for (const auto& [x, v] : r.evaluated) EXPECT_LE(r.f_best, v);
  }
}

TEST(NloptMinimizeTest, DirectFindsTheBowlMinimum) {
  NloptOptions o = Box2(NloptAlgorithm::kDirect, 2000);
  o.xtol_rel = 0.0;
  const NloptResult r = NloptMinimize(Bowl, o);
  EXPECT_TRUE(r.success) << r.termination;
  EXPECT_NEAR(r.x_best[0], 0.3, 1e-2);
  EXPECT_NEAR(r.x_best[1], -0.7, 1e-2);
  EXPECT_LE(r.evaluations, 2000);
}

TEST(NloptMinimizeTest, EveryMethodGetsCloseToTheBowlMinimum) {
  for (NloptAlgorithm a : kAllAlgorithms) {
    SCOPED_TRACE(NloptAlgorithmName(a));
    NloptOptions o = Box2(a, 2000);
    o.xtol_rel = 1e-8;
    const NloptResult r = NloptMinimize(Bowl, o);
    EXPECT_TRUE(r.success) << r.termination;
    EXPECT_NEAR(r.x_best[0], 0.3, 2e-2);
    EXPECT_NEAR(r.x_best[1], -0.7, 2e-2);
  }
}

TEST(NloptMinimizeTest, BobyqaWorksInOneDimension) {
  NloptOptions o;
  o.algorithm = NloptAlgorithm::kBobyqa;
  o.lower = {-2.0};
  o.upper = {2.0};
  const NloptResult r = NloptMinimize(
      [](const std::vector<double>& x) {
        return (x[0] - 0.3) * (x[0] - 0.3) + 1.0;
      },
      o);
  EXPECT_TRUE(r.success) << r.termination;
  ASSERT_EQ(r.x_best.size(), 1u);
  EXPECT_NEAR(r.x_best[0], 0.3, 1e-4);
}

TEST(NloptMinimizeTest, BoundsAreRespected) {
  // Unconstrained optimum (3, -3) lies outside [-2, 2]^2: the corner wins.
  const auto outside = [](const std::vector<double>& x) {
    return (x[0] - 3.0) * (x[0] - 3.0) + (x[1] + 3.0) * (x[1] + 3.0);
  };
  for (NloptAlgorithm a : kAllAlgorithms) {
    SCOPED_TRACE(NloptAlgorithmName(a));
    const NloptResult r = NloptMinimize(outside, Box2(a, 1000));
    for (const auto& [x, v] : r.evaluated) {
      EXPECT_GE(x[0], -2.0);
      EXPECT_LE(x[0], 2.0);
      EXPECT_GE(x[1], -2.0);
      EXPECT_LE(x[1], 2.0);
    }
    if (!IsGlobal(a)) {
      EXPECT_NEAR(r.x_best[0], 2.0, 1e-3);
      EXPECT_NEAR(r.x_best[1], -2.0, 1e-3);
    }
  }
}

TEST(NloptMinimizeTest, NonFiniteValuesAreReplacedAndCounted) {
  // A "failed run" (NaN) wherever x > 1; local methods start at (0.9, 0) so
  // that their first steps (0.4) fall into it.
  const auto f = [](const std::vector<double>& x) {
    return x[0] > 1.0 ? std::numeric_limits<double>::quiet_NaN() : Bowl(x);
  };
  for (NloptAlgorithm a : kAllAlgorithms) {
    SCOPED_TRACE(NloptAlgorithmName(a));
    NloptOptions o = Box2(a, 400);
    o.initial = {0.9, 0.0};
    const NloptResult r = NloptMinimize(f, o);
    EXPECT_GT(r.nonfinite, 0);
    int replaced = 0;
    for (const auto& [x, v] : r.evaluated) {
      EXPECT_TRUE(std::isfinite(v));
      if (x[0] > 1.0) {
        EXPECT_EQ(v, o.nonfinite_value);
        ++replaced;
      }
    }
    EXPECT_EQ(replaced, r.nonfinite);
    EXPECT_NEAR(r.x_best[0], 0.3, 2e-2);
    EXPECT_NEAR(r.x_best[1], -0.7, 2e-2);
  }
}

TEST(NloptMinimizeTest, LocalMethodStartedWhereEveryRunFailsStops) {
  // Every value near the start is replaced by the same nonfinite_value: a
  // flat plateau on which a local method stops; nothing better was seen.
  const auto f = [](const std::vector<double>& x) {
    return x[0] > 1.0 ? std::numeric_limits<double>::infinity() : Bowl(x);
  };
  NloptOptions o = Box2(NloptAlgorithm::kBobyqa, 400);
  o.initial = {1.5, 0.0};
  const NloptResult r = NloptMinimize(f, o);
  EXPECT_EQ(r.nonfinite, r.evaluations);
  EXPECT_EQ(r.f_best, o.nonfinite_value);
  EXPECT_EQ(r.x_best, o.initial);
}

TEST(NloptMinimizeTest, ExceptionsFromTheCostAreRethrown) {
  for (NloptAlgorithm a :
       {NloptAlgorithm::kBobyqa, NloptAlgorithm::kDirect,
        NloptAlgorithm::kCrs2}) {
    SCOPED_TRACE(NloptAlgorithmName(a));
    int calls = 0;
    const auto f = [&calls](const std::vector<double>& x) {
      if (++calls == 5) throw CostError("simulation diverged");
      return Bowl(x);
    };
    EXPECT_THROW(NloptMinimize(f, Box2(a)), CostError);
    EXPECT_EQ(calls, 5);  // NLopt stopped at once.
  }
  // An ArgumentError from the cost is rethrown as itself, not translated.
  const auto bad = [](const std::vector<double>&) -> double {
    throw ArgumentError("cost: bad parameter");
  };
  EXPECT_THAT(ArgumentErrorMessage(
                  [&] { NloptMinimize(bad, Box2(NloptAlgorithm::kSbplx)); }),
              HasSubstr("cost: bad parameter"));
}

TEST(NloptMinimizeTest, MaxEvaluationsIsAHardCap) {
  // CRS2's initial population in 2-D is larger than 15 points.
  for (NloptAlgorithm a : kAllAlgorithms) {
    SCOPED_TRACE(NloptAlgorithmName(a));
    int calls = 0;
    const auto f = [&calls](const std::vector<double>& x) {
      ++calls;
      return Bowl(x);
    };
    NloptOptions o = Box2(a, 15);
    o.xtol_rel = 0.0;
    const NloptResult r = NloptMinimize(f, o);
    EXPECT_EQ(calls, r.evaluations);
    EXPECT_LE(r.evaluations, 15);
    if (r.evaluations == 15) {
      EXPECT_TRUE(r.success);
      EXPECT_EQ(r.termination, "max evaluations");
    }
  }
}

TEST(NloptMinimizeTest, IsDeterministicIncludingSeededCrs2) {
  for (NloptAlgorithm a : kAllAlgorithms) {
    SCOPED_TRACE(NloptAlgorithmName(a));
    NloptOptions o = Box2(a, 300);
    o.seed = 42;
    const NloptResult r1 = NloptMinimize(Bowl, o);
    const NloptResult r2 = NloptMinimize(Bowl, o);
    EXPECT_EQ(r1.evaluated, r2.evaluated);
    EXPECT_EQ(r1.x_best, r2.x_best);
    EXPECT_EQ(r1.termination, r2.termination);
  }
  NloptOptions o = Box2(NloptAlgorithm::kCrs2, 300);
  o.seed = 1;
  const NloptResult s1 = NloptMinimize(Bowl, o);
  o.seed = 2;
  const NloptResult s2 = NloptMinimize(Bowl, o);
  EXPECT_NE(s1.evaluated, s2.evaluated);
}

TEST(NloptMinimizeTest, StartsLocalMethodsFromTheInitialPoint) {
  NloptOptions o = Box2(NloptAlgorithm::kBobyqa);
  o.initial = {-1.5, 1.0};
  const NloptResult r = NloptMinimize(Bowl, o);
  ASSERT_FALSE(r.evaluated.empty());
  EXPECT_EQ(r.evaluated.front().first, o.initial);
  // Without an initial point the box centre is the start.
  o.initial.clear();
  const NloptResult c = NloptMinimize(Bowl, o);
  EXPECT_EQ(c.evaluated.front().first, (std::vector<double>{0.0, 0.0}));
}

TEST(NloptMinimizeTest, InvalidOptionsThrowNamingTheField) {
  NloptOptions o = Box2(NloptAlgorithm::kBobyqa);
  const auto message = [](const NloptOptions& opts) {
    return ArgumentErrorMessage([&] { NloptMinimize(Bowl, opts); });
  };
  NloptOptions empty = o;
  empty.lower.clear();
  empty.upper.clear();
  EXPECT_THAT(message(empty), HasSubstr("lower has size 0, expected >= 1"));
  NloptOptions sizes = o;
  sizes.upper = {1.0, 1.0, 1.0};
  EXPECT_THAT(message(sizes), HasSubstr("upper has size 3"));
  NloptOptions order = o;
  order.upper[1] = -2.0;
  EXPECT_THAT(message(order),
              HasSubstr("upper[1] = -2, expected > lower[1] = -2"));
  NloptOptions start = o;
  start.initial = {0.0, 2.5};
  EXPECT_THAT(message(start),
              ContainsRegex("initial\\[1\\] = 2.5, expected in"));
  NloptOptions evals = o;
  evals.max_evaluations = 0;
  EXPECT_THAT(message(evals), HasSubstr("max_evaluations = 0, expected >= 1"));
  NloptOptions xtol = o;
  xtol.xtol_rel = -1.0;
  EXPECT_THAT(message(xtol), HasSubstr("xtol_rel = -1"));
  NloptOptions nonfinite = o;
  nonfinite.nonfinite_value = std::numeric_limits<double>::infinity();
  EXPECT_THAT(message(nonfinite), HasSubstr("nonfinite_value = inf"));
  EXPECT_TRUE(o.IsValid(nullptr));
}

}  // namespace
}  // namespace furrow
