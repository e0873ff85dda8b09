// The arms in the plant (ArmedPlant): each joint follows its command with
// the trapezoidal profile, read exactly at any instant the co-simulator
// samples, whether the integrator stops there or interpolates; commands
// beyond a joint's limits end at the limit; the vehicle's own motion is
// the vehicle's alone.
#include "furrow/plant/arm_plant.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "furrow/core/error.h"
#include "furrow/plant/kinematic_bicycle.h"
#include "furrow/sim/cosimulator.h"

namespace furrow {
namespace {

ArmChain PrismaticArm() {
  ArmChain c;
  c.name = "outlet";
  for (int k = 0; k < 2; ++k) {
    ArmJoint& j = c.joints[static_cast<std::size_t>(k)];
    j.name = k == 0 ? "lift" : "reach";
    j.type = ArmJointType::kPrismatic;
    j.axis = k == 0 ? Eigen::Vector3d(0, 0, 1) : Eigen::Vector3d(0, -1, 0);
    j.lower = 0.0;
    j.upper = k == 0 ? 0.8 : 0.6;
    j.max_velocity = 0.2;
    j.max_acceleration = 0.5;
    j.effort = 100.0;
  }
  return c;
}

// Commands the arm at 1 s (lift 0.5 m, reach 0.9 m: beyond its 0.6 m
// limit) and records the joints at every observer instant.
class Recorder final : public ObserverTask {
 public:
  void Observe(const Snapshot& s) override {
    t.push_back(ToSeconds(s.t_ns));
    lift.push_back(s.truth->arm_q[0]);
    reach.push_back(s.truth->arm_q[1]);
    x.push_back(s.truth->x_m);
  }
  std::vector<double> t, lift, reach, x;
};

class Commander final : public ControllerTask {
 public:
  void Step(TimeNs t, const Monitored&, Controlled* c) override {
    c->speed_cmd_mps = 0.3;
    if (t >= kNsPerSec) {
      c->arm_a_q1_cmd = 0.5;
      c->arm_a_q2_cmd = 0.9;
    }
  }
};

Recorder Simulate(bool interpolate, bool arms) {
  KinematicBicycleParams kp;
  std::unique_ptr<Plant> plant = std::make_unique<KinematicBicycle>(kp);
  if (arms) plant = std::make_unique<ArmedPlant>(std::move(plant), std::vector<ArmChain>{PrismaticArm()});
  CoSimOptions o;
  o.duration_ns = 6 * kNsPerSec;
  o.interpolate_samples = interpolate;
  CoSimulator sim(std::move(plant), o);
  sim.AddController("commander", std::make_unique<Commander>(), 100 * kNsPerMs);
  auto* rec = static_cast<Recorder*>(
      sim.AddObserver("recorder", std::make_unique<Recorder>(), 10 * kNsPerMs, 3 * kNsPerMs));
  EXPECT_TRUE(sim.Run().ok());
  return *rec;
}

// Rest to rest over D at v 0.2, a 0.5: accelerate 0.4 s over 0.04 m, cruise,
// brake 0.4 s; T = D / v + v / a.
double Profile(double t_since, double distance) {
  const double v = 0.2, a = 0.5, ta = v / a, total = distance / v + ta;
  if (t_since <= 0.0) return 0.0;
  if (t_since >= total) return distance;
  if (t_since < ta) return 0.5 * a * t_since * t_since;
  if (t_since < total - ta) return 0.5 * a * ta * ta + v * (t_since - ta);
  const double r = total - t_since;
  return distance - 0.5 * a * r * r;
}

TEST(ArmedPlantTest, JointsFollowTheTrapezoidAtEverySampledInstant) {
  const Recorder r = Simulate(true, true);
  ASSERT_FALSE(r.t.empty());
  for (std::size_t k = 0; k < r.t.size(); ++k) {
    EXPECT_NEAR(r.lift[k], Profile(r.t[k] - 1.0, 0.5), 1e-12) << r.t[k];
    EXPECT_NEAR(r.reach[k], Profile(r.t[k] - 1.0, 0.6), 1e-12) << r.t[k];  // at its limit
  }
  EXPECT_DOUBLE_EQ(r.lift.back(), 0.5);
  EXPECT_DOUBLE_EQ(r.reach.back(), 0.6);
}

TEST(ArmedPlantTest, StoppingAtEveryInstantChangesNothing) {
  const Recorder a = Simulate(true, true), b = Simulate(false, true);
  ASSERT_EQ(a.t.size(), b.t.size());
  for (std::size_t k = 0; k < a.t.size(); ++k) {
    EXPECT_EQ(a.lift[k], b.lift[k]);
    EXPECT_EQ(a.reach[k], b.reach[k]);
  }
}

TEST(ArmedPlantTest, TheVehicleMovesAsWithoutArms) {
  const Recorder with = Simulate(true, true), without = Simulate(true, false);
  ASSERT_EQ(with.x.size(), without.x.size());
  for (std::size_t k = 0; k < with.x.size(); ++k) EXPECT_EQ(with.x[k], without.x[k]);
}

TEST(ArmedPlantTest, JointsWithoutLimitsOrFoldedPositionAreRejected) {
  ArmChain c = PrismaticArm();
  c.joints[1].max_acceleration = 0.0;
  EXPECT_THROW(ArmedPlant(std::make_unique<KinematicBicycle>(KinematicBicycleParams{}),
                          std::vector<ArmChain>{c}),
               ArgumentError);
  c = PrismaticArm();
  c.joints[0].lower = 0.1;  // 0, the folded start, outside the limits
  EXPECT_THROW(ArmedPlant(std::make_unique<KinematicBicycle>(KinematicBicycleParams{}),
                          std::vector<ArmChain>{c}),
               ArgumentError);
  EXPECT_THROW(ArmedPlant(std::make_unique<KinematicBicycle>(KinematicBicycleParams{}),
                          std::vector<ArmChain>{PrismaticArm(), PrismaticArm(), PrismaticArm()}),
               ArgumentError);
}

}  // namespace
}  // namespace furrow
