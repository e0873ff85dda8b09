// ReadUrdfVehicle (our XML reader, no urdfdom) against LoadUrdfVehicle
// (urdfdom, the simulator's reader): for every shipped URDF and every URDF
// text the io tests use, both give exactly the same vehicle, every double
// compared with ==; the same for chains of rpy rotations. Then the
// reader's own errors: located at the line, naming element and attribute.
#include "furrow/config/urdf_description.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "furrow/core/error.h"
#include "furrow/io/urdf_vehicle.h"
#include "../input_error_message.h"
#include "../temp_dir.h"

#include "../urdf_test_texts.h"

namespace furrow {
namespace {

using ::testing::HasSubstr;

const std::string kVehicles = std::string(FURROW_SOURCE_DIR) + "/config/vehicles";

// Each text gets its own file name: LoadUrdfVehicle caches by path, size
// and modification time.
class UrdfDescriptionTest : public ::testing::Test {
 protected:
  // In the test's own scratch directory (furrow_test::TempDir).
  std::string WriteUrdf(const std::string& name, const std::string& text) {
    return dir_.Write(name, text);
  }
  furrow_test::TempDir dir_;
};

// Every field equal, doubles with == (bit-identical up to the sign of 0).
void ExpectSameVehicle(const UrdfVehicle& a, const UrdfVehicle& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.wheelbase_m, b.wheelbase_m);
  EXPECT_EQ(a.track_m, b.track_m);
  EXPECT_EQ(a.rear_wheel_radius_m, b.rear_wheel_radius_m);
  EXPECT_EQ(a.mass_kg, b.mass_kg);
  EXPECT_EQ(a.steer_max_rad, b.steer_max_rad);
  EXPECT_EQ(a.steer_rate_max_radps, b.steer_rate_max_radps);
  EXPECT_EQ(a.num_steer_joints, b.num_steer_joints);
  EXPECT_EQ(a.num_front_wheels, b.num_front_wheels);
  EXPECT_EQ(a.num_rear_wheels, b.num_rear_wheels);
  EXPECT_EQ(a.front_track_m, b.front_track_m);
  EXPECT_EQ(a.front_wheel_radius_m, b.front_wheel_radius_m);
  EXPECT_EQ(a.rear_axle_x_m, b.rear_axle_x_m);
  EXPECT_EQ(a.cg_x_m, b.cg_x_m);
  EXPECT_EQ(a.cg_y_m, b.cg_y_m);
  EXPECT_EQ(a.cg_z_m, b.cg_z_m);
  EXPECT_EQ(a.yaw_inertia_kg_m2, b.yaw_inertia_kg_m2);
  EXPECT_EQ(a.roll_inertia_kg_m2, b.roll_inertia_kg_m2);
  ASSERT_EQ(a.wheels.size(), b.wheels.size());
  for (std::size_t i = 0; i < a.wheels.size(); ++i) {
    SCOPED_TRACE("wheel " + std::to_string(i));
    EXPECT_EQ(a.wheels[i].joint, b.wheels[i].joint);
    EXPECT_EQ(a.wheels[i].x_m, b.wheels[i].x_m);
    EXPECT_EQ(a.wheels[i].y_m, b.wheels[i].y_m);
    EXPECT_EQ(a.wheels[i].z_m, b.wheels[i].z_m);
    EXPECT_EQ(a.wheels[i].radius_m, b.wheels[i].radius_m);
    EXPECT_EQ(a.wheels[i].steered, b.wheels[i].steered);
  }
}

// Both readers on one file: the same vehicle, or the same error text.
void ExpectSameFromBoth(const std::string& path) {
  SCOPED_TRACE(path);
  std::string read_error, load_error;
  UrdfVehicle read, load;
  try {
    read = ReadUrdfVehicle(path);
  } catch (const InputError& e) {
    read_error = e.what();
  }
  try {
    load = LoadUrdfVehicle(path);
  } catch (const InputError& e) {
    load_error = e.what();
  }
  EXPECT_EQ(read_error, load_error);
  if (read_error.empty() && load_error.empty()) ExpectSameVehicle(read, load);
}

InputError ParseError(const std::string& text) {
  return CatchInputError([&] { ParseUrdfXml(text, "v.urdf"); });
}

using furrow_test::FourWheeler;
using furrow_test::UrdfSpec;
using furrow_test::UrdfText;

// ---------------------------------------------------------------------------
// The same vehicle from both readers.

TEST_F(UrdfDescriptionTest, EveryShippedUrdfGivesTheSameVehicleFromBothReaders) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kVehicles)) {
    if (entry.path().extension() != ".urdf") continue;
    ExpectSameFromBoth(entry.path().string());
    // And the shipped vehicles do load (no error on either side).
    EXPECT_NO_THROW(ReadUrdfVehicle(entry.path().string()));
    ++count;
  }
  EXPECT_GE(count, 4);
}

