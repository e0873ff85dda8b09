// Tests of LoadScenario (scenario YAML + vehicle YAML + URDF) and
// LoadUrdfVehicle. Malformed inputs are written by each test into its own
// temporary directory; every error is checked for its type (InputError), the
// file and 1-based line/column it names, the dotted field and the problem.

#include "furrow/io/scenario_loader.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "furrow/core/angles.h"
#include "furrow/core/error.h"
#include "furrow/io/urdf_vehicle.h"
#include "../input_error_message.h"
#include "../temp_dir.h"

#include "../urdf_test_texts.h"

namespace furrow {
namespace {

namespace fs = std::filesystem;
using ::testing::ContainsRegex;
using ::testing::HasSubstr;
using ::testing::Not;

const std::string kSourceDir = FURROW_SOURCE_DIR;
const std::string kDefaultScenario =
    kSourceDir + "/config/scenarios/lego_tractor.yaml";
const std::string kLegoVehicleYaml =
    kSourceDir + "/config/vehicles/lego_nxt.yaml";
const std::string kLegoUrdf = kSourceDir + "/config/vehicles/lego_nxt.urdf";

// A small valid scenario; tests edit single lines of it. Its lines are:
//   1 name: probe
//   2 vehicle: <source>/config/vehicles/lego_nxt.yaml     (value at col 10)
//   3 pose_sensor:
//   4   period_s: 0.05
//   5 controller:
//   6   type: heading_error
//   7   period_s: 0.05                                      (value at col 13)
//   8   lookahead_m: 0.2                                    (value at col 16)
//   9   heading_gain: 1.5
//  10   cruise_speed_mps: 0.2                               (value at col 21)
//  11 route:
//  12   waypoints:
//  13     - [0.0, 0.0]
//  14     - [1.0, 0.0]                                      (value at col 7)
//  15     - [2.0, 0.5]
//  16 simulation:
//  17   duration_s: 30
//  18   seed: 7
std::vector<std::string> BaseLines() {
  return {
      "name: probe",
      "vehicle: " + kLegoVehicleYaml,
      "pose_sensor:",
      "  period_s: 0.05",
      "controller:",
      "  type: heading_error",
      "  period_s: 0.05",
      "  lookahead_m: 0.2",
      "  heading_gain: 1.5",
      "  cruise_speed_mps: 0.2",
      "route:",
      "  waypoints:",
      "    - [0.0, 0.0]",
      "    - [1.0, 0.0]",
      "    - [2.0, 0.5]",
      "simulation:",
      "  duration_s: 30",
      "  seed: 7",
  };
}

// Line edits on BaseLines(); line numbers are 1-based and refer to the lines
// as they are when the edit is applied.
class Lines {
 public:
  Lines() : lines_(BaseLines()) {}
  Lines& Replace(std::size_t line, const std::string& text) {
    lines_.at(line - 1) = text;
    return *this;
  }
  Lines& InsertAfter(std::size_t line, const std::string& text) {
    lines_.insert(lines_.begin() + static_cast<std::ptrdiff_t>(line), text);
    return *this;
  }
  Lines& Erase(std::size_t first, std::size_t last) {
    lines_.erase(lines_.begin() + static_cast<std::ptrdiff_t>(first - 1),
                 lines_.begin() + static_cast<std::ptrdiff_t>(last));
    return *this;
  }
  std::string Text() const {
    std::string s;
    for (const auto& l : lines_) s += l + "\n";
    return s;
  }

 private:
  std::vector<std::string> lines_;
};

// A URDF with known numbers:
//   base_link mass 2.5; rear_left_wheel and rear_right_wheel (mass 0.25 each,
//   cylinder radius 0.15) on continuous joints at (0.1, +-0.2, 0), axis y;
//   knuckle (mass 0.1) on a revolute steering joint at steer_origin;
//   front_wheel (mass 0.15, radius 0.1) on a continuous joint under the
//   knuckle, axis y.
// So: mass 3.25 kg, wheelbase 0.6 - 0.1 = 0.5 m, track 0.4 m, rear radius
// 0.15 m, steer limit min(|-0.6|, |0.4|) = 0.4 rad, steer rate 1.5 rad/s.
using furrow_test::UrdfSpec;
using furrow_test::UrdfText;

InputError ScenarioError(const std::string& path) {
  return CatchInputError([&] { LoadScenario(path); });
}

InputError UrdfError(const std::string& path) {
  return CatchInputError([&] { LoadUrdfVehicle(path); });
}

// Checks the located parts of an error: file, line, column and field, and
// that what() begins with "file:line:col: field 'field': " (or "file: " and
// no field part when line or field are absent).
void CheckLocated(const InputError& e, const std::string& file, int line,
                  int column, const std::string& field) {
  EXPECT_EQ(e.where().file, file);
  EXPECT_EQ(e.where().line, line);
  EXPECT_EQ(e.where().column, column);
  EXPECT_EQ(e.field(), field);
  std::string prefix = file;
  if (line > 0) {
    prefix += ":" + std::to_string(line);
    if (column > 0) prefix += ":" + std::to_string(column);
  }
  prefix += ": ";
  if (!field.empty()) prefix += "field '" + field + "': ";
  EXPECT_EQ(std::string(e.what()).substr(0, prefix.size()), prefix)
      << "full message: " << e.what();
}
#define EXPECT_LOCATED(e, file, line, column, field) \
  do {                                               \
    SCOPED_TRACE("EXPECT_LOCATED");                  \
    CheckLocated(e, file, line, column, field);      \
  } while (0)

// Each test gets its own directory under the system temp directory.
class ScenarioLoaderTest : public ::testing::Test {
 protected:
  // Writes text to dir_/name (creating subfolders) and returns the path.
  std::string Write(const std::string& name, const std::string& text) const {
    const fs::path p = dir_ / name;
    fs::create_directories(p.parent_path());
    std::ofstream f(p, std::ios::binary);
    f << text;
    return p.string();
  }
  std::string WriteScenario(const Lines& lines,
                            const std::string& name = "scenario.yaml") const {
    return Write(name, lines.Text());
  }
  std::string Path(const std::string& name) const {
    return (dir_ / name).string();
  }

