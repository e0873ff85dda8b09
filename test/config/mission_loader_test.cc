// The controller process's reading of a scenario (furrow::config, no
// simulator) against the simulator's (furrow::io, plant models): the same
// file gives the same MissionConfig and the same facts, for every shipped
// scenario and for variants that reach each vehicle model, each setting of
// the vehicle and each sensor default.
#include "furrow/config/mission_loader.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <regex>
#include <string>
#include <vector>

#include "furrow/core/error.h"
#include "furrow/io/scenario_loader.h"
#include "../file_text.h"
#include "../input_error_message.h"
#include "../temp_dir.h"

namespace furrow {
namespace {

std::string Source(const std::string& rel) {
  return std::string(FURROW_SOURCE_DIR) + "/" + rel;
}

// The simulator's facts without what only the plant's tyre model gives.
VehicleFacts SimFacts(const LoadedScenario& l) {
  VehicleFacts f = ControllerVehicleFacts(l);
  f.rear_radius_by_payload.clear();
  return f;
}

void ExpectSame(const std::string& path) {
  SCOPED_TRACE(path);
  const LoadedScenario sim = LoadScenario(path);
  const LoadedMission ctl = LoadMissionConfig(path);
  EXPECT_EQ(ctl.name, sim.scenario.name);
  EXPECT_EQ(ctl.vehicle.model, SimFacts(sim).model);
  EXPECT_EQ(ctl.vehicle.design_parameters.values(),
            SimFacts(sim).design_parameters.values());
  EXPECT_TRUE(ctl.vehicle == SimFacts(sim)) << "vehicle facts differ";
  EXPECT_TRUE(ctl.sensors == ControllerSensorFacts(sim.scenario))
      << "sensor facts differ";
  EXPECT_EQ(ctl.world.tags.size(), sim.scenario.world.tags.size());
  EXPECT_EQ(ctl.mission.kind, sim.scenario.mission.kind);
  EXPECT_TRUE(ctl.mission == sim.scenario.mission) << "MissionConfig differs";
}

class ShippedScenarioTest : public ::testing::TestWithParam<std::string> {};

TEST_P(ShippedScenarioTest, ControllerProcessBuildsTheSimulatorsMissionConfig) {
  ExpectSame(Source("config/scenarios/" + GetParam() + ".yaml"));
}

std::vector<std::string> ShippedScenarios() {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(
           Source("config/scenarios"))) {
    if (e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

INSTANTIATE_TEST_SUITE_P(Shipped, ShippedScenarioTest,
                         ::testing::ValuesIn(ShippedScenarios()),
                         [](const auto& p) { return p.param; });

TEST(ShippedScenarioList, CoversEveryKindOfController) {
  std::vector<std::string> kinds;
  for (const std::string& n : ShippedScenarios()) {
    kinds.push_back(ControllerKindName(
        LoadMissionConfig(Source("config/scenarios/" + n + ".yaml")).mission.kind));
  }
  for (const char* k : {"heading_error", "ekf_heading_error", "path_tracker", "playback"}) {
    EXPECT_NE(std::find(kinds.begin(), kinds.end(), k), kinds.end()) << k;
  }
}

// A shipped scenario rewritten into a scratch directory, with its relative
// file names made absolute and some lines replaced by regex.
std::string Variant(const furrow_test::TempDir& dir, const std::string& name,
                    const std::vector<std::pair<std::string, std::string>>& subs) {
  std::string text =
      furrow_test::ReadFile(Source("config/scenarios/" + name + ".yaml"));
  text = std::regex_replace(text, std::regex("\\.\\./vehicles/"),
                            Source("config/vehicles/"));
  text = std::regex_replace(text, std::regex("(commands|recorded_path): data/"),
                            "$1: " + Source("config/scenarios/data/"));
  for (const auto& [from, to] : subs) {
    const std::string before = text;
    text = std::regex_replace(text, std::regex(from), to);
    EXPECT_NE(text, before) << "pattern '" << from << "' matched nothing in " << name;
  }
  return dir.Write(name + "_variant.yaml", text);
}

TEST(MissionLoaderVariantTest, DynamicBicycleWithCgShiftFrictionAndPathTracker) {
  furrow_test::TempDir dir;
  ExpectSame(Variant(dir, "asubot_route",
                     {{"cg_shift_back_m: 0.0", "cg_shift_back_m: 0.23\nterrain: {default_friction: 0.61}"}}));
}

TEST(MissionLoaderVariantTest, FourWheelWithAnotherPayloadAndCameraNoise) {
  furrow_test::TempDir dir;
  const std::string p = Variant(
      dir, "mink_feeding",
      {{"initial_mass_kg: [0-9.]+", "initial_mass_kg: 137.5"},
       {"range_noise_m: 0.03\n", "range_noise_m: 0.031\n"},
       {"bearing_noise_deg: 0.5\n", "bearing_noise_deg: 0.7\n"}});
  ExpectSame(p);
  EXPECT_DOUBLE_EQ(LoadMissionConfig(p).vehicle.payload_initial_kg, 137.5);
}

TEST(MissionLoaderVariantTest, SpeedScheduleOnAVehicleParameter) {
  furrow_test::TempDir dir;
  const std::string p = Variant(
      dir, "asubot_route",
      {{"cg_shift_back_m: 0.0", "cg_shift_back_m: 0.2"},
       {"controller:\n",
        "controller:\n  speed_schedule: {parameter: cg_shift_back_m, "
        "table: [[0.0, 1.8], [0.4, 1.2]]}\n"}});
  ExpectSame(p);
  EXPECT_NEAR(LoadMissionConfig(p).mission.tracker.cruise_speed_mps, 1.5, 1e-12);
}

TEST(MissionLoaderVariantTest, EverySensorWithItsDefaults) {
  // Sensors given as empty mappings take the sensor models' defaults: the
  // controller side's defaults must be the same.
  furrow_test::TempDir dir;
  const std::string p = Variant(
      dir, "mink_feeding",
      {{"\nsensors:\n(  .*\n|    .*\n)*", "\nsensors:\n  gnss: {}\n  imu: {}\n  encoders: {}\n"
                                          "  vision: {}\n  radius_estimator: {}\n"
                                          "  tag_readers: [{}, {mount_offset: [-0.5, 0]}]\n"}});
  ExpectSame(p);
}

TEST(MissionLoaderTest, AutoRadiiExistOnlyInTheSimulator) {
  furrow_test::TempDir dir;
  const std::string p = Variant(
      dir, "mink_feeding",
      {{"wheel_radius_m: 0.1984", "wheel_radius_m: auto"}});
  EXPECT_NO_THROW(LoadScenario(p));
  const InputError e = CatchInputError([&] { LoadMissionConfig(p); });
  EXPECT_EQ(e.where().file, p);
  EXPECT_GT(e.where().line, 0);
  EXPECT_NE(std::string(e.what()).find("controller.localization.wheel_radius_m"),
            std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("tyre model"), std::string::npos) << e.what();
}

TEST(MissionLoaderTest, ErrorsInTheControllerSectionAreTheSimulatorsWordForWord) {
  furrow_test::TempDir dir;
  const std::string p = Variant(dir, "asubot_route",
                                {{"lookahead_m: [0-9.]+", "lookahead_m: -1"}});
  const std::string sim_error = InputErrorMessage([&] { LoadScenario(p); });
  const std::string ctl_error =
      InputErrorMessage([&] { LoadMissionConfig(p); });
  EXPECT_FALSE(sim_error.empty());
  EXPECT_EQ(ctl_error, sim_error);
}

TEST(MissionLoaderTest, AMissingVehicleFileIsLocatedAtTheVehicleKey) {
  furrow_test::TempDir dir;
  const std::string p =
      Variant(dir, "lego_tractor", {{"vehicle: .*", "vehicle: nowhere.yaml"}});
  const InputError e = CatchInputError([&] { LoadMissionConfig(p); });
  EXPECT_EQ(e.where().file, p);
  EXPECT_GT(e.where().line, 0);
  EXPECT_NE(std::string(e.what()).find("nowhere.yaml"), std::string::npos);
}

}  // namespace
}  // namespace furrow