TEST_F(UrdfDescriptionTest, TheIoTestTextsGiveTheSameResultFromBothReaders) {
  ExpectSameFromBoth(WriteUrdf("four.urdf", FourWheeler(true)));
  ExpectSameFromBoth(WriteUrdf("skid.urdf", FourWheeler(false)));
  ExpectSameFromBoth(WriteUrdf("spec.urdf", UrdfText(UrdfSpec{})));
  {
    UrdfSpec spec;
    spec.rear_shape_tag = "visual";
    spec.rear_geometry = R"(<sphere radius="0.12"/>)";
    ExpectSameFromBoth(WriteUrdf("visual.urdf", UrdfText(spec)));
  }
  {
    UrdfSpec spec;
    spec.steer_limit =
        R"(<limit lower="-0.4" upper="0.4" effort="1" velocity="0"/>)";
    ExpectSameFromBoth(WriteUrdf("norate.urdf", UrdfText(spec)));
  }
  {
    UrdfSpec spec;
    spec.steer_axis = "1 0 0";
    ExpectSameFromBoth(WriteUrdf("nosteer.urdf", UrdfText(spec)));
  }
  // The texts the io tests expect to be rejected by the math: the same
  // error, word for word.
  {
    UrdfSpec spec;
    spec.steer_origin = "-0.3 0 0";
    ExpectSameFromBoth(WriteUrdf("backwards.urdf", UrdfText(spec)));
  }
  {
    UrdfSpec spec;
    spec.rear_geometry = R"(<box size="0.1 0.1 0.1"/>)";
    ExpectSameFromBoth(WriteUrdf("box.urdf", UrdfText(spec)));
  }
  {
    std::string text = UrdfText(UrdfSpec{});
    for (std::size_t a; (a = text.find("<inertial>")) != std::string::npos;) {
      const std::size_t b = text.find("</inertial>", a);
      text.erase(a, b + std::string("</inertial>").size() - a);
    }
    ExpectSameFromBoth(WriteUrdf("massless.urdf", text));
  }
  {
    UrdfSpec spec;
    spec.steer_limit =
        R"(<limit lower="0" upper="0.4" effort="1" velocity="1"/>)";
    ExpectSameFromBoth(WriteUrdf("zerosteer.urdf", UrdfText(spec)));
  }
  {
    UrdfSpec spec;
    spec.base_mass = "-1";
    ExpectSameFromBoth(WriteUrdf("negmass.urdf", UrdfText(spec)));
  }
  ExpectSameFromBoth(WriteUrdf("missing.urdf", "") + ".absent");
}

