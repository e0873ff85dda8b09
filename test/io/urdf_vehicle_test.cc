// Mass properties from a URDF against hand-computed values: total mass,
// combined CG and the yaw and roll inertias about it (parallel-axis
// theorem), plus the wheel geometry, with and without steering joints.
#include "furrow/io/urdf_vehicle.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "furrow/core/error.h"
#include "../input_error_message.h"
#include "../temp_dir.h"

#include "../urdf_test_texts.h"

namespace furrow {
namespace {

class UrdfVehicleTest : public ::testing::Test {
 protected:
  // In the test's own scratch directory (furrow_test::TempDir).
  std::string WriteUrdf(const std::string& name, const std::string& text) {
    return dir_.Write(name, text);
  }
  furrow_test::TempDir dir_;
};

using furrow_test::FourWheeler;

TEST_F(UrdfVehicleTest, MassPropertiesAboutTheCombinedCg) {
  const UrdfVehicle v = LoadUrdfVehicle(WriteUrdf("four.urdf", FourWheeler(true)));
  // M = 8 + 4 = 12 kg; x_cg = (8 * 0.6 + 2 * 1.2) / 12 = 0.6;
  // z_cg = 8 * 0.4 / 12 = 0.2667.
  EXPECT_DOUBLE_EQ(v.mass_kg, 12.0);
  EXPECT_NEAR(v.cg_x_m, 0.6, 1e-12);
  EXPECT_NEAR(v.cg_y_m, 0.0, 1e-12);
  EXPECT_NEAR(v.cg_z_m, 0.8 / 3.0, 1e-12);
  // I_zz = 1.2 + 4 (0.01 + 1 (0.6^2 + 0.4^2)) = 1.2 + 4 * 0.53 = 3.32.
  EXPECT_NEAR(v.yaw_inertia_kg_m2, 3.32, 1e-12);
  // I_xx = 0.5 + 8 (0.4 - 4/15)^2 + 4 (0.02 + 0.4^2 + (4/15)^2).
  const double dz_body = 0.4 - 0.8 / 3.0, dz_wheel = 0.8 / 3.0;
  EXPECT_NEAR(v.roll_inertia_kg_m2,
              0.5 + 8 * dz_body * dz_body +
                  4 * (0.02 + 0.16 + dz_wheel * dz_wheel),
              1e-12);
  EXPECT_NEAR(v.wheelbase_m, 1.2, 1e-12);
  EXPECT_NEAR(v.track_m, 0.8, 1e-12);
  EXPECT_NEAR(v.front_track_m, 0.8, 1e-12);
  EXPECT_DOUBLE_EQ(v.rear_wheel_radius_m, 0.3);
  EXPECT_DOUBLE_EQ(v.front_wheel_radius_m, 0.3);
  EXPECT_NEAR(v.steer_max_rad, 0.6, 1e-12);
  EXPECT_NEAR(v.steer_rate_max_radps, 0.8, 1e-12);
  EXPECT_EQ(v.wheels.size(), 4u);
}

// Without steering joints every wheel is unsteered (a skid-steer vehicle):
// no wheelbase, and all four wheels listed with their positions.
TEST_F(UrdfVehicleTest, UnsteeredVehicleHasAllWheelsRear) {
  const UrdfVehicle v =
      LoadUrdfVehicle(WriteUrdf("skid.urdf", FourWheeler(false)));
  EXPECT_EQ(v.num_steer_joints, 0);
  EXPECT_EQ(v.num_rear_wheels, 4);
  EXPECT_EQ(v.wheelbase_m, 0.0);
  EXPECT_NEAR(v.rear_axle_x_m, 0.6, 1e-12);  // mean x of all wheels
  EXPECT_NEAR(v.yaw_inertia_kg_m2, 3.32, 1e-12);
  int left = 0;
  for (const UrdfWheel& w : v.wheels) left += w.y_m > 0 ? 1 : 0;
  EXPECT_EQ(left, 2);
}

// A skid-steer vehicle, one element per line so that errors can be pinned
// to a line: the base link (line 3) with `mass` and an inertia whose ixx
// and ixy are given, the rear-left wheel link (line 4) with `radius`.
std::string Skid(const std::string& mass, const std::string& ixx = "1",
                 const std::string& ixy = "0", const std::string& radius = "0.3",
                 const std::string& inertial = "") {
  const std::string base_inertial =
      inertial.empty()
          ? "<inertial><mass value='" + mass + "'/><inertia ixx='" + ixx +
                "' ixy='" + ixy + "' ixz='0' iyy='1' iyz='0' izz='1'/></inertial>"
          : inertial;
  auto wheel = [](const std::string& name, const std::string& r) {
    return "<link name='" + name + "'><inertial><mass value='1'/><inertia "
           "ixx='0.02' ixy='0' ixz='0' iyy='0.03' iyz='0' izz='0.02'/>"
           "</inertial><collision><geometry><cylinder radius='" + r +
           "' length='0.1'/></geometry></collision></link>\n";
  };
  auto joint = [](const std::string& name, const std::string& y) {
    return "<joint name='" + name + "_joint' type='continuous'><parent "
           "link='base_link'/><child link='" + name + "'/><origin xyz='0 " +
           y + " 0'/><axis xyz='0 1 0'/></joint>\n";
  };
  return "<?xml version='1.0'?>\n<robot name='skid'>\n<link name='base_link'>" +
         base_inertial + "</link>\n" + wheel("rl", radius) +
         wheel("rr", "0.3") + joint("rl", "0.4") + joint("rr", "-0.4") +
         "</robot>\n";
}

// The error LoadUrdfVehicle throws for `text`, from a file of its own.
struct LoadFailure {
  std::string path;
  InputError error;
};
LoadFailure LoadError(const furrow_test::TempDir& dir, const std::string& name,
                      const std::string& text) {
  const std::string path = dir.Write(name, text);
  return {path, CatchInputError([&] { LoadUrdfVehicle(path); })};
}

TEST_F(UrdfVehicleTest, TheSkidTextLoads) {
  const furrow_test::TempDir dir;
  const UrdfVehicle v = LoadUrdfVehicle(dir.Write("ok.urdf", Skid("165")));
  EXPECT_DOUBLE_EQ(v.mass_kg, 167.0);
}

// Values urdfdom would read leniently (a decimal comma, a word, NaN) are
// rejected by the strict reader at their line, naming the link.
TEST_F(UrdfVehicleTest, NonNumbersAreErrorsAtTheirLine) {
  const furrow_test::TempDir dir;
  struct Case {
    const char* name;
    std::string text;
    const char* value;
  };
  const Case cases[] = {
      {"comma.urdf", Skid("165,0"), "'165,0'"},
      {"word.urdf", Skid("165", "1 kg"), "'1 kg'"},
      {"nan.urdf", Skid("nan"), "'nan'"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const LoadFailure f = LoadError(dir, c.name, c.text);
    EXPECT_EQ(f.error.where().file, f.path);
    EXPECT_EQ(f.error.where().line, 3);
    EXPECT_THAT(f.error.what(), ::testing::HasSubstr(f.path + ":3:"));
    EXPECT_THAT(f.error.what(), ::testing::HasSubstr("link 'base_link'"));
    EXPECT_THAT(f.error.what(), ::testing::HasSubstr(c.value));
  }
}

// Numbers that are numbers but not physical: the range checks of
// DescribeUrdfVehicle, at the link's line.
TEST_F(UrdfVehicleTest, UnphysicalValuesAreErrorsAtTheLinkLine) {
  const furrow_test::TempDir dir;
  {
    const LoadFailure f = LoadError(dir, "radius.urdf", Skid("165", "1", "0", "-0.3"));
    EXPECT_EQ(f.error.where().file, f.path);
    EXPECT_EQ(f.error.where().line, 4);
    EXPECT_THAT(f.error.what(),
                ::testing::HasSubstr(f.path + ":4: link 'rl' <collision>: "
                                     "cylinder radius -0.3 m; expected > 0"));
  }
  {
    // Eigenvalues of [[1 2 0] [2 1 0] [0 0 1]]: -1, 1, 3.
    const LoadFailure f = LoadError(dir, "notpd.urdf", Skid("165", "1", "2"));
    EXPECT_EQ(f.error.where().line, 3);
    EXPECT_THAT(f.error.what(),
                ::testing::HasSubstr(f.path + ":3: link 'base_link': inertia "
                                     "(ixx 1, ixy 2, ixz 0, iyy 1, iyz 0, izz "
                                     "1) is not positive definite"));
  }
  {
    // Positive definite, but iyy + izz = 2 < ixx = 3: no body has it.
    const LoadFailure f = LoadError(dir, "triangle.urdf", Skid("165", "3"));
    EXPECT_EQ(f.error.where().line, 3);
    EXPECT_THAT(f.error.what(),
                ::testing::HasSubstr("link 'base_link': inertia (ixx 3, ixy 0, "
                                     "ixz 0, iyy 1, iyz 0, izz 1) breaks the "
                                     "triangle inequality iyy + izz >= ixx"));
  }
  {
    const LoadFailure f = LoadError(dir, "negmass.urdf", Skid("-165"));
    EXPECT_EQ(f.error.where().line, 3);
    EXPECT_THAT(f.error.what(),
                ::testing::HasSubstr("link 'base_link': mass -165.000000 is "
                                     "invalid; expected >= 0"));
  }  {
    // A chassis whose mass is 0 but whose inertia is not: a mass left out,
    // which would silently lighten the vehicle by the chassis' mass.
    const LoadFailure f = LoadError(dir, "zeromass.urdf", Skid("0"));
    EXPECT_EQ(f.error.where().line, 3);
    EXPECT_THAT(f.error.what(),
                ::testing::HasSubstr("link 'base_link': mass 0 with inertia (ixx "
                                     "1, ixy 0, ixz 0, iyy 1, iyz 0, izz 1); "
                                     "expected a mass > 0 (a massless frame has "
                                     "a zero inertia)"));
  }
}

// An <inertial> urdfdom cannot parse (no <inertia>) is an error naming the
// file, with urdfdom's message naming the link and our reader's line.
TEST_F(UrdfVehicleTest, AnInertialUrdfdomCannotParseIsAnError) {
  const furrow_test::TempDir dir;
  const LoadFailure f = LoadError(
      dir, "noinertia.urdf",
      Skid("", "", "", "0.3", "<inertial><mass value='165'/></inertial>"));
  EXPECT_EQ(f.error.where().file, f.path);
  EXPECT_THAT(f.error.what(),
              ::testing::HasSubstr("urdfdom could not parse the URDF: "));
  EXPECT_THAT(f.error.what(), ::testing::HasSubstr("base_link"));
  EXPECT_THAT(f.error.what(), ::testing::HasSubstr(f.path + ":3:"));
}

// The range checks on a tree built by hand (as from urdfdom's model): a NaN
// mass and joint limits the other way round, named with the tree's lines.
TEST_F(UrdfVehicleTest, DescribeChecksTheTreesNumbers) {
  UrdfTree tree;
  UrdfLink base;
  base.name = "base_link";
  base.line = 7;
  base.has_inertial = true;
  base.inertial.mass_kg = std::numeric_limits<double>::quiet_NaN();
  base.inertial.ixx_kg_m2 = base.inertial.iyy_kg_m2 = base.inertial.izz_kg_m2 = 1;
  tree.links.push_back(base);
  const std::string nan =
      InputErrorMessage([&] { DescribeUrdfVehicle(tree, "t.urdf"); });
  EXPECT_THAT(nan, ::testing::HasSubstr("t.urdf:7: link 'base_link': mass nan "
                                        "is invalid; expected >= 0"));
  tree.links[0].inertial.mass_kg = 2.0;
  UrdfLink knuckle;
  knuckle.name = "knuckle";
  tree.links.push_back(knuckle);
  UrdfJoint steer;
  steer.name = "steer";
  steer.line = 12;
  steer.type = UrdfJointType::kRevolute;
  steer.parent = "base_link";
  steer.child = "knuckle";
  steer.has_limit = true;
  steer.limit.lower = 0.5;
  steer.limit.upper = -0.5;
  tree.joints.push_back(steer);
  EXPECT_THAT(InputErrorMessage([&] { DescribeUrdfVehicle(tree, "t.urdf"); }),
              ::testing::HasSubstr("t.urdf:12: joint 'steer': limit lower 0.5, "
                                   "upper -0.5; expected finite with lower <= "
                                   "upper"));
  tree.joints[0].limit = {-0.5, 0.5, -1.0, 1.0};
  EXPECT_THAT(InputErrorMessage([&] { DescribeUrdfVehicle(tree, "t.urdf"); }),
              ::testing::HasSubstr("joint 'steer': limit velocity -1; expected "
                                   "finite and >= 0"));
}

}  // namespace
}  // namespace furrow
