// Tests of ComparePaths against references computed independently in the
// test: exact offsets on a straight line, the chord (sagitta) bound of linear
// interpolation on a circle, heading wrap across +-pi, the span and skipped
// points, and the argument checks.

#include "furrow/sim/path_comparison.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "furrow/core/angles.h"
#include "furrow/core/error.h"
#include "../argument_error_message.h"

namespace furrow {
namespace {

using ::testing::HasSubstr;

TraceRow Row(double t, double x, double y, double yaw = 0.0) {
  TraceRow r{};
  r.t_s = t;
  r.x_m = x;
  r.y_m = y;
  r.yaw_rad = yaw;
  return r;
}

void Add(RecordedPath* p, double t, double x, double y) {
  p->t_s.push_back(t);
  p->x_m.push_back(x);
  p->y_m.push_back(y);
}

// Irregular, strictly increasing recording times: steps in
// [0.0731 - 0.04, 0.0731 + 0.04] s.
double IrregularTime(int k) {
  return 0.01 + 0.0731 * k + 0.02 * std::sin(1.7 * k);
}

// ---------------------------------------------------------------------------
// Straight line: a constant lateral offset is reported exactly.

TEST(ComparePathsTest, StraightLineWithLateralOffsetGivesTheOffset) {
  const double heading = DegToRad(30.0);
  const double v = 0.5;  // m/s
  const double c = std::cos(heading), s = std::sin(heading);
  std::vector<TraceRow> trace;
  for (int i = 0; i <= 200; ++i) {  // 20 Hz, 0..10 s
    const double t = 0.05 * i;
    trace.push_back(Row(t, 1.0 + v * t * c, 2.0 + v * t * s, heading));
  }
  // The recording is 0.1 m to the left (normal (-s, c)) at irregular times.
  RecordedPath rec;
  int n = 0;
  for (int k = 0; IrregularTime(k) <= 10.0; ++k, ++n) {
    const double t = IrregularTime(k);
    Add(&rec, t, 1.0 + v * t * c - 0.1 * s, 2.0 + v * t * s + 0.1 * c);
  }
  ASSERT_GT(n, 100);

  const PathComparison r = ComparePaths(trace, rec);
  EXPECT_EQ(r.samples, n);
  EXPECT_EQ(r.skipped, 0);
  EXPECT_NEAR(r.mean_position_error_m, 0.1, 1e-12);
  EXPECT_NEAR(r.rms_position_error_m, 0.1, 1e-12);
  EXPECT_NEAR(r.max_position_error_m, 0.1, 1e-12);
  EXPECT_FALSE(r.has_heading);
  EXPECT_EQ(r.final_heading_error_rad, 0.0);
}

// ---------------------------------------------------------------------------
// Circle: the only error is linear interpolation between trace rows, which
// is at most the sagitta R (1 - cos(dtheta / 2)) of one trace step.

struct Circle {
  double radius_m = 5.0;
  double rate_radps = 0.2;
  double ThetaAt(double t) const { return rate_radps * t; }
  double X(double t) const { return radius_m * std::cos(ThetaAt(t)); }
  double Y(double t) const { return radius_m * std::sin(ThetaAt(t)); }
  // Heading of counter-clockwise travel, wrapped as a simulator reports it.
  double Yaw(double t) const { return WrapToPi(ThetaAt(t) + kPi / 2.0); }
};

std::vector<TraceRow> CircleTrace(const Circle& c, double dt, int steps) {
  std::vector<TraceRow> trace;
  for (int i = 0; i <= steps; ++i) {
    const double t = dt * i;
    trace.push_back(Row(t, c.X(t), c.Y(t), c.Yaw(t)));
  }
  return trace;
}

TEST(ComparePathsTest, CircleAtIrregularTimesIsWithinTheChordBound) {
  const Circle circle;
  const double dt = 0.05;  // 20 Hz
  const std::vector<TraceRow> trace = CircleTrace(circle, dt, 400);  // 20 s
  const double dtheta = circle.rate_radps * dt;
  const double bound = circle.radius_m * (1.0 - std::cos(dtheta / 2.0));

  RecordedPath rec;
  for (int k = 0; IrregularTime(k) <= 20.0; ++k) {
    const double t = IrregularTime(k);
    Add(&rec, t, circle.X(t), circle.Y(t));
    rec.yaw_rad.push_back(circle.Yaw(t));
  }
  // The heading passes +pi (theta = pi/2 at t = 7.85 s) inside the span.
  ASSERT_GT(rec.t_s.back(), 8.0);

  const PathComparison r = ComparePaths(trace, rec);
  EXPECT_EQ(r.samples, static_cast<long>(rec.t_s.size()));
  EXPECT_EQ(r.skipped, 0);
  EXPECT_LE(r.max_position_error_m, bound + 1e-12);
  EXPECT_LE(r.rms_position_error_m, r.max_position_error_m);
  EXPECT_LE(r.mean_position_error_m, r.rms_position_error_m);
  // Irregular times fall inside the steps, so the error is not trivially 0.
  EXPECT_GT(r.max_position_error_m, 0.25 * bound);
  EXPECT_GT(r.mean_position_error_m, 0.0);
  // Yaw is linear in t, so interpolating the unwrapped angle is exact.
  EXPECT_TRUE(r.has_heading);
  EXPECT_NEAR(r.final_heading_error_rad, 0.0, 1e-9);
}

TEST(ComparePathsTest, CircleAtStepMidpointsReachesTheChordBoundExactly) {
  // At the middle of a step the chord's midpoint lies R cos(dtheta/2) from
  // the centre on the radius through the arc's midpoint: error = sagitta.
  const Circle circle;
  const double dt = 0.05;
  const std::vector<TraceRow> trace = CircleTrace(circle, dt, 400);
  const double bound =
      circle.radius_m * (1.0 - std::cos(circle.rate_radps * dt / 2.0));
  RecordedPath rec;
  for (int i = 0; i < 400; i += 7) {
    const double t = dt * (i + 0.5);
    Add(&rec, t, circle.X(t), circle.Y(t));
  }
  const PathComparison r = ComparePaths(trace, rec);
  EXPECT_EQ(r.samples, static_cast<long>(rec.t_s.size()));
  EXPECT_NEAR(r.mean_position_error_m, bound, 1e-12);
  EXPECT_NEAR(r.rms_position_error_m, bound, 1e-12);
  EXPECT_NEAR(r.max_position_error_m, bound, 1e-12);
}

// ---------------------------------------------------------------------------
// Heading.

TEST(ComparePathsTest, HeadingErrorIsWrappedAcrossPi) {
  const std::vector<TraceRow> trace = {Row(0.0, 0.0, 0.0, 3.1),
                                       Row(1.0, 1.0, 0.0, 3.1)};
  RecordedPath rec;
  Add(&rec, 0.2, 0.2, 0.0);
  Add(&rec, 0.7, 0.7, 0.0);
  rec.yaw_rad = {0.0, -3.1};
  const PathComparison r = ComparePaths(trace, rec);
  ASSERT_TRUE(r.has_heading);
  // wrap(3.1 - (-3.1)) = 6.2 - 2 pi = -0.0831853..., not 6.2.
  EXPECT_NEAR(r.final_heading_error_rad, 6.2 - 2.0 * kPi, 1e-12);
  EXPECT_NEAR(std::abs(r.final_heading_error_rad), 0.0832, 1e-4);
}

TEST(ComparePathsTest, SimulatedYawIsInterpolatedTheShortWayAcrossPi) {
  // Wrapped yaw jumps from 3.1 to -3.1 between rows: the vehicle turned
  // 2 pi - 6.2 = 0.083 rad left through +pi, not 6.2 rad right.
  const std::vector<TraceRow> trace = {Row(0.0, 0.0, 0.0, 3.1),
                                       Row(1.0, 0.0, 0.0, -3.1)};
  RecordedPath rec;
  Add(&rec, 0.5, 0.0, 0.0);
  const double unwrapped_mid = 3.1 + 0.5 * (2.0 * kPi - 6.2);  // = pi
  rec.yaw_rad = {WrapToPi(unwrapped_mid)};
  const PathComparison r = ComparePaths(trace, rec);
  ASSERT_TRUE(r.has_heading);
  EXPECT_NEAR(r.final_heading_error_rad, 0.0, 1e-12);

  // A quarter of the way: unwrapped yaw 3.1 + 0.25 * 0.0832.
  RecordedPath quarter;
  Add(&quarter, 0.25, 0.0, 0.0);
  quarter.yaw_rad = {3.1};
  const PathComparison q = ComparePaths(trace, quarter);
  EXPECT_NEAR(q.final_heading_error_rad, 0.25 * (2.0 * kPi - 6.2), 1e-12);
}

TEST(ComparePathsTest, HeadingIsAbsentWhenNothingIsCompared) {
  const std::vector<TraceRow> trace = {Row(0.0, 0.0, 0.0), Row(1.0, 1.0, 0.0)};
  RecordedPath rec;
  Add(&rec, 2.0, 0.0, 0.0);
  rec.yaw_rad = {1.0};
  const PathComparison r = ComparePaths(trace, rec);
  EXPECT_EQ(r.samples, 0);
  EXPECT_EQ(r.skipped, 1);
  EXPECT_FALSE(r.has_heading);
  EXPECT_EQ(r.final_heading_error_rad, 0.0);
}

// ---------------------------------------------------------------------------
// Span, skipped points and statistics.

TEST(ComparePathsTest, PointsOutsideTheSimulatedSpanAreSkipped) {
  std::vector<TraceRow> trace;
  for (int i = 0; i <= 8; ++i) {  // t = 1 .. 5 s, x = t
    const double t = 1.0 + 0.5 * i;
    trace.push_back(Row(t, t, 0.0));
  }
  RecordedPath rec;
  Add(&rec, 0.5, 50.0, 50.0);  // before the span
  Add(&rec, 1.0, 1.0, 0.0);    // first trace time: compared
  Add(&rec, 3.25, 3.25, 0.0);
  Add(&rec, 5.0, 5.0, 0.0);    // last trace time: compared
  Add(&rec, 5.5, 90.0, 0.0);   // beyond the trace
  Add(&rec, 9.0, 90.0, 0.0);   // beyond the trace
  const PathComparison r = ComparePaths(trace, rec);
  EXPECT_EQ(r.samples, 3);
  EXPECT_EQ(r.skipped, 3);
  EXPECT_NEAR(r.max_position_error_m, 0.0, 1e-15);
  EXPECT_NEAR(r.mean_position_error_m, 0.0, 1e-15);
}

TEST(ComparePathsTest, StatisticsAndTimeOfTheMaximum) {
  std::vector<TraceRow> trace;
  for (int i = 0; i <= 100; ++i) trace.push_back(Row(0.1 * i, 0.1 * i, 0.0));
  // Offsets: 0.1 m (along y) everywhere, 0.4 m (along x) at t = 2.3 s.
  RecordedPath rec;
  const std::vector<double> times = {0.05, 1.0, 2.3, 4.44, 7.0, 9.99};
  for (double t : times) {
    if (t == 2.3) {
      Add(&rec, t, t + 0.4, 0.0);
    } else {
      Add(&rec, t, t, -0.1);
    }
  }
  const PathComparison r = ComparePaths(trace, rec);
  const double n = static_cast<double>(times.size());
  EXPECT_EQ(r.samples, 6);
  EXPECT_NEAR(r.mean_position_error_m, (5 * 0.1 + 0.4) / n, 1e-12);
  EXPECT_NEAR(r.rms_position_error_m, std::sqrt((5 * 0.01 + 0.16) / n),
              1e-12);
  EXPECT_NEAR(r.max_position_error_m, 0.4, 1e-12);
  EXPECT_EQ(r.max_error_time_s, 2.3);
}

TEST(ComparePathsTest, SingleRowTraceComparesOnlyItsTime) {
  const std::vector<TraceRow> trace = {Row(2.0, 3.0, 4.0, 0.5)};
  RecordedPath rec;
  Add(&rec, 1.0, 0.0, 0.0);
  Add(&rec, 2.0, 0.0, 0.0);  // 5 m from (3, 4)
  Add(&rec, 3.0, 0.0, 0.0);
  rec.yaw_rad = {0.0, 0.2, 0.0};
  const PathComparison r = ComparePaths(trace, rec);
  EXPECT_EQ(r.samples, 1);
  EXPECT_EQ(r.skipped, 2);
  EXPECT_DOUBLE_EQ(r.max_position_error_m, 5.0);
  EXPECT_DOUBLE_EQ(r.max_error_time_s, 2.0);
  EXPECT_NEAR(r.final_heading_error_rad, 0.3, 1e-15);
}

TEST(ComparePathsTest, EmptyRecordingComparesNothing) {
  const std::vector<TraceRow> trace = {Row(0.0, 0.0, 0.0), Row(1.0, 1.0, 0.0)};
  const PathComparison r = ComparePaths(trace, RecordedPath{});
  EXPECT_EQ(r.samples, 0);
  EXPECT_EQ(r.skipped, 0);
  EXPECT_EQ(r.mean_position_error_m, 0.0);
  EXPECT_EQ(r.rms_position_error_m, 0.0);
  EXPECT_EQ(r.max_position_error_m, 0.0);
  EXPECT_FALSE(r.has_heading);
}

// ---------------------------------------------------------------------------
// Argument checks.

TEST(ComparePathsTest, RejectsAnEmptyTrace) {
  RecordedPath rec;
  Add(&rec, 0.0, 0.0, 0.0);
  EXPECT_THAT(ArgumentErrorMessage([&] { ComparePaths({}, rec); }),
              HasSubstr("trace is empty"));
}

TEST(ComparePathsTest, RejectsTraceTimesNotIncreasing) {
  const std::vector<TraceRow> trace = {Row(0.0, 0, 0), Row(0.5, 0, 0),
                                       Row(0.5, 0, 0)};
  RecordedPath rec;
  Add(&rec, 0.1, 0.0, 0.0);
  EXPECT_THAT(ArgumentErrorMessage([&] { ComparePaths(trace, rec); }),
              HasSubstr("trace times are not strictly increasing: [2] = 0.5 "
                        "after [1] = 0.5"));
}

TEST(ComparePathsTest, RejectsRecordedTimesNotIncreasing) {
  const std::vector<TraceRow> trace = {Row(0.0, 0, 0), Row(1.0, 0, 0)};
  RecordedPath rec;
  Add(&rec, 0.5, 0.0, 0.0);
  Add(&rec, 0.25, 0.0, 0.0);
  EXPECT_THAT(ArgumentErrorMessage([&] { ComparePaths(trace, rec); }),
              HasSubstr("recorded times are not strictly increasing: [1] = "
                        "0.25 after [0] = 0.5"));
}

TEST(ComparePathsTest, RejectsNonFiniteTimes) {
  const std::vector<TraceRow> trace = {
      Row(0.0, 0, 0), Row(std::numeric_limits<double>::quiet_NaN(), 0, 0)};
  RecordedPath rec;
  Add(&rec, 0.5, 0.0, 0.0);
  EXPECT_THAT(ArgumentErrorMessage([&] { ComparePaths(trace, rec); }),
              HasSubstr("trace time [1] = nan is not finite"));
}

TEST(ComparePathsTest, RejectsRecordedArraysOfDifferentLengths) {
  const std::vector<TraceRow> trace = {Row(0.0, 0, 0), Row(1.0, 0, 0)};
  {
    RecordedPath rec;
    rec.t_s = {0.0, 0.5};
    rec.x_m = {0.0};
    rec.y_m = {0.0, 0.0};
    EXPECT_THAT(ArgumentErrorMessage([&] { ComparePaths(trace, rec); }),
                HasSubstr("differ in length: t_s 2, x_m 1, y_m 2"));
  }
  {
    RecordedPath rec;
    rec.t_s = {0.0, 0.5};
    rec.x_m = {0.0, 0.0};
    rec.y_m = {0.0, 0.0, 0.0};
    EXPECT_THAT(ArgumentErrorMessage([&] { ComparePaths(trace, rec); }),
                HasSubstr("y_m 3"));
  }
  {
    RecordedPath rec;
    rec.t_s = {0.0, 0.5};
    rec.x_m = {0.0, 0.0};
    rec.y_m = {0.0, 0.0};
    rec.yaw_rad = {0.0};
    EXPECT_THAT(ArgumentErrorMessage([&] { ComparePaths(trace, rec); }),
                HasSubstr("yaw_rad 1"));
  }
}

}  // namespace
}  // namespace furrow