// A vehicle whose wheels sit below rotated frames: a yawed, rolled axle
// carrier (fixed joint with rpy) carries the rear wheels, whose own joints
// turn again; the steering knuckles hang under a pitched mount; inertial
// and collision origins are rotated too. Both readers compose the same
// quaternions in the same order, so every number matches bit for bit.
TEST_F(UrdfDescriptionTest, RpyChainsGiveTheSameResultFromBothReaders) {
  auto inertial = [](const std::string& xyz, const std::string& rpy,
                     const std::string& mass) {
    return "<inertial><origin xyz='" + xyz + "' rpy='" + rpy +
           "'/><mass value='" + mass +
           "'/><inertia ixx='0.31' ixy='0.011' ixz='-0.02' iyy='0.47' "
           "iyz='0.003' izz='0.53'/></inertial>";
  };
  auto wheel_link = [&](const std::string& name, const std::string& r) {
    return "<link name='" + name + "'>" + inertial("0 0.01 0", "1.5707963 0 0", "3.3") +
           "<collision><origin rpy='1.5707963 0 0'/><geometry><cylinder "
           "radius='" + r + "' length='0.1'/></geometry></collision></link>\n";
  };
  std::string s = "<?xml version='1.0' encoding='utf-8'?>\n"
                  "<!-- rotated frames all the way down -->\n"
                  "<robot name='rotated'>\n"
                  "<link name='base_link'>" +
                  inertial("0.7 0.02 0.3", "0.01 -0.03 0.2", "61.7") +
                  "</link>\n<link name='carrier'>" +
                  inertial("0 0 0.05", "0 0 0.4", "7.25") + "</link>\n" +
                  "<joint name='carrier_mount' type='fixed'><parent "
                  "link='base_link'/><child link='carrier'/><origin "
                  "xyz='0.05 0.01 -0.02' rpy='0.05 -0.02 0.3'/></joint>\n";
  for (const char* side : {"left", "right"}) {
    const bool left = std::string(side) == "left";
    s += wheel_link(std::string("rear_") + side, "0.3185");
    s += std::string("<joint name='rear_") + side +
         "_joint' type='continuous'><parent link='carrier'/><child "
         "link='rear_" + side + "'/><origin xyz='0 " + (left ? "0.41" : "-0.43") +
         " 0' rpy='0 0.2 -0.1'/><axis xyz='0 1 0'/></joint>\n";
  }
  s += "<link name='mount'>" + inertial("0 0 0", "0 0.1 0", "2.5") + "</link>\n"
       "<joint name='mount_joint' type='fixed'><parent link='base_link'/>"
       "<child link='mount'/><origin xyz='1.31 0 0.07' rpy='0 0.12 0.015'/>"
       "</joint>\n";
  for (const char* side : {"left", "right"}) {
    const bool left = std::string(side) == "left";
    s += std::string("<link name='knuckle_") + side + "'>" +
         inertial("0 0 -0.02", "0.3 0.2 0.1", "0.8") + "</link>\n";
    s += std::string("<joint name='steer_") + side +
         "' type='revolute'><parent link='mount'/><child link='knuckle_" +
         side + "'/><origin xyz='0.01 " + (left ? "0.37" : "-0.37") +
         " 0' rpy='0.02 0 0'/><axis xyz='0 0 1'/><limit lower='-0.61' "
         "upper='0.59' effort='50' velocity='0.9'/></joint>\n";
    s += wheel_link(std::string("front_") + side, "0.2286");
    s += std::string("<joint name='front_") + side +
         "_joint' type='continuous'><parent link='knuckle_" + side +
         "'/><child link='front_" + side + "'/><origin xyz='0 " +
         (left ? "0.05" : "-0.05") + " -0.04' rpy='0 0 0.03'/>"
         "<axis xyz='0 1 0'/></joint>\n";
  }
  s += "</robot>\n";
  const std::string path = WriteUrdf("rotated.urdf", s);
  ExpectSameFromBoth(path);
  const UrdfVehicle v = ReadUrdfVehicle(path);
  EXPECT_EQ(v.num_steer_joints, 2);
  EXPECT_EQ(v.num_front_wheels, 2);
  EXPECT_EQ(v.num_rear_wheels, 2);
  EXPECT_GT(v.wheelbase_m, 1.0);
  EXPECT_DOUBLE_EQ(v.rear_wheel_radius_m, 0.3185);
}

