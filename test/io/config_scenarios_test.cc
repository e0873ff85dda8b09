// Every scenario shipped in config/scenarios loads and runs, and the
// open-loop ones show what they are for: the LEGO playback agrees with an
// independent implementation of its model, the mink feeder's payload obeys
// the mass balance of its dispensing commands, the ASuBot crosses into the
// wet patch with one located state event per axle.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "furrow/io/scenario_loader.h"
#include "furrow/plant/four_wheel_vehicle.h"
#include "furrow/sim/path_comparison.h"
#include "furrow/sim/scenario_runner.h"

namespace furrow {
namespace {

std::string ScenarioPath(const std::string& name) {
  return std::string(FURROW_SOURCE_DIR) + "/config/scenarios/" + name + ".yaml";
}

class ConfigScenarioTest : public testing::TestWithParam<std::string> {};

TEST_P(ConfigScenarioTest, LoadsAndRuns) {
  const LoadedScenario loaded = LoadScenario(ScenarioPath(GetParam()));
  const ScenarioResult r = RunScenario(loaded.scenario);
  EXPECT_TRUE(r.run.ok()) << r.run.message;
  EXPECT_GT(r.trace.size(), 10u);
  for (const TraceRow& row : r.trace) {
    ASSERT_TRUE(std::isfinite(row.x_m) && std::isfinite(row.y_m)) << row.t_s;
  }
}

INSTANTIATE_TEST_SUITE_P(Shipped, ConfigScenarioTest,
                         testing::Values("lego_tractor", "lego_open_loop",
                                         "asubot_open_loop",
                                         "mink_feeder_open_loop",
                                         "field_robot_dd_open_loop",
                                         "mink_feeding", "asubot_route",
                                         "lego_coverage", "mink_dual_tag",
                                         "mink_barn_dual_tag",
                                         "mink_feeding_arms",
                                         "skovgaard_coverage"));

// Every scenario file in the folder is in the list above.
TEST(ConfigScenarioFolderTest, EveryScenarioIsCovered) {
  const std::vector<std::string> listed = {
      "lego_tractor", "lego_open_loop", "asubot_open_loop",
      "mink_feeder_open_loop", "field_robot_dd_open_loop", "mink_feeding",
      "asubot_route", "lego_coverage", "mink_dual_tag", "mink_barn_dual_tag",
      "mink_feeding_arms", "skovgaard_coverage"};
  for (const auto& e : std::filesystem::directory_iterator(
           std::string(FURROW_SOURCE_DIR) + "/config/scenarios")) {
    if (e.path().extension() != ".yaml") continue;
    const std::string stem = e.path().stem().string();
    EXPECT_NE(std::find(listed.begin(), listed.end(), stem), listed.end())
        << stem << " is not run by ConfigScenarioTest";
  }
}

// Playback of recorded commands through Furrow's kinematic bicycle against a
// path from an independent RK4 implementation of the same equations
// (scripts/make_reference_path.py): sub-millimetre agreement.
TEST(ConfigScenarioCaseTest, LegoPlaybackMatchesIndependentImplementation) {
  const LoadedScenario loaded = LoadScenario(ScenarioPath("lego_open_loop"));
  ASSERT_TRUE(loaded.recorded_path.has_value());
  const ScenarioResult r = RunScenario(loaded.scenario);
  ASSERT_TRUE(r.run.ok()) << r.run.message;
  const PathComparison c = ComparePaths(r.trace, *loaded.recorded_path);
  EXPECT_GT(c.samples, 200);
  EXPECT_LT(c.max_position_error_m, 1e-4);
  EXPECT_TRUE(c.has_heading);
  EXPECT_LT(std::fabs(c.final_heading_error_rad), 1e-4);
}

// Mass balance: 3 stretches of 10 s at 2 kg/s leave 600 - 60 = 540 kg, and
// the lighter load lets the rear tyres' effective radius grow.
TEST(ConfigScenarioCaseTest, MinkFeederPayloadFollowsDispensing) {
  const LoadedScenario loaded =
      LoadScenario(ScenarioPath("mink_feeder_open_loop"));
  const ScenarioResult r = RunScenario(loaded.scenario);
  ASSERT_TRUE(r.run.ok()) << r.run.message;
  EXPECT_NEAR(r.trace.front().payload_kg, 600.0, 1e-9);
  EXPECT_NEAR(r.trace.back().payload_kg, 540.0, 1e-4);
  EXPECT_GT(r.trace.back().rear_left_radius_m,
            r.trace.front().rear_left_radius_m);
  EXPECT_NEAR(r.trace.back().mass_kg - r.trace.front().mass_kg, -60.0, 1e-4);
}

// The ASuBot's front and then rear axle cross into the wet patch: two state
// events, located by root finding.
TEST(ConfigScenarioCaseTest, AsubotCrossesIntoTheWetPatch) {
  const LoadedScenario loaded = LoadScenario(ScenarioPath("asubot_open_loop"));
  const ScenarioResult r = RunScenario(loaded.scenario);
  ASSERT_TRUE(r.run.ok()) << r.run.message;
  EXPECT_EQ(r.run.state_events, 2);
}

// The ASuBot loop closes on itself, the tracker completes it, and the
// cross-track error is reported per route element, the elements' samples
// adding up to the overall count and their maxima to the overall maximum.
TEST(ConfigScenarioCaseTest, AsubotRouteLoopWithPerSegmentErrors) {
  const LoadedScenario loaded = LoadScenario(ScenarioPath("asubot_route"));
  const Route route = ScenarioRoute(loaded.scenario);
  EXPECT_LT((route.elements().back().stop - route.elements().front().start).norm(), 1e-9);
  EXPECT_EQ(route.elements().size(), 11u);
  const ScenarioResult r = RunScenario(loaded.scenario);
  ASSERT_TRUE(r.run.ok()) << r.run.message;
  EXPECT_TRUE(r.route_complete);
  ASSERT_EQ(r.xte_per_element.size(), 11u);
  long n = 0;
  double mx = 0.0;
  for (const XteStats& x : r.xte_per_element) {
    n += x.samples;
    mx = std::max(mx, x.max_abs_m);
    EXPECT_GT(x.samples, 0);
  }
  EXPECT_EQ(n, r.xte.samples);
  EXPECT_DOUBLE_EQ(mx, r.xte.max_abs_m);
}

// LEGO coverage: the plan is driven to its end, the coverage measures are
// reported and consistent (worked + missed = field; overlap within worked),
// and most of the field is worked.
TEST(ConfigScenarioCaseTest, LegoCoverageMeasures) {
  const LoadedScenario loaded = LoadScenario(ScenarioPath("lego_coverage"));
  const ScenarioResult r = RunScenario(loaded.scenario);
  ASSERT_TRUE(r.run.ok()) << r.run.message;
  ASSERT_TRUE(r.has_coverage);
  EXPECT_TRUE(r.route_complete);
  const CoverageMetrics& c = r.coverage;
  EXPECT_NEAR(c.field_area_m2, 24.0, 0.05);
  EXPECT_NEAR(c.worked_area_m2 + c.missed_area_m2, c.field_area_m2, 1e-9);
  EXPECT_LE(c.overlapped_area_m2, c.worked_area_m2);
  EXPECT_GT(c.worked_area_m2, 0.9 * c.field_area_m2);
  EXPECT_GT(c.non_working_distance_m, 0.0);
  EXPECT_NEAR(c.operational_time_s, ToSeconds(r.run.end_time_ns), 0.06);
}

// A GeoJSON field with a pond: the plan is driven to its end, the pond is
// not field area (the meter's field is the polygon's area less the pond's,
// to the 0.3 m cells), and almost all of it is worked.
TEST(ConfigScenarioCaseTest, SkovgaardCoverageLeavesThePondOut) {
  const LoadedScenario loaded = LoadScenario(ScenarioPath("skovgaard_coverage"));
  ASSERT_EQ(loaded.scenario.coverage.holes.size(), 1u);
  const Field field{loaded.scenario.coverage.field, loaded.scenario.coverage.holes};
  const ScenarioResult r = RunScenario(loaded.scenario);
  ASSERT_TRUE(r.run.ok()) << r.run.message;
  ASSERT_TRUE(r.has_coverage);
  EXPECT_TRUE(r.route_complete);
  const CoverageMetrics& c = r.coverage;
  EXPECT_NEAR(c.field_area_m2, FieldArea(field), 0.3 * 600.0);  // cell x perimeter
  EXPECT_LT(FieldArea(field), FieldArea(Field{field.outer, {}}) - 600.0);
  EXPECT_NEAR(c.worked_area_m2 + c.missed_area_m2, c.field_area_m2, 1e-6);
  EXPECT_GT(c.worked_area_m2, 0.95 * c.field_area_m2);
}

// The feeding sequence on the EKF estimate: every portion lands within
// 0.08 m of its placement centre, the fodder that left the tank is the sum
// of the portions (mass balance through the plant), and no wall is hit.
// With dead reckoning alone the estimate drifts and portions miss; with the
// a body wider than the lane it hits the cage fronts.
TEST(ConfigScenarioCaseTest, MinkFeedingSequence) {
  const LoadedScenario loaded = LoadScenario(ScenarioPath("mink_feeding"));
  const ScenarioResult r = RunScenario(loaded.scenario);
  ASSERT_TRUE(r.run.ok()) << r.run.message;
  ASSERT_TRUE(r.has_feeding);
  EXPECT_EQ(r.feeding.b_tot, 20);
  EXPECT_EQ(r.feeding.b_suc, 20);
  EXPECT_DOUBLE_EQ(r.feeding.cost, -20.0);
  EXPECT_EQ(r.feeding.collisions, 0);
  double portions = 0.0;
  for (const Cage& c : loaded.scenario.world.cages) portions += c.portion_kg;
  EXPECT_NEAR(r.feeding.landed_kg, portions, 1e-9);
  EXPECT_NEAR(r.trace.front().payload_kg - r.trace.back().payload_kg, portions, 1e-6);

  Scenario dr = loaded.scenario;
  dr.mission.localization.use_tags = dr.mission.localization.use_vision = false;
  const ScenarioResult d = RunScenario(dr);
  ASSERT_TRUE(d.has_feeding);
  EXPECT_LT(d.feeding.b_suc, r.feeding.b_suc);

  ASSERT_TRUE(r.has_collision);
  EXPECT_EQ(r.collision.contacts, 0);
  EXPECT_GT(r.collision.min_clearance_m, 0.0);
  Scenario tight = loaded.scenario;
  ASSERT_FALSE(tight.vehicle.body_shapes.empty());
  tight.vehicle.body_shapes[0].size.y() = 1.8;  // 0.9 m either side: past the wall at 0.8 m
  const ScenarioResult t = RunScenario(tight);
  EXPECT_GT(t.feeding.collisions, 0);
  EXPECT_EQ(t.collision.first_contact_link, "base_link");
}

// Dual-tag radius: the odometry radius estimated from the two readers tracks
// the true (loaded) rear rolling radius within 1 mm RMS after three tags, at
// full and at low load, where the Static radius is off by millimetres; the
// feeding success is at least the Static mode's.
TEST(ConfigScenarioCaseTest, DualTagRadiusTracksTheLoadedRadius) {
  const LoadedScenario loaded = LoadScenario(ScenarioPath("mink_feeding"));
  for (double payload : {600.0, 100.0}) {
    Scenario st = loaded.scenario;
    st.vehicle.four_wheel.payload_initial_kg = payload;
    st.mission.localization.initial_payload_kg = payload;
    Scenario dt = st;
    dt.mission.localization.radius_mode = RadiusMode::kDualTag;
    const ScenarioResult rs = RunScenario(st);
    const ScenarioResult rd = RunScenario(dt);
    ASSERT_TRUE(rs.run.ok() && rd.run.ok());
    ASSERT_TRUE(rd.has_wheel_radius);
    EXPECT_LT(rd.wheel_radius.rms_error_after_3_tags_m, 1e-3) << payload;
    EXPECT_GT(std::fabs(rs.wheel_radius.final_used_m - rs.wheel_radius.final_true_m),
              1e-3)
        << payload;
    EXPECT_GE(rd.feeding.b_suc, rs.feeding.b_suc) << payload;
    EXPECT_EQ(rd.wheel_radius.passes, 5);  // window full
  }
}

// The tank drains from 600 kg along the row, so the true rear radius grows
// by millimetres; the dual-tag estimate tracks it within 1 mm RMS after its
// first three tags, and the feeding success is at least the Static mode's.
TEST(ConfigScenarioCaseTest, DualTagTracksTheGrowingRadius) {
  const LoadedScenario loaded = LoadScenario(ScenarioPath("mink_dual_tag"));
  const ScenarioResult d = RunScenario(loaded.scenario);
  ASSERT_TRUE(d.run.ok()) << d.run.message;
  EXPECT_GT(d.wheel_radius.final_true_m - d.wheel_radius.initial_true_m, 0.003);
  EXPECT_LT(d.trace.back().payload_kg, 100.0);
  EXPECT_LT(d.wheel_radius.rms_error_after_3_tags_m, 1e-3);
  Scenario st = loaded.scenario;
  st.mission.localization.radius_mode = RadiusMode::kStatic;
  const ScenarioResult s = RunScenario(st);
  EXPECT_GE(d.feeding.b_suc, s.feeding.b_suc);
  EXPECT_TRUE(d.warnings.empty());
}

// The barn layout (8 kg/s, 80 kg between two tags): the payload-following
// fit's RMS error after three tags and its 2-sigma coverage beat the
// one-parameter window's (0.80 mm and 0.53 against 1.12 mm and 0.016 with
// seed 1; docs/wheel_radius.md "The barn layout"), with every portion
// placed in both.
TEST(ConfigScenarioCaseTest, BarnDualTagFollowsTheLoad) {
  const LoadedScenario loaded = LoadScenario(ScenarioPath("mink_barn_dual_tag"));
  ASSERT_EQ(loaded.scenario.mission.localization.dual_tag.load_model,
            RadiusLoadModel::kLinear);
  const ScenarioResult lin = RunScenario(loaded.scenario);
  Scenario sc = loaded.scenario;
  sc.mission.localization.dual_tag.load_model = RadiusLoadModel::kConstant;
  const ScenarioResult con = RunScenario(sc);
  ASSERT_TRUE(lin.run.ok() && con.run.ok());
  std::printf("RMS after 3 tags: linear %.3f mm (coverage %.3f), constant %.3f mm (%.3f)\n",
              1e3 * lin.wheel_radius.rms_error_after_3_tags_m, lin.wheel_radius.coverage_2sigma,
              1e3 * con.wheel_radius.rms_error_after_3_tags_m, con.wheel_radius.coverage_2sigma);
  EXPECT_LT(lin.wheel_radius.rms_error_after_3_tags_m, 0.9e-3);
  EXPECT_GT(con.wheel_radius.rms_error_after_3_tags_m, 1.0e-3);
  EXPECT_GT(lin.wheel_radius.coverage_2sigma, con.wheel_radius.coverage_2sigma + 0.3);
  EXPECT_GT(lin.wheel_radius.samples_after_3_tags, 100);
  EXPECT_EQ(lin.feeding.b_suc, lin.feeding.b_tot);
  EXPECT_EQ(con.feeding.b_suc, con.feeding.b_tot);
  EXPECT_TRUE(lin.warnings.empty());
}

// The four radius modes of the thesis' study on the full-tank run: each
// odometry radius is off the true one by what the mode states: Static by
// the difference to the mean of empty and full, Pre-calibration by its
// table's +1 mm error, Estimator by its -5 mm bias, DualTag by less than
// 1 mm (after three tags).
TEST(ConfigScenarioCaseTest, RadiusModes) {
  const LoadedScenario loaded = LoadScenario(ScenarioPath("mink_feeding"));
  // The true loaded radius at 0, 300 and 600 kg, from the plant itself, as
  // a calibration table would record it.
  Scenario base = loaded.scenario;
  std::vector<std::pair<double, double>> table;
  for (double kg : {0.0, 300.0, 600.0}) {
    FourWheelParams p = base.vehicle.four_wheel;
    p.payload_initial_kg = kg;
    FourWheelVehicle v(p);
    std::vector<double> x(FourWheelVehicle::kNumStates);
    v.InitialState(x.data());
    PlantOutputs y;
    v.Outputs(0.0, x.data(), &y);
    table.emplace_back(kg, 0.5 * (y.wheel_radius_m[kRearLeft] + y.wheel_radius_m[kRearRight]));
  }
  auto run = [&](RadiusMode mode) {
    Scenario sc = base;
    sc.mission.localization.radius_mode = mode;
    sc.mission.localization.precalibration = table;
    sc.mission.localization.precalibration_error_m = 0.001;
    sc.sensors.has_radius_estimator = true;
    sc.sensors.radius_estimator.bias_m = -0.005;
    const ScenarioResult r = RunScenario(sc);
    EXPECT_TRUE(r.run.ok());
    return r;
  };
  const ScenarioResult st = run(RadiusMode::kStatic);
  const ScenarioResult pc = run(RadiusMode::kPreCalibration);
  const ScenarioResult es = run(RadiusMode::kEstimator);
  const ScenarioResult dt = run(RadiusMode::kDualTag);
  auto err = [](const ScenarioResult& r) {
    return r.wheel_radius.final_used_m - r.wheel_radius.final_true_m;
  };
  EXPECT_NEAR(err(st), 0.1984 - st.wheel_radius.final_true_m, 1e-12);
  EXPECT_NEAR(err(pc), 0.001, 2e-4);
  EXPECT_NEAR(err(es), -0.005, 2e-4);
  EXPECT_LT(dt.wheel_radius.rms_error_after_3_tags_m, 1e-3);
  EXPECT_GE(dt.feeding.b_suc, st.feeding.b_suc);
  std::printf("b_suc: static %d, precalibration %d, estimator %d, dual tag %d\n",
              st.feeding.b_suc, pc.feeding.b_suc, es.feeding.b_suc, dt.feeding.b_suc);
}

// Reader health: no warning in the nominal run; each warning fires in a run
// built to trigger it: a reader that misses most passes, a tag moved away
// from its mapped position, a tag that is missing from the floor.
TEST(ConfigScenarioCaseTest, ReaderHealthWarnings) {
  using Kind = HealthWarning::Kind;
  const LoadedScenario loaded = LoadScenario(ScenarioPath("mink_feeding"));
  auto kinds = [](const ScenarioResult& r, Kind k, int* reader, int* tag) {
    int n = 0;
    for (const HealthWarning& w : r.warnings) {
      if (w.kind != k) continue;
      ++n;
      *reader = w.reader;
      *tag = w.tag_id;
    }
    return n;
  };
  int reader = -2, tag = -2;
  const ScenarioResult nominal = RunScenario(loaded.scenario);
  EXPECT_TRUE(nominal.warnings.empty());

  Scenario failing = loaded.scenario;
  failing.sensors.tag_readers[1].miss_probability = 0.95;
  const ScenarioResult f = RunScenario(failing);
  EXPECT_EQ(kinds(f, Kind::kReaderMissing, &reader, &tag), 1);
  EXPECT_EQ(reader, 1);

  Scenario moved = loaded.scenario;
  moved.world.tags[3].position.x() += 0.5;  // the map keeps the old place
  const ScenarioResult m = RunScenario(moved);
  EXPECT_EQ(kinds(m, Kind::kTagMisplaced, &reader, &tag), 1);
  EXPECT_EQ(tag, loaded.scenario.world.tags[3].id);

  Scenario lost = loaded.scenario;
  const int lost_id = lost.world.tags[5].id;
  lost.world.tags.erase(lost.world.tags.begin() + 5);
  const ScenarioResult l = RunScenario(lost);
  EXPECT_EQ(kinds(l, Kind::kTagUnread, &reader, &tag), 1);
  EXPECT_EQ(tag, lost_id);
}

// The mink feeder steered on its EKF: the localisation error is reported,
// small with the corrections, and larger when the same run relies on dead
// reckoning alone (odometry that reads long); the same seed reproduces the
// run exactly.
TEST(ConfigScenarioCaseTest, MinkFeedingLocalisation) {
  const LoadedScenario loaded = LoadScenario(ScenarioPath("mink_feeding"));
  const ScenarioResult r = RunScenario(loaded.scenario);
  ASSERT_TRUE(r.run.ok()) << r.run.message;
  ASSERT_TRUE(r.has_localization);
  EXPECT_TRUE(r.route_complete);
  EXPECT_GT(r.localization.ekf.tag_updates, 20);
  EXPECT_GT(r.localization.ekf.landmark_updates, 100);
  EXPECT_LT(r.localization.mean_m, 0.05);
  EXPECT_LT(r.localization.max_m, 0.25);
  Scenario dr = loaded.scenario;
  dr.mission.localization.use_tags = dr.mission.localization.use_vision = false;
  const ScenarioResult d = RunScenario(dr);
  ASSERT_TRUE(d.run.ok());
  EXPECT_GT(d.localization.mean_m, 2.0 * r.localization.mean_m);
  const ScenarioResult again = RunScenario(loaded.scenario);
  ASSERT_EQ(again.trace.size(), r.trace.size());
  for (std::size_t i = 0; i < r.trace.size(); ++i) {
    ASSERT_EQ(again.trace[i].x_m, r.trace[i].x_m);
    ASSERT_EQ(again.trace[i].steer_cmd_rad, r.trace[i].steer_cmd_rad);
  }
  EXPECT_EQ(again.localization.mean_m, r.localization.mean_m);
}

}  // namespace
}  // namespace furrow
