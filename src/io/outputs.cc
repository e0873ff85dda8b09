#include "furrow/io/outputs.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "furrow/core/angles.h"
#include "json_text.h"

namespace furrow {
namespace {

std::string Num(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

std::string Quote(const std::string& s) { return io::JsonQuote(s); }

void WriteFile(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) throw std::runtime_error("cannot open '" + path + "' for writing");
  f << text;
  f.close();
  if (!f) throw std::runtime_error("failed writing '" + path + "'");
}

}  // namespace

void WriteTraceCsv(const std::string& path, const ScenarioResult& r) {
  std::string out = kTraceHeader;
  out += '\n';
  out.reserve(r.trace.size() * 200 + 100);
  auto num = [&out](double v) {
    char b[32];
    if (std::isfinite(v)) {
      std::snprintf(b, sizeof(b), "%.17g,", v);
    } else {
      std::snprintf(b, sizeof(b), "nan,");
    }
    out += b;
  };
  for (const TraceRow& row : r.trace) {
    num(row.t_s);
    num(row.x_m);
    num(row.y_m);
    num(row.yaw_rad);
    num(row.speed_mps);
    num(row.steer_rad);
    num(row.xte_m);
    num(row.speed_cmd_mps);
    num(row.steer_cmd_rad);
    num(row.distance_m);
    out += std::to_string(row.segment) + ",";
    num(row.lateral_speed_mps);
    num(row.yaw_rate_radps);
    num(row.roll_rad);
    num(row.mass_kg);
    num(row.payload_kg);
    num(row.rear_left_wheel_rad);
    num(row.rear_right_wheel_rad);
    num(row.rear_left_radius_m);
    num(row.rear_right_radius_m);
    out.back() = '\n';
  }
  WriteFile(path, out);
}

void WriteSummaryJson(const std::string& path, const LoadedScenario& loaded,
                      const ScenarioResult& r, const PathComparison* val) {
  const RunSummary& s = r.run;
  std::ostringstream j;
  j << "{\n";
  j << "  \"status\": " << Quote(s.ok() ? "ok" : "failed") << ",\n";
  j << "  \"end_reason\": " << Quote(RunStatusName(s.status)) << ",\n";
  j << "  \"message\": " << Quote(s.message) << ",\n";
  j << "  \"scenario\": " << Quote(loaded.scenario.name) << ",\n";
  j << "  \"scenario_file\": " << Quote(loaded.scenario_path) << ",\n";
  j << "  \"seed\": " << loaded.scenario.seed << ",\n";
  j << "  \"vehicle\": " << Quote(loaded.scenario.vehicle.name) << ",\n";
  j << "  \"model\": "
    << Quote(VehicleModelName(loaded.scenario.vehicle.model)) << ",\n";
  j << "  \"reference_point\": "
    << Quote(loaded.scenario.vehicle.reference_point()) << ",\n";
  j << "  \"controller\": "
    << Quote(loaded.scenario.mission.kind == ControllerKind::kHeadingError
                 ? "heading_error"
                 : loaded.scenario.mission.kind == ControllerKind::kPlayback
                       ? "playback"
                       : loaded.scenario.mission.kind == ControllerKind::kPathTracker
                             ? "path_tracker"
                             : "ekf_heading_error")
    << ",\n";
  j << "  \"sim_time_s\": " << Num(ToSeconds(s.end_time_ns)) << ",\n";
  j << "  \"wall_time_s\": " << Num(s.wall_time_s) << ",\n";
  j << "  \"realtime_factor\": " << Num(s.realtime_factor()) << ",\n";
  j << "  \"distance_m\": " << Num(r.distance_m) << ",\n";
  j << "  \"route_length_m\": " << Num(r.route_length_m) << ",\n";
  j << "  \"route_complete\": " << (r.route_complete ? "true" : "false")
    << ",\n";
  j << "  \"has_route\": " << (r.has_route ? "true" : "false") << ",\n";
  j << "  \"xte_samples\": " << r.xte.samples << ",\n";
  const double nan = std::numeric_limits<double>::quiet_NaN();
  j << "  \"xte_mean_m\": " << Num(r.has_route ? r.xte.mean_m() : nan) << ",\n";
  j << "  \"xte_rms_m\": " << Num(r.has_route ? r.xte.rms_m() : nan) << ",\n";
  j << "  \"xte_max_m\": " << Num(r.has_route ? r.xte.max_abs_m : nan) << ",\n";
  if (r.has_route) {
    j << "  \"xte_per_segment\": [";
    for (std::size_t i = 0; i < r.xte_per_element.size(); ++i) {
      const XteStats& x = r.xte_per_element[i];
      j << (i == 0 ? "\n" : ",\n") << "    {\"segment\": " << i
        << ", \"samples\": " << x.samples << ", \"xte_mean_m\": "
        << Num(x.samples > 0 ? x.mean_m() : nan) << ", \"xte_max_m\": "
        << Num(x.samples > 0 ? x.max_abs_m : nan) << "}";
    }
    j << "\n  ],\n";
  }
  if (!r.trace.empty()) {
    const TraceRow& last = r.trace.back();
    j << "  \"final_pose\": {\"x_m\": " << Num(last.x_m) << ", \"y_m\": "
      << Num(last.y_m) << ", \"yaw_rad\": " << Num(last.yaw_rad) << "},\n";
    j << "  \"final_payload_kg\": " << Num(last.payload_kg) << ",\n";
  }
  j << "  \"warnings\": [";
  for (std::size_t i = 0; i < r.warnings.size(); ++i) {
    const HealthWarning& w = r.warnings[i];
    const char* kind = w.kind == HealthWarning::Kind::kReaderMissing ? "reader_missing"
                       : w.kind == HealthWarning::Kind::kTagMisplaced ? "tag_misplaced"
                                                                       : "tag_unread";
    j << (i == 0 ? "\n" : ",\n") << "    {\"t_s\": " << Num(ToSeconds(w.t_ns))
      << ", \"kind\": " << Quote(kind) << ", \"reader\": " << w.reader
      << ", \"tag\": " << w.tag_id << ", \"value\": " << Num(w.value)
      << ", \"message\": " << Quote(w.message) << "}";
  }
  j << (r.warnings.empty() ? "],\n" : "\n  ],\n");
  if (r.has_wheel_radius) {
    const WheelRadiusStats& w = r.wheel_radius;
    const RadiusMode mode = loaded.scenario.mission.localization.radius_mode;
    j << "  \"wheel_radius\": {\n";
    j << "    \"mode\": "
      << Quote(mode == RadiusMode::kStatic ? "static"
               : mode == RadiusMode::kPreCalibration ? "precalibration"
               : mode == RadiusMode::kEstimator ? "estimator"
                                                : "dual_tag")
      << ",\n";
    j << "    \"rms_error_m\": " << Num(w.rms_error_m) << ",\n";
    j << "    \"rms_error_after_3_tags_m\": " << Num(w.rms_error_after_3_tags_m) << ",\n";
    j << "    \"initial_true_m\": " << Num(w.initial_true_m) << ",\n";
    j << "    \"final_true_m\": " << Num(w.final_true_m) << ",\n";
    j << "    \"final_used_m\": " << Num(w.final_used_m) << ",\n";
    j << "    \"final_sigma_m\": " << Num(w.final_sigma_m) << ",\n";
    j << "    \"passes_in_window\": " << w.passes << "\n";
    j << "  },\n";
  }
  if (r.has_feeding) {
    const FeedingMetrics& f = r.feeding;
    j << "  \"feeding\": {\n";
    j << "    \"b_tot\": " << f.b_tot << ",\n";
    j << "    \"b_suc\": " << f.b_suc << ",\n";
    j << "    \"cost\": " << Num(f.cost) << ",\n";
    j << "    \"landed_kg\": " << Num(f.landed_kg) << ",\n";
    j << "    \"max_placement_error_m\": " << Num(f.max_placement_error_m) << ",\n";
    j << "    \"collisions\": " << f.collisions << ",\n";
    j << "    \"placement_error_m\": [";
    for (std::size_t i = 0; i < f.landing_error_m.size(); ++i) {
      j << (i == 0 ? "" : ", ") << Num(f.landing_error_m[i]);
    }
    j << "]\n  },\n";
  }
  if (r.has_coverage) {
    const CoverageMetrics& c = r.coverage;
    j << "  \"coverage\": {\n";
    j << "    \"field_area_m2\": " << Num(c.field_area_m2) << ",\n";
    j << "    \"worked_area_m2\": " << Num(c.worked_area_m2) << ",\n";
    j << "    \"overlapped_area_m2\": " << Num(c.overlapped_area_m2) << ",\n";
    j << "    \"missed_area_m2\": " << Num(c.missed_area_m2) << ",\n";
    j << "    \"working_distance_m\": " << Num(c.working_distance_m) << ",\n";
    j << "    \"non_working_distance_m\": " << Num(c.non_working_distance_m) << ",\n";
    j << "    \"operational_time_s\": " << Num(c.operational_time_s) << "\n";
    j << "  },\n";
  }
  if (r.has_localization) {
    const LocalizationStats& l = r.localization;
    j << "  \"localization\": {\n";
    j << "    \"samples\": " << l.samples << ",\n";
    j << "    \"error_mean_m\": " << Num(l.mean_m) << ",\n";
    j << "    \"error_rms_m\": " << Num(l.rms_m) << ",\n";
    j << "    \"error_max_m\": " << Num(l.max_m) << ",\n";
    j << "    \"yaw_error_max_rad\": " << Num(l.yaw_max_rad) << ",\n";
    j << "    \"predictions\": " << l.ekf.predictions << ",\n";
    j << "    \"landmark_updates\": " << l.ekf.landmark_updates << ",\n";
    j << "    \"wall_updates\": " << l.ekf.wall_updates << ",\n";
    j << "    \"tag_updates\": " << l.ekf.tag_updates << ",\n";
    j << "    \"gnss_updates\": " << l.ekf.gnss_updates << ",\n";
    j << "    \"rejected\": " << l.ekf.rejected << "\n";
    j << "  },\n";
  }
  if (val != nullptr) {
    j << "  \"validation\": {\n";
    j << "    \"recorded_path\": " << Quote(loaded.recorded_path_file) << ",\n";
    j << "    \"samples\": " << val->samples << ",\n";
    j << "    \"skipped\": " << val->skipped << ",\n";
    j << "    \"position_error_mean_m\": " << Num(val->mean_position_error_m) << ",\n";
    j << "    \"position_error_rms_m\": " << Num(val->rms_position_error_m) << ",\n";
    j << "    \"position_error_max_m\": " << Num(val->max_position_error_m) << ",\n";
    j << "    \"max_error_time_s\": " << Num(val->max_error_time_s) << ",\n";
    j << "    \"final_heading_error_rad\": "
      << Num(val->has_heading ? val->final_heading_error_rad : nan) << "\n";
    j << "  },\n";
  }
  if (s.pacing) {
    const PacingStats& p = *s.pacing;
    j << "  \"pacing\": {\n";
    j << "    \"target_factor\": " << Num(p.target_factor) << ",\n";
    j << "    \"deadline_tolerance_s\": " << Num(p.deadline_tolerance_s) << ",\n";
    j << "    \"instants\": " << p.instants << ",\n";
    j << "    \"missed_deadlines\": " << p.missed_deadlines << ",\n";
    j << "    \"lateness_mean_s\": " << Num(p.lateness_mean_s) << ",\n";
    j << "    \"lateness_p50_s\": " << Num(p.lateness_p50_s) << ",\n";
    j << "    \"lateness_p99_s\": " << Num(p.lateness_p99_s) << ",\n";
    j << "    \"lateness_max_s\": " << Num(p.lateness_max_s) << ",\n";
    j << "    \"achieved_factor\": " << Num(p.achieved_factor) << ",\n";
    j << "    \"window_s\": " << Num(p.window_s) << ",\n";
    j << "    \"window_factor\": " << Num(p.window_factor) << ",\n";
    j << "    \"window_factor_min\": " << Num(p.window_factor_min) << ",\n";
    j << "    \"paced_wall_s\": " << Num(p.paced_wall_s) << "\n";
    j << "  },\n";
  }
  j << "  \"instants\": " << s.instants << ",\n";
  j << "  \"task_firings\": " << s.firings << ",\n";
  j << "  \"control_firings\": " << s.control_firings << ",\n";
  j << "  \"input_changes\": " << s.input_changes << ",\n";
  j << "  \"state_events\": " << s.state_events << ",\n";
  const IntegratorStats& st = s.integrator;
  j << "  \"integrator\": {\n";
  j << "    \"method\": "
    << Quote(IntegratorMethodName(loaded.scenario.sim.integrator.method))
    << ",\n";
  j << "    \"steps\": " << st.steps << ",\n";
  j << "    \"rhs_evals\": " << st.rhs_evals << ",\n";
  j << "    \"jac_evals\": " << st.jac_evals << ",\n";
  j << "    \"error_test_failures\": " << st.error_test_failures << ",\n";
  j << "    \"nonlinear_conv_failures\": " << st.nonlinear_conv_failures
    << ",\n";
  j << "    \"root_evals\": " << st.root_evals << ",\n";
  j << "    \"roots_found\": " << st.roots_found << ",\n";
  j << "    \"reinits\": " << st.reinits << ",\n";
  j << "    \"stops\": " << st.stops << ",\n";
  j << "    \"interpolations\": " << st.interpolations << "\n";
  j << "  },\n";
  j << "  \"design_parameters\": {";
  bool first = true;
  const DesignParameters params = loaded.scenario.design_parameters();
  for (const auto& [k, v] : params.values()) {
    j << (first ? "\n" : ",\n") << "    " << Quote(k) << ": " << Num(v);
    first = false;
  }
  j << "\n  }\n";
  j << "}\n";
  WriteFile(path, j.str());
}

std::string HumanSummary(const LoadedScenario& loaded,
                         const ScenarioResult& r, const PathComparison* val) {
  const RunSummary& s = r.run;
  char buf[1024];
  std::string xte = "none (no route)";
  if (r.has_route) {
    std::snprintf(buf, sizeof(buf),
                  "mean %.4f m, rms %.4f m, max %.4f m over %ld samples",
                  r.xte.mean_m(), r.xte.rms_m(), r.xte.max_abs_m,
                  r.xte.samples);
    xte = buf;
  }
  std::snprintf(
      buf, sizeof(buf),
      "scenario      %s (seed %llu)\n"
      "status        %s (%s)%s%s\n"
      "simulated     %.3f s in %.3f s wall (real-time factor %.1f)\n"
      "vehicle       %s (%s, x/y at the %s)\n"
      "route         %s, %.3f m driven of %.3f m planned\n"
      "cross-track   %s\n"
      "integrator    %s: %ld steps, %ld rhs evals, %ld re-inits, %ld stops, "
      "%ld error-test fails\n",
      loaded.scenario.name.c_str(),
      static_cast<unsigned long long>(loaded.scenario.seed),
      s.ok() ? "ok" : "FAILED", RunStatusName(s.status),
      s.message.empty() ? "" : ": ", s.message.c_str(),
      ToSeconds(s.end_time_ns), s.wall_time_s, s.realtime_factor(),
      loaded.scenario.vehicle.name.c_str(),
      VehicleModelName(loaded.scenario.vehicle.model),
      loaded.scenario.vehicle.reference_point(),
      !r.has_route ? "none (open loop)" : r.route_complete ? "complete" : "not complete", r.distance_m,
      r.route_length_m, xte.c_str(),
      IntegratorMethodName(loaded.scenario.sim.integrator.method),
      s.integrator.steps, s.integrator.rhs_evals, s.integrator.reinits,
      s.integrator.stops, s.integrator.error_test_failures);
  std::string out = buf;
  if (s.pacing) {
    const PacingStats& p = *s.pacing;
    std::snprintf(buf, sizeof(buf),
                  "pacing        x%g target: lateness p50 %.3f ms, p99 %.3f ms, "
                  "max %.3f ms; %ld of %ld instants late by more than %g ms; "
                  "achieved x%.3f overall, x%.3f over the last %g s "
                  "(min x%.3f)\n",
                  p.target_factor, p.lateness_p50_s * 1e3,
                  p.lateness_p99_s * 1e3, p.lateness_max_s * 1e3,
                  p.missed_deadlines, p.instants, p.deadline_tolerance_s * 1e3,
                  p.achieved_factor, p.window_factor, p.window_s,
                  p.window_factor_min);
    out += buf;
  }
  for (const HealthWarning& w : r.warnings) {
    std::snprintf(buf, sizeof(buf), "warning       t = %.2f s: %s\n",
                  ToSeconds(w.t_ns), w.message.c_str());
    out += buf;
  }
  if (r.has_feeding) {
    const FeedingMetrics& f = r.feeding;
    std::snprintf(buf, sizeof(buf),
                  "feeding       %d of %d portions placed (b_suc of b_tot), "
                  "cost %.3f, %.3f kg landed, max placement error %.3f m, "
                  "%d wall collisions\n",
                  f.b_suc, f.b_tot, f.cost, f.landed_kg, f.max_placement_error_m,
                  f.collisions);
    out += buf;
  }
  if (r.has_coverage) {
    const CoverageMetrics& c = r.coverage;
    std::snprintf(buf, sizeof(buf),
                  "coverage      worked %.2f of %.2f m2, overlapped %.2f m2, "
                  "missed %.2f m2; non-working distance %.2f m in %.1f s\n",
                  c.worked_area_m2, c.field_area_m2, c.overlapped_area_m2,
                  c.missed_area_m2, c.non_working_distance_m,
                  c.operational_time_s);
    out += buf;
  }
  if (r.has_localization) {
    const LocalizationStats& l = r.localization;
    std::snprintf(buf, sizeof(buf),
                  "localisation  EKF error mean %.4f m, max %.4f m, yaw max "
                  "%.4f rad; %ld landmark, %ld wall, %ld tag, %ld GNSS "
                  "updates, %ld gated out\n",
                  l.mean_m, l.max_m, l.yaw_max_rad, l.ekf.landmark_updates,
                  l.ekf.wall_updates, l.ekf.tag_updates, l.ekf.gnss_updates,
                  l.ekf.rejected);
    out += buf;
  }
  if (val != nullptr) {
    std::snprintf(buf, sizeof(buf),
                  "validation    position error vs recording: mean %.3g m, "
                  "rms %.3g m, max %.3g m (t = %.2f s) over %ld points; "
                  "final heading error %.3g rad\n",
                  val->mean_position_error_m, val->rms_position_error_m,
                  val->max_position_error_m, val->max_error_time_s,
                  val->samples,
                  val->has_heading ? val->final_heading_error_rad
                                   : std::numeric_limits<double>::quiet_NaN());
    out += buf;
  }
  return out;
}

}  // namespace furrow