// Random rotations and numbers written with 17 significant digits: the
// quaternions and the numbers read match urdfdom's bit for bit (the CG and
// the inertias depend on every one of them).
TEST_F(UrdfDescriptionTest, RandomRotationsGiveTheSameResultFromBothReaders) {
  std::mt19937 rng(20240611);
  std::uniform_real_distribution<double> angle(-3.2, 3.2), pos(-1.0, 1.0),
      mass(0.1, 20.0);
  auto num = [](double x) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", x);
    return std::string(buf);
  };
  for (int trial = 0; trial < 20; ++trial) {
    std::string s = "<robot name='r'>\n<link name='base_link'/>\n";
    std::string parent = "base_link";
    for (int k = 0; k < 6; ++k) {
      // (appended, not "l" + to_string: GCC 12 warns falsely, -Wrestrict)
      std::string name = "l";
      name += std::to_string(k);
      s += "<link name='" + name + "'><inertial><origin xyz='" + num(pos(rng)) +
           " " + num(pos(rng)) + " " + num(pos(rng)) + "' rpy='" +
           num(angle(rng)) + " " + num(angle(rng)) + " " + num(angle(rng)) +
           "'/><mass value='" + num(mass(rng)) +
           "'/><inertia ixx='0.3' ixy='0.01' ixz='0.02' iyy='0.4' iyz='0.03' "
           "izz='0.5'/></inertial></link>\n";
      s += "<joint name='j" + std::to_string(k) + "' type='fixed'><parent link='" +
           parent + "'/><child link='" + name + "'/><origin xyz='" +
           num(pos(rng)) + " 0 0' rpy='" + num(angle(rng)) + " " +
           num(angle(rng)) + " " + num(angle(rng)) + "'/></joint>\n";
      parent = k % 2 == 0 ? name : "base_link";
    }
    // One rear wheel on the root so the vehicle is complete.
    s += "<link name='w'><collision><geometry><sphere radius='0.25'/>"
         "</geometry></collision></link><joint name='wj' type='continuous'>"
         "<parent link='base_link'/><child link='w'/><axis xyz='0 1 0'/>"
         "</joint>\n</robot>\n";
    const std::string path =
        WriteUrdf("random" + std::to_string(trial) + ".urdf", s);
    ExpectSameFromBoth(path);
    EXPECT_NO_THROW(ReadUrdfVehicle(path));
  }
}

// The reader's XML: single and double quotes, entities, comments,
// processing instructions, self-closing tags and ignored text.
TEST_F(UrdfDescriptionTest, ReadsTheXmlSubsetOfUrdf) {
  const std::string text =
      "\xEF\xBB\xBF<?xml version=\"1.0\"?>\n"
      "<!-- a comment with <tags> & ampersands -->\n"
      "<robot name=\"a &lt;b&gt; &amp; &quot;c&quot; &apos;d&apos; &#65;&#x42;\""
      " version='1.0'>\n"
      "  some text\n"
      "  <link name='base'>\n"
      "    <inertial><mass value=' 2.5 '/>\n"
      "      <inertia ixx='+1' ixy='0' ixz='0' iyy='1e-1' iyz='0' izz='.5'/>\n"
      "    </inertial>\n"
      "  </link>\n"
      "  <link name = \"w\" ><visual><geometry><box size='1 2\t3'/></geometry>"
      "</visual></link>\n"
      "  <joint name='j' type='continuous'><parent link='base'/>"
      "<child link='w'/><?pi ignored?></joint>\n"
      "  <gazebo><anything goes='here'/></gazebo>\n"
      "</robot>\n<!-- trailing -->\n";
  const UrdfTree t = ParseUrdfXml(text, "x.urdf");
  EXPECT_EQ(t.name, "a <b> & \"c\" 'd' AB");
  ASSERT_EQ(t.links.size(), 2u);
  EXPECT_EQ(t.links[0].name, "base");
  EXPECT_EQ(t.links[0].line, 5);
  EXPECT_TRUE(t.links[0].has_inertial);
  EXPECT_EQ(t.links[0].inertial.mass_kg, 2.5);
  EXPECT_EQ(t.links[0].inertial.ixx_kg_m2, 1.0);
  EXPECT_EQ(t.links[0].inertial.iyy_kg_m2, 0.1);
  EXPECT_EQ(t.links[0].inertial.izz_kg_m2, 0.5);
  ASSERT_EQ(t.links[1].visuals.size(), 1u);
  EXPECT_EQ(t.links[1].visuals[0].geometry.type, UrdfGeometryType::kBox);
  EXPECT_EQ(t.links[1].visuals[0].geometry.size_m,
            (std::array<double, 3>{1.0, 2.0, 3.0}));
  ASSERT_EQ(t.joints.size(), 1u);
  EXPECT_EQ(t.joints[0].type, UrdfJointType::kContinuous);
  EXPECT_EQ(t.joints[0].parent, "base");
  EXPECT_EQ(t.joints[0].child, "w");
  EXPECT_EQ(t.joints[0].axis, (std::array<double, 3>{1.0, 0.0, 0.0}));
  EXPECT_FALSE(t.joints[0].has_limit);
  EXPECT_EQ(t.joints[0].line, 11);
}

