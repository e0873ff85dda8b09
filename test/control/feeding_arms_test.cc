// The feeding sequence with an arm (FeedingSequencer, furrow/control/
// feeding.h), on its own: the deploy in stages (lift, then reach, each
// stage waiting for the encoders), the retraction in the reverse order, and
// a row out of reach reported and skipped, never clamped.
#include <gtest/gtest.h>

#include <cmath>

#include "furrow/control/feeding.h"

namespace furrow {
namespace {

// A right-hand prismatic arm: lift (z, 0..0.8 m) then reach (-y, 0..0.6 m)
// from (1.05, -0.3, 0.5) in the URDF frame; outlet 0.15 m beyond the beam's
// joint and 0.25 m below it.
ArmChain Arm() {
  ArmChain c;
  c.name = "outlet_right";
  ArmJoint& lift = c.joints[0];
  lift.name = "lift";
  lift.type = ArmJointType::kPrismatic;
  lift.origin = Eigen::Isometry3d::Identity();
  lift.origin.translate(Eigen::Vector3d(1.05, -0.3, 0.5));
  lift.axis = Eigen::Vector3d(0, 0, 1);
  lift.lower = 0.0;
  lift.upper = 0.8;
  lift.max_velocity = 0.2;
  lift.max_acceleration = 0.5;
  lift.effort = 300;
  ArmJoint& reach = c.joints[1];
  reach = lift;
  reach.name = "reach";
  reach.origin = Eigen::Isometry3d::Identity();
  reach.axis = Eigen::Vector3d(0, -1, 0);
  reach.upper = 0.6;
  c.outlet = Eigen::Isometry3d::Identity();
  c.outlet.translate(Eigen::Vector3d(0, -0.15, -0.25));
  return c;
}

FeedingParams Params() {
  FeedingParams p;
  p.row_origin = Vec2(0, 0);
  p.row_angle_rad = 0.0;
  for (int i = 0; i < 3; ++i) p.targets.push_back({0.5 + i, 0.15, 0});
  p.entry_s_m = -0.5;
  p.exit_s_m = 3.5;
  p.dispense_rate_kgps = 0.5;
  p.arms = {Arm()};
  p.arm_mount = ArmMount{-0.5, 0.2032};  // root 0.5 m behind the reference point
  p.rows[0] = FeedingRowPlacement{-0.15, 1.0};
  return p;
}

// Encoders that report exactly the last command (ideal joints).
ArmMeasurement Report(const Controlled& c) {
  ArmMeasurement m;
  m.valid = true;
  m.arm_a_q1 = c.arm_a_q1_cmd;
  m.arm_a_q2 = c.arm_a_q2_cmd;
  return m;
}

TEST(FeedingArmsSequenceTest, DeploysInStagesAndRetractsInReverse) {
  FeedingSequencer seq(Params());
  Controlled tracked;
  tracked.speed_cmd_mps = 0.25;
  Controlled out;
  ArmMeasurement enc;
  enc.valid = true;
  // The outlet (x 1.05 - 0.5 = 0.55 m ahead of the reference) reaches the
  // entry (-0.5 m) with the reference at -1.05 m.
  Pose2 pose{-1.2, 0.8, 0.0};
  TimeNs t = 0;
  seq.Step(t, pose, enc, tracked, &out);
  EXPECT_EQ(seq.phase(), FeedingPhase::kApproach);
  pose.x_m = -1.0;
  seq.Step(t += 50 * kNsPerMs, pose, enc, tracked, &out);
  ASSERT_EQ(seq.phase(), FeedingPhase::kDeploying);
  EXPECT_EQ(out.speed_cmd_mps, 0.0);
  // Stage 1: the lift to the cage height, the reach still folded. Outlet
  // z = 0.5 + lift - 0.25 above the 0.2032 m root: 1.0 m above the ground.
  EXPECT_NEAR(out.arm_a_q1_cmd, 1.0 - 0.2032 - 0.25, 1e-12);
  EXPECT_EQ(out.arm_a_q2_cmd, 0.0);
  const double lift = out.arm_a_q1_cmd;
  // Until the encoders report it, stage 1 holds.
  seq.Step(t += 50 * kNsPerMs, pose, enc, tracked, &out);
  EXPECT_EQ(out.arm_a_q2_cmd, 0.0);
  // Lift reported: stage 2, the reach to d = -0.15 m from the lane at
  // d = 0.8 m: |y| = 0.95 = 0.45 + reach.
  seq.Step(t += 50 * kNsPerMs, pose, Report(out), tracked, &out);
  EXPECT_NEAR(out.arm_a_q2_cmd, 0.5, 1e-12);
  EXPECT_EQ(out.arm_a_q1_cmd, lift);
  seq.Step(t += 50 * kNsPerMs, pose, Report(out), tracked, &out);
  EXPECT_EQ(seq.phase(), FeedingPhase::kFeeding);
  enc = Report(out);
  // Feed along the row; every portion flows.
  double dispensed = 0.0;
  while (seq.phase() == FeedingPhase::kFeeding) {
    seq.Step(t += 50 * kNsPerMs, pose, enc, tracked, &out);
    dispensed += out.dispense_rate_kgps * 0.05;
    pose.x_m += out.speed_cmd_mps * 0.05;
    ASSERT_LT(t, 200 * kNsPerSec);
  }
  EXPECT_NEAR(dispensed, 0.45, 1e-9);
  ASSERT_EQ(seq.phase(), FeedingPhase::kRetracting);
  // Retract: the reach in first, the lift held; then the lift down.
  EXPECT_EQ(out.arm_a_q2_cmd, 0.0);
  EXPECT_EQ(out.arm_a_q1_cmd, lift);
  seq.Step(t += 50 * kNsPerMs, pose, Report(out), tracked, &out);
  EXPECT_EQ(out.arm_a_q1_cmd, 0.0);
  seq.Step(t += 50 * kNsPerMs, pose, Report(out), tracked, &out);
  EXPECT_EQ(seq.phase(), FeedingPhase::kDone);
  EXPECT_TRUE(seq.warnings().empty());
}

TEST(FeedingArmsSequenceTest, ARowOutOfReachIsReportedAndSkipped) {
  FeedingParams p = Params();
  p.rows[0].outlet_z_m = 1.6;  // needs a lift of 1.15 m; the mast has 0.8 m
  FeedingSequencer seq(p);
  Controlled tracked;
  tracked.speed_cmd_mps = 0.25;
  Controlled out;
  ArmMeasurement enc;
  enc.valid = true;
  Pose2 pose{-1.0, 0.8, 0.0};
  TimeNs t = 0;
  double dispensed = 0.0;
  for (int k = 0; k < 2000 && seq.phase() != FeedingPhase::kDone; ++k) {
    seq.Step(t += 50 * kNsPerMs, pose, enc, tracked, &out);
    enc = Report(out);
    dispensed += out.dispense_rate_kgps * 0.05;
    pose.x_m += out.speed_cmd_mps * 0.05;
    EXPECT_EQ(out.arm_a_q1_cmd, 0.0);  // never deployed, never clamped
    EXPECT_EQ(out.arm_a_q2_cmd, 0.0);
  }
  EXPECT_EQ(seq.phase(), FeedingPhase::kDone);
  EXPECT_EQ(dispensed, 0.0);
  EXPECT_EQ(seq.next_target(), p.targets.size());
  ASSERT_EQ(seq.warnings().size(), 1u);
  EXPECT_EQ(seq.warnings()[0].kind, HealthWarning::Kind::kArmUnreachable);
  EXPECT_NE(seq.warnings()[0].message.find("joint 'lift' would need"), std::string::npos)
      << seq.warnings()[0].message;
}

TEST(FeedingArmsSequenceTest, APortionWithNoArmOnItsSideIsRejected) {
  FeedingParams p = Params();
  p.targets[1].row = 1;
  EXPECT_THROW(FeedingSequencer{p}, ArgumentError);
}

}  // namespace
}  // namespace furrow
