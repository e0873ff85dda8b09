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
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "furrow/control/mission_controller.h"
#include "furrow/deploy/controller_node.h"
#include "furrow/lcm/contract_messages.h"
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
// the first 3 steps), encoder counts and an IMU yaw rate for the EKF, and
// arm joint encoders every other step (no controller reads them yet; they
// travel all the same).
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
  m.arm.valid = true;
  m.arm.stamp_ns = t - t % (2 * kPeriodNs);
  m.arm.seq = k / 2;
  m.arm.arm_a_q1 = 0.001 * (k / 2);
  m.arm.arm_a_q2 = -0.01 * (k / 2);
  m.arm.arm_b_q1 = -0.0;
  m.arm.arm_b_q2 = std::sin(0.1 * (k / 2));
  return m;
}

bool SameBits(const Controlled& a, const Controlled& b) {
  static_assert(sizeof(Controlled) == 10 * sizeof(double));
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

// A stand-in controller on the bridge that rebuilds the monitored stream
// and answers every tick with arm joint demands made of the arm encoders
// it received (and bit patterns a conversion could lose: -0.0, a
// subnormal, an infinity): the simulator's side gets exactly those
// commands, and the controller exactly the arm part that was sent.
TEST(RemoteMissionArmTest, ArmEncodersAndArmCommandsTravelBitForBit) {
  LcmBridge bridge("memq://");
  const ContractChannels ch;
  MonitoredAssembler assembler;
  SubscribeMonitored(&bridge, &assembler, ch);
  std::vector<ArmMeasurement> seen;
  int arm_messages = 0;
  bridge.Subscribe<furrow_lcm::arm_t>(
      ch.arm, [&](const furrow_lcm::arm_t&) { ++arm_messages; });
  auto demands = [](const ArmMeasurement& a, long tick) {
    Controlled c;
    c.speed_cmd_mps = 0.1;
    c.arm_a_q1_cmd = a.arm_a_q1 + 0.5;
    c.arm_a_q2_cmd = tick % 3 == 0 ? -0.0 : a.arm_a_q2;
    c.arm_b_q1_cmd = std::numeric_limits<double>::denorm_min() *
                     static_cast<double>(tick);
    c.arm_b_q2_cmd = tick % 5 == 0 ? -std::numeric_limits<double>::infinity()
                                   : a.arm_b_q2;
    return c;
  };
  bridge.Subscribe<furrow_lcm::control_tick_t>(
      ch.tick, [&](const furrow_lcm::control_tick_t& tk) {
        if (tk.tick < 0) return;  // a new run
        seen.push_back(assembler.monitored().arm);
        bridge.Publish(ch.command, ToMessage(demands(seen.back(), tk.tick),
                                             tk.tick, tk.t_ns));
      });
  RemoteMissionOptions ro;
  ro.lockstep = true;
  RemoteMission remote(&bridge, nullptr, ro);
  constexpr int kSteps = 40;
  for (int k = 0; k < kSteps; ++k) {
    const TimeNs t = k * kPeriodNs;
    const Monitored m = MonitoredAt(k, t);
    Controlled c;
    remote.Step(t, m, &c);
    ASSERT_FALSE(remote.failed()) << remote.failure_message();
    ASSERT_EQ(seen.size(), static_cast<std::size_t>(k + 1));
    ASSERT_TRUE(SameFields<furrow_lcm::arm_t>(seen.back(), m.arm))
        << "step " << k;
    ASSERT_TRUE(SameBits(c, demands(m.arm, k))) << "step " << k;
    ASSERT_TRUE(SameBits(assembler.monitored(), m)) << "step " << k;
  }
  // The arm part changed every other step: only those steps sent it.
  EXPECT_EQ(arm_messages, kSteps / 2);
  EXPECT_EQ(bridge.decode_failures(), 0);
}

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
