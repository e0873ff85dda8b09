// Mass properties from a URDF against hand-computed values: total mass,
// combined CG and the yaw and roll inertias about it (parallel-axis
// theorem), plus the wheel geometry, with and without steering joints.
#include "furrow/io/urdf_vehicle.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "furrow/core/error.h"

namespace furrow {
namespace {

std::string WriteUrdf(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / "furrow_urdf_test";
  std::filesystem::create_directories(dir);
  const auto path = (dir / name).string();
  std::ofstream(path) << text;
  return path;
}

std::string Wheel(const std::string& name, const std::string& parent,
                  const std::string& xyz) {
  return "<link name='" + name + "'><inertial><mass value='1'/>"
         "<inertia ixx='0.02' ixy='0' ixz='0' iyy='0.03' iyz='0' izz='0.01'/>"
         "</inertial><collision><geometry><cylinder radius='0.3' length='0.2'/>"
         "</geometry></collision></link>"
         "<joint name='" + name + "_joint' type='continuous'><parent link='" +
         parent + "'/><child link='" + name + "'/><origin xyz='" + xyz +
         "'/><axis xyz='0 1 0'/></joint>";
}

// A chassis of 8 kg at (0.6, 0, 0.4) with I = diag(0.5, 1.0, 1.2), and four
// 1 kg wheels (own I = diag(0.02, 0.03, 0.01)) at x = 0 and 1.2, y = +-0.4,
// z = 0; the front ones under massless steering knuckles.
std::string FourWheeler(bool steered) {
  std::string s = "<robot name='box'><link name='base_link'><inertial>"
                  "<origin xyz='0.6 0 0.4'/><mass value='8'/>"
                  "<inertia ixx='0.5' ixy='0' ixz='0' iyy='1.0' iyz='0' "
                  "izz='1.2'/></inertial></link>";
  s += Wheel("rl", "base_link", "0 0.4 0") + Wheel("rr", "base_link", "0 -0.4 0");
  if (steered) {
    for (const char* side : {"l", "r"}) {
      const std::string y = std::string(side) == "l" ? "0.4" : "-0.4";
      s += std::string("<link name='k") + side + "'/>" + "<joint name='steer_" +
           side + "' type='revolute'><parent link='base_link'/><child link='k" +
           side + "'/><origin xyz='1.2 " + y + " 0'/><axis xyz='0 0 1'/>"
           "<limit lower='-0.6' upper='0.6' effort='10' velocity='0.8'/></joint>";
      s += Wheel(std::string("f") + side, std::string("k") + side, "0 0 0");
    }
  } else {
    s += Wheel("fl", "base_link", "1.2 0.4 0") +
         Wheel("fr", "base_link", "1.2 -0.4 0");
  }
  return s + "</robot>";
}

TEST(UrdfVehicleTest, MassPropertiesAboutTheCombinedCg) {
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
TEST(UrdfVehicleTest, UnsteeredVehicleHasAllWheelsRear) {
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

}  // namespace
}  // namespace furrow
