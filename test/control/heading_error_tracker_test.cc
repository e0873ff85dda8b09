// Method 1 path tracker and the route manager's preconditions.
#include "furrow/control/heading_error_tracker.h"

#include <gtest/gtest.h>

#include <cmath>

#include "furrow/core/angles.h"
#include "furrow/core/error.h"

namespace furrow {
namespace {

Monitored PoseAt(double x, double y, double yaw) {
  Monitored m;
  m.pose.valid = true;
  m.pose.x_m = x;
  m.pose.y_m = y;
  m.pose.yaw_rad = yaw;
  return m;
}

HeadingErrorTrackerParams Params() {
  HeadingErrorTrackerParams p;
  p.lookahead_m = 0.3;
  p.heading_gain = 2.0;
  p.steer_max_rad = 0.5;
  p.cruise_speed_mps = 0.2;
  p.goal_tolerance_m = 0.05;
  return p;
}

TEST(RouteManagerTest, AdvancingAnExhaustedRouteIsAnError) {
  RouteManager r({Vec2(0, 0), Vec2(1, 0)});
  EXPECT_FALSE(r.is_last());
  r.Advance();
  EXPECT_TRUE(r.is_last());
  try {
    r.Advance();
    FAIL() << "expected ArgumentError";
  } catch (const ArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("exhausted"), std::string::npos);
  }
  EXPECT_THROW(RouteManager({Vec2(0, 0)}), ArgumentError);
}

// The steer command is K times the heading error to the target waypoint,
// clamped to the limit; the sign follows ISO 8855 (+ = left).
TEST(HeadingErrorTrackerTest, SteerIsGainTimesHeadingError) {
  HeadingErrorTracker t(Params(), {Vec2(0, 0), Vec2(10, 1), Vec2(20, 1)});
  Controlled c;
  // At the origin heading +x; the target (0,0) is within l_d, so the tracker
  // advances to (10, 1): error atan2(1, 10).
  t.Step(PoseAt(0, 0, 0), &c);
  EXPECT_EQ(t.route().index(), 1u);
  EXPECT_NEAR(c.steer_cmd_rad, 2.0 * std::atan2(1.0, 10.0), 1e-12);
  EXPECT_DOUBLE_EQ(c.speed_cmd_mps, 0.2);
  // Heading well to the left of the target: steer right, clamped.
  t.Step(PoseAt(0, 0, 1.0), &c);
  EXPECT_DOUBLE_EQ(c.steer_cmd_rad, -0.5);
  // Wrapping: heading just below +pi with the target behind-left.
  HeadingErrorTracker back(Params(), {Vec2(0, 0), Vec2(-10, -0.1)});
  back.Step(PoseAt(0, 0, kPi - 0.001), &c);
  EXPECT_NEAR(WrapToPi(std::atan2(-0.1, -10.0) - (kPi - 0.001)),
              back.heading_error_rad(), 1e-12);
  EXPECT_LT(std::fabs(back.heading_error_rad()), 0.02);
}

TEST(HeadingErrorTrackerTest, CompletesAtTheLastWaypointAndStops) {
  HeadingErrorTracker t(Params(), {Vec2(0, 0), Vec2(1, 0)});
  Controlled c;
  t.Step(PoseAt(0.5, 0, 0), &c);
  EXPECT_FALSE(t.done());
  t.Step(PoseAt(0.97, 0.01, 0), &c);  // within the goal tolerance
  EXPECT_TRUE(t.done());
  EXPECT_DOUBLE_EQ(c.speed_cmd_mps, 0.0);
  // Passing the end outside the tolerance also completes (no circling back).
  HeadingErrorTracker u(Params(), {Vec2(0, 0), Vec2(1, 0)});
  u.Step(PoseAt(1.02, 0.2, 0), &c);
  EXPECT_TRUE(u.done());
}

TEST(HeadingErrorTrackerTest, NoValidPoseMeansStop) {
  HeadingErrorTracker t(Params(), {Vec2(0, 0), Vec2(5, 0)});
  Controlled c{1.0, 0.3};
  t.Step(Monitored{}, &c);
  EXPECT_DOUBLE_EQ(c.speed_cmd_mps, 0.0);
  EXPECT_DOUBLE_EQ(c.steer_cmd_rad, 0.0);
}

TEST(HeadingErrorTrackerTest, RejectsInvalidParameters) {
  auto p = Params();
  p.lookahead_m = -1;
  EXPECT_THROW(HeadingErrorTracker(p, {Vec2(0, 0), Vec2(1, 0)}), ArgumentError);
  p = Params();
  p.steer_max_rad = 2.0;
  std::string why;
  EXPECT_FALSE(p.IsValid(&why));
  EXPECT_NE(why.find("steer_max_rad"), std::string::npos);
}

}  // namespace
}  // namespace furrow
