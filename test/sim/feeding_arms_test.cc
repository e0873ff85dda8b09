// The feeding arms in the loop (mink_feeding_arms.yaml): joints that move
// within their limits, portions landing where the true joints put the
// outlet, one pump over two rows, collisions found by FCL, and the located
// load errors of arms that cannot do the job.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "furrow/core/error.h"
#include "furrow/io/scenario_loader.h"
#include "furrow/sim/scenario_runner.h"
#include "../input_error_message.h"

namespace furrow {
namespace {

std::string ScenarioPath() {
  return std::string(FURROW_SOURCE_DIR) + "/config/scenarios/mink_feeding_arms.yaml";
}

ScenarioOverride Vehicle(const std::string& candidate) {
  return {"vehicle", "../vehicles/mink_feeder_arm_" + candidate + ".yaml", "test"};
}

LoadedScenario Load(const std::vector<ScenarioOverride>& ov) {
  return LoadScenario(ScenarioPath(), ov);
}

// The error LoadScenario throws for `ov` (a test failure if it loads).
std::string LoadError(const std::vector<ScenarioOverride>& ov) {
  return InputErrorMessage([&] { Load(ov); });
}

// A double-sided robot feeds both rows in one pass: twice the portions of a
// single-sided one on the same right-hand row, each landing within the
// tolerance, in about half the time per cage.
TEST(FeedingArmsTest, DoubleSidedPlacesTwiceThePortionsOfSingleSided) {
  const ScenarioResult one = RunScenario(Load({Vehicle("single_prismatic")}).scenario);
  const ScenarioResult two = RunScenario(Load({Vehicle("double_prismatic")}).scenario);
  ASSERT_TRUE(one.run.ok() && two.run.ok()) << one.run.message << two.run.message;
  ASSERT_TRUE(one.has_feeding && two.has_feeding);
  EXPECT_EQ(one.feeding.b_tot, 20);
  EXPECT_EQ(two.feeding.b_tot, 2 * one.feeding.b_tot);
  EXPECT_EQ(one.feeding.b_suc, one.feeding.b_tot);
  EXPECT_EQ(two.feeding.b_suc, two.feeding.b_tot);
  int left = 0;
  for (int row : one.feeding.landing_row) EXPECT_EQ(row, 0);
  for (int row : two.feeding.landing_row) left += row;
  EXPECT_EQ(left, 20);
  // The fodder that left the tank is the portions' (one pump, 0.15 kg each).
  EXPECT_NEAR(two.feeding.landed_kg, 40 * 0.15, 1e-9);
  EXPECT_NEAR(two.trace.front().payload_kg - two.trace.back().payload_kg, 40 * 0.15, 1e-6);
  const double ratio = two.feeding.feeding_time_per_cage_s / one.feeding.feeding_time_per_cage_s;
  EXPECT_GT(ratio, 0.45);
  EXPECT_LT(ratio, 0.56);
  EXPECT_EQ(one.collision.contacts, 0);
  EXPECT_EQ(two.collision.contacts, 0);
}

// The true joints stay within their URDF limits, move no faster than their
// velocity limits, and fold back to 0 at the end; the arm deploys in
// stages (the lift is up before the reach moves out).
TEST(FeedingArmsTest, JointsMoveWithinTheirLimitsAndFoldBack) {
  const LoadedScenario ls = Load({Vehicle("single_prismatic")});
  const ScenarioResult r = RunScenario(ls.scenario);
  ASSERT_TRUE(r.run.ok()) << r.run.message;
  ASSERT_EQ(r.collision_trace.size(), r.trace.size());
  const ArmChain& arm = ls.scenario.vehicle.arms.at(0);
  ASSERT_EQ(arm.joints[0].name, "arm_right_lift");
  double peak_lift = 0.0, peak_reach = 0.0, reach_when_lift_moving = 0.0;
  for (std::size_t k = 0; k < r.collision_trace.size(); ++k) {
    const auto& q = r.collision_trace[k].arm_q;
    EXPECT_TRUE(arm.joints[0].Within(q[0]) && arm.joints[1].Within(q[1])) << k;
    peak_lift = std::max(peak_lift, q[0]);
    peak_reach = std::max(peak_reach, q[1]);
    if (k > 0) {
      const double dt = r.trace[k].t_s - r.trace[k - 1].t_s;
      const auto& p = r.collision_trace[k - 1].arm_q;
      EXPECT_LE(std::fabs(q[0] - p[0]) / dt, arm.joints[0].max_velocity + 1e-9);
      EXPECT_LE(std::fabs(q[1] - p[1]) / dt, arm.joints[1].max_velocity + 1e-9);
      if (q[0] > p[0] + 1e-9 && q[0] < 0.5) reach_when_lift_moving = std::max(reach_when_lift_moving, q[1]);
    }
  }
  // 0.9 m tops + 0.1 m: outlet 1.0 m above ground, 0.25 + lift above the
  // 0.2032 m base frame; 0.15 m inside a cage front 0.8 m from the lane.
  EXPECT_NEAR(peak_lift, 1.0 - 0.2032 - 0.25, 2e-3);
  EXPECT_NEAR(peak_reach, 0.8 + 0.15 - 0.45, 0.05);
  EXPECT_EQ(reach_when_lift_moving, 0.0);
  EXPECT_NEAR(r.collision_trace.back().arm_q[0], 0.0, 1e-3);
  EXPECT_NEAR(r.collision_trace.back().arm_q[1], 0.0, 1e-3);
}

// An arm sent to the height of a lower row (0.3 m below the real cage
// tops) drives its spout into the cages: the collision checks find it, and
// name an arm link and a cage top or the cage-front wall.
TEST(FeedingArmsTest, AnArmSetForALowerRowHitsTheCageTopsOfAHigherOne) {
  LoadedScenario ls = Load({Vehicle("single_prismatic")});
  ls.scenario.mission.feeding.rows[0].outlet_z_m -= 0.3;
  const ScenarioResult r = RunScenario(ls.scenario);
  ASSERT_TRUE(r.has_collision);
  EXPECT_GT(r.collision.contacts, 0);
  EXPECT_GT(r.collision.max_penetration_m, 0.1);
  EXPECT_EQ(r.feeding.collisions, r.collision.contacts);
  EXPECT_EQ(r.collision.first_contact_link.rfind("arm_right_", 0), 0u)
      << r.collision.first_contact_link;
  const std::string& o = r.collision.first_contact_object;
  EXPECT_TRUE(o.rfind("cage ", 0) == 0 || o == "wall 0") << o;
}

// A revolute arm that swings both joints at once sweeps its forearm through
// the cage-front wall; unfolding the elbow first, then the shoulder, keeps
// it clear.
TEST(FeedingArmsTest, RevoluteArmsClearTheWallOnlyWhenStaged) {
  const ScenarioResult staged = RunScenario(Load({Vehicle("single_revolute")}).scenario);
  const ScenarioResult together = RunScenario(
      Load({Vehicle("single_revolute"), {"controller.feeding.revolute_deploy", "together", "test"}})
          .scenario);
  ASSERT_TRUE(staged.run.ok()) << staged.run.message;
  EXPECT_EQ(staged.collision.contacts, 0);
  EXPECT_GT(staged.collision.min_arm_clearance_m, 0.0);
  EXPECT_GT(together.collision.contacts, 0);
  EXPECT_EQ(together.collision.first_contact_link, "arm_right_forearm");
}

// A row the arm cannot reach is a load error at the feeding section, with
// the reach needed and the joint's limit.
TEST(FeedingArmsTest, ARowOutOfReachIsALoadError) {
  const std::string e =
      LoadError({Vehicle("single_prismatic"), {"world.cage_row.cage_height_m", "1.3", "test"}});
  EXPECT_NE(e.find("mink_feeding_arms.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("feeding"), std::string::npos) << e;
  EXPECT_NE(e.find("cannot reach the right-hand row"), std::string::npos) << e;
  EXPECT_NE(e.find("reach needed"), std::string::npos) << e;
  EXPECT_NE(e.find("arm_right_lift"), std::string::npos) << e;
}

// Settings that do not fit the vehicle or the barn are located errors.
TEST(FeedingArmsTest, MisfitSettingsAreLoadErrors) {
  EXPECT_NE(LoadError({{"controller.feeding.outlet_offset", "[0.3, -0.75]", "test"}})
                .find("does not apply to a vehicle with feeding arms"),
            std::string::npos);
  EXPECT_NE(LoadError({{"vehicle.arms", "null", "test"}}).find("missing required key 'arms'"),
            std::string::npos);
  EXPECT_NE(LoadError({{"vehicle.arms.revolute_acceleration_radps2", "1.0", "test"}})
                .find("no revolute joint"),
            std::string::npos);
  EXPECT_NE(LoadError({{"world.cage_row.double_sided", "false", "test"}}).find("set double_sided: true"),
            std::string::npos);
  EXPECT_NE(LoadError({{"world.cage_row.second_row_cage_height_m", "0", "test"}}).find("second_row_cage_height_m"),
            std::string::npos);
}

// The scenario without arms (mink_feeding.yaml's vehicle) refuses the arm keys.
TEST(FeedingArmsTest, ArmKeysNeedAVehicleWithArms) {
  const std::string e = LoadError({{"vehicle", "../vehicles/mink_feeder.yaml", "test"}});
  EXPECT_NE(e.find("applies to a vehicle with feeding arms"), std::string::npos) << e;
}

}  // namespace
}  // namespace furrow
