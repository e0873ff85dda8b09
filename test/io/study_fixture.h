#pragma once
// A small study over the ASuBot route (CG shift x speed, two frictions) and
// a run function that stands in for the simulation, for the tests of the
// study journal and outputs.

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "furrow/dse/study.h"
#include "furrow/io/study_loader.h"

namespace furrow_test {

/// Writes the study file into `dir` and returns its path. The constraint
/// is xte_max_m <= 0.2 in every test condition; the cost is xte_max_m.
inline std::filesystem::path WriteSmallStudy(const std::filesystem::path& dir) {
  const std::filesystem::path p = dir / "small.yaml";
  std::ofstream(p)
      << "name: small\n"
      << "scenario: " << FURROW_SOURCE_DIR << "/config/scenarios/asubot_route.yaml\n"
      << "seed: 3\n"
      << "design:\n"
      << "  - name: cg_shift_back_m\n    path: cg_shift_back_m\n"
      << "    range: {min: 0.0, max: 0.1, step: 0.1}\n"
      << "  - name: speed_mps\n    path: controller.cruise_speed_mps\n"
      << "    values: [1.0, 2.0]\n"
      << "test_set:\n  product:\n"
      << "    - {name: friction, path: terrain.default_friction, values: [0.55, 0.7]}\n"
      << "criterion:\n  constraints:\n    - {metric: xte_max_m, le: 0.2}\n"
      << "  cost: {metric: xte_max_m}\n  over_test_set: max\n"
      << "tables:\n  - {x: cg_shift_back_m, y: speed_mps, file: speed_schedule.yaml}\n";
  return p;
}

/// Stands in for RunStudyScenario: xte_max_m = 0.05 * speed * (1 + 10 cg)
/// * (1 + (0.7 - friction)), so that only 2 m/s with the CG shifted back
/// breaks the constraint; a path of two points; every other metric NaN.
inline furrow::RunOutcome FakeRun(const furrow::RunRequest& r) {
  const double cg = r.design.at(0).number, speed = r.design.at(1).number;
  const double friction = r.instance == 0 ? 0.55 : 0.7;
  furrow::RunOutcome o;
  for (const auto& n : {"xte_max_m", "end_time_s"}) o.metrics[n] = NAN;
  o.metrics["xte_max_m"] = 0.05 * speed * (1.0 + 10.0 * cg) * (1.0 + (0.7 - friction));
  o.metrics["end_time_s"] = 10.0 + static_cast<double>(r.run_id);
  o.wall_time_s = 0.001;
  o.path = {{0.0, 0.0}, {speed, cg}};
  return o;
}

}  // namespace furrow_test
