// Every shipped scenario with its shipped integrator settings against the
// reference: CVODE BDF stopped at every instant where a task runs, restarted
// with CVODE's own initial step, at the tolerances the scenarios shipped
// with before (rel_tol 1e-6, abs_tol 1e-9, or the file's if tighter). The
// summary metrics agree within stated tolerances: cross-track error max
// within 1 mm, localisation error within 1 mm, feeding b_suc and b_tot
// identical, route completion identical.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "furrow/io/scenario_loader.h"
#include "furrow/sim/scenario_runner.h"

namespace furrow {
namespace {

// Every scenario in config/scenarios, so that a new one is compared too.
std::vector<std::string> Shipped() {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(FURROW_SOURCE_DIR "/config/scenarios")) {
    if (e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

Scenario Reference(Scenario s) {
  IntegratorOptions& o = s.sim.integrator;
  o.method = IntegratorOptions::Method::kBdf;
  o.warm_restart = false;
  o.rel_tol = std::min(o.rel_tol, 1e-6);
  o.abs_tol = std::min(o.abs_tol, 1e-9);
  s.sim.interpolate_samples = false;
  return s;
}

class ShippedScenarioTest : public testing::TestWithParam<std::string> {};

TEST_P(ShippedScenarioTest, DefaultsMatchTheBdfReference) {
  const Scenario shipped =
      LoadScenario(std::string(FURROW_SOURCE_DIR "/config/scenarios/") +
                   GetParam() + ".yaml")
          .scenario;
  const ScenarioResult fast = RunScenario(shipped);
  const ScenarioResult ref = RunScenario(Reference(shipped));
  ASSERT_TRUE(fast.run.ok()) << fast.run.message;
  ASSERT_TRUE(ref.run.ok()) << ref.run.message;
  EXPECT_EQ(fast.run.status, ref.run.status);
  EXPECT_EQ(fast.route_complete, ref.route_complete);
  if (ref.has_route) {
    EXPECT_NEAR(fast.xte.max_abs_m, ref.xte.max_abs_m, 1e-3);
    EXPECT_NEAR(fast.xte.mean_m(), ref.xte.mean_m(), 1e-3);
  }
  // The end of the run (route end) within one control period either way.
  EXPECT_NEAR(ToSeconds(fast.run.end_time_ns), ToSeconds(ref.run.end_time_ns),
              0.0501);
  EXPECT_NEAR(fast.distance_m, ref.distance_m, 1e-3);
  ASSERT_EQ(fast.has_localization, ref.has_localization);
  if (ref.has_localization) {
    EXPECT_NEAR(fast.localization.max_m, ref.localization.max_m, 1e-3);
    EXPECT_NEAR(fast.localization.mean_m, ref.localization.mean_m, 1e-3);
  }
  ASSERT_EQ(fast.has_feeding, ref.has_feeding);
  if (ref.has_feeding) {
    EXPECT_EQ(fast.feeding.b_tot, ref.feeding.b_tot);
    EXPECT_EQ(fast.feeding.b_suc, ref.feeding.b_suc);
    EXPECT_EQ(fast.feeding.collisions, ref.feeding.collisions);
    EXPECT_NEAR(fast.feeding.max_placement_error_m,
                ref.feeding.max_placement_error_m, 1e-3);
  }
  ASSERT_EQ(fast.has_coverage, ref.has_coverage);
  if (ref.has_coverage) {
    EXPECT_NEAR(fast.coverage.worked_area_m2, ref.coverage.worked_area_m2,
                1e-3 * std::max(1.0, ref.coverage.worked_area_m2));
  }
  // The point of the defaults: far fewer stops and steps.
  EXPECT_LE(fast.run.integrator.stops, ref.run.integrator.stops);
  EXPECT_LT(fast.run.integrator.steps, ref.run.integrator.steps);
  RecordProperty("steps_default", static_cast<int>(fast.run.integrator.steps));
  RecordProperty("steps_reference", static_cast<int>(ref.run.integrator.steps));
}

INSTANTIATE_TEST_SUITE_P(
    Shipped, ShippedScenarioTest, testing::ValuesIn(Shipped()),
    [](const testing::TestParamInfo<std::string>& i) { return i.param; });

}  // namespace
}  // namespace furrow
