// Tests of LoadScenario with overrides (the design-space exploration's way
// of loading one scenario many times with some fields replaced), of the
// tyres' radius_change_full_load_m, of the `auto` Static radius and
// pre-calibration table, and of the EKF's believed initial pose.
//
// The shipped scenarios are loaded from the source tree; the few malformed
// or inline inputs are written into a per-test temporary directory. The
// expected radii and stiffnesses are computed here by hand from the
// vehicle's numbers (R_e = R0 - Fz / (3 k_z), static rear tyre load
// Fz = M g a / (2 L)), not through the plant code the loader uses.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "furrow/control/ekf_tracker_controller.h"
#include "furrow/core/angles.h"
#include "furrow/core/error.h"
#include "furrow/io/scenario_loader.h"
#include "furrow/plant/dynamic_bicycle.h"
#include "../file_text.h"
#include "../input_error_message.h"
#include "../temp_dir.h"

namespace furrow {
namespace {

namespace fs = std::filesystem;
using ::testing::ContainsRegex;
using ::testing::HasSubstr;
using ::testing::Not;

const std::string kSourceDir = FURROW_SOURCE_DIR;
const std::string kAsubotRoute =
    kSourceDir + "/config/scenarios/asubot_route.yaml";
const std::string kMinkFeeding =
    kSourceDir + "/config/scenarios/mink_feeding.yaml";
const std::string kMinkVehicle =
    kSourceDir + "/config/vehicles/mink_feeder.yaml";
const std::string kLegoScenario =
    kSourceDir + "/config/scenarios/lego_tractor.yaml";
const std::string kLegoVehicle = kSourceDir + "/config/vehicles/lego_nxt.yaml";
const std::string kLegoUrdf = kSourceDir + "/config/vehicles/lego_nxt.urdf";
const std::string kOrigin = "study.yaml:12 design parameter 'speed'";

ScenarioOverride Ov(const std::string& path, const std::string& yaml,
                    const std::string& origin = kOrigin) {
  return {path, yaml, origin};
}

// The InputError LoadScenario throws; a test failure if none (or another).
InputError LoadError(const std::string& path,
                     const std::vector<ScenarioOverride>& ov) {
  return CatchInputError([&] { LoadScenario(path, ov); });
}

using furrow_test::ReadFile;
// Static rear tyre load and effective radius of the four-wheel vehicle at a
// payload, by hand: M = m0 + mp, x_cg = (m0 x0 + mp xp) / M ahead of the
// rear axle, a = L - x_cg, rear axle M g a / L shared by two tyres.
double RearTyreLoadByHand(const FourWheelParams& p, double mp) {
  const double m = p.mass_kg + mp;
  const double x_cg = (p.mass_kg * p.cg_x_m + mp * p.payload_cg_x_m) / m;
  const double a = p.wheelbase_m - x_cg;
  return 0.5 * m * kGravity * a / p.wheelbase_m;
}
double RearRadiusByHand(const FourWheelParams& p, double mp) {
  return p.rear_tyre.unloaded_radius_m -
         RearTyreLoadByHand(p, mp) /
             (3.0 * p.rear_tyre.vertical_stiffness_n_per_m);
}

class ScenarioOverridesTest : public ::testing::Test {
 protected:
  std::string Write(const std::string& name, const std::string& text) const {
    return tmp_.Write(name, text);
  }
  furrow_test::TempDir tmp_;
  fs::path dir_ = tmp_.path();
};

// ---------------------------------------------------------------------------
// Overrides change what is loaded.

TEST_F(ScenarioOverridesTest, NumericOverrideChangesTheLoadedValue) {
  const LoadedScenario base = LoadScenario(kAsubotRoute);
  EXPECT_DOUBLE_EQ(base.scenario.mission.tracker.cruise_speed_mps, 1.5);
  const LoadedScenario l =
      LoadScenario(kAsubotRoute, {Ov("controller.cruise_speed_mps", "1.8")});
  EXPECT_DOUBLE_EQ(l.scenario.mission.tracker.cruise_speed_mps, 1.8);
  // A top-level design parameter of the thesis' ASuBot study, too.
  const LoadedScenario cg =
      LoadScenario(kAsubotRoute, {Ov("cg_shift_back_m", "0.2")});
  EXPECT_DOUBLE_EQ(cg.scenario.vehicle.dynamic.cg_shift_back_m, 0.2);
  EXPECT_DOUBLE_EQ(cg.scenario.design_parameters().Get("cg_shift_back_m"), 0.2);
}

TEST_F(ScenarioOverridesTest, EmptyOverrideListLoadsAsTheOneArgumentForm) {
  const LoadedScenario a = LoadScenario(kMinkFeeding);
  const LoadedScenario b = LoadScenario(kMinkFeeding, {});
  EXPECT_EQ(a.scenario.mission.tracker.cruise_speed_mps,
            b.scenario.mission.tracker.cruise_speed_mps);
  EXPECT_EQ(a.scenario.mission.localization.wheel_radius_m,
            b.scenario.mission.localization.wheel_radius_m);
}

TEST_F(ScenarioOverridesTest, LaterOverrideOfTheSamePathWins) {
  const LoadedScenario l =
      LoadScenario(kAsubotRoute, {Ov("controller.cruise_speed_mps", "1.8"),
                                  Ov("controller.cruise_speed_mps", "1.2")});
  EXPECT_DOUBLE_EQ(l.scenario.mission.tracker.cruise_speed_mps, 1.2);
}

TEST_F(ScenarioOverridesTest, VehiclePathReachesIntoTheVehicleFile) {
  const std::string before = ReadFile(kMinkVehicle);
  const LoadedScenario l = LoadScenario(
      kMinkFeeding,
      {Ov("vehicle.tyres.rear.vertical_stiffness_n_per_m", "100000"),
       Ov("vehicle.tyres.friction", "0.3")});
  EXPECT_DOUBLE_EQ(
      l.scenario.vehicle.four_wheel.rear_tyre.vertical_stiffness_n_per_m,
      100000.0);
  EXPECT_DOUBLE_EQ(
      l.scenario.vehicle.four_wheel.front_tyre.vertical_stiffness_n_per_m,
      120000.0);
  EXPECT_DOUBLE_EQ(l.scenario.vehicle.four_wheel.terrain.default_mu(), 0.3);
  EXPECT_EQ(l.vehicle_path, fs::path(kMinkVehicle).lexically_normal().string());
  // Neither the file nor a later plain load sees the override.
  EXPECT_EQ(ReadFile(kMinkVehicle), before);
  const LoadedScenario again = LoadScenario(kMinkFeeding);
  EXPECT_DOUBLE_EQ(
      again.scenario.vehicle.four_wheel.rear_tyre.vertical_stiffness_n_per_m,
      120000.0);
  EXPECT_DOUBLE_EQ(again.scenario.vehicle.four_wheel.terrain.default_mu(), 0.5);
}

TEST_F(ScenarioOverridesTest, VehicleOverridesFollowAReplacedVehicleFile) {
  // `vehicle` itself is replaced first (with the same file, by an absolute
  // path), and the vehicle. override goes into the file it now names.
  const LoadedScenario l = LoadScenario(
      kLegoScenario,
      {Ov("vehicle.drive.max_speed_mps", "0.35"), Ov("vehicle", kLegoVehicle)});
  EXPECT_EQ(l.vehicle_path, kLegoVehicle);
  EXPECT_DOUBLE_EQ(l.scenario.vehicle.kinematic.speed_max_mps, 0.35);
}

TEST_F(ScenarioOverridesTest, InlineVehicleIsOverriddenInPlace) {
  const std::string s = Write(
      "inline.yaml",
      "name: inline\n"
      "vehicle: {model: kinematic_bicycle, urdf: " +
          kLegoUrdf +
          ", drive: {max_speed_mps: 0.4}}\n"
          "pose_sensor: {period_s: 0.05}\n"
          "controller: {type: heading_error, period_s: 0.05, lookahead_m: 0.2, "
          "heading_gain: 1.5, cruise_speed_mps: 0.2}\n"
          "route: {waypoints: [[0, 0], [2, 0]]}\n"
          "simulation: {duration_s: 10}\n");
  const LoadedScenario l =
      LoadScenario(s, {Ov("vehicle.drive.max_speed_mps", "0.3"),
                       Ov("vehicle.drive.time_constant_s", "0.2")});
  EXPECT_TRUE(l.vehicle_path.empty());
  EXPECT_DOUBLE_EQ(l.scenario.vehicle.kinematic.speed_max_mps, 0.3);
  EXPECT_DOUBLE_EQ(l.scenario.vehicle.kinematic.drive_time_constant_s, 0.2);
}

TEST_F(ScenarioOverridesTest, MissingOptionalKeysAreCreated) {
  // asubot_route has no terrain section and no stop_at_route_end.
  const LoadedScenario l =
      LoadScenario(kAsubotRoute, {Ov("terrain.default_friction", "0.6"),
                                  Ov("simulation.stop_at_route_end", "false")});
  EXPECT_DOUBLE_EQ(l.scenario.vehicle.dynamic.terrain.default_mu(), 0.6);
  EXPECT_FALSE(l.scenario.sim.stop_when_controllers_done);
  const LoadedScenario base = LoadScenario(kAsubotRoute);
  EXPECT_TRUE(base.scenario.sim.stop_when_controllers_done);
}

TEST_F(ScenarioOverridesTest, IntegerSegmentIndexesASequence) {
  const LoadedScenario l = LoadScenario(
      kMinkFeeding, {Ov("sensors.tag_readers.1.half_length_m", "0.07")});
  ASSERT_EQ(l.scenario.sensors.tag_readers.size(), 2u);
  EXPECT_DOUBLE_EQ(l.scenario.sensors.tag_readers[0].half_length_m, 0.05);
  EXPECT_DOUBLE_EQ(l.scenario.sensors.tag_readers[1].half_length_m, 0.07);
  const LoadedScenario r =
      LoadScenario(kAsubotRoute, {Ov("route.elements.0.line_m", "25.0")});
  EXPECT_DOUBLE_EQ(r.scenario.mission.route_elements.at(0).length_m(), 25.0);
  // A whole entry, given as a flow mapping.
  const LoadedScenario w = LoadScenario(
      kAsubotRoute, {Ov("route.elements.1",
                        "{arc: {radius_m: 9.0, sweep_deg: 180, turn: left}}")});
  EXPECT_NEAR(w.scenario.mission.route_elements.at(1).length_m(), 9.0 * kPi, 1e-12);
}

TEST_F(ScenarioOverridesTest, MappingAndSequenceValuesReplaceWholeNodes) {
  const LoadedScenario l = LoadScenario(
      kMinkFeeding, {Ov("initial_pose", "{x_m: -7.5, yaw_deg: 15}"),
                     Ov("route.waypoints", "[[-7.5, 0.8], [23.0, 0.8]]")});
  const Pose2& p = l.scenario.vehicle.four_wheel.initial_pose;
  EXPECT_DOUBLE_EQ(p.x_m, -7.5);
  EXPECT_DOUBLE_EQ(p.y_m, 0.0);  // the replaced mapping has no y_m
  EXPECT_NEAR(p.yaw_rad, DegToRad(15.0), 1e-15);
  ASSERT_EQ(l.scenario.mission.waypoints.size(), 2u);
  EXPECT_DOUBLE_EQ(l.scenario.mission.waypoints[1].x(), 23.0);
}

TEST_F(ScenarioOverridesTest, NullRemovesAKey) {
  // mink_feeding gives wheel_radius_m 0.1984; removed, the default is the
  // URDF's unloaded rear radius.
  const LoadedScenario l = LoadScenario(
      kMinkFeeding, {Ov("controller.localization.wheel_radius_m", "null"),
                     Ov("controller.localization.no_such_key", "~")});
  EXPECT_DOUBLE_EQ(l.scenario.mission.localization.wheel_radius_m,
                   l.urdf.rear_wheel_radius_m);
}

// ---------------------------------------------------------------------------
// Errors in the override itself name its origin, its path and the problem.

TEST_F(ScenarioOverridesTest, PathThroughAScalarIsRejected) {
  const InputError e = LoadError(kAsubotRoute, {Ov("controller.type.x", "1")});
  EXPECT_EQ(e.field(), "controller.type.x");
  EXPECT_EQ(e.where().file, kAsubotRoute);
  EXPECT_EQ(e.where().line, 15);  // the scalar the path runs into
  EXPECT_THAT(e.what(), HasSubstr(kOrigin));
  EXPECT_THAT(e.what(),
              HasSubstr("'controller.type' is 'heading_error', not a mapping"));
  EXPECT_THAT(e.what(), Not(HasSubstr("loaded with overrides")));
}

TEST_F(ScenarioOverridesTest, IndexOutOfRangeIsRejected) {
  const InputError e =
      LoadError(kAsubotRoute, {Ov("route.elements.11.line_m", "1")});
  EXPECT_EQ(e.field(), "route.elements.11.line_m");
  EXPECT_THAT(e.what(), HasSubstr(kOrigin));
  EXPECT_THAT(e.what(),
              ContainsRegex(
                  "index 11 is out of range: 'route.elements' has 11 entries"));
}

TEST_F(ScenarioOverridesTest, NonIntegerIndexIntoASequenceIsRejected) {
  for (const std::string key : {"first", "-1", "1x"}) {
    const InputError e =
        LoadError(kAsubotRoute, {Ov("route.elements." + key + ".line_m", "1")});
    EXPECT_EQ(e.field(), "route.elements." + key + ".line_m");
    EXPECT_THAT(e.what(), HasSubstr(kOrigin));
    EXPECT_THAT(e.what(), HasSubstr("'route.elements' is a sequence; key '" +
                                    key + "' is not an index"));
  }
}

TEST_F(ScenarioOverridesTest, EmptyPathOrKeyIsRejected) {
  const InputError e = LoadError(kAsubotRoute, {Ov("", "1")});
  EXPECT_THAT(e.what(), HasSubstr(kOrigin));
  EXPECT_THAT(e.what(), HasSubstr("the path is empty"));
  for (const std::string path : {"controller..period_s", ".name", "name."}) {
    const InputError k = LoadError(kAsubotRoute, {Ov(path, "1")});
    EXPECT_EQ(k.field(), path);
    EXPECT_THAT(k.what(), HasSubstr(kOrigin));
    EXPECT_THAT(k.what(), HasSubstr("the path has an empty key"));
  }
}

TEST_F(ScenarioOverridesTest, UnparsableOrEmptyYamlIsRejected) {
  const InputError e =
      LoadError(kAsubotRoute, {Ov("controller.cruise_speed_mps", "[1, 2")});
  EXPECT_EQ(e.field(), "controller.cruise_speed_mps");
  EXPECT_EQ(e.where().file, kAsubotRoute);
  EXPECT_EQ(e.where().line, 0);
  EXPECT_THAT(e.what(), HasSubstr(kOrigin));
  EXPECT_THAT(e.what(), HasSubstr("is not valid YAML"));
  const InputError empty =
      LoadError(kAsubotRoute, {Ov("controller.cruise_speed_mps", "  ")});
  EXPECT_THAT(empty.what(), HasSubstr(kOrigin));
  EXPECT_THAT(empty.what(), HasSubstr("the YAML text is empty"));
}

TEST_F(ScenarioOverridesTest, RemovingASequenceEntryIsRejected) {
  const InputError e =
      LoadError(kAsubotRoute, {Ov("route.elements.0", "null")});
  EXPECT_EQ(e.field(), "route.elements.0");
  EXPECT_THAT(e.what(), HasSubstr(kOrigin));
  EXPECT_THAT(e.what(), HasSubstr("an entry cannot be removed"));
}

TEST_F(ScenarioOverridesTest, PathErrorInTheVehicleFileNamesTheVehicleFile) {
  const InputError e = LoadError(kMinkFeeding, {Ov("vehicle.model.x", "1")});
  EXPECT_EQ(e.where().file, fs::path(kMinkVehicle).lexically_normal().string());
  EXPECT_EQ(e.field(), "vehicle.model.x");
  EXPECT_THAT(e.what(), HasSubstr(kOrigin));
  EXPECT_THAT(e.what(), HasSubstr("'vehicle.model' is 'four_wheel'"));
}

// ---------------------------------------------------------------------------
// The strict reader checks overridden values; its errors say so.

TEST_F(ScenarioOverridesTest, InvalidOverriddenValueNamesOriginPathAndValue) {
  const InputError e =
      LoadError(kAsubotRoute, {Ov("controller.cruise_speed_mps", "-1")});
  EXPECT_EQ(e.where().file, kAsubotRoute);
  EXPECT_EQ(e.where().line, 0);  // not line 1 of the override's own text
  EXPECT_EQ(e.field(), "controller.cruise_speed_mps");
  EXPECT_THAT(e.what(), HasSubstr("value -1 is out of range; expected > 0"));
  EXPECT_THAT(
      e.what(),
      HasSubstr("(set by override controller.cruise_speed_mps = -1 from " +
                kOrigin + ")"));
  // Above the vehicle's limit: the cross-field check names the override too.
  const InputError fast =
      LoadError(kAsubotRoute, {Ov("controller.cruise_speed_mps", "3")});
  EXPECT_THAT(fast.what(),
              HasSubstr("exceeds the vehicle's drive.max_speed_mps 2.5"));
  EXPECT_THAT(fast.what(), HasSubstr(kOrigin));
}

TEST_F(ScenarioOverridesTest, ErrorInsideAnOverriddenMappingNamesTheOverride) {
  const InputError e = LoadError(
      kAsubotRoute, {Ov("initial_pose", "{x_m: 1, y_m: abc}", "row 4")});
  EXPECT_EQ(e.field(), "initial_pose.y_m");
  EXPECT_EQ(e.where().line, 0);
  EXPECT_THAT(e.what(), HasSubstr("value 'abc' is not a number"));
  EXPECT_THAT(
      e.what(),
      HasSubstr(
          "set by override initial_pose = {x_m: 1, y_m: abc} from row 4"));
}

TEST_F(ScenarioOverridesTest, MisspeltOverrideKeyGetsADidYouMean) {
  const InputError e =
      LoadError(kAsubotRoute, {Ov("controller.cruise_sped_mps", "1.2")});
  EXPECT_EQ(e.field(), "controller.cruise_sped_mps");
  EXPECT_EQ(e.where().line, 0);
  EXPECT_THAT(e.what(), HasSubstr("did you mean 'cruise_speed_mps'?"));
  EXPECT_THAT(e.what(), HasSubstr(kOrigin));
  // A created mapping that lacks its required keys names the override too.
  const InputError s =
      LoadError(kAsubotRoute,
                {Ov("controller.speed_schedule.parameter", "cg_shift_back_m")});
  EXPECT_EQ(s.field(), "controller.speed_schedule");
  EXPECT_THAT(s.what(), HasSubstr("missing required key 'table'"));
  EXPECT_THAT(s.what(), HasSubstr(kOrigin));
}

TEST_F(ScenarioOverridesTest, InvalidValueInTheVehicleFileNamesTheVehicleFile) {
  const InputError e =
      LoadError(kMinkFeeding,
                {Ov("vehicle.tyres.rear.vertical_stiffness_n_per_m", "-5")});
  EXPECT_EQ(e.where().file, fs::path(kMinkVehicle).lexically_normal().string());
  EXPECT_EQ(e.field(), "tyres.rear.vertical_stiffness_n_per_m");
  EXPECT_THAT(e.what(), HasSubstr("value -5 is out of range"));
  EXPECT_THAT(
      e.what(),
      HasSubstr("vehicle.tyres.rear.vertical_stiffness_n_per_m = -5 from " +
                kOrigin));
}

TEST_F(ScenarioOverridesTest, OtherErrorsListTheOverridesApplied) {
  // The error is at the base file's cruise speed, which the overridden
  // vehicle limit makes too fast.
  const InputError e = LoadError(
      kAsubotRoute, {Ov("vehicle.drive.max_speed_mps", "1.0", "row 2")});
  EXPECT_EQ(e.where().file, kAsubotRoute);
  EXPECT_EQ(e.where().line, 19);
  EXPECT_THAT(e.what(),
              HasSubstr("exceeds the vehicle's drive.max_speed_mps 1"));
  EXPECT_THAT(e.what(),
              HasSubstr("(loaded with overrides: vehicle.drive.max_speed_mps = "
                        "1.0 from row 2)"));
}

// ---------------------------------------------------------------------------
// The files and later loads are unaffected; loads are thread-safe.

TEST_F(ScenarioOverridesTest, BaseFileIsUnchangedAfterLoadingWithOverrides) {
  const std::string before = ReadFile(kAsubotRoute);
  LoadScenario(kAsubotRoute, {Ov("controller.cruise_speed_mps", "1.1"),
                              Ov("terrain.default_friction", "0.6"),
                              Ov("route.elements.0.line_m", "20")});
  EXPECT_EQ(ReadFile(kAsubotRoute), before);
  const LoadedScenario again = LoadScenario(kAsubotRoute);
  EXPECT_DOUBLE_EQ(again.scenario.mission.tracker.cruise_speed_mps, 1.5);
  EXPECT_DOUBLE_EQ(again.scenario.mission.route_elements.at(0).length_m(), 30.0);
  EXPECT_DOUBLE_EQ(
      again.scenario.vehicle.dynamic.terrain.default_mu(),
      LoadScenario(kAsubotRoute).scenario.vehicle.dynamic.terrain.default_mu());
}

// The values a study would vary, from one load.
std::vector<double> Fingerprint(const LoadedScenario& l) {
  const Scenario& s = l.scenario;
  std::vector<double> f = {
      s.mission.tracker.cruise_speed_mps,
      s.vehicle.four_wheel.rear_tyre.vertical_stiffness_n_per_m,
      s.vehicle.four_wheel.payload_initial_kg,
      s.mission.localization.wheel_radius_m,
      s.mission.localization.initial_pose.x_m,
      s.vehicle.four_wheel.initial_pose.x_m,
      s.sensors.tag_readers.at(1).half_length_m,
      static_cast<double>(s.world.tags.size())};
  for (const auto& [kg, r] : s.mission.localization.precalibration) {
    f.push_back(kg);
    f.push_back(r);
  }
  return f;
}

TEST_F(ScenarioOverridesTest, ConcurrentLoadsGiveIdenticalResults) {
  auto overrides = [](int k) {
    return std::vector<ScenarioOverride>{
        Ov("controller.cruise_speed_mps", std::to_string(0.1 + 0.01 * k)),
        Ov("vehicle.tyres.rear.vertical_stiffness_n_per_m", "null"),
        Ov("vehicle.tyres.rear.radius_change_full_load_m",
           k % 2 ? "0.02" : "0.04"),
        Ov("payload.initial_mass_kg", std::to_string(100 * k)),
        Ov("world.cage_row.tag_spacing_m", k % 2 ? "1.0" : "4.0"),
        Ov("sensors.tag_readers.1.half_length_m", "0.06"),
        Ov("initial_pose.x_m", "-7.5"),
        Ov("controller.localization.initial_pose", "{x_m: -8.0}"),
        Ov("controller.localization.wheel_radius_m", "auto"),
        Ov("controller.localization.radius_mode", "precalibration"),
        Ov("controller.localization.precalibration", "auto")};
  };
  constexpr int kThreads = 4, kLoads = 6;
  std::vector<std::vector<double>> reference;
  for (int k = 0; k < kThreads; ++k) {
    reference.push_back(Fingerprint(LoadScenario(kMinkFeeding, overrides(k))));
  }
  EXPECT_NE(reference[0], reference[1]);
  std::vector<std::vector<std::vector<double>>> got(kThreads);
  std::vector<std::string> errors(kThreads);
  std::vector<std::thread> threads;
  for (int k = 0; k < kThreads; ++k) {
    threads.emplace_back([&, k] {
      try {
        for (int i = 0; i < kLoads; ++i) {
          // Every thread loads every variant, and the plain file, so the
          // same file is read by all threads at once.
          const int variant = (k + i) % kThreads;
          got[k].push_back(
              Fingerprint(LoadScenario(kMinkFeeding, overrides(variant))));
          LoadScenario(kMinkFeeding);
        }
      } catch (const std::exception& e) {
        errors[k] = e.what();
      }
    });
  }
  for (auto& t : threads) t.join();
  for (int k = 0; k < kThreads; ++k) {
    EXPECT_EQ(errors[k], "") << "thread " << k;
    ASSERT_EQ(got[k].size(), static_cast<std::size_t>(kLoads));
    for (int i = 0; i < kLoads; ++i) {
      EXPECT_EQ(got[k][i], reference[(k + i) % kThreads])
          << "thread " << k << " load " << i;
    }
  }
}

// ---------------------------------------------------------------------------
// tyres.*.radius_change_full_load_m

TEST_F(ScenarioOverridesTest, RadiusChangeGivesTheVerticalStiffness) {
  for (double change : {0.001, 0.02, 0.04}) {  // the thesis' rear tyre cases
    const LoadedScenario l = LoadScenario(
        kMinkFeeding,
        {Ov("vehicle.tyres.rear.vertical_stiffness_n_per_m", "null"),
         Ov("vehicle.tyres.rear.radius_change_full_load_m",
            std::to_string(change))});
    const FourWheelParams& p = l.scenario.vehicle.four_wheel;
    const double fz0 = RearTyreLoadByHand(p, 0.0);
    const double fz1 = RearTyreLoadByHand(p, p.payload_max_kg);
    const double kz = (fz1 - fz0) / (3.0 * change);
    EXPECT_NEAR(p.rear_tyre.vertical_stiffness_n_per_m, kz, 1e-9 * kz)
        << change;
    EXPECT_NEAR(
        RearRadiusByHand(p, 0.0) - RearRadiusByHand(p, p.payload_max_kg),
        change, 1e-12);
    EXPECT_DOUBLE_EQ(p.front_tyre.vertical_stiffness_n_per_m, 120000.0);
  }
}

TEST_F(ScenarioOverridesTest, RadiusChangeOnTheFrontAxle) {
  const LoadedScenario l =
      LoadScenario(kMinkFeeding, {Ov("vehicle.tyres.front",
                                     "{cornering_stiffness_n_per_rad: 9000, "
                                     "radius_change_full_load_m: 0.01}")});
  const FourWheelParams& p = l.scenario.vehicle.four_wheel;
  auto front_load = [&](double mp) {
    const double m = p.mass_kg + mp;
    const double b = (p.mass_kg * p.cg_x_m + mp * p.payload_cg_x_m) / m;
    return 0.5 * m * kGravity * b / p.wheelbase_m;
  };
  const double kz =
      (front_load(p.payload_max_kg) - front_load(0.0)) / (3.0 * 0.01);
  EXPECT_NEAR(p.front_tyre.vertical_stiffness_n_per_m, kz, 1e-9 * kz);
}

TEST_F(ScenarioOverridesTest, RadiusChangeAndVerticalStiffnessAreExclusive) {
  const InputError both =
      LoadError(kMinkFeeding,
                {Ov("vehicle.tyres.rear.radius_change_full_load_m", "0.02")});
  EXPECT_EQ(both.field(), "tyres.rear.radius_change_full_load_m");
  EXPECT_THAT(both.what(),
              HasSubstr("give either vertical_stiffness_n_per_m or "
                        "radius_change_full_load_m, not both"));
  EXPECT_THAT(both.what(), HasSubstr(kOrigin));
  const InputError neither =
      LoadError(kMinkFeeding,
                {Ov("vehicle.tyres.rear.vertical_stiffness_n_per_m", "null")});
  EXPECT_EQ(neither.field(), "tyres.rear");
  EXPECT_GT(neither.where().line, 0);  // the base file's mapping
  EXPECT_THAT(neither.what(),
              HasSubstr("missing required key 'vertical_stiffness_n_per_m' "
                        "(or, for model four_wheel, "
                        "'radius_change_full_load_m')"));
  EXPECT_THAT(neither.what(), HasSubstr("loaded with overrides"));
  const InputError zero =
      LoadError(kMinkFeeding, {Ov("vehicle.tyres.rear",
                                  "{cornering_stiffness_n_per_rad: 1, "
                                  "radius_change_full_load_m: 0}")});
  EXPECT_THAT(zero.what(), HasSubstr("value 0 is out of range; expected > 0"));
}

TEST_F(ScenarioOverridesTest, RadiusChangeNeedsAFourWheelVehicleWithAPayload) {
  const InputError dyn =
      LoadError(kAsubotRoute,
                {Ov("vehicle.tyres.rear.vertical_stiffness_n_per_m", "null"),
                 Ov("vehicle.tyres.rear.radius_change_full_load_m", "0.02")});
  EXPECT_THAT(dyn.what(),
              HasSubstr("radius_change_full_load_m needs model four_wheel"));
  EXPECT_THAT(dyn.what(), HasSubstr("model dynamic_bicycle has no payload"));
  const InputError empty = LoadError(
      kMinkFeeding,
      {Ov("vehicle.tyres.rear.vertical_stiffness_n_per_m", "null"),
       Ov("vehicle.tyres.rear.radius_change_full_load_m", "0.02"),
       Ov("vehicle.payload.max_mass_kg", "0"),
       Ov("vehicle.payload.initial_mass_kg", "0"), Ov("payload", "null")});
  EXPECT_THAT(empty.what(), HasSubstr("needs a payload to change the load: "
                                      "payload.max_mass_kg is 0"));
  // A change so large the full-load radius would not be positive.
  const InputError big =
      LoadError(kMinkFeeding,
                {Ov("vehicle.tyres.rear.vertical_stiffness_n_per_m", "null"),
                 Ov("vehicle.tyres.rear.radius_change_full_load_m", "0.2")});
  EXPECT_THAT(
      big.what(),
      ContainsRegex("gives the rear tyres k_z = .* N/m and an effective "
                    "radius of -.* m at full load"));
}

// ---------------------------------------------------------------------------
// wheel_radius_m: auto and precalibration: auto

TEST_F(ScenarioOverridesTest, AutoStaticRadiusIsTheMeanOfEmptyAndFull) {
  const LoadedScenario l = LoadScenario(
      kMinkFeeding, {Ov("controller.localization.wheel_radius_m", "auto")});
  const FourWheelParams& p = l.scenario.vehicle.four_wheel;
  const double r0 = RearRadiusByHand(p, 0.0),
               r1 = RearRadiusByHand(p, p.payload_max_kg);
  EXPECT_NEAR(l.scenario.mission.localization.wheel_radius_m, 0.5 * (r0 + r1), 1e-12);
  // The vehicle file's comment: 0.20076 m empty, 0.19599 m full; the
  // scenario's hand-set Static value is 0.1984 m.
  EXPECT_NEAR(r0, 0.20076, 1e-5);
  EXPECT_NEAR(r1, 0.19599, 1e-5);
  EXPECT_NEAR(l.scenario.mission.localization.wheel_radius_m, 0.1984, 1e-4);
  // With a radius change the auto value follows the tyre.
  const LoadedScenario c = LoadScenario(
      kMinkFeeding,
      {Ov("controller.localization.wheel_radius_m", "auto"),
       Ov("vehicle.tyres.rear.vertical_stiffness_n_per_m", "null"),
       Ov("vehicle.tyres.rear.radius_change_full_load_m", "0.04")});
  const FourWheelParams& q = c.scenario.vehicle.four_wheel;
  EXPECT_NEAR(c.scenario.mission.localization.wheel_radius_m,
              RearRadiusByHand(q, 0.0) - 0.02, 1e-12);
}

TEST_F(ScenarioOverridesTest, AutoPrecalibrationTableHoldsTheTrueRadiusByLoad) {
  const LoadedScenario l = LoadScenario(
      kMinkFeeding,
      {Ov("controller.localization.radius_mode", "precalibration"),
       Ov("controller.localization.precalibration", "auto"),
       Ov("controller.localization.precalibration_error_m", "0.001")});
  const FourWheelParams& p = l.scenario.vehicle.four_wheel;
  const auto& table = l.scenario.mission.localization.precalibration;
  EXPECT_EQ(l.scenario.mission.localization.radius_mode, RadiusMode::kPreCalibration);
  EXPECT_DOUBLE_EQ(l.scenario.mission.localization.precalibration_error_m, 0.001);
  ASSERT_EQ(table.size(), 11u);
  for (int k = 0; k <= 10; ++k) {
    const double kg = 60.0 * k;
    EXPECT_NEAR(table[k].first, kg, 1e-12) << k;
    EXPECT_NEAR(table[k].second, RearRadiusByHand(p, kg), 1e-12) << k;
  }
  EXPECT_DOUBLE_EQ(table.back().first, p.payload_max_kg);
}

TEST_F(ScenarioOverridesTest, AutoRadiiNeedAFourWheelVehicleWithAPayload) {
  const std::vector<ScenarioOverride> ekf = {
      Ov("controller.type", "ekf_heading_error"),
      Ov("sensors", "{encoders: {}, imu: {}}")};
  auto with = [&](ScenarioOverride o) {
    std::vector<ScenarioOverride> v = ekf;
    v.push_back(std::move(o));
    return v;
  };
  const InputError w = LoadError(
      kAsubotRoute, with(Ov("controller.localization.wheel_radius_m", "auto")));
  EXPECT_EQ(w.field(), "controller.localization.wheel_radius_m");
  EXPECT_THAT(
      w.what(),
      HasSubstr("wheel_radius_m: auto needs a vehicle of model four_wheel"));
  EXPECT_THAT(w.what(), HasSubstr("not dynamic_bicycle"));
  const InputError t = LoadError(
      kAsubotRoute, with(Ov("controller.localization.precalibration", "auto")));
  EXPECT_THAT(
      t.what(),
      HasSubstr("precalibration: auto needs a vehicle of model four_wheel"));
  const InputError empty = LoadError(
      kMinkFeeding,
      {Ov("controller.localization.wheel_radius_m", "auto"),
       Ov("vehicle.payload.max_mass_kg", "0"),
       Ov("vehicle.payload.initial_mass_kg", "0"), Ov("payload", "null")});
  EXPECT_THAT(empty.what(), HasSubstr("needs a payload to vary: the vehicle's "
                                      "payload.max_mass_kg is 0"));
  // Any other word is still not a number.
  const InputError word =
      LoadError(kMinkFeeding,
                {Ov("controller.localization.wheel_radius_m", "automatic")});
  EXPECT_THAT(word.what(), HasSubstr("value 'automatic' is not a number"));
}

// ---------------------------------------------------------------------------
// controller.localization.initial_pose

TEST_F(ScenarioOverridesTest, BelievedInitialPoseDefaultsToTheScenarios) {
  const LoadedScenario l = LoadScenario(kMinkFeeding);
  const Pose2& b = l.scenario.mission.localization.initial_pose;
  EXPECT_DOUBLE_EQ(b.x_m, -8.0);
  EXPECT_DOUBLE_EQ(b.y_m, 0.8);
  EXPECT_DOUBLE_EQ(b.yaw_rad, 0.0);
}

TEST_F(ScenarioOverridesTest, BelievedInitialPoseIsTheNominalPlacement) {
  // The operator misplaces the robot (the true start is perturbed) while
  // the controller believes the nominal start.
  const LoadedScenario l = LoadScenario(
      kMinkFeeding, {Ov("controller.localization.initial_pose",
                        "{x_m: -8.0, y_m: 0.8, yaw_deg: 0.0}"),
                     Ov("initial_pose", "{x_m: -7.5, y_m: 0.9, yaw_deg: 15}")});
  const Pose2& truth = l.scenario.vehicle.four_wheel.initial_pose;
  EXPECT_DOUBLE_EQ(truth.x_m, -7.5);
  EXPECT_DOUBLE_EQ(truth.y_m, 0.9);
  EXPECT_NEAR(truth.yaw_rad, DegToRad(15.0), 1e-15);
  const EkfTrackerConfig& c = l.scenario.mission.localization;
  EXPECT_DOUBLE_EQ(c.initial_pose.x_m, -8.0);
  EXPECT_DOUBLE_EQ(c.initial_pose.y_m, 0.8);
  EXPECT_DOUBLE_EQ(c.initial_pose.yaw_rad, 0.0);
  // The controller starts its estimate there.
  EkfTrackerController ctl(c, l.scenario.mission.tracker, l.scenario.mission.waypoints);
  Controlled out;
  ctl.Step(0, Monitored{}, &out);
  EXPECT_NEAR(ctl.estimate().x_m, -8.0, 1e-12);
  EXPECT_NEAR(ctl.estimate().y_m, 0.8, 1e-12);
  EXPECT_NEAR(ctl.estimate().yaw_rad, 0.0, 1e-12);
  // Keys not given are the scenario's.
  const LoadedScenario part = LoadScenario(
      kMinkFeeding, {Ov("controller.localization.initial_pose.yaw_deg", "-15"),
                     Ov("initial_pose.y_m", "0.7")});
  EXPECT_DOUBLE_EQ(part.scenario.mission.localization.initial_pose.x_m, -8.0);
  EXPECT_DOUBLE_EQ(part.scenario.mission.localization.initial_pose.y_m, 0.7);
  EXPECT_NEAR(part.scenario.mission.localization.initial_pose.yaw_rad, DegToRad(-15.0),
              1e-15);
  const InputError e = LoadError(
      kMinkFeeding,
      {Ov("controller.localization.initial_pose", "{x_m: 0, z_m: 1}")});
  EXPECT_EQ(e.field(), "controller.localization.initial_pose.z_m");
  EXPECT_THAT(e.what(), HasSubstr("allowed keys here: x_m, y_m, yaw_deg"));
}

}  // namespace
}  // namespace furrow