// The rotation of an rpy origin: urdfdom's formula (a quarter turn in yaw
// is the quaternion (0, 0, sin(pi/4), cos(pi/4))).
TEST_F(UrdfDescriptionTest, QuaternionFromRpy) {
  const auto q = UrdfQuaternionFromRpy(0.0, 0.0, 1.5707963267948966);
  EXPECT_DOUBLE_EQ(q[0], 0.0);
  EXPECT_DOUBLE_EQ(q[1], 0.0);
  EXPECT_NEAR(q[2], std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(q[3], std::sqrt(0.5), 1e-15);
  const auto id = UrdfQuaternionFromRpy(0.0, 0.0, 0.0);
  EXPECT_EQ(id, (std::array<double, 4>{0.0, 0.0, 0.0, 1.0}));
}

// ---------------------------------------------------------------------------
// Errors: located and named.

// Pins that a number with a decimal comma is rejected at its line and
// column, naming the element, the attribute, the link and the value.
TEST_F(UrdfDescriptionTest, DecimalCommaIsRejectedNamingLineElementAndAttribute) {
  std::string text = UrdfText(UrdfSpec{});
  text.replace(text.find("value=\"2.5\""), 11, "value=\"165,0\"");
  const InputError e = ParseError(text);
  EXPECT_EQ(e.where().file, "v.urdf");
  EXPECT_EQ(e.where().line, 3);
  EXPECT_GT(e.where().column, 0);
  EXPECT_EQ(e.field(), "mass.value");
  EXPECT_THAT(e.what(), HasSubstr("v.urdf:3:"));
  EXPECT_THAT(e.what(), HasSubstr("value '165,0' in link 'base_link' is not a "
                                  "finite number"));
}

// Pins that a word in a vector is rejected, naming the joint.
TEST_F(UrdfDescriptionTest, WordInANumberIsRejected) {
  UrdfSpec spec;
  spec.steer_origin = "0.6 abc 0";
  const InputError e = ParseError(UrdfText(spec));
  EXPECT_EQ(e.where().line, 9);
  EXPECT_EQ(e.field(), "origin.xyz");
  EXPECT_THAT(e.what(), HasSubstr("value '0.6 abc 0' in joint 'steer_joint' "
                                  "is not three finite numbers"));
  // And in a scalar, a number with a unit, a trailing word, inf and nan,
  // and a vector of two or four numbers.
  for (const char* bad : {"abc", "0.6m", "1.5 x", "inf", "nan", "1e999", "",
                          "0x10", "1..5"}) {
    UrdfSpec s2;
    s2.steer_limit = std::string("<limit lower=\"-0.6\" upper=\"") + bad +
                     "\" effort=\"1\" velocity=\"1.5\"/>";
    const InputError e2 = ParseError(UrdfText(s2));
    EXPECT_EQ(e2.where().line, 9) << bad;
    EXPECT_EQ(e2.field(), "limit.upper") << bad;
    EXPECT_THAT(e2.what(), HasSubstr("is not a finite number")) << bad;
  }
  for (const char* bad : {"0.6 0", "0.6 0 0 0"}) {
    UrdfSpec s3;
    s3.steer_origin = bad;
    EXPECT_THAT(ParseError(UrdfText(s3)).what(),
                HasSubstr("is not three finite numbers"))
        << bad;
  }
}

// Pins that malformed XML is reported at the line of the fault.
TEST_F(UrdfDescriptionTest, MalformedXmlIsLocated) {
  struct Case {
    std::string text;
    int line;
    std::string message;
  };
  const std::vector<Case> cases = {
      {"<robot name='x'>\n<link name='a'>\n</robot>\n", 3,
       "end tag </robot> does not match <link> opened at line 2"},
      {"<robot name='x'>\n<link name='a'/>\n", 1,
       "element <robot> is not closed"},
      {"<robot name='x'>\n<link name=a/>\n</robot>", 2,
       "the value of attribute 'name' of <link> is not in quotes"},
      {"<robot name='x'>\n<link name='a' name='b'/>\n</robot>", 2,
       "attribute 'name' given twice"},
      {"<robot name='x'>\n\n<link name='a &nbsp;'/>\n</robot>", 3,
       "unknown entity reference '&nbsp;'"},
      {"<robot name='x'>\n<!-- never closed\n</robot>", 2,
       "comment is not closed"},
      {"<?xml version='1.0'?>\n<!DOCTYPE robot>\n<robot name='x'/>", 2,
       "DOCTYPE declarations are not supported"},
      {"<robot name='x'>\n<link name='a'><![CDATA[x]]></link>\n</robot>", 2,
       "CDATA sections are not supported"},
      {"<robot name='x'><link name='a'/></robot>\n<robot name='y'/>", 2,
       "a second root element <robot>"},
      {"", 1, "no root element"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.text);
    const InputError e = ParseError(c.text);
    EXPECT_EQ(e.where().file, "v.urdf");
    EXPECT_EQ(e.where().line, c.line);
    EXPECT_THAT(e.what(), HasSubstr("malformed XML: " + c.message));
  }
}

// Pins the URDF-level errors of the reader: located at the element.
TEST_F(UrdfDescriptionTest, UrdfStructureErrorsAreLocated) {
  struct Case {
    std::string text;
    int line;
    std::string message;
  };
  const std::string wheel =
      "<link name='w'/>\n<joint name='j' type='continuous'><parent "
      "link='b'/><child link='w'/></joint>\n";
  const std::vector<Case> cases = {
      {"<world name='w'/>", 1, "the root element is <world>; expected <robot>"},
      {"<robot>\n<link name='b'/>\n</robot>", 1,
       "<robot> has no 'name' attribute"},
      {"<robot name='x' version='2.0'>\n<link name='b'/></robot>", 1,
       "URDF version '2.0' is not supported"},
      {"<robot name='x'>\n</robot>", 1, "the robot has no <link>"},
      {"<robot name='x'>\n<link name='b'/>\n<link name='b'/>\n</robot>", 3,
       "link 'b' is defined twice (first at line 2)"},
      {"<robot name='x'>\n<link name='b'/>\n" + wheel + wheel + "</robot>", 5,
       "link 'w' is defined twice"},
      {"<robot name='x'>\n<link name='b'/>\n<joint name='j' type='continuous'>"
       "<parent link='b'/><child link='nowhere'/></joint>\n</robot>",
       3, "joint 'j' names link 'nowhere', which is not defined"},
      {"<robot name='x'>\n<link name='b'/>\n<link name='c'/>\n</robot>", 1,
       "two root links (no joint's child): 'b' (line 2) and 'c' (line 3)"},
      {"<robot name='x'>\n<link name='b'/>\n<link name='w'/>\n<joint name='j' "
       "type='wobbly'><parent link='b'/><child link='w'/></joint>\n</robot>",
       4, "joint 'j' has unknown type 'wobbly'"},
      {"<robot name='x'>\n<link name='b'/>\n<link name='w'/>\n<joint name='j' "
       "type='revolute'><parent link='b'/><child link='w'/></joint>\n</robot>",
       4, "joint 'j' is revolute but has no <limit>"},
      {"<robot name='x'>\n<link name='b'/>\n<link name='w'/>\n<joint name='j' "
       "type='revolute'><parent link='b'/><child link='w'/>\n<limit "
       "lower='0' upper='1' velocity='1'/></joint>\n</robot>",
       5, "<limit> has no 'effort' attribute"},
      {"<robot name='x'>\n<link name='b'>\n<inertial><mass value='1'/>"
       "</inertial></link>\n</robot>",
       3, "<inertial> in link 'b' has no <inertia>"},
      {"<robot name='x'>\n<link name='b'>\n<collision><geometry><cone/>"
       "</geometry></collision></link>\n</robot>",
       3, "unknown geometry <cone> in link 'b'"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.text);
    const InputError e = ParseError(c.text);
    EXPECT_EQ(e.where().file, "v.urdf");
    EXPECT_EQ(e.where().line, c.line);
    EXPECT_THAT(e.what(), HasSubstr(c.message));
  }
}

// Pins that ReadUrdfVehicle names the file when it cannot be read.
TEST_F(UrdfDescriptionTest, MissingFileIsNamed) {
  const std::string path = WriteUrdf("gone.urdf", "") + ".absent";
  const InputError e = CatchInputError([&] { ReadUrdfVehicle(path); });
  EXPECT_EQ(e.where().file, path);
  EXPECT_EQ(e.where().line, 0);
  EXPECT_THAT(e.what(), HasSubstr("cannot open the URDF file for reading"));
}

// Pins that DescribeUrdfVehicle checks the tree it is given (a tree built
// by hand, not by a reader).
TEST_F(UrdfDescriptionTest, DescribeRejectsATreeWithoutOneRoot) {
  UrdfTree t;
  t.name = "t";
  t.links.push_back(UrdfLink{});
  t.links[0].name = "a";
  t.links.push_back(UrdfLink{});
  t.links[1].name = "b";
  const InputError e =
      CatchInputError([&] { DescribeUrdfVehicle(t, "hand.urdf"); });
  EXPECT_EQ(e.where().file, "hand.urdf");
  EXPECT_THAT(e.what(), HasSubstr("two root links found: 'a' and 'b'"));
}

// Nesting is bounded before any recursive reader sees the text: 64 levels
// pass, the 65th start tag is an error at its line and column. Empty-element
// tags, comments, CDATA, declarations and a '>' in a quoted value open
// nothing.
TEST_F(UrdfDescriptionTest, NestingDeeperThanTheBoundIsALocatedError) {
  auto nested = [](int levels) {
    std::string t = "<?xml version='1.0'?>\n<!DOCTYPE robot>\n";
    for (int k = 0; k < levels; ++k) {
      t += "<e a='>' b=\"/>\"><!-- <c> --><![CDATA[<d>]]><f/>\n";
    }
    for (int k = 0; k < levels; ++k) t += "</e>";
    return t;
  };
  EXPECT_NO_THROW(CheckUrdfXmlDepth(nested(kMaxUrdfXmlDepth), "ok.urdf"));
  const InputError e =
      CatchInputError([&] { CheckUrdfXmlDepth(nested(kMaxUrdfXmlDepth + 1), "deep.urdf"); });
  EXPECT_EQ(e.where().file, "deep.urdf");
  EXPECT_EQ(e.where().line, kMaxUrdfXmlDepth + 3);  // two header lines
  EXPECT_EQ(e.where().column, 1);
  EXPECT_THAT(e.what(), HasSubstr("nested more than 64 deep"));
  // The reader itself and the urdfdom path (whose TinyXML recursion would
  // overflow the stack at a few hundred thousand levels) both refuse it.
  std::string deep = FourWheeler(true);
  const std::size_t end = deep.rfind("</robot>");
  deep.insert(end, std::string(200000 * 3, ' '));
  for (std::size_t k = 0; k < 200000; ++k) deep.replace(end + 3 * k, 3, "<a>");
  deep.insert(end + 3 * 200000, [] {
    std::string c;
    for (int k = 0; k < 200000; ++k) c += "</a>";
    return c;
  }());
  const std::string path = WriteUrdf("deep.urdf", deep);
  EXPECT_THAT(InputErrorMessage([&] { ParseUrdfXml(deep, path); }),
              HasSubstr("nested more than 64 deep"));
  EXPECT_THAT(InputErrorMessage([&] { LoadUrdfVehicle(path); }),
              HasSubstr("nested more than 64 deep"));
}

}  // namespace
}  // namespace furrow
