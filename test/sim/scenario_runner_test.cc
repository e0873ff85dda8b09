// The default scenario (config/scenarios/lego_tractor.yaml) end to end: the
// LEGO micro-tractor completes its coverage route with a bounded
// cross-track error.
#include "furrow/sim/scenario_runner.h"

#include <gtest/gtest.h>

#include <cmath>

#include "furrow/io/scenario_loader.h"

namespace furrow {
namespace {

const char* kDefaultScenario =
    FURROW_SOURCE_DIR "/config/scenarios/lego_tractor.yaml";

// Bounds, from the geometry of the case:
// - The passes are one working width w = 0.25 m apart. The path stays within
//   w / 2 = 0.125 m of the route everywhere (turns included), or adjacent
//   passes would leave unworked strips; this is the physical requirement.
//   The tracker aims at a waypoint between l_d = 0.2 m and l_d + 0.13 m
//   (the spacing on the 0.5 m turns) ahead, so a pure-pursuit-like chord
//   cuts the arcs by at most about (l_d + s)^2 / (2 r) = 0.33^2 / 0.75 =
//   0.145 m on the tightest (0.375 m) turn; the rate and lag of the steering
//   and the turn radius above the minimum (0.31 m) keep it well below that.
// - With an ideal pose sensor the mean error must be below the thesis'
//   0.028 m, measured on the real platform with its own sensors.
TEST(LegoTractorTest, DefaultScenarioCompletesWithBoundedCrossTrackError) {
  const LoadedScenario loaded = LoadScenario(kDefaultScenario);
  const ScenarioResult r = RunScenario(loaded.scenario);
  ASSERT_TRUE(r.run.ok()) << r.run.message;
  EXPECT_TRUE(r.route_complete);
  EXPECT_EQ(r.run.status, RunStatus::kControllersDone);
  EXPECT_LT(r.xte.max_abs_m, 0.125);
  EXPECT_LT(r.xte.mean_m(), 0.028);
  EXPECT_LE(r.xte.rms_m(), r.xte.max_abs_m);
  EXPECT_GE(r.xte.rms_m(), r.xte.mean_m());
  // Distance driven: the route length, less the corners cut and the goal
  // tolerance, within 2 %.
  EXPECT_NEAR(r.distance_m, r.route_length_m, 0.02 * r.route_length_m);
  // Time: distance over the cruise speed plus the drive lag's start-up,
  // within 2 %.
  const double expected_t =
      r.distance_m / loaded.scenario.mission.tracker.cruise_speed_mps +
      loaded.scenario.vehicle.kinematic.drive_time_constant_s;
  EXPECT_NEAR(ToSeconds(r.run.end_time_ns), expected_t, 0.02 * expected_t);
  // One trace row per logging period, from t = 0 to the end.
  const double rows =
      ToSeconds(r.run.end_time_ns) / DurationSeconds(loaded.scenario.log_period_ns) + 1;
  EXPECT_EQ(static_cast<double>(r.trace.size()), std::round(rows));
}

// Heading errors of the tracker must never drive the steering past its
// limit, and the steering rate stays within the servo's rate limit.
TEST(LegoTractorTest, ActuatorLimitsHold) {
  const LoadedScenario loaded = LoadScenario(kDefaultScenario);
  const ScenarioResult r = RunScenario(loaded.scenario);
  const auto& v = loaded.scenario.vehicle.kinematic;
  for (std::size_t i = 1; i < r.trace.size(); ++i) {
    const TraceRow& a = r.trace[i - 1];
    const TraceRow& b = r.trace[i];
    ASSERT_LE(std::fabs(b.steer_rad), v.steer_max_rad + 1e-9) << "t " << b.t_s;
    ASSERT_LE(std::fabs(b.steer_rad - a.steer_rad),
              v.steer_rate_max_radps * (b.t_s - a.t_s) + 1e-7)
        << "t " << b.t_s;
  }
}


// CheckScenario names the part a failed check is about, so that the loader
// can report it at that part's key (and `validate` refuses what `run`
// would).
ScenarioPart FailedPart(const Scenario& sc) {
  try {
    CheckScenario(sc);
  } catch (const ScenarioCheckError& e) {
    return e.part();
  }
  ADD_FAILURE() << "CheckScenario accepted the scenario";
  return ScenarioPart::kVehicle;
}

TEST(CheckScenarioTest, NamesThePartOfEachFailedCheck) {
  const Scenario mink =
      LoadScenario(FURROW_SOURCE_DIR "/config/scenarios/mink_feeding.yaml").scenario;
  EXPECT_NO_THROW(CheckScenario(mink));
  {
    Scenario sc = mink;
    sc.sensors.gnss.noise_m = -1.0;
    sc.sensors.has_gnss = true;
    EXPECT_EQ(FailedPart(sc), ScenarioPart::kGnss);
  }
  {
    // The dual-tag pair's zones overlap: the controller's estimator
    // refuses them.
    Scenario sc = mink;
    ASSERT_GE(sc.mission.localization.readers.size(), 2u);
    sc.mission.localization.readers[1].offset_m =
        sc.mission.localization.readers[0].offset_m;
    EXPECT_EQ(FailedPart(sc), ScenarioPart::kController);
  }
  {
    Scenario sc = mink;
    ASSERT_FALSE(sc.sensors.tag_readers.empty());
    sc.sensors.tag_readers[0].miss_probability = 1.0;
    EXPECT_EQ(FailedPart(sc), ScenarioPart::kTagReaders);
  }
  {
    Scenario sc = mink;
    sc.sensors.pose.period_ns = 0;
    EXPECT_EQ(FailedPart(sc), ScenarioPart::kPoseSensor);
  }
  {
    Scenario sc = mink;
    sc.mission.waypoints.clear();
    sc.mission.route_elements.clear();
    EXPECT_EQ(FailedPart(sc), ScenarioPart::kRoute);
  }
}

}  // namespace
}  // namespace furrow
