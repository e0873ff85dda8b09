// RemoteMission, the simulator's stand-in for a controller elsewhere, on
// its own: stepped by hand (no scenario run) on hand-made monitored values
// against a lockstep ControllerNode on the same in-process LCM bridge
// (memq://, one thread), its commands (and estimates) against an
// in-process MissionController fed the same values; and a controller that
// stops answering.
#include "furrow/deploy/software_in_the_loop.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>

#include "furrow/control/mission_controller.h"
#include "furrow/deploy/controller_node.h"
#include "furrow/lcm/lcm_bridge.h"

namespace furrow {
namespace {

constexpr TimeNs kPeriodNs = 50 * kNsPerMs;

// A short straight route from (0, 0) to (3, 0).
MissionConfig ShortMission(ControllerKind kind) {
  MissionConfig c;
  c.kind = kind;
  c.waypoints = {Vec2(0.0, 0.0), Vec2(3.0, 0.0)};
  c.control_period_ns = kPeriodNs;
  c.tracker.cruise_speed_mps = 0.4;
  c.tracker.goal_tolerance_m = 0.05;
  c.max_accel_mps2 = 0.5;
  c.localization.initial_pose = Pose2{0.05, 0.1, 0.02};
  return c;
}

// Step k's monitored values: a pose weaving along the route (invalid for
// the first 3 steps), encoder counts and an IMU yaw rate for the EKF.
Monitored MonitoredAt(int k, TimeNs t) {
  Monitored m;
  if (k >= 3) {
    m.pose = PoseMeasurement{t, true, 0.02 * k, 0.15 * std::sin(0.1 * k),
                             0.05 * std::cos(0.2 * k)};
  }
  m.encoders.valid = true;
  m.encoders.stamp_ns = t;
  m.encoders.seq = k;
  m.encoders.rear_left_count = 16 * k;
  m.encoders.rear_right_count = 17 * k;
  m.imu.valid = true;
  m.imu.stamp_ns = t;
  m.imu.seq = k;
  m.imu.yaw_rate_radps = 0.03 * std::sin(0.05 * k);
  return m;
}

bool SameBits(const Controlled& a, const Controlled& b) {
  static_assert(sizeof(Controlled) == 6 * sizeof(double));
  return std::memcmp(&a, &b, sizeof(Controlled)) == 0;
}

class RemoteMissionTest : public ::testing::TestWithParam<ControllerKind> {};

// Tick by tick the remote commands equal the in-process controller's bit
// for bit, and so does done(); for the EKF kind, the estimate the remote
// side receives is the in-process controller's too. Every tick is answered,
// and the node steps the mission once per tick.
TEST_P(RemoteMissionTest, ReproducesTheInProcessControllerBitForBit) {
  const MissionConfig cfg = ShortMission(GetParam());
  const bool ekf = cfg.kind == ControllerKind::kEkfHeadingError;
  LcmBridge bridge("memq://");
  ControllerNodeOptions no;
  no.lockstep = true;
  no.watchdog_max_age_s = 0.0;
  ControllerNode node(&bridge, nullptr, cfg, no);
  RemoteMissionOptions ro;
  ro.lockstep = true;
  ro.expect_estimate = ekf;
  RemoteMission remote(&bridge, nullptr, ro);
  MissionController local(cfg);

  Controlled c_remote, c_local;
  constexpr int kSteps = 200;  // past the route's end at 0.02 m a step
  int done_at = -1;
  double max_speed = 0.0, max_steer = 0.0;
  for (int k = 0; k < kSteps; ++k) {
    const TimeNs t = k * kPeriodNs;
    const Monitored m = MonitoredAt(k, t);
    remote.Step(t, m, &c_remote);
    local.Step(t, m, &c_local);
    ASSERT_FALSE(remote.failed()) << remote.failure_message();
    ASSERT_TRUE(SameBits(c_remote, c_local))
        << "step " << k << ": speed " << c_remote.speed_cmd_mps << " vs "
        << c_local.speed_cmd_mps << ", steer " << c_remote.steer_cmd_rad
        << " vs " << c_local.steer_cmd_rad;
    ASSERT_EQ(remote.done(), local.done()) << "step " << k;
    if (ekf) {
      const MissionReport a = remote.report(), b = local.report();
      ASSERT_TRUE(a.has_estimate);
      ASSERT_EQ(std::memcmp(&a.estimate, &b.estimate, sizeof(Pose2)), 0)
          << "step " << k;
    }
    if (done_at < 0 && local.done()) done_at = k;
    max_speed = std::max(max_speed, c_local.speed_cmd_mps);
    max_steer = std::max(max_steer, std::fabs(c_local.steer_cmd_rad));
  }
  // The run reached the route's end, and the commands were not trivial.
  EXPECT_GT(done_at, 100);
  EXPECT_GT(max_speed, 0.1);
  EXPECT_GT(max_steer, 0.01);
  EXPECT_EQ(remote.stats().ticks, kSteps);
  EXPECT_GE(remote.stats().commands, kSteps);
  EXPECT_EQ(node.stats().mission_steps, kSteps);
  EXPECT_EQ(node.stats().decode_failures, 0);
  if (ekf) {
    EXPECT_GE(remote.stats().estimates, kSteps);
  }
  EXPECT_TRUE(remote.warnings().empty());
  EXPECT_FALSE(remote.timed_out());
}

INSTANTIATE_TEST_SUITE_P(
    Kinds, RemoteMissionTest,
    ::testing::Values(ControllerKind::kHeadingError,
                      ControllerKind::kEkfHeadingError,
                      ControllerKind::kPathTracker),
    [](const ::testing::TestParamInfo<ControllerKind>& param) {
      return std::string(ControllerKindName(param.param));
    });

// The controller answers five ticks and then goes away: the sixth tick
// (number 5) is not answered within timeout_s, so the mission has failed
// (and is done, so a run ends there) with a message naming the tick, and
// the command is the safe stop (speed 0, the steer kept).
TEST(RemoteMissionFailureTest, AControllerThatStopsAnsweringFailsTheMission) {
  const MissionConfig cfg = ShortMission(ControllerKind::kPathTracker);
  LcmBridge bridge("memq://");
  ControllerNodeOptions no;
  no.lockstep = true;
  no.watchdog_max_age_s = 0.0;
  auto node = std::make_unique<ControllerNode>(&bridge, nullptr, cfg, no);
  RemoteMissionOptions ro;
  ro.timeout_s = 0.2;
  ro.resend_s = 0.05;
  RemoteMission remote(&bridge, nullptr, ro);
  Controlled c;
  for (int k = 0; k < 5; ++k) {
    remote.Step(k * kPeriodNs, MonitoredAt(k + 3, k * kPeriodNs), &c);
    ASSERT_FALSE(remote.failed()) << remote.failure_message();
  }
  ASSERT_GT(c.speed_cmd_mps, 0.0);
  const double steer = c.steer_cmd_rad;
  node.reset();  // the controller stops answering
  c.dispense_rate_kgps = 0.1;
  remote.Step(5 * kPeriodNs, MonitoredAt(8, 5 * kPeriodNs), &c);
  EXPECT_TRUE(remote.failed());
  EXPECT_TRUE(remote.timed_out());
  EXPECT_TRUE(remote.done());
  const std::string msg = remote.failure_message();
  EXPECT_EQ(msg, remote.message());
  EXPECT_NE(msg.find("did not answer control tick 5"), std::string::npos) << msg;
  EXPECT_NE(msg.find("the last answered tick 4"), std::string::npos) << msg;
  EXPECT_EQ(c.speed_cmd_mps, 0.0);
  EXPECT_EQ(c.dispense_rate_kgps, 0.0);
  EXPECT_EQ(c.steer_cmd_rad, steer);
}

}  // namespace
}  // namespace furrow
