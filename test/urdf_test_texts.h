#pragma once
// URDF texts shared by the URDF and scenario-loader tests: a four-wheeler
// box (steered through knuckles or not) and a parameterised tractor whose
// steering joint, rear wheel shape and base mass a test can vary.

#include <string>

namespace furrow_test {

inline std::string Wheel(const std::string& name, const std::string& parent,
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
inline std::string FourWheeler(bool steered) {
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

struct UrdfSpec {
  std::string steer_origin = "0.6 0 0";
  std::string steer_axis = "0 0 1";
  std::string steer_limit =
      R"(<limit lower="-0.6" upper="0.4" effort="1" velocity="1.5"/>)";
  std::string rear_shape_tag = "collision";  // or "visual"
  std::string rear_geometry = R"(<cylinder radius="0.15" length="0.1"/>)";
  std::string base_mass = "2.5";
};

inline std::string UrdfText(const UrdfSpec& s) {
  auto inertial = [](const std::string& mass) {
    return "<inertial><mass value=\"" + mass +
           "\"/><inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" "
           "iyz=\"0\" izz=\"0.01\"/></inertial>";
  };
  auto rear_wheel = [&](const std::string& name) {
    return "  <link name=\"" + name + "\">" + inertial("0.25") + "<" +
           s.rear_shape_tag + "><geometry>" + s.rear_geometry +
           "</geometry></" + s.rear_shape_tag + "></link>\n";
  };
  std::string u;
  u += "<?xml version=\"1.0\"?>\n";
  u += "<robot name=\"test_tractor\">\n";
  u += "  <link name=\"base_link\">" + inertial(s.base_mass) + "</link>\n";
  u += rear_wheel("rear_left_wheel");
  u += rear_wheel("rear_right_wheel");
  u += "  <joint name=\"rear_left_joint\" type=\"continuous\"><parent "
       "link=\"base_link\"/><child link=\"rear_left_wheel\"/><origin "
       "xyz=\"0.1 0.2 0\"/><axis xyz=\"0 1 0\"/></joint>\n";
  u += "  <joint name=\"rear_right_joint\" type=\"continuous\"><parent "
       "link=\"base_link\"/><child link=\"rear_right_wheel\"/><origin "
       "xyz=\"0.1 -0.2 0\"/><axis xyz=\"0 1 0\"/></joint>\n";
  u += "  <link name=\"knuckle\">" + inertial("0.1") + "</link>\n";
  u += "  <joint name=\"steer_joint\" type=\"revolute\"><parent "
       "link=\"base_link\"/><child link=\"knuckle\"/><origin xyz=\"" +
       s.steer_origin + "\"/><axis xyz=\"" + s.steer_axis + "\"/>" +
       s.steer_limit + "</joint>\n";
  u += "  <link name=\"front_wheel\">" + inertial("0.15") +
       "<collision><geometry><cylinder radius=\"0.1\" "
       "length=\"0.05\"/></geometry></collision></link>\n";
  u += "  <joint name=\"front_wheel_joint\" type=\"continuous\"><parent "
       "link=\"knuckle\"/><child link=\"front_wheel\"/><origin xyz=\"0 0 "
       "0\"/><axis xyz=\"0 1 0\"/></joint>\n";
  u += "</robot>\n";
  return u;
}

}  // namespace furrow_test
