// MissionController on tiny hand-built MissionConfigs, one kind at a time:
// its commands against the control laws written out by hand (method 1's
// heading error, the speed ramp a * T per step), its refusals, its end of
// route and hold, and the design parameters it declares.
#include "furrow/control/mission_controller.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "../argument_error_message.h"
#include "furrow/core/time.h"

namespace furrow {
namespace {

using ::testing::ContainsRegex;
using ::testing::HasSubstr;

constexpr TimeNs kPeriodNs = 50 * kNsPerMs;

// A straight route from (0, 0) to (10, 0).
MissionConfig StraightMission(ControllerKind kind) {
  MissionConfig c;
  c.kind = kind;
  c.waypoints = {Vec2(0.0, 0.0), Vec2(10.0, 0.0)};
  c.control_period_ns = kPeriodNs;
  c.tracker.lookahead_m = 0.3;
  c.tracker.heading_gain = 2.0;
  c.tracker.cruise_speed_mps = 0.2;
  c.tracker.goal_tolerance_m = 0.05;
  c.max_accel_mps2 = 0.5;
  c.tracker_method = TrackerMethod::kPurePursuit;
  return c;
}

Monitored PoseAt(TimeNs t, double x, double y, double yaw) {
  Monitored m;
  m.pose = PoseMeasurement{t, true, x, y, yaw};
  return m;
}

// Method 1 by hand at (0.5, 1) heading +x: the position projects onto the
// first segment beyond its start, so the first waypoint is passed and the
// target is (10, 0); e = atan2(-1, 9.5), steer = K e (inside the limit),
// speed = the cruise speed.
TEST(MissionControllerTest, HeadingErrorSteersByTheHandComputedLaw) {
  MissionController mc(StraightMission(ControllerKind::kHeadingError));
  EXPECT_EQ(mc.kind(), ControllerKind::kHeadingError);
  Controlled c;
  mc.Step(0, PoseAt(0, 0.5, 1.0, 0.0), &c);
  EXPECT_NEAR(c.steer_cmd_rad, 2.0 * std::atan2(-1.0, 9.5), 1e-12);
  EXPECT_DOUBLE_EQ(c.speed_cmd_mps, 0.2);
  EXPECT_FALSE(mc.done());
  EXPECT_EQ(mc.ekf(), nullptr);
  EXPECT_EQ(mc.sequencer(), nullptr);
  EXPECT_TRUE(mc.warnings().empty());
  EXPECT_FALSE(mc.report().has_estimate);
}

// The EKF kind steers on its estimate, not on the pose sensor: standing
// still with no sensor input the estimate stays at the configured initial
// pose (0.5, 1, 0), so the command is method 1's there whatever the pose
// sensor says (here (0.5, -1), which would steer the other way).
TEST(MissionControllerTest, EkfHeadingErrorSteersOnItsEstimateNotThePoseSensor) {
  MissionConfig cfg = StraightMission(ControllerKind::kEkfHeadingError);
  cfg.localization.initial_pose = Pose2{0.5, 1.0, 0.0};
  MissionController mc(cfg);
  ASSERT_NE(mc.ekf(), nullptr);
  EXPECT_EQ(mc.sequencer(), nullptr);
  Monitored m = PoseAt(0, 0.5, -1.0, 0.0);
  m.encoders.valid = true;
  Controlled c;
  mc.Step(0, m, &c);
  EXPECT_NEAR(c.steer_cmd_rad, 2.0 * std::atan2(-1.0, 9.5), 1e-12);
  EXPECT_DOUBLE_EQ(c.speed_cmd_mps, 0.2);
  const MissionReport r = mc.report();
  ASSERT_TRUE(r.has_estimate);
  EXPECT_DOUBLE_EQ(r.estimate.x_m, 0.5);
  EXPECT_DOUBLE_EQ(r.estimate.y_m, 1.0);
  EXPECT_DOUBLE_EQ(r.estimate.yaw_rad, 0.0);
  EXPECT_TRUE(mc.warnings().empty());
}

// kPathTracker on the line, on it and aligned: the speed ramps by
// max_accel * period per step from 0 up to the cruise speed and then
// stays there; the steer is 0 on the line.
TEST(MissionControllerTest, PathTrackerSpeedRampsByMaxAccelTimesPeriod) {
  const MissionConfig cfg = StraightMission(ControllerKind::kPathTracker);
  MissionController mc(cfg);
  const double step_mps = cfg.max_accel_mps2 * DurationSeconds(kPeriodNs);
  ASSERT_DOUBLE_EQ(step_mps, 0.025);
  Controlled c;
  for (int k = 1; k <= 12; ++k) {
    const TimeNs t = (k - 1) * kPeriodNs;
    mc.Step(t, PoseAt(t, 1.0 + 0.01 * k, 0.0, 0.0), &c);
    const double expected = std::min(0.2, k * step_mps);
    EXPECT_NEAR(c.speed_cmd_mps, expected, 1e-12) << "step " << k;
    EXPECT_NEAR(c.steer_cmd_rad, 0.0, 1e-12) << "step " << k;
  }
  EXPECT_DOUBLE_EQ(c.speed_cmd_mps, 0.2);
  EXPECT_FALSE(mc.done());
}

// Left of the line (y = +0.5) heading along it, every path tracker method
// steers right (negative), back towards the line.
TEST(MissionControllerTest, PathTrackerSteersBackTowardsTheLineForEachMethod) {
  for (TrackerMethod method :
       {TrackerMethod::kLateralError, TrackerMethod::kLineSegment,
        TrackerMethod::kPurePursuit, TrackerMethod::kStanley,
        TrackerMethod::kHeadingError}) {
    MissionConfig cfg = StraightMission(ControllerKind::kPathTracker);
    cfg.tracker_method = method;
    MissionController mc(cfg);
    Controlled c;
    mc.Step(0, PoseAt(0, 2.0, 0.5, 0.0), &c);
    EXPECT_LT(c.steer_cmd_rad, -1e-3) << "method " << static_cast<int>(method);
    EXPECT_GT(c.speed_cmd_mps, 0.0);
  }
}

// Within the goal tolerance of the route's end the path tracker is done
// and commands speed and steer 0 from then on.
TEST(MissionControllerTest, PathTrackerIsDoneAtTheRouteEnd) {
  MissionController mc(StraightMission(ControllerKind::kPathTracker));
  Controlled c;
  TimeNs t = 0;
  for (double x = 9.0; x < 9.9; x += 0.1, t += kPeriodNs) {
    mc.Step(t, PoseAt(t, x, 0.0, 0.0), &c);
    ASSERT_FALSE(mc.done()) << "at x = " << x;
  }
  EXPECT_GT(c.speed_cmd_mps, 0.0);
  mc.Step(t, PoseAt(t, 9.98, 0.01, 0.0), &c);
  EXPECT_TRUE(mc.done());
  EXPECT_EQ(c.speed_cmd_mps, 0.0);
  EXPECT_EQ(c.steer_cmd_rad, 0.0);
  // Once done it stays done, even if the pose moves back along the route.
  t += kPeriodNs;
  mc.Step(t, PoseAt(t, 9.5, 0.0, 0.0), &c);
  EXPECT_TRUE(mc.done());
  EXPECT_EQ(c.speed_cmd_mps, 0.0);
}

// The heading-error kind is done at the route's end too (method 1's goal
// tolerance), with a zero speed command.
TEST(MissionControllerTest, HeadingErrorIsDoneAtTheRouteEnd) {
  MissionController mc(StraightMission(ControllerKind::kHeadingError));
  Controlled c;
  mc.Step(0, PoseAt(0, 5.0, 0.0, 0.0), &c);
  EXPECT_FALSE(mc.done());
  mc.Step(kPeriodNs, PoseAt(kPeriodNs, 9.99, 0.0, 0.0), &c);
  EXPECT_TRUE(mc.done());
  EXPECT_EQ(c.speed_cmd_mps, 0.0);
}

// Hold() (a watchdog's safe stop) restarts the ramp from 0: the first step
// after it commands max_accel * period again, not the cruise speed.
TEST(MissionControllerTest, HoldRestartsThePathTrackerRampFromZero) {
  MissionController mc(StraightMission(ControllerKind::kPathTracker));
  Controlled c;
  TimeNs t = 0;
  for (int k = 0; k < 10; ++k, t += kPeriodNs) {
    mc.Step(t, PoseAt(t, 1.0, 0.0, 0.0), &c);
  }
  ASSERT_DOUBLE_EQ(c.speed_cmd_mps, 0.2);
  mc.Hold(t);
  t += kPeriodNs;
  mc.Step(t, PoseAt(t, 1.0, 0.0, 0.0), &c);
  EXPECT_NEAR(c.speed_cmd_mps, 0.025, 1e-12);
  t += kPeriodNs;
  mc.Step(t, PoseAt(t, 1.0, 0.0, 0.0), &c);
  EXPECT_NEAR(c.speed_cmd_mps, 0.05, 1e-12);
}

// Without a valid pose the pose-driven kinds command speed and steer 0
// (overwriting whatever the commands held), and are not done.
TEST(MissionControllerTest, InvalidPoseCommandsZeroSpeedAndSteer) {
  for (ControllerKind kind :
       {ControllerKind::kPathTracker, ControllerKind::kHeadingError}) {
    MissionController mc(StraightMission(kind));
    Controlled c;
    c.speed_cmd_mps = 0.7;
    c.steer_cmd_rad = 0.3;
    Monitored m = PoseAt(0, 1.0, 0.5, 0.0);
    m.pose.valid = false;
    mc.Step(0, m, &c);
    EXPECT_EQ(c.speed_cmd_mps, 0.0) << ControllerKindName(kind);
    EXPECT_EQ(c.steer_cmd_rad, 0.0) << ControllerKindName(kind);
    EXPECT_FALSE(mc.done()) << ControllerKindName(kind);
  }
}

// Fields the controller does not command keep their values (Step's
// contract): the path tracker writes speed and steer only.
TEST(MissionControllerTest, PathTrackerLeavesOtherCommandsAlone) {
  MissionController mc(StraightMission(ControllerKind::kPathTracker));
  Controlled c;
  c.dispense_rate_kgps = 0.125;
  c.drive_torque_cmd_nm = 3.5;
  mc.Step(0, PoseAt(0, 1.0, 0.0, 0.0), &c);
  EXPECT_EQ(c.dispense_rate_kgps, 0.125);
  EXPECT_EQ(c.drive_torque_cmd_nm, 3.5);
}

TEST(MissionControllerTest, PlaybackIsRefusedNamingTheControllerType) {
  const std::string msg = ArgumentErrorMessage([] {
    MissionController mc(StraightMission(ControllerKind::kPlayback));
  });
  EXPECT_THAT(msg, HasSubstr("playback"));
}

TEST(MissionControllerTest, NonPositiveControlPeriodIsRefusedNamingTheField) {
  for (TimeNs period : {TimeNs{0}, TimeNs{-kPeriodNs}}) {
    for (ControllerKind kind :
         {ControllerKind::kHeadingError, ControllerKind::kEkfHeadingError,
          ControllerKind::kPathTracker}) {
      MissionConfig cfg = StraightMission(kind);
      cfg.control_period_ns = period;
      const std::string msg =
          ArgumentErrorMessage([&cfg] { MissionController mc(cfg); });
      // The field and its offending value (0 s or -0.05 s), and the range.
      EXPECT_THAT(msg, ContainsRegex(period == 0
                                         ? "control_period_s = 0.*expected > 0"
                                         : "control_period_s = -0\\.05.*expected > 0"))
          << ControllerKindName(kind) << " with period " << period << " ns";
    }
  }
}

// The documented names per kind (mission_controller.h), with the values
// of the configuration; the period in seconds.
TEST(MissionControllerTest, AddDesignParametersListsTheDocumentedNamesPerKind) {
  auto names = [](const DesignParameters& d) {
    std::vector<std::string> n;
    for (const auto& [k, v] : d.values()) n.push_back(k);
    return n;
  };
  MissionConfig cfg = StraightMission(ControllerKind::kPathTracker);
  cfg.control_period_ns = 40 * kNsPerMs;
  cfg.tracker_params.lookahead_m = 0.7;
  cfg.tracker_params.lookahead_time_s = 1.5;
  cfg.tracker.cruise_speed_mps = 0.3;
  cfg.tracker.lookahead_m = 0.9;  // method 1's, not the path tracker's
  cfg.tracker.heading_gain = 2.5;
  {
    DesignParameters d;
    AddDesignParameters(cfg, &d);
    EXPECT_EQ(names(d),
              (std::vector<std::string>{"control_period_s", "cruise_speed_mps",
                                        "lookahead_m", "lookahead_time_s"}));
    EXPECT_EQ(d.Get("lookahead_m"), 0.7);
    EXPECT_EQ(d.Get("lookahead_time_s"), 1.5);
    EXPECT_EQ(d.Get("cruise_speed_mps"), 0.3);
    EXPECT_DOUBLE_EQ(d.Get("control_period_s"), 0.04);
  }
  for (ControllerKind kind :
       {ControllerKind::kHeadingError, ControllerKind::kEkfHeadingError}) {
    cfg.kind = kind;
    DesignParameters d;
    AddDesignParameters(cfg, &d);
    EXPECT_EQ(names(d),
              (std::vector<std::string>{"control_period_s", "cruise_speed_mps",
                                        "heading_gain", "lookahead_m"}))
        << ControllerKindName(kind);
    EXPECT_EQ(d.Get("lookahead_m"), 0.9);
    EXPECT_EQ(d.Get("heading_gain"), 2.5);
    EXPECT_EQ(d.Get("cruise_speed_mps"), 0.3);
    EXPECT_DOUBLE_EQ(d.Get("control_period_s"), 0.04);
  }
  cfg.kind = ControllerKind::kPlayback;
  DesignParameters d;
  AddDesignParameters(cfg, &d);
  EXPECT_TRUE(d.values().empty());
}

TEST(MissionControllerTest, KindNamesAreTheDocumentedOnes) {
  EXPECT_STREQ(ControllerKindName(ControllerKind::kHeadingError), "heading_error");
  EXPECT_STREQ(ControllerKindName(ControllerKind::kPlayback), "playback");
  EXPECT_STREQ(ControllerKindName(ControllerKind::kEkfHeadingError),
               "ekf_heading_error");
  EXPECT_STREQ(ControllerKindName(ControllerKind::kPathTracker), "path_tracker");
}

}  // namespace
}  // namespace furrow