  furrow_test::TempDir tmp_;
  fs::path dir_ = tmp_.path();
};

// ---------------------------------------------------------------------------
// The shipped scenario.

// Pins every value of config/scenarios/lego_tractor.yaml that is known
// independently from the files themselves.
TEST_F(ScenarioLoaderTest, DefaultScenarioLoadsWithValuesFromTheFiles) {
  const LoadedScenario s = LoadScenario(kDefaultScenario);
  const Scenario& sc = s.scenario;

  EXPECT_EQ(s.scenario_path, kDefaultScenario);
  EXPECT_EQ(s.vehicle_path, kLegoVehicleYaml);
  EXPECT_EQ(s.urdf_path, kLegoUrdf);
  EXPECT_EQ(sc.name, "lego_tractor");
  EXPECT_EQ(s.urdf.name, "lego_nxt_tractor");

  // lego_nxt.urdf: front wheel joints at x = 0.18 (steer joint) + 0 (wheel
  // joint under the knuckle); rear wheel joints at x = 0.
  EXPECT_NEAR(sc.vehicle.kinematic.wheelbase_m, 0.18 - 0.0, 1e-12);
  EXPECT_NEAR(s.urdf.wheelbase_m, 0.18, 1e-12);
  // Rear wheel joints at y = +-0.065.
  EXPECT_NEAR(s.urdf.track_m, 0.13, 1e-12);
  // Rear wheel collision cylinders: radius 0.0408 (81.6 mm tyres).
  EXPECT_NEAR(s.wheel_radius_m, 0.0408, 1e-12);
  // Link masses: base_link 0.62 + two rear wheels 0.06 + two knuckles 0.02
  // + two front wheels 0.03 = 0.62 + 0.12 + 0.04 + 0.06 = 0.84 kg.
  EXPECT_NEAR(s.mass_kg, 0.84, 1e-12);
  // Steering joints: <limit lower="-0.5236" upper="0.5236" velocity="2.0"/>.
  EXPECT_NEAR(sc.vehicle.kinematic.steer_max_rad, 0.5236, 1e-12);
  EXPECT_NEAR(sc.vehicle.kinematic.steer_rate_max_radps, 2.0, 1e-12);
  EXPECT_NEAR(sc.mission.tracker.steer_max_rad, 0.5236, 1e-12);
  EXPECT_EQ(s.urdf.num_steer_joints, 2);
  EXPECT_EQ(s.urdf.num_front_wheels, 2);
  EXPECT_EQ(s.urdf.num_rear_wheels, 2);

  // lego_nxt.yaml: steering and drive lags, speed limit.
  EXPECT_DOUBLE_EQ(sc.vehicle.kinematic.steer_time_constant_s, 0.05);
  EXPECT_DOUBLE_EQ(sc.vehicle.kinematic.drive_time_constant_s, 0.10);
  EXPECT_DOUBLE_EQ(sc.vehicle.kinematic.speed_max_mps, 0.40);

  // lego_tractor.yaml itself.
  EXPECT_EQ(sc.mission.waypoints.size(), 110u);
  EXPECT_DOUBLE_EQ(sc.mission.waypoints.front().x(), 0.0);
  EXPECT_DOUBLE_EQ(sc.mission.waypoints.front().y(), 0.0);
  EXPECT_DOUBLE_EQ(sc.mission.waypoints[1].x(), 1.925);
  EXPECT_DOUBLE_EQ(sc.mission.waypoints.back().x(), 0.0);
  EXPECT_DOUBLE_EQ(sc.mission.waypoints.back().y(), 1.75);
  EXPECT_EQ(sc.mission.control_period_ns, 50 * kNsPerMs);
  EXPECT_EQ(sc.log_period_ns, 50 * kNsPerMs);
  EXPECT_EQ(sc.sensors.pose.period_ns, 50 * kNsPerMs);
  EXPECT_DOUBLE_EQ(sc.sensors.pose.position_noise_m, 0.0);
  EXPECT_DOUBLE_EQ(sc.sensors.pose.yaw_noise_rad, 0.0);
  EXPECT_DOUBLE_EQ(sc.mission.tracker.lookahead_m, 0.20);
  EXPECT_DOUBLE_EQ(sc.mission.tracker.heading_gain, 1.5);
  EXPECT_DOUBLE_EQ(sc.mission.tracker.cruise_speed_mps, 0.20);
  EXPECT_DOUBLE_EQ(sc.mission.tracker.goal_tolerance_m, 0.05);
  EXPECT_DOUBLE_EQ(sc.vehicle.kinematic.initial_pose.x_m, 0.0);
  EXPECT_DOUBLE_EQ(sc.vehicle.kinematic.initial_pose.y_m, 0.0);
  EXPECT_DOUBLE_EQ(sc.vehicle.kinematic.initial_pose.yaw_rad, 0.0);
  EXPECT_EQ(sc.sim.duration_ns, 600 * kNsPerSec);
  EXPECT_EQ(sc.seed, 1u);
  EXPECT_TRUE(sc.sim.stop_when_controllers_done);
  EXPECT_EQ(sc.sim.integrator.method, IntegratorOptions::Method::kDopri5);
  EXPECT_DOUBLE_EQ(sc.sim.integrator.rel_tol, 1.0e-6);
  EXPECT_DOUBLE_EQ(sc.sim.integrator.abs_tol, 1.0e-9);
  EXPECT_DOUBLE_EQ(sc.sim.integrator.max_step_s, 0.05);
  EXPECT_EQ(s.lcm.channel, "FURROW_STATE");
  EXPECT_DOUBLE_EQ(s.lcm.rate_hz, 20.0);
}

// Pins the defaults of every optional key (the base scenario gives none).
TEST_F(ScenarioLoaderTest, MinimalScenarioTakesDefaults) {
  const std::string path = WriteScenario(Lines());
  const LoadedScenario s = LoadScenario(path);
  const Scenario& sc = s.scenario;
  EXPECT_EQ(sc.name, "probe");
  EXPECT_EQ(sc.mission.waypoints.size(), 3u);
  EXPECT_DOUBLE_EQ(sc.mission.waypoints[2].x(), 2.0);
  EXPECT_DOUBLE_EQ(sc.mission.waypoints[2].y(), 0.5);
  EXPECT_EQ(sc.sim.duration_ns, 30 * kNsPerSec);
  EXPECT_EQ(sc.seed, 7u);
  // log_period_s defaults to the control period.
  EXPECT_EQ(sc.log_period_ns, sc.mission.control_period_ns);
  EXPECT_DOUBLE_EQ(sc.mission.tracker.goal_tolerance_m,
                   HeadingErrorTrackerParams{}.goal_tolerance_m);
  EXPECT_DOUBLE_EQ(sc.vehicle.kinematic.initial_speed_mps, 0.0);
  EXPECT_DOUBLE_EQ(sc.sensors.pose.position_noise_m, 0.0);
  EXPECT_TRUE(sc.sim.stop_when_controllers_done);
  EXPECT_EQ(s.lcm.channel, LcmSettings{}.channel);
  EXPECT_DOUBLE_EQ(s.lcm.rate_hz, LcmSettings{}.rate_hz);
  EXPECT_EQ(sc.sim.integrator.max_num_steps,
            IntegratorOptions{}.max_num_steps);
}

// Pins that degrees in the file become radians (initial yaw, yaw noise).
TEST_F(ScenarioLoaderTest, DegreesAreConvertedToRadians) {
  const std::string path = WriteScenario(
      Lines()
          .InsertAfter(4, "  yaw_noise_deg: 2.0")
          .InsertAfter(2, "initial_pose: {x_m: 1.5, y_m: -0.5, yaw_deg: 90}"));
  const Scenario sc = LoadScenario(path).scenario;
  EXPECT_DOUBLE_EQ(sc.vehicle.kinematic.initial_pose.x_m, 1.5);
  EXPECT_DOUBLE_EQ(sc.vehicle.kinematic.initial_pose.y_m, -0.5);
  EXPECT_NEAR(sc.vehicle.kinematic.initial_pose.yaw_rad, kPi / 2, 1e-12);
  EXPECT_NEAR(sc.sensors.pose.yaw_noise_rad, 2.0 * kPi / 180.0, 1e-12);
}

// Pins that relative paths are resolved against the directory of the file
// that holds them (scenario -> vehicle YAML -> URDF).
TEST_F(ScenarioLoaderTest, RelativePathsResolveAgainstTheirFile) {
  std::ifstream vin(kLegoVehicleYaml);
  std::stringstream vehicle;
  vehicle << vin.rdbuf();
  std::ifstream uin(kLegoUrdf);
  std::stringstream urdf;
  urdf << uin.rdbuf();
  Write("vehicles/lego_nxt.yaml", vehicle.str());  // says urdf: lego_nxt.urdf
  Write("vehicles/lego_nxt.urdf", urdf.str());
  const std::string path = WriteScenario(
      Lines().Replace(2, "vehicle: ../vehicles/lego_nxt.yaml"),
      "scenarios/relative.yaml");
  const LoadedScenario s = LoadScenario(path);
  EXPECT_EQ(s.vehicle_path, Path("vehicles/lego_nxt.yaml"));
  EXPECT_EQ(s.urdf_path, Path("vehicles/lego_nxt.urdf"));
  EXPECT_NEAR(s.scenario.vehicle.kinematic.wheelbase_m, 0.18, 1e-12);
}

// ---------------------------------------------------------------------------
// Inline vehicle mappings.

// Pins that `vehicle:` may be a flow mapping instead of a file name, and that
// its steering section overrides the URDF limits.
TEST_F(ScenarioLoaderTest, InlineFlowVehicleMappingIsAccepted) {
  const std::string path = WriteScenario(Lines().Replace(
      2, "vehicle: {model: kinematic_bicycle, urdf: " + kLegoUrdf +
             ", steering: {time_constant_s: 0.08, max_angle_deg: 25, "
             "max_rate_deg_s: 90}, drive: {max_speed_mps: 0.3}}"));
  const LoadedScenario s = LoadScenario(path);
  EXPECT_TRUE(s.vehicle_path.empty());
  EXPECT_EQ(s.urdf_path, kLegoUrdf);
  const KinematicBicycleParams& p = s.scenario.vehicle.kinematic;
  EXPECT_NEAR(p.wheelbase_m, 0.18, 1e-12);
  EXPECT_DOUBLE_EQ(p.steer_time_constant_s, 0.08);
  EXPECT_NEAR(p.steer_max_rad, 25.0 * kPi / 180.0, 1e-12);
  EXPECT_NEAR(p.steer_rate_max_radps, 90.0 * kPi / 180.0, 1e-12);
  EXPECT_DOUBLE_EQ(p.speed_max_mps, 0.3);
  EXPECT_NEAR(s.mass_kg, 0.84, 1e-12);
}

// Pins the block form of an inline vehicle, with the steering rate taken
// from the URDF when the steering section does not give one.
TEST_F(ScenarioLoaderTest, InlineBlockVehicleMappingIsAccepted) {
  const std::string urdf = Write("test.urdf", UrdfText(UrdfSpec{}));
  const std::string path =
      WriteScenario(Lines()
                        .Replace(2, "vehicle:")
                        .InsertAfter(2, "  name: t")
                        .InsertAfter(3, "  model: kinematic_bicycle")
                        .InsertAfter(4, "  urdf: " + urdf)
                        .InsertAfter(5, "  steering:")
                        .InsertAfter(6, "    time_constant_s: 0.02"));
  const LoadedScenario s = LoadScenario(path);
  EXPECT_EQ(s.urdf.name, "test_tractor");
  EXPECT_NEAR(s.scenario.vehicle.kinematic.wheelbase_m, 0.5, 1e-12);
  EXPECT_NEAR(s.scenario.vehicle.kinematic.steer_max_rad, 0.4, 1e-12);
  EXPECT_NEAR(s.scenario.vehicle.kinematic.steer_rate_max_radps, 1.5, 1e-12);
  EXPECT_DOUBLE_EQ(s.scenario.vehicle.kinematic.steer_time_constant_s, 0.02);
  EXPECT_NEAR(s.wheel_radius_m, 0.15, 1e-12);
  EXPECT_NEAR(s.mass_kg, 3.25, 1e-12);
}

// Pins that a URDF without a steering velocity limit needs
// steering.max_rate_deg_s, and the error names the vehicle mapping.
TEST_F(ScenarioLoaderTest, InlineVehicleWithoutAnySteerRateIsRejected) {
  UrdfSpec spec;
  spec.steer_limit =
      R"(<limit lower="-0.4" upper="0.4" effort="1" velocity="0"/>)";
  const std::string urdf = Write("norate.urdf", UrdfText(spec));
  const std::string path = WriteScenario(Lines().Replace(
      2, "vehicle: {model: kinematic_bicycle, urdf: " + urdf + "}"));
  const InputError e = ScenarioError(path);
  EXPECT_LOCATED(e, path, 2, 10, "vehicle");
  EXPECT_THAT(e.what(), HasSubstr("missing key 'steering'"));
  EXPECT_THAT(e.what(), HasSubstr("max_rate_deg_s"));
}

// Pins that the vehicle model is checked against the known models.
TEST_F(ScenarioLoaderTest, InlineVehicleWithUnknownModelIsRejected) {
  const std::string path = WriteScenario(Lines().Replace(
      2, "vehicle: {model: hovercraft, urdf: " + kLegoUrdf + "}"));
  const InputError e = ScenarioError(path);
  EXPECT_LOCATED(e, path, 2, 18, "vehicle.model");
  EXPECT_THAT(e.what(),
              HasSubstr("value 'hovercraft' is not one of: kinematic_bicycle"));
}

// ---------------------------------------------------------------------------
// Syntax errors.

// Pins that a YAML syntax error names the file, line and column.
TEST_F(ScenarioLoaderTest, BrokenYamlSyntaxReportsLine) {
  const std::string path =
      WriteScenario(Lines().Replace(8, "  lookahead_m: 0.2: 3"));
  const InputError e = ScenarioError(path);
  EXPECT_LOCATED(e, path, 8, 19, "");
  EXPECT_THAT(e.what(), ContainsRegex("YAML syntax error: illegal map value"));
}

// Pins the line of a tab used for indentation (a common hand-editing slip).
TEST_F(ScenarioLoaderTest, TabIndentationReportsLine) {
  const std::string path =
      WriteScenario(Lines().Replace(9, "\theading_gain: 1.5"));
  const InputError e = ScenarioError(path);
  EXPECT_EQ(e.where().file, path);
  EXPECT_EQ(e.where().line, 9);
  EXPECT_THAT(e.what(), ContainsRegex(":9:[0-9]+: YAML syntax error: .*tab"));
}

// Pins that an unclosed flow sequence is a syntax error naming the file and
// a line at or after the opening bracket.
TEST_F(ScenarioLoaderTest, UnclosedFlowSequenceIsSyntaxError) {
  const std::string path =
      WriteScenario(Lines().Replace(14, "    - [1.0, 0.0"));
  const InputError e = ScenarioError(path);
  EXPECT_EQ(e.where().file, path);
  EXPECT_GE(e.where().line, 14);
  EXPECT_THAT(e.what(), HasSubstr(path + ":"));
  EXPECT_THAT(e.what(), HasSubstr("YAML syntax error: end of sequence flow"));
}

// Pins that a syntax error in the vehicle file names the vehicle file.
TEST_F(ScenarioLoaderTest, SyntaxErrorInVehicleFileNamesVehicleFile) {
  const std::string vehicle = Write(
      "vehicle.yaml", "name: v\nmodel: kinematic_bicycle\nurdf: " + kLegoUrdf +
                          "\ndrive: {max_speed_mps: 0.3: 1}\n");
  const std::string path =
      WriteScenario(Lines().Replace(2, "vehicle: " + vehicle));
  const InputError e = ScenarioError(path);
  EXPECT_EQ(e.where().file, vehicle);
  EXPECT_EQ(e.where().line, 4);
  EXPECT_THAT(e.what(), HasSubstr(vehicle + ":4:"));
  EXPECT_THAT(e.what(), HasSubstr("YAML syntax error"));
}

// Pins that an empty file is rejected (no line to report).
TEST_F(ScenarioLoaderTest, EmptyFileIsRejected) {
  const std::string path = Write("empty.yaml", "");
  const InputError e = ScenarioError(path);
  EXPECT_LOCATED(e, path, 0, 0, "");
  EXPECT_THAT(e.what(),
              HasSubstr("the file is empty; expected a YAML mapping"));
}

// Pins that a document that is not a mapping is rejected at line 1.
TEST_F(ScenarioLoaderTest, NonMappingDocumentIsRejected) {
  const std::string path = Write("list.yaml", "- a\n- b\n");
  const InputError e = ScenarioError(path);
  EXPECT_LOCATED(e, path, 1, 1, "");
  EXPECT_THAT(e.what(), HasSubstr("is not a mapping of keys to values"));
}

// ---------------------------------------------------------------------------
// Unknown and duplicate keys.

// Pins that an unknown top-level key is named, with the keys allowed there.
TEST_F(ScenarioLoaderTest, UnknownTopLevelKeyIsNamed) {
  const std::string path =
      WriteScenario(Lines().InsertAfter(10, "colour: red"));
  const InputError e = ScenarioError(path);
  EXPECT_LOCATED(e, path, 11, 1, "colour");
  EXPECT_THAT(e.what(),
              ContainsRegex("unknown key 'colour'; allowed keys here: "
                            "name, description, vehicle, .*route, "
                            "simulation, validation, lcm$"));
}

// Pins that an unknown nested key is named by its dotted field.
TEST_F(ScenarioLoaderTest, UnknownNestedKeyIsNamedWithDottedField) {
  const std::string path =
      WriteScenario(Lines().InsertAfter(8, "  lookahead_mm: 0.2"));
  const InputError e = ScenarioError(path);
  EXPECT_LOCATED(e, path, 9, 3, "controller.lookahead_mm");
  EXPECT_THAT(e.what(), ContainsRegex("unknown key 'lookahead_mm'; did you "
                                      "mean 'lookahead_m'\\? allowed keys "
                                      "here: type, period_s, lookahead_m, "));
}

// Pins the dotted field of an unknown key two levels down.
TEST_F(ScenarioLoaderTest, UnknownKeyInIntegratorIsNamed) {
  const std::string path = WriteScenario(
      Lines().InsertAfter(18, "  integrator: {method: bdf, metod: adams}"));
  const InputError e = ScenarioError(path);
  EXPECT_LOCATED(e, path, 19, 29, "simulation.integrator.metod");
  EXPECT_THAT(e.what(), HasSubstr("unknown key 'metod'"));
}

// Pins that an unknown key in the vehicle file names the vehicle file.
TEST_F(ScenarioLoaderTest, UnknownKeyInVehicleFileNamesVehicleFile) {
  const std::string vehicle = Write(
      "vehicle.yaml", "name: v\nmodel: kinematic_bicycle\nurdf: " + kLegoUrdf +
                          "\nsteering:\n  time_constant_s: 0.05\n"
                          "  max_rate: 90\n");
  const std::string path =
      WriteScenario(Lines().Replace(2, "vehicle: " + vehicle));
  const InputError e = ScenarioError(path);
  EXPECT_LOCATED(e, vehicle, 6, 3, "steering.max_rate");
  EXPECT_THAT(e.what(), HasSubstr("unknown key 'max_rate'"));
}

// A misspelt *required* key should be reported as the unknown key it is.
TEST_F(ScenarioLoaderTest, MisspeltRequiredKeyIsNamed) {
  const std::string path =
      WriteScenario(Lines().Replace(8, "  lookahead_mm: 0.2"));
  const InputError e = ScenarioError(path);
  EXPECT_LOCATED(e, path, 8, 3, "controller.lookahead_mm");
  EXPECT_THAT(e.what(), HasSubstr("unknown key 'lookahead_mm'"));
}

// Pins that a duplicate nested key is reported at its second occurrence.
TEST_F(ScenarioLoaderTest, DuplicateNestedKeyIsRejected) {
  const std::string path =
      WriteScenario(Lines().InsertAfter(9, "  heading_gain: 2.0"));
  const InputError e = ScenarioError(path);
  EXPECT_LOCATED(e, path, 10, 3, "controller.heading_gain");
  EXPECT_THAT(e.what(), HasSubstr("duplicate key 'heading_gain'"));
}

// Pins that a duplicate top-level key is reported at its second occurrence.
TEST_F(ScenarioLoaderTest, DuplicateTopLevelKeyIsRejected) {
  const std::string path =
      WriteScenario(Lines().InsertAfter(18, "name: again"));
  const InputError e = ScenarioError(path);
  EXPECT_LOCATED(e, path, 19, 1, "name");
  EXPECT_THAT(e.what(), HasSubstr("duplicate key 'name'"));
}

// Pins that a duplicate key in a flow mapping is rejected too.
TEST_F(ScenarioLoaderTest, DuplicateKeyInFlowMappingIsRejected) {
  const std::string path = WriteScenario(
      Lines().InsertAfter(2, "initial_pose: {x_m: 1.0, x_m: 2.0}"));
  const InputError e = ScenarioError(path);
  EXPECT_LOCATED(e, path, 3, 26, "initial_pose.x_m");
  EXPECT_THAT(e.what(), HasSubstr("duplicate key 'x_m'"));
}

// ---------------------------------------------------------------------------
// Missing keys and files.

// Pins that a missing nested key is reported at the mapping that lacks it.
TEST_F(ScenarioLoaderTest, MissingNestedKeyIsNamed) {
  const std::string path = WriteScenario(Lines().Erase(9, 9));
  const InputError e = ScenarioError(path);
  // yaml-cpp marks a block mapping at its first key (line 6, "type").
  EXPECT_LOCATED(e, path, 6, 3, "controller");
  EXPECT_THAT(e.what(), HasSubstr("missing required key 'heading_gain'"));
}

// Pins that a missing top-level section is named (at the document start).
TEST_F(ScenarioLoaderTest, MissingTopLevelSectionIsNamed) {
  const std::string path = WriteScenario(Lines().Erase(11, 15));
  const InputError e = ScenarioError(path);
  EXPECT_LOCATED(e, path, 1, 1, "");
  EXPECT_THAT(e.what(), HasSubstr("missing required key 'route'"));
}

// Pins the message for a scenario file that does not exist.
TEST_F(ScenarioLoaderTest, MissingScenarioFileIsNamed) {
  const std::string path = Path("does/not/exist.yaml");
  const InputError e = ScenarioError(path);
  EXPECT_LOCATED(e, path, 0, 0, "");
  EXPECT_THAT(e.what(), HasSubstr("cannot open the file for reading"));
}

// Pins that a missing vehicle file is reported at the scenario line naming
// it, with the resolved path.
TEST_F(ScenarioLoaderTest, MissingVehicleFileIsReportedWhereNamed) {
  const std::string path =
      WriteScenario(Lines().Replace(2, "vehicle: nope/missing.yaml"));
  const InputError e = ScenarioError(path);
  EXPECT_LOCATED(e, path, 2, 10, "vehicle");
  EXPECT_THAT(e.what(), HasSubstr(Path("nope/missing.yaml") +
                                  ": cannot open the file for reading"));
}

// Pins that a missing URDF is reported at the vehicle file's `urdf:` line,
// naming the resolved URDF path.
TEST_F(ScenarioLoaderTest, MissingUrdfIsReportedInVehicleFile) {
  const std::string vehicle = Write(
      "vehicle.yaml",
      "name: v\nmodel: kinematic_bicycle\nurdf: missing.urdf\n");
  const std::string path =
      WriteScenario(Lines().Replace(2, "vehicle: " + vehicle));
  const InputError e = ScenarioError(path);
  EXPECT_LOCATED(e, vehicle, 3, 7, "urdf");
  EXPECT_THAT(e.what(), HasSubstr("the URDF it names is not usable: " + Path("missing.urdf") + ": "));
  EXPECT_THAT(e.what(), HasSubstr("cannot open the URDF file for reading"));
}

// A directory given as the scenario should say it cannot be read.
TEST_F(ScenarioLoaderTest, DirectoryIsNotReportedAsEmptyFile) {
  const std::string path = dir_.string();
  const InputError e = ScenarioError(path);
  EXPECT_EQ(e.where().file, path);
  EXPECT_THAT(e.what(), Not(HasSubstr("the file is empty")));
}

// ---------------------------------------------------------------------------
// Types and ranges.

// Pins that a word where a number is expected is a type error.
TEST_F(ScenarioLoaderTest, StringWhereNumberExpectedIsRejected) {
  const std::string path =
      WriteScenario(Lines().Replace(8, "  lookahead_m: fast"));
  const InputError e = ScenarioError(path);
  EXPECT_LOCATED(e, path, 8, 16, "controller.lookahead_m");
  EXPECT_THAT(e.what(),
              ContainsRegex("value 'fast' is not a number; expected > 0$"));
}

// Pins that a mapping where a number is expected is a type error.
TEST_F(ScenarioLoaderTest, MappingWhereNumberExpectedIsRejected) {
  const std::string path =
      WriteScenario(Lines().Replace(8, "  lookahead_m: {m: 0.2}"));
  const InputError e = ScenarioError(path);
  EXPECT_LOCATED(e, path, 8, 16, "controller.lookahead_m");
  EXPECT_THAT(e.what(), HasSubstr("value a mapping is not a number"));
}

// Pins that a scalar where a section (mapping) is expected is a type error.
TEST_F(ScenarioLoaderTest, ScalarWhereMappingExpectedIsRejected) {
  const std::string path = WriteScenario(
      Lines().Erase(17, 18).Replace(16, "simulation: 30"));
  const InputError e = ScenarioError(path);
  EXPECT_LOCATED(e, path, 16, 13, "simulation");
  EXPECT_THAT(e.what(),
              HasSubstr("value '30' is not a mapping of keys to values"));
}

// Pins that a non-integer seed is rejected as such.
TEST_F(ScenarioLoaderTest, FractionalSeedIsRejected) {
  const std::string path = WriteScenario(Lines().Replace(18, "  seed: 1.5"));
  const InputError e = ScenarioError(path);
  EXPECT_LOCATED(e, path, 18, 9, "simulation.seed");
  EXPECT_THAT(e.what(), HasSubstr("value '1.5' is not an integer"));
}

// Pins that a negative seed is out of range.
TEST_F(ScenarioLoaderTest, NegativeSeedIsRejected) {
  const std::string path = WriteScenario(Lines().Replace(18, "  seed: -3"));
  const InputError e = ScenarioError(path);
  EXPECT_LOCATED(e, path, 18, 9, "simulation.seed");
  EXPECT_THAT(e.what(), ContainsRegex("value -3 is out of range; expected an "
                                      "integer in \\[0, [0-9]+\\]"));
}

// Pins that an unknown enum word lists the allowed ones.
TEST_F(ScenarioLoaderTest, UnknownControllerTypeListsAllowed) {
  const std::string path =
      WriteScenario(Lines().Replace(6, "  type: pure_pursuit"));
  const InputError e = ScenarioError(path);
  EXPECT_LOCATED(e, path, 6, 9, "controller.type");
  EXPECT_THAT(e.what(),
              HasSubstr("value 'pure_pursuit' is not one of: heading_error"));
}

// Pins that a non-boolean for a flag is rejected.
TEST_F(ScenarioLoaderTest, NonBooleanFlagIsRejected) {
  const std::string path =
      WriteScenario(Lines().InsertAfter(18, "  stop_at_route_end: maybe"));
  const InputError e = ScenarioError(path);
  EXPECT_LOCATED(e, path, 19, 22, "simulation.stop_at_route_end");
  EXPECT_THAT(e.what(), HasSubstr("is not a boolean; expected true or false"));
}

// A quoted value is a YAML string, so "0.2" where a number is expected
// should be a type error like 'fast' is.
TEST_F(ScenarioLoaderTest, QuotedNumberIsRejectedAsString) {
  const std::string path =
      WriteScenario(Lines().Replace(8, "  lookahead_m: \"0.2\""));
  const InputError e = ScenarioError(path);
  EXPECT_LOCATED(e, path, 8, 16, "controller.lookahead_m");
}

// Pins that a negative value where > 0 is required is rejected, with the
// value and the range.
TEST_F(ScenarioLoaderTest, NegativeLookaheadIsRejected) {
  const std::string path =
      WriteScenario(Lines().Replace(8, "  lookahead_m: -0.2"));
  const InputError e = ScenarioError(path);
  EXPECT_LOCATED(e, path, 8, 16, "controller.lookahead_m");
  EXPECT_THAT(e.what(),
              ContainsRegex("value -0\\.2 is out of range; expected > 0$"));
}

// Pins that zero is rejected where a period (1 us to 1 h) is required.
TEST_F(ScenarioLoaderTest, ZeroPeriodIsRejected) {
  const std::string path = WriteScenario(Lines().Replace(7, "  period_s: 0"));
  const InputError e = ScenarioError(path);
  EXPECT_LOCATED(e, path, 7, 13, "controller.period_s");
  EXPECT_THAT(e.what(), HasSubstr("value 0 is out of range; expected in "
                                  "[1e-06, 3600]"));
}

// Pins that a negative noise (>= 0 required) is rejected.
TEST_F(ScenarioLoaderTest, NegativeNoiseIsRejected) {
  const std::string path =
      WriteScenario(Lines().InsertAfter(4, "  position_noise_m: -0.01"));
  const InputError e = ScenarioError(path);
  EXPECT_LOCATED(e, path, 5, 21, "pose_sensor.position_noise_m");
  EXPECT_THAT(e.what(), HasSubstr("expected >= 0"));
}

// Pins that NaN and infinity are not accepted as finite numbers.
TEST_F(ScenarioLoaderTest, NonFiniteNumberIsRejected) {
  const std::string path =
      WriteScenario(Lines().Replace(14, "    - [nan, 0.0]"));
  const InputError e = ScenarioError(path);
  EXPECT_LOCATED(e, path, 14, 8, "route.waypoints[1][0]");
  EXPECT_THAT(e.what(), HasSubstr("expected a finite number"));
}

// Pins the cross-field check of the cruise speed against the vehicle limit.
TEST_F(ScenarioLoaderTest, CruiseSpeedAboveVehicleLimitIsRejected) {
  const std::string path =
      WriteScenario(Lines().Replace(10, "  cruise_speed_mps: 0.5"));
  const InputError e = ScenarioError(path);
  EXPECT_LOCATED(e, path, 10, 21, "controller.cruise_speed_mps");
  EXPECT_THAT(e.what(), ContainsRegex("value 0\\.5 exceeds the vehicle's "
                                      "drive\\.max_speed_mps 0\\.4; "
                                      "expected <= 0\\.4$"));
}

// Pins that a URDF whose front axle is behind the rear one (negative
// wheelbase) is rejected at the scenario's `urdf:` value, naming the URDF.
TEST_F(ScenarioLoaderTest, NegativeWheelbaseFromInlineUrdfIsRejected) {
  UrdfSpec spec;
  spec.steer_origin = "-0.3 0 0";  // front wheel at x = -0.3, rear at 0.1
  const std::string urdf = Write("backwards.urdf", UrdfText(spec));
  const std::string path = WriteScenario(Lines().Replace(
      2, "vehicle: {model: kinematic_bicycle, urdf: " + urdf + "}"));
  const InputError e = ScenarioError(path);
  EXPECT_LOCATED(e, path, 2, 43, "vehicle.urdf");
  EXPECT_THAT(e.what(), HasSubstr("the URDF it names is not usable: " + urdf + ": "));
  EXPECT_THAT(e.what(), ContainsRegex("wheelbase from the wheel joints is "
                                      "-0\\.4[0-9]* m; expected > 0"));
}

// A period shorter than the 1 ns time step should be rejected by the loader
// with its location (the library's time is int64 nanoseconds).
TEST_F(ScenarioLoaderTest, SubNanosecondPeriodIsRejectedWithLocation) {
  const std::string path =
      WriteScenario(Lines().Replace(7, "  period_s: 1.0e-10"));
  const InputError e = ScenarioError(path);
  EXPECT_LOCATED(e, path, 7, 13, "controller.period_s");
}

// ---------------------------------------------------------------------------
// Routes.

// Pins that an empty route is rejected with the count and the minimum.
TEST_F(ScenarioLoaderTest, EmptyRouteIsRejected) {
  const std::string path =
      WriteScenario(Lines().Erase(13, 15).Replace(12, "  waypoints: []"));
  const InputError e = ScenarioError(path);
  EXPECT_LOCATED(e, path, 12, 14, "route.waypoints");
  EXPECT_THAT(e.what(),
              HasSubstr("sequence has 0 entries; expected at least 2"));
}

// Pins that a one-waypoint route is rejected (a route needs a segment).
TEST_F(ScenarioLoaderTest, OneWaypointRouteIsRejected) {
  const std::string path = WriteScenario(Lines().Erase(14, 15));
  const InputError e = ScenarioError(path);
  // A block sequence is marked at its first entry.
  EXPECT_LOCATED(e, path, 13, 5, "route.waypoints");
  EXPECT_THAT(e.what(),
              HasSubstr("sequence has 1 entries; expected at least 2"));
}

// Pins that two equal consecutive waypoints are rejected at the second.
TEST_F(ScenarioLoaderTest, RepeatedConsecutiveWaypointIsRejected) {
  const std::string path =
      WriteScenario(Lines().Replace(14, "    - [0.0, 0.0]"));
  const InputError e = ScenarioError(path);
  EXPECT_LOCATED(e, path, 14, 7, "route.waypoints[1]");
  EXPECT_THAT(e.what(), HasSubstr("waypoint repeats the previous one"));
}

// Pins that a repeat that is not consecutive is allowed (a closed loop).
TEST_F(ScenarioLoaderTest, NonConsecutiveRepeatIsAllowed) {
  const std::string path =
      WriteScenario(Lines().Replace(15, "    - [0.0, 0.0]"));
  EXPECT_EQ(LoadScenario(path).scenario.mission.waypoints.size(), 3u);
}

// Pins that a waypoint must have exactly two coordinates.
TEST_F(ScenarioLoaderTest, WaypointWithThreeCoordinatesIsRejected) {
  const std::string path =
      WriteScenario(Lines().Replace(14, "    - [1.0, 0.0, 3.0]"));
  const InputError e = ScenarioError(path);
  EXPECT_LOCATED(e, path, 14, 7, "route.waypoints[1]");
  EXPECT_THAT(e.what(),
              HasSubstr("sequence has 3 entries; expected exactly 2"));
}

// Pins the field path of one coordinate of one waypoint.
TEST_F(ScenarioLoaderTest, NonNumericCoordinateNamesIndex) {
  const std::string path =
      WriteScenario(Lines().Replace(14, "    - [1.0, abc]"));
  const InputError e = ScenarioError(path);
  EXPECT_LOCATED(e, path, 14, 13, "route.waypoints[1][1]");
  EXPECT_THAT(e.what(), HasSubstr("value 'abc' is not a number"));
}

// ---------------------------------------------------------------------------
// LoadUrdfVehicle.

// Pins every value read from a URDF with known numbers (see UrdfSpec).
TEST_F(ScenarioLoaderTest, UrdfWithKnownNumbersLoads) {
  const std::string path = Write("test.urdf", UrdfText(UrdfSpec{}));
  const UrdfVehicle v = LoadUrdfVehicle(path);
  EXPECT_EQ(v.name, "test_tractor");
  EXPECT_NEAR(v.wheelbase_m, 0.6 - 0.1, 1e-12);
  EXPECT_NEAR(v.track_m, 0.2 - (-0.2), 1e-12);
  EXPECT_NEAR(v.rear_wheel_radius_m, 0.15, 1e-12);
  EXPECT_NEAR(v.mass_kg, 2.5 + 0.25 + 0.25 + 0.1 + 0.15, 1e-12);
  EXPECT_NEAR(v.steer_max_rad, 0.4, 1e-12);  // min(|-0.6|, |0.4|)
  EXPECT_NEAR(v.steer_rate_max_radps, 1.5, 1e-12);
  EXPECT_EQ(v.num_steer_joints, 1);
  EXPECT_EQ(v.num_front_wheels, 1);
  EXPECT_EQ(v.num_rear_wheels, 2);
}

// Pins the shipped LEGO URDF (numbers as in the default scenario test).
TEST_F(ScenarioLoaderTest, LegoUrdfLoads) {
  const UrdfVehicle v = LoadUrdfVehicle(kLegoUrdf);
  EXPECT_EQ(v.name, "lego_nxt_tractor");
  EXPECT_NEAR(v.wheelbase_m, 0.18, 1e-12);
  EXPECT_NEAR(v.track_m, 0.13, 1e-12);
  EXPECT_NEAR(v.rear_wheel_radius_m, 0.0408, 1e-12);
  EXPECT_NEAR(v.mass_kg, 0.84, 1e-12);
  EXPECT_NEAR(v.steer_max_rad, 0.5236, 1e-12);
  EXPECT_NEAR(v.steer_rate_max_radps, 2.0, 1e-12);
  EXPECT_EQ(v.num_steer_joints, 2);
  EXPECT_EQ(v.num_front_wheels, 2);
  EXPECT_EQ(v.num_rear_wheels, 2);
}

// Pins that the rear radius falls back to visual geometry (here a sphere).
TEST_F(ScenarioLoaderTest, UrdfRearRadiusFromVisualSphere) {
  UrdfSpec spec;
  spec.rear_shape_tag = "visual";
  spec.rear_geometry = R"(<sphere radius="0.12"/>)";
  const UrdfVehicle v = LoadUrdfVehicle(Write("visual.urdf", UrdfText(spec)));
  EXPECT_NEAR(v.rear_wheel_radius_m, 0.12, 1e-12);
}

// Pins that a steering joint without a velocity limit gives rate 0.
TEST_F(ScenarioLoaderTest, UrdfWithoutSteerVelocityGivesZeroRate) {
  UrdfSpec spec;
  spec.steer_limit =
      R"(<limit lower="-0.4" upper="0.4" effort="1" velocity="0"/>)";
  const UrdfVehicle v = LoadUrdfVehicle(Write("norate.urdf", UrdfText(spec)));
  EXPECT_DOUBLE_EQ(v.steer_rate_max_radps, 0.0);
  EXPECT_NEAR(v.steer_max_rad, 0.4, 1e-12);
}

// A URDF with no vertical-axis revolute joint is a vehicle without steering
// (a differential drive): it loads, with every wheel unsteered, and a model
// that steers rejects it at the urdf key, naming what is missing.
TEST_F(ScenarioLoaderTest, UrdfWithoutSteeringJointIsRejectedBySteeredModels) {
  UrdfSpec spec;
  spec.steer_axis = "1 0 0";  // a roll joint, not a steering joint
  const std::string path = Write("nosteer.urdf", UrdfText(spec));
  const UrdfVehicle v = LoadUrdfVehicle(path);
  EXPECT_EQ(v.num_steer_joints, 0);
  EXPECT_EQ(v.num_front_wheels, 0);
  EXPECT_EQ(v.wheelbase_m, 0.0);
  const std::string sc = WriteScenario(Lines().Replace(
      2, "vehicle: {model: kinematic_bicycle, urdf: " + path +
             ", steering: {max_rate_deg_s: 90}}"));
  const InputError e = ScenarioError(sc);
  EXPECT_EQ(e.where().file, sc);
  EXPECT_EQ(e.where().line, 2);
  EXPECT_EQ(e.field(), "vehicle.urdf");
  EXPECT_THAT(e.what(), HasSubstr("model kinematic_bicycle needs a steering "
                                  "joint, but the URDF has none"));
}

// Pins that malformed XML is reported naming the file.
TEST_F(ScenarioLoaderTest, MalformedUrdfXmlIsRejected) {
  const std::string path =
      Write("bad.urdf", "<robot name=\"x\"><link name=\"a\"></robot>\n");
  const InputError e = UrdfError(path);
  EXPECT_LOCATED(e, path, 0, 0, "");
  EXPECT_THAT(e.what(), HasSubstr("not a valid URDF model"));
}

// Pins that well-formed XML that is not a robot is rejected too.
TEST_F(ScenarioLoaderTest, NonRobotXmlIsRejected) {
  const std::string path = Write("notrobot.urdf", "<world name=\"w\"/>\n");
  const InputError e = UrdfError(path);
  EXPECT_LOCATED(e, path, 0, 0, "");
  EXPECT_THAT(e.what(), HasSubstr("not a valid URDF model"));
}

// Pins the message for a URDF file that does not exist.
TEST_F(ScenarioLoaderTest, MissingUrdfFileIsRejected) {
  const std::string path = Path("missing.urdf");
  const InputError e = UrdfError(path);
  EXPECT_LOCATED(e, path, 0, 0, "");
  EXPECT_THAT(e.what(), HasSubstr("cannot open the URDF file for reading"));
}

// Pins the direct LoadUrdfVehicle error for a front axle behind the rear.
TEST_F(ScenarioLoaderTest, UrdfNegativeWheelbaseIsRejected) {
  UrdfSpec spec;
  spec.steer_origin = "-0.3 0 0";
  const std::string path = Write("backwards.urdf", UrdfText(spec));
  const InputError e = UrdfError(path);
  EXPECT_LOCATED(e, path, 0, 0, "");
  EXPECT_THAT(e.what(), ContainsRegex("wheelbase from the wheel joints is "
                                      "-0\\.4[0-9]* m; expected > 0"));
}

// Pins that a rear wheel needs a cylinder or sphere to give its radius.
TEST_F(ScenarioLoaderTest, UrdfRearWheelWithoutRadiusIsRejected) {
  UrdfSpec spec;
  spec.rear_geometry = R"(<box size="0.1 0.1 0.1"/>)";
  const std::string path = Write("box.urdf", UrdfText(spec));
  const InputError e = UrdfError(path);
  EXPECT_LOCATED(e, path, 0, 0, "");
  EXPECT_THAT(e.what(), ContainsRegex("rear wheel link 'rear_(left|right)_"
                                      "wheel' has no cylinder or sphere"));
}

// Pins that a URDF whose links carry no mass is rejected.
TEST_F(ScenarioLoaderTest, UrdfWithZeroMassIsRejected) {
  std::string text = UrdfText(UrdfSpec{});
  // Drop every <inertial> element: links without inertia weigh nothing.
  for (std::size_t a; (a = text.find("<inertial>")) != std::string::npos;) {
    const std::size_t b = text.find("</inertial>", a);
    text.erase(a, b + std::string("</inertial>").size() - a);
  }
  const std::string path = Write("massless.urdf", text);
  const InputError e = UrdfError(path);
  EXPECT_LOCATED(e, path, 0, 0, "");
  EXPECT_THAT(e.what(), HasSubstr("total link mass is 0"));
}

}  // namespace
}  // namespace furrow
