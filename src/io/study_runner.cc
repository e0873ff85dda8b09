// The study runner: a RunRequest run on the study's scenario, and the
// metrics of the run.

#include "furrow/io/study_runner.h"

#include "furrow/io/outputs.h"

#include <exception>
#include <limits>

namespace furrow {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

const std::vector<std::string>& StudyMetricNames() {
  static const std::vector<std::string> kNames = {
      "route_complete", "end_time_s", "distance_m", "route_length_m",
      "xte_mean_m", "xte_rms_m", "xte_max_m",
      "loc_error_mean_m", "loc_error_rms_m", "loc_error_max_m",
      "b_tot", "b_suc", "success_rate", "feeding_cost", "landed_kg", "max_placement_error_m",
      "collisions", "tag_spacing_m", "row_length_m",
      "radius_rms_error_m", "radius_final_error_m",
      "radius_rms_error_after_3_tags_m", "radius_coverage_2sigma",
      "coverage_worked_m2", "coverage_missed_m2", "coverage_overlapped_m2",
      "warnings", "final_payload_kg", "integrator_steps",
      "contacts", "first_contact_t_s", "max_penetration_m", "min_clearance_m",
      "min_arm_clearance_m", "feeding_time_s", "feeding_time_per_cage_s"};
  return kNames;
}

MetricMap ScenarioMetrics(const LoadedScenario& ls, const ScenarioResult& r) {
  MetricMap m;
  for (const auto& n : StudyMetricNames()) m[n] = kNaN;
  m["end_time_s"] = ToSeconds(r.run.end_time_ns);
  m["distance_m"] = r.distance_m;
  m["integrator_steps"] = static_cast<double>(r.run.integrator.steps);
  m["warnings"] = static_cast<double>(r.warnings.size());
  if (!r.trace.empty()) m["final_payload_kg"] = r.trace.back().payload_kg;
  if (r.has_route) {
    m["route_complete"] = r.route_complete ? 1.0 : 0.0;
    m["route_length_m"] = r.route_length_m;
    if (r.xte.samples > 0) {
      m["xte_mean_m"] = r.xte.mean_m();
      m["xte_rms_m"] = r.xte.rms_m();
      m["xte_max_m"] = r.xte.max_abs_m;
    }
  }
  if (r.has_localization) {
    m["loc_error_mean_m"] = r.localization.mean_m;
    m["loc_error_rms_m"] = r.localization.rms_m;
    m["loc_error_max_m"] = r.localization.max_m;
  }
  if (r.has_feeding) {
    const auto& f = r.feeding;
    m["b_tot"] = f.b_tot;
    m["b_suc"] = f.b_suc;
    if (f.b_tot > 0) m["success_rate"] = static_cast<double>(f.b_suc) / f.b_tot;
    m["feeding_cost"] = f.cost;
    m["landed_kg"] = f.landed_kg;
    m["max_placement_error_m"] = f.max_placement_error_m;
    m["collisions"] = f.collisions;
    m["feeding_time_s"] = f.feeding_time_s;
    m["feeding_time_per_cage_s"] = f.feeding_time_per_cage_s;
  }
  if (r.has_collision) {
    const CollisionMetrics& c = r.collision;
    m["contacts"] = c.contacts;
    m["first_contact_t_s"] = c.first_contact_t_s;
    m["max_penetration_m"] = c.max_penetration_m;
    m["min_clearance_m"] = c.min_clearance_m;
    m["min_arm_clearance_m"] = c.min_arm_clearance_m;
  }
  const World& w = ls.scenario.world;
  if (!w.cages.empty()) {
    m["row_length_m"] = w.cages.back().end_m - w.cages.front().start_m;
    if (w.tag_spacing_m > 0.0) m["tag_spacing_m"] = w.tag_spacing_m;
  }
  if (r.has_wheel_radius) {
    m["radius_rms_error_m"] = r.wheel_radius.rms_error_m;
    m["radius_final_error_m"] = r.wheel_radius.final_used_m - r.wheel_radius.final_true_m;
    m["radius_rms_error_after_3_tags_m"] = r.wheel_radius.rms_error_after_3_tags_m;
    m["radius_coverage_2sigma"] = r.wheel_radius.coverage_2sigma;
  }
  if (r.has_coverage) {
    m["coverage_worked_m2"] = r.coverage.worked_area_m2;
    m["coverage_missed_m2"] = r.coverage.missed_area_m2;
    m["coverage_overlapped_m2"] = r.coverage.overlapped_area_m2;
  }
  return m;
}

RunOutcome RunStudyScenario(const LoadedStudy& study, const RunRequest& req) {
  RunOutcome out;
  std::vector<ScenarioOverride> ov;
  ov.reserve(req.settings.size());
  for (const auto& s : req.settings) ov.push_back({s.path, s.yaml, s.origin});
  LoadedScenario ls;
  try {
    ls = LoadScenario(study.study.scenario_path, ov);  // makes every CheckScenario check
  } catch (const std::exception& e) {
    out.status = "load_error";
    out.message = e.what();
    return out;
  }
  ScenarioResult r;
  try {
    r = RunScenario(ls.scenario);
  } catch (const std::exception& e) {
    out.status = "load_error";
    out.message = e.what();
    return out;
  }
  out.status = r.run.ok() ? "ok" : "failed";
  out.message = r.run.message;
  out.metrics = ScenarioMetrics(ls, r);
  if (req.instance == 0 && req.evaluation == 0) out.scene = SceneJson(r);
  if (study.path_spacing_m > 0.0 && !r.trace.empty()) {
    const double d2 = study.path_spacing_m * study.path_spacing_m;
    double lx = r.trace.front().x_m, ly = r.trace.front().y_m;
    out.path.emplace_back(lx, ly);
    for (std::size_t i = 1; i < r.trace.size(); ++i) {
      const auto& t = r.trace[i];
      const bool last = i + 1 == r.trace.size();
      if (last || (t.x_m - lx) * (t.x_m - lx) + (t.y_m - ly) * (t.y_m - ly) >= d2) {
        out.path.emplace_back(t.x_m, t.y_m);
        lx = t.x_m;
        ly = t.y_m;
      }
    }
  }
  return out;
}

}  // namespace furrow
