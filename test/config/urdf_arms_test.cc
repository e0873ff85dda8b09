// Arms read from URDF text: the chain and its shapes against the geometry
// written in the file, and each malformed arm a located error.

#include "furrow/config/urdf_arms.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "furrow/control/arm_ik.h"

#include "../input_error_message.h"

namespace furrow {
namespace {

using ::testing::HasSubstr;

// A body with a side-reaching prismatic arm (lines numbered for messages):
// joint 'reach' slides the carriage right (-y) from (0.3, -0.4, 0.5),
// joint 'lower' drops the spout (-z), the outlet 0.05 m below the spout.
std::string Urdf(const std::string& lower_joint_extra = "",
                 const std::string& spout_collision =
                     "<collision><geometry><cylinder radius=\"0.03\" length=\"0.3\"/>"
                     "</geometry></collision>") {
  return std::string(
             "<robot name=\"feeder\">\n"                                         // 1
             "  <link name=\"base_link\"/>\n"                                    // 2
             "  <link name=\"carriage\"><collision><origin xyz=\"0 -0.1 0\"/>"   // 3
             "<geometry><box size=\"0.1 0.2 0.1\"/></geometry></collision></link>\n"
             "  <link name=\"spout\">" + spout_collision + "</link>\n"           // 4
             "  <link name=\"outlet\"><collision><geometry><box size=\"0.05 0.05 0.05\"/>"
             "</geometry></collision></link>\n"                                   // 5
             "  <joint name=\"reach\" type=\"prismatic\"><parent link=\"base_link\"/>"
             "<child link=\"carriage\"/><origin xyz=\"0.3 -0.4 0.5\"/><axis xyz=\"0 -1 0\"/>"
             "<limit lower=\"0\" upper=\"0.8\" velocity=\"0.3\" effort=\"50\"/></joint>\n"  // 6
             "  <joint name=\"lower\" type=\"prismatic\"><parent link=\"carriage\"/>"
             "<child link=\"spout\"/><axis xyz=\"0 0 -1\"/>" +
             lower_joint_extra + "</joint>\n"                                     // 7
             "  <joint name=\"tip\" type=\"fixed\"><parent link=\"spout\"/>"
             "<child link=\"outlet\"/><origin xyz=\"0 0 -0.05\"/></joint>\n"      // 8
             "</robot>\n");
}

const std::string kLimit = "<limit lower=\"-0.1\" upper=\"0.4\" velocity=\"0.2\" effort=\"30\"/>";

TEST(UrdfArmsTest, ReadsTheChainItsLimitsAndItsShapes) {
  const std::vector<ArmChain> arms = DescribeUrdfArms(ParseUrdfXml(Urdf(kLimit), "f.urdf"), "f.urdf");
  ASSERT_EQ(arms.size(), 1u);
  const ArmChain& a = arms[0];
  EXPECT_EQ(a.name, "outlet");
  EXPECT_EQ(a.joints[0].name, "reach");
  EXPECT_EQ(a.joints[1].name, "lower");
  EXPECT_EQ(a.joints[0].type, ArmJointType::kPrismatic);
  EXPECT_EQ(a.joints[1].upper, 0.4);
  EXPECT_EQ(a.joints[1].max_velocity, 0.2);
  EXPECT_EQ(a.joints[0].effort, 50.0);
  // The outlet: mast + 0.5 m to the right, 0.2 m down, 0.05 m below the spout.
  EXPECT_LT((a.Outlet({0.5, 0.2}) - Eigen::Vector3d(0.3, -0.9, 0.25)).norm(), 1e-15);
  // Shapes: the carriage box (link 1, 0.1 m right of its frame), the spout
  // cylinder and the outlet box (link 2, the outlet 0.05 m down).
  ASSERT_EQ(a.shapes.size(), 3u);
  EXPECT_EQ(a.shapes[0].link, "carriage");
  EXPECT_EQ(a.shapes[0].arm_link, 1);
  EXPECT_TRUE(a.shapes[0].box);
  EXPECT_LT((a.ShapePose(0, {0.5, 0.2}).translation() - Eigen::Vector3d(0.3, -1.0, 0.5)).norm(), 1e-15);
  EXPECT_EQ(a.shapes[1].link, "spout");
  EXPECT_FALSE(a.shapes[1].box);
  EXPECT_EQ(a.shapes[1].size, Eigen::Vector3d(0.03, 0.03, 0.3));
  EXPECT_EQ(a.shapes[2].arm_link, 2);
  EXPECT_LT((a.ShapePose(2, {0.5, 0.2}).translation() - Eigen::Vector3d(0.3, -0.9, 0.25)).norm(), 1e-15);
}

TEST(UrdfArmsTest, AVehicleWithoutAnOutletHasNoArm) {
  const std::string text = "<robot name=\"r\"><link name=\"base_link\"/></robot>";
  EXPECT_TRUE(DescribeUrdfArms(ParseUrdfXml(text, "r.urdf"), "r.urdf").empty());
}

std::string Error(const std::string& text) {
  return InputErrorMessage([&] { DescribeUrdfArms(ParseUrdfXml(text, "f.urdf"), "f.urdf"); });
}

TEST(UrdfArmsTest, MalformedArmsAreLocatedErrors) {
  // The URDF reader itself requires a prismatic joint's <limit>.
  EXPECT_EQ(Error(Urdf("")), "f.urdf:7:3: joint 'lower' is prismatic but has no <limit>");
  EXPECT_THAT(Error(Urdf("<limit lower=\"0.4\" upper=\"0.1\" velocity=\"0.2\" effort=\"3\"/>")),
              HasSubstr("has limits lower 0.4, upper 0.1; expected lower < upper"));
  EXPECT_THAT(Error(Urdf("<limit lower=\"0\" upper=\"0.1\" velocity=\"0\" effort=\"3\"/>")),
              HasSubstr("velocity limit 0; expected > 0"));
  EXPECT_THAT(Error(Urdf("<limit lower=\"0\" upper=\"0.1\" velocity=\"0.2\" effort=\"0\"/>")),
              HasSubstr("effort limit 0; expected > 0"));
  EXPECT_EQ(Error(Urdf(kLimit, "")),
            "f.urdf:4: field 'link 'spout'': arm link 'spout' has no <collision>; expected a "
            "box or a cylinder for the collision checks");
  EXPECT_THAT(Error(Urdf(kLimit, "<collision><geometry><sphere radius=\"0.1\"/></geometry></collision>")),
              HasSubstr("not a box or a cylinder"));
  // One movable joint: 'lower' made fixed.
  std::string one = Urdf(kLimit);
  one.replace(one.find("name=\"lower\" type=\"prismatic\""), 29, "name=\"lower\" type=\"fixed\"");
  EXPECT_EQ(Error(one),
            "f.urdf:5: field 'link 'outlet'': outlet link 'outlet' is reached through 1 "
            "movable joint: 'reach' (prismatic); expected a chain of exactly two prismatic "
            "or two revolute joints from the body");
  // Parallel prismatic axes cannot place the outlet in y and z.
  std::string parallel = Urdf(kLimit);
  parallel.replace(parallel.find("<axis xyz=\"0 0 -1\"/>"), 20, "<axis xyz=\"0 1 0\"/>");
  EXPECT_THAT(Error(parallel), HasSubstr("f.urdf:6: field 'joint 'reach'': the arm of outlet "
                                         "'outlet': the axes of joints 'reach' and 'lower' do "
                                         "not span"));
}


// The four shipped candidates: each is the mink feeder of mink_feeder.urdf
// (same mass, wheels and steering), with one or two arms that reach over a
// cage row of every shipped height from the lane's centre line (0.8 m from
// the cage fronts; the outlet 0.15 m beyond them, 0.1 m above the tops).
TEST(UrdfArmsTest, TheShippedCandidatesReachEveryCageHeight) {
  const std::string dir = FURROW_SOURCE_DIR "/config/vehicles/";
  const UrdfVehicle base = ReadUrdfVehicle(dir + "mink_feeder.urdf");
  const double axle_height_m = 0.2032;
  struct Candidate {
    const char* file;
    std::size_t arms;
    ArmJointType type;
  };
  for (const Candidate& c : {Candidate{"mink_feeder_arm_single_prismatic.urdf", 1, ArmJointType::kPrismatic},
                             Candidate{"mink_feeder_arm_single_revolute.urdf", 1, ArmJointType::kRevolute},
                             Candidate{"mink_feeder_arm_double_prismatic.urdf", 2, ArmJointType::kPrismatic},
                             Candidate{"mink_feeder_arm_double_revolute.urdf", 2, ArmJointType::kRevolute}}) {
    SCOPED_TRACE(c.file);
    const UrdfVehicle v = ReadUrdfVehicle(dir + c.file);
    EXPECT_NEAR(v.mass_kg, base.mass_kg, 1e-9);
    EXPECT_EQ(v.wheelbase_m, base.wheelbase_m);
    EXPECT_EQ(v.num_steer_joints, base.num_steer_joints);
    EXPECT_EQ(v.wheels.size(), base.wheels.size());
    EXPECT_NEAR(v.cg_x_m, base.cg_x_m, 0.01);
    const std::string text = [&] {
      std::ifstream in(dir + c.file);
      std::stringstream b;
      b << in.rdbuf();
      return b.str();
    }();
    const std::vector<ArmChain> arms = DescribeUrdfArms(ParseUrdfXml(text, c.file), c.file);
    ASSERT_EQ(arms.size(), c.arms);
    for (const ArmChain& a : arms) {
      SCOPED_TRACE(a.name);
      EXPECT_EQ(a.joints[0].type, c.type);
      const double side = a.name == "outlet_left" ? 1.0 : -1.0;
      for (double cage_top_m : {0.7, 0.9, 1.05}) {
        const Eigen::Vector2d target(side * (0.8 + 0.15), cage_top_m + 0.1 - axle_height_m);
        const ArmIkSolution s = SolveArmIk(a, target, ArmElbow::kUp);
        EXPECT_TRUE(s.reachable) << cage_top_m << ": " << s.problem;
        EXPECT_NEAR(s.outlet.y(), target.x(), 1e-9);
        EXPECT_NEAR(s.outlet.z(), target.y(), 1e-9);
      }
    }
    if (c.arms == 2) {
      // Half a 1.0 m cage length apart along the vehicle.
      EXPECT_NEAR(arms[0].Outlet({0, 0}).x() - arms[1].Outlet({0, 0}).x(), 0.5, 1e-12);
    }
  }
}

}  // namespace
}  // namespace furrow
