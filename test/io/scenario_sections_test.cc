// Scenario sections beyond the basics: world, sensors, the EKF controller,
// terrain, playback and the vehicle file's dynamics and drive mode. Good
// input loads with the stated values; bad input fails with the file, line,
// field, value and expectation.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "furrow/core/error.h"
#include "furrow/io/scenario_loader.h"
#include "../input_error_message.h"
#include "../temp_dir.h"

namespace furrow {
namespace {

using ::testing::HasSubstr;

const std::string kVehicles = std::string(FURROW_SOURCE_DIR) + "/config/vehicles/";

class SectionsTest : public ::testing::Test {
 protected:
  std::string Write(const std::string& name, const std::string& text) {
    return tmp_.Write(name, text);
  }
  InputError Error(const std::string& path) {
    SCOPED_TRACE(path);
    return CatchInputError([&] { LoadScenario(path); });
  }
  furrow_test::TempDir tmp_;
  std::filesystem::path dir_ = tmp_.path();
};

// Lines 1-14 of a feeder scenario steered on its EKF.
std::string Feeder(const std::string& extra_sensors = "",
                   const std::string& controller_type = "ekf_heading_error") {
  return "name: f\n"                                             // 1
         "vehicle: " + kVehicles + "mink_feeder.yaml\n"          // 2
         "world:\n"                                              // 3
         "  cage_row: {num_cages: 4, tag_spacing_m: 1.0}\n"      // 4
         "pose_sensor: {period_s: 0.05}\n"                       // 5
         "sensors:\n"                                            // 6
         "  imu: {period_s: 0.01}\n"                             // 7
         "  encoders: {period_s: 0.02}\n" + extra_sensors +      // 8
         "controller: {type: " + controller_type +
         ", period_s: 0.05, lookahead_m: 0.5, heading_gain: 1.0,"
         " cruise_speed_mps: 0.2}\n"
         "route: {waypoints: [[0, 0.8], [4, 0.8]]}\n"
         "simulation: {duration_s: 5}\n";
}

TEST_F(SectionsTest, WorldSensorsAndEkfLoad) {
  const LoadedScenario s = LoadScenario(Write("ok.yaml", Feeder(
      "  tag_readers:\n"
      "    - {mount_offset: [0.5, 0.0], zone: rectangle, half_length_m: 0.04}\n")));
  const Scenario& sc = s.scenario;
  EXPECT_EQ(sc.mission.kind, ControllerKind::kEkfHeadingError);
  EXPECT_EQ(sc.world.cages.size(), 4u);
  EXPECT_EQ(sc.world.tags.size(), 5u);  // 0, 1, 2, 3, 4 m
  ASSERT_EQ(sc.sensors.tag_readers.size(), 1u);
  EXPECT_EQ(sc.sensors.tag_readers[0].shape, ZoneShape::kRectangle);
  EXPECT_DOUBLE_EQ(sc.sensors.tag_readers[0].half_length_m, 0.04);
  // The EKF's map is the world; its odometry the URDF's rear radius.
  EXPECT_EQ(sc.mission.localization.tags.size(), 5u);
  EXPECT_EQ(sc.mission.localization.readers.size(), 1u);
  EXPECT_DOUBLE_EQ(sc.mission.localization.wheel_radius_m, s.wheel_radius_m);
  EXPECT_EQ(sc.mission.localization.counts_per_revolution, 1024);
}

TEST_F(SectionsTest, EkfControllerWithoutOdometryIsRejected) {
  const std::string text =
      "name: f\nvehicle: " + kVehicles + "mink_feeder.yaml\n"
      "pose_sensor: {period_s: 0.05}\n"
      "controller: {type: ekf_heading_error, period_s: 0.05, lookahead_m: 0.5,"
      " heading_gain: 1.0, cruise_speed_mps: 0.2}\n"
      "route: {waypoints: [[0, 0], [4, 0]]}\nsimulation: {duration_s: 5}\n";
  const std::string p = Write("noodo.yaml", text);
  const InputError e = Error(p);
  EXPECT_EQ(e.where().file, p);
  EXPECT_EQ(e.where().line, 4);
  EXPECT_EQ(e.field(), "controller");
  EXPECT_THAT(e.what(), HasSubstr("needs sensors.encoders and sensors.imu"));
}

TEST_F(SectionsTest, UnknownSensorKeyIsNamedWithSuggestion) {
  const std::string p = Write("bad.yaml", Feeder("  vision: {period_s: 0.1, max_rang_m: 5}\n"));
  const InputError e = Error(p);
  EXPECT_EQ(e.where().line, 9);
  EXPECT_EQ(e.field(), "sensors.vision.max_rang_m");
  EXPECT_THAT(e.what(), HasSubstr("did you mean 'max_range_m'?"));
}

TEST_F(SectionsTest, OutOfRangeSensorValueNamesValueAndRange) {
  const std::string p = Write(
      "bad.yaml", Feeder("  tag_readers: [{miss_probability: 1.5}]\n"));
  const InputError e = Error(p);
  EXPECT_EQ(e.where().line, 9);
  EXPECT_EQ(e.field(), "sensors.tag_readers[0].miss_probability");
  EXPECT_THAT(e.what(), HasSubstr("value 1.5 is out of range; expected in [0, 1)"));
}

TEST_F(SectionsTest, TerrainRegionNeedsThreeVertices) {
  const std::string text =
      "name: a\nvehicle: " + kVehicles + "asubot.yaml\n"
      "terrain:\n"
      "  regions:\n"
      "    - {name: mud, friction: 0.2, polygon: [[0, 0], [1, 0]]}\n"
      "pose_sensor: {period_s: 0.05}\n"
      "controller: {type: heading_error, period_s: 0.05, lookahead_m: 0.5,"
      " heading_gain: 1.0, cruise_speed_mps: 1.0}\n"
      "route: {waypoints: [[0, 0], [4, 0]]}\nsimulation: {duration_s: 5}\n";
  const std::string p = Write("terrain.yaml", text);
  const InputError e = Error(p);
  EXPECT_EQ(e.where().line, 5);
  EXPECT_EQ(e.field(), "terrain.regions[0].polygon");
  EXPECT_THAT(e.what(), HasSubstr("sequence has 2 entries; expected at least 3"));
}

TEST_F(SectionsTest, PlaybackCsvErrorsNameTheCsvFileAndLine) {
  Write("cmd.csv", "t,speed,steer\n0,1.0,0\n1,fast,0\n");
  const std::string text =
      "name: a\nvehicle: " + kVehicles + "asubot.yaml\n"
      "pose_sensor: {period_s: 0.05}\n"
      "controller: {type: playback, commands: cmd.csv}\n"
      "simulation: {duration_s: 5}\n";
  const InputError e = Error(Write("pb.yaml", text));
  EXPECT_EQ(e.where().file, (dir_ / "cmd.csv").string());
  EXPECT_EQ(e.where().line, 3);
  EXPECT_EQ(e.field(), "speed");
  EXPECT_THAT(e.what(), HasSubstr("'fast' is not a number"));
}

TEST_F(SectionsTest, CgShiftOutsideTheAxlesIsRejected) {
  Write("asubot.urdf", std::string(std::istreambuf_iterator<char>(
                           std::ifstream(kVehicles + "asubot.urdf").rdbuf()), {}));
  const std::string veh = Write(
      "v.yaml",
      "model: dynamic_bicycle\nurdf: asubot.urdf\n"
      "tyres: {front: {cornering_stiffness_n_per_rad: 3000, vertical_stiffness_n_per_m: 70000},"
      " rear: {cornering_stiffness_n_per_rad: 4000, vertical_stiffness_n_per_m: 90000}}\n"
      "dynamics: {cg_shift_back_m: 0.9}\n");
  const std::string text =
      "name: a\nvehicle: v.yaml\npose_sensor: {period_s: 0.05}\n"
      "controller: {type: heading_error, period_s: 0.05, lookahead_m: 0.5,"
      " heading_gain: 1.0, cruise_speed_mps: 1.0}\n"
      "route: {waypoints: [[0, 0], [4, 0]]}\nsimulation: {duration_s: 5}\n";
  const InputError e = Error(Write("s.yaml", text));
  EXPECT_EQ(e.where().file, veh);
  EXPECT_EQ(e.where().line, 4);
  EXPECT_EQ(e.field(), "dynamics.cg_shift_back_m");
  EXPECT_THAT(e.what(), HasSubstr("puts the CG outside the axles"));
}

TEST_F(SectionsTest, CgShiftMovesTheAxleLoads) {
  auto front_share = [&](double shift) {
    Write("asubot.urdf", std::string(std::istreambuf_iterator<char>(
                             std::ifstream(kVehicles + "asubot.urdf").rdbuf()), {}));
    Write("v.yaml",
          "model: dynamic_bicycle\nurdf: asubot.urdf\n"
          "tyres: {front: {cornering_stiffness_n_per_rad: 3000, vertical_stiffness_n_per_m: 70000},"
          " rear: {cornering_stiffness_n_per_rad: 4000, vertical_stiffness_n_per_m: 90000}}\n"
          "dynamics: {cg_shift_back_m: " + std::to_string(shift) + "}\n");
    const LoadedScenario s = LoadScenario(Write(
        "s.yaml",
        "name: a\nvehicle: v.yaml\npose_sensor: {period_s: 0.05}\n"
        "controller: {type: heading_error, period_s: 0.05, lookahead_m: 0.5,"
        " heading_gain: 1.0, cruise_speed_mps: 1.0}\n"
        "route: {waypoints: [[0, 0], [4, 0]]}\nsimulation: {duration_s: 5}\n"));
    const DynamicBicycleParams& p = s.scenario.vehicle.dynamic;
    return p.b_m() / p.wheelbase_m;  // N_f / N = b / L
  };
  // a = a0 + dcg, b = L - a: a 0.2 m backward shift moves 0.2 / L of the
  // weight from the front axle to the rear.
  EXPECT_NEAR(front_share(0.0) - front_share(0.2), 0.2 / 1.2, 1e-9);
}

// The adaptive speed schedule: the cruise speed interpolated from a table
// over a design parameter (here the CG shift, 0.2 m between 0 and 0.4).
TEST_F(SectionsTest, SpeedScheduleSetsTheCruiseSpeed) {
  const std::string text =
      "name: a\nvehicle: " + kVehicles + "asubot.yaml\ncg_shift_back_m: 0.2\n"
      "pose_sensor: {period_s: 0.05}\n"
      "controller: {type: heading_error, period_s: 0.05, lookahead_m: 2.0,"
      " heading_gain: 1.0, cruise_speed_mps: 1.0,"
      " speed_schedule: {parameter: cg_shift_back_m, table: [[0.0, 2.0], [0.4, 1.2]]}}\n"
      "route: {waypoints: [[0, 0], [40, 0]]}\nsimulation: {duration_s: 5}\n";
  const LoadedScenario s = LoadScenario(Write("sched.yaml", text));
  EXPECT_NEAR(s.scenario.mission.tracker.cruise_speed_mps, 1.6, 1e-12);
  const std::string bad = text;
  const std::string p = Write("sched_bad.yaml",
      std::string(bad).replace(bad.find("parameter: cg_shift_back_m"),
                               std::string("parameter: cg_shift_back_m").size(),
                               "parameter: cg_shfit"));
  const InputError e = Error(p);
  EXPECT_EQ(e.field(), "controller.speed_schedule.parameter");
  EXPECT_THAT(e.what(), HasSubstr("no design parameter 'cg_shfit'"));
}

TEST_F(SectionsTest, TorqueDriveCannotFollowARoute) {
  Write("asubot.urdf", std::string(std::istreambuf_iterator<char>(
                           std::ifstream(kVehicles + "asubot.urdf").rdbuf()), {}));
  Write("v.yaml",
        "model: dynamic_bicycle\nurdf: asubot.urdf\ndrive: {mode: torque}\n"
        "tyres: {front: {cornering_stiffness_n_per_rad: 3000, vertical_stiffness_n_per_m: 70000},"
        " rear: {cornering_stiffness_n_per_rad: 4000, vertical_stiffness_n_per_m: 90000}}\n");
  const std::string p = Write(
      "s.yaml",
      "name: a\nvehicle: v.yaml\npose_sensor: {period_s: 0.05}\n"
      "controller: {type: heading_error, period_s: 0.05, lookahead_m: 0.5,"
      " heading_gain: 1.0, cruise_speed_mps: 1.0}\n"
      "route: {waypoints: [[0, 0], [4, 0]]}\nsimulation: {duration_s: 5}\n");
  const InputError e = Error(p);
  EXPECT_EQ(e.where().line, 4);
  EXPECT_THAT(e.what(), HasSubstr("torque mode"));
}

}  // namespace
}  // namespace furrow
