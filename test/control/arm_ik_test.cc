// Forward kinematics of the two-joint arms against poses computed by hand,
// and the closed-form inverse kinematics against the forward kinematics
// over the whole reachable set, with the unreachable and unsupported cases
// rejected.

#include "furrow/control/arm_ik.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "furrow/core/error.h"

namespace furrow {
namespace {

using ::testing::HasSubstr;
constexpr double kPi = 3.14159265358979323846;

Eigen::Isometry3d At(double x, double y, double z) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translate(Eigen::Vector3d(x, y, z));
  return t;
}

ArmJoint Joint(const char* name, ArmJointType type, Eigen::Isometry3d origin,
               Eigen::Vector3d axis, double lower, double upper) {
  ArmJoint j;
  j.name = name;
  j.type = type;
  j.origin = origin;
  j.axis = axis;
  j.lower = lower;
  j.upper = upper;
  j.max_velocity = 0.5;
  j.max_acceleration = 1.0;
  return j;
}

// A side-reaching prismatic arm: joint 1 slides right (-y) from a mast at
// (0.3, -0.4, 0.5), joint 2 lowers the outlet (-z), the outlet 0.05 m below
// link 2's frame.
ArmChain Prismatic() {
  ArmChain c;
  c.joints[0] = Joint("reach", ArmJointType::kPrismatic, At(0.3, -0.4, 0.5),
                      Eigen::Vector3d(0, -1, 0), 0.0, 0.8);
  c.joints[1] = Joint("lower", ArmJointType::kPrismatic, At(0, 0, 0),
                      Eigen::Vector3d(0, 0, -1), -0.1, 0.4);
  c.outlet = At(0, 0, -0.05);
  return c;
}

// A planar revolute arm in the y-z plane: shoulder at (0.3, -0.4, 0.8),
// link 1 of 0.5 m and link 2 of 0.4 m pointing right (-y) at zero.
ArmChain Revolute() {
  ArmChain c;
  c.joints[0] = Joint("shoulder", ArmJointType::kRevolute, At(0.3, -0.4, 0.8),
                      Eigen::Vector3d(1, 0, 0), -kPi, kPi);
  c.joints[1] = Joint("elbow", ArmJointType::kRevolute, At(0, -0.5, 0),
                      Eigen::Vector3d(1, 0, 0), -kPi, kPi);
  c.outlet = At(0, -0.4, 0);
  return c;
}

void ExpectNear(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double tol) {
  EXPECT_LT((a - b).norm(), tol) << a.transpose() << " vs " << b.transpose();
}

TEST(ArmChainTest, ForwardKinematicsMatchesHandComputedPoses) {
  const ArmChain p = Prismatic();
  ExpectNear(p.Outlet({0.0, 0.0}), {0.3, -0.4, 0.45}, 1e-15);
  ExpectNear(p.Outlet({0.5, 0.2}), {0.3, -0.9, 0.25}, 1e-15);
  ExpectNear(p.LinkPose(1, {0.5, 0.2}).translation(), {0.3, -0.9, 0.5}, 1e-15);

  const ArmChain r = Revolute();
  ExpectNear(r.Outlet({0.0, 0.0}), {0.3, -1.3, 0.8}, 1e-15);
  // Shoulder -90 deg about +x: the arm, pointing along -y, turns to +z.
  ExpectNear(r.Outlet({-kPi / 2, 0.0}), {0.3, -0.4, 1.7}, 1e-12);
  // Elbow +90 deg: link 2 (along -y) turns to -z.
  ExpectNear(r.Outlet({0.0, kPi / 2}), {0.3, -0.9, 0.4}, 1e-12);
  ExpectNear(r.LinkPose(2, {0.0, kPi / 2}).translation(), {0.3, -0.9, 0.8}, 1e-15);
}

TEST(ArmIkTest, PrismaticRoundTripsOverItsLimits) {
  const ArmChain c = Prismatic();
  ASSERT_EQ(ArmIkSupport(c), "");
  int n = 0;
  for (double q1 = 0.0; q1 <= 0.8; q1 += 0.05) {
    for (double q2 = -0.1; q2 <= 0.4; q2 += 0.05) {
      const Eigen::Vector3d target = c.Outlet({q1, q2});
      const ArmIkSolution s = SolveArmIk(c, {target.y(), target.z()});
      ASSERT_TRUE(s.reachable) << s.problem;
      EXPECT_NEAR(s.q[0], q1, 1e-12);
      EXPECT_NEAR(s.q[1], q2, 1e-12);
      ExpectNear(s.outlet, target, 1e-12);
      ++n;
    }
  }
  EXPECT_GT(n, 150);
}

TEST(ArmIkTest, RevoluteRoundTripsWithBothElbows) {
  const ArmChain c = Revolute();
  ASSERT_EQ(ArmIkSupport(c), "");
  int n = 0;
  for (double q1 = -3.0; q1 <= 3.0; q1 += 0.25) {
    for (double q2 = -3.0; q2 <= 3.0; q2 += 0.25) {
      if (std::fabs(std::sin(q2)) < 1e-3) continue;  // a stretched arm: one solution
      const Eigen::Vector3d target = c.Outlet({q1, q2});
      const ArmIkSolution up = SolveArmIk(c, {target.y(), target.z()}, ArmElbow::kUp);
      const ArmIkSolution down = SolveArmIk(c, {target.y(), target.z()}, ArmElbow::kDown);
      ASSERT_TRUE(up.reachable) << up.problem;
      ASSERT_TRUE(down.reachable) << down.problem;
      ExpectNear(up.outlet, target, 1e-9);
      ExpectNear(down.outlet, target, 1e-9);
      // The two elbows are mirror solutions (q2 of opposite signs), and the
      // given q is one of them.
      EXPECT_NEAR(up.q[1], -down.q[1], 1e-9);
      const double e_up = c.LinkPose(2, up.q).translation().z();
      const double e_down = c.LinkPose(2, down.q).translation().z();
      EXPECT_GE(e_up, e_down - 1e-12);
      const bool is_up = std::fabs(up.q[0] - q1) < 1e-9 && std::fabs(up.q[1] - q2) < 1e-9;
      const bool is_down =
          std::fabs(down.q[0] - q1) < 1e-9 && std::fabs(down.q[1] - q2) < 1e-9;
      EXPECT_TRUE(is_up || is_down) << q1 << " " << q2;
      ++n;
    }
  }
  EXPECT_GT(n, 500);
}

TEST(ArmIkTest, UnreachableTargetsAreReportedWithTheReach) {
  const ArmChain r = Revolute();
  // 1.2 m from the shoulder; the arm reaches 0.1..0.9 m.
  const ArmIkSolution far = SolveArmIk(r, {-0.4 - 1.2, 0.8});
  EXPECT_FALSE(far.reachable);
  EXPECT_NEAR(far.reach_needed_m, 1.2, 1e-12);
  EXPECT_NEAR(far.reach_min_m, 0.1, 1e-12);
  EXPECT_NEAR(far.reach_max_m, 0.9, 1e-12);
  EXPECT_THAT(far.problem, HasSubstr("1.2 m from the shoulder"));
  EXPECT_THAT(far.problem, HasSubstr("reaches from 0.1 to 0.9 m"));
  // Closer than |l1 - l2|.
  EXPECT_FALSE(SolveArmIk(r, {-0.4 - 0.05, 0.8}).reachable);

  // Joint limits: a shoulder that may only turn within +/- 0.5 rad cannot
  // point the arm straight up.
  ArmChain limited = r;
  limited.joints[0].lower = -0.5;
  limited.joints[0].upper = 0.5;
  const ArmIkSolution up = SolveArmIk(limited, {-0.4, 0.8 + 0.9});
  EXPECT_FALSE(up.reachable);
  EXPECT_THAT(up.problem, HasSubstr("joint 'shoulder' would need"));
  EXPECT_THAT(up.problem, HasSubstr("its limits are [-0.5, 0.5] rad"));

  const ArmChain p = Prismatic();
  const ArmIkSolution wide = SolveArmIk(p, {-1.3, 0.3});
  EXPECT_FALSE(wide.reachable);
  EXPECT_THAT(wide.problem, HasSubstr("joint 'reach' would need 0.9 m; its limits are [0, 0.8] m"));
}

TEST(ArmIkTest, ChainsWithoutAClosedFormAreRejected) {
  ArmChain mixed = Prismatic();
  mixed.joints[1].type = ArmJointType::kRevolute;
  EXPECT_THAT(ArmIkSupport(mixed), HasSubstr("different kinds"));
  EXPECT_THROW(SolveArmIk(mixed, {0.0, 0.0}), ArgumentError);

  ArmChain parallel = Prismatic();
  parallel.joints[1].axis = Eigen::Vector3d(0, 1, 0);
  EXPECT_THAT(ArmIkSupport(parallel), HasSubstr("do not span"));

  ArmChain vertical = Revolute();
  vertical.joints[1].axis = Eigen::Vector3d(0, 0, 1);
  EXPECT_THAT(ArmIkSupport(vertical), HasSubstr("'elbow' is not along the body's x"));
}

}  // namespace
}  // namespace furrow