namespace furrow {
namespace {

const std::string kMinkDualTag =
    std::string(FURROW_SOURCE_DIR) + "/config/scenarios/mink_dual_tag.yaml";

// The dual-tag load model's keys: the default is the payload-following
// fit; each key is read into WheelRadiusOptions, and a bad value is an
// error at its field naming the value.
TEST(DualTagLoadModelKeysTest, ReadIntoTheOptionsWithLocatedErrors) {
  const WheelRadiusOptions& d =
      LoadScenario(kMinkDualTag).scenario.mission.localization.dual_tag;
  EXPECT_EQ(d.load_model, RadiusLoadModel::kLinear);
  EXPECT_EQ(d.load_sensitivity_prior_m_per_kg, 0.0);
  EXPECT_EQ(d.load_sensitivity_sigma_m_per_kg, 1e-4);
  const WheelRadiusOptions& o =
      LoadScenario(kMinkDualTag,
                   {{"controller.localization.dual_tag",
                     "{load_model: constant, load_sensitivity_prior_m_per_kg: -8.0e-6, "
                     "load_sensitivity_sigma_m_per_kg: 2.0e-6}",
                     "test"}})
          .scenario.mission.localization.dual_tag;
  EXPECT_EQ(o.load_model, RadiusLoadModel::kConstant);
  EXPECT_EQ(o.load_sensitivity_prior_m_per_kg, -8.0e-6);
  EXPECT_EQ(o.load_sensitivity_sigma_m_per_kg, 2.0e-6);
  const InputError word = CatchInputError([&] {
    LoadScenario(kMinkDualTag,
                 {{"controller.localization.dual_tag.load_model", "quadratic", "test"}});
  });
  EXPECT_EQ(word.field(), "controller.localization.dual_tag.load_model");
  EXPECT_THAT(word.what(), HasSubstr("quadratic"));
  EXPECT_THAT(word.what(), HasSubstr("constant"));
  EXPECT_THAT(word.what(), HasSubstr("linear"));
  const InputError sigma = CatchInputError([&] {
    LoadScenario(kMinkDualTag,
                 {{"controller.localization.dual_tag.load_sensitivity_sigma_m_per_kg",
                   "0", "test"}});
  });
  EXPECT_EQ(sigma.field(), "controller.localization.dual_tag.load_sensitivity_sigma_m_per_kg");
  EXPECT_THAT(sigma.what(), HasSubstr("value 0 is out of range; expected > 0"));
}

}  // namespace
}  // namespace furrow
