#include "furrow/io/outputs.h"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <iterator>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "furrow/core/angles.h"
#include "json_text.h"
#include "study_files.h"

namespace furrow {
namespace {

using io::Json;

// A number, or null for NaN and infinities (which JSON cannot hold).
Json Num(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

// Whole or not at all (a full disk leaves the earlier file, not a torn
// one); throws std::runtime_error naming the file and the reason. Not
// fsync'd: a run is made again in milliseconds (io::Durability).
void WriteFile(const std::string& path, const std::string& text) {
  io::WriteFileText(path, text, io::Durability::kAtomic);
}

}  // namespace

std::string SceneJson(const ScenarioResult& r) {
  if (!r.has_collision || r.feeding_pose_shapes.empty()) return "";
  auto shapes = [](const std::vector<CollisionShape>& v) {
    Json a = Json::array();
    for (const CollisionShape& c : v) {
      Json e = Json::object();
      e["name"] = c.name;
      e["kind"] = c.kind == CollisionShape::Kind::kBox ? "box" : "cylinder";
      e["size"] = {c.size.x(), c.size.y(), c.size.z()};
      const Eigen::Vector3d t = c.pose.translation();
      e["position"] = {t.x(), t.y(), t.z()};
      Json rot = Json::array();
      for (int i = 0; i < 3; ++i) {
        rot.push_back({c.pose.linear()(i, 0), c.pose.linear()(i, 1), c.pose.linear()(i, 2)});
      }
      e["rotation"] = std::move(rot);
      a.push_back(std::move(e));
    }
    return a;
  };
  Json j = Json::object();
  j["t_s"] = Num(r.feeding_pose_t_s);
  double clearance = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t k = 0; k < r.trace.size() && k < r.collision_trace.size(); ++k) {
    if (std::fabs(r.trace[k].t_s - r.feeding_pose_t_s) < 1e-9) clearance = r.collision_trace[k].clearance_m;
  }
  j["clearance_m"] = Num(clearance);
  j["robot"] = shapes(r.feeding_pose_shapes);
  j["objects"] = shapes(r.world_objects);
  return io::DumpJson(j);
}

void WriteSceneJson(const std::string& path, const ScenarioResult& r) {
  const std::string text = SceneJson(r);
  if (!text.empty()) WriteFile(path, text);
}

namespace {

// The columns of trace.csv, group by group, each with its unit and meaning;
// TraceColumns and WriteTraceCsv walk the same groups in the same order.
constexpr TraceColumn kBaseColumns[] = {
    {"t", "s", "time"},
    {"x", "m", "reference point x (world frame)"},
    {"y", "m", "reference point y (world frame)"},
    {"yaw", "rad", "heading, (-pi, pi]"},
    {"speed", "m/s", "longitudinal speed"},
    {"steer", "rad", "road-wheel steer angle, + left"},
    {"xte", "m", "cross-track error against the route, + left; nan without a route"},
    {"speed_cmd", "m/s", "speed demand"},
    {"steer_cmd", "rad", "steer demand"},
    {"distance", "m", "distance travelled"},
    {"segment", "1", "route element the xte is measured against (-1 without a route)"},
    {"lateral_speed", "m/s", "lateral speed v (0 for kinematic models)"},
    {"yaw_rate", "rad/s", "yaw rate"},
    {"roll", "rad", "body roll"},
    {"mass", "kg", "vehicle mass with payload"},
    {"payload", "kg", "payload carried"},
    {"rear_left_wheel_angle", "rad", "rear left wheel rotation angle"},
    {"rear_right_wheel_angle", "rad", "rear right wheel rotation angle"},
    {"rear_left_radius", "m", "rear left effective rolling radius (true)"},
    {"rear_right_radius", "m", "rear right effective rolling radius (true)"},
};
constexpr TraceColumn kCollisionColumns[] = {
    {"contacts", "1", "collision contacts begun so far"},
    {"clearance", "m", "least clearance of the body and arm links to the world's objects"},
    {"penetration", "m",
     "deepest penetration of the body or an arm link into an object at this instant (0: none)"},
};
constexpr TraceColumn kArmColumns[] = {
    {"arm_a_q1", "m or rad", "arm A inner joint, true position (m prismatic, rad revolute)"},
    {"arm_a_q2", "m or rad", "arm A outer joint, true position"},
    {"arm_b_q1", "m or rad", "arm B inner joint, true position"},
    {"arm_b_q2", "m or rad", "arm B outer joint, true position"},
};
constexpr TraceColumn kEstimateColumns[] = {
    {"est_x", "m", "EKF estimate of x"},
    {"est_y", "m", "EKF estimate of y"},
    {"est_yaw", "rad", "EKF estimate of yaw"},
    {"est_var_x", "m^2", "EKF covariance, x variance"},
    {"est_var_y", "m^2", "EKF covariance, y variance"},
    {"est_var_yaw", "rad^2", "EKF covariance, yaw variance"},
    {"est_cov_xy", "m^2", "EKF covariance, x-y term"},
    {"radius_used", "m", "wheel radius the odometry uses"},
    {"radius_sigma", "m", "dual-tag radius estimate's standard deviation (0 before one)"},
    {"radius_passes", "1", "dual-tag passes used by the radius estimate so far"},
    {"landmark_updates", "1", "vision landmark corrections so far"},
    {"wall_updates", "1", "side wall corrections so far"},
    {"tag_updates", "1", "tag edge corrections so far"},
    {"gnss_updates", "1", "GNSS fix corrections so far"},
    {"rejected", "1", "measurements rejected by the gate so far"},
};
constexpr TraceColumn kFeedingColumns[] = {
    {"feeding_phase", "", "feeding sequence phase: approach, deploying, feeding, retracting or done"},
    {"feeding_target", "1", "index of the next cage to feed (= number of cages when all are fed)"},
};

const char* PhaseName(FeedingPhase p) {
  switch (p) {
    case FeedingPhase::kApproach: return "approach";
    case FeedingPhase::kDeploying: return "deploying";
    case FeedingPhase::kFeeding: return "feeding";
    case FeedingPhase::kRetracting: return "retracting";
    case FeedingPhase::kDone: return "done";
  }
  return "unknown";
}

// Which column groups a run's trace has.
struct TraceGroups {
  bool collision = false, arms = false, estimate = false, feeding = false;
};

TraceGroups GroupsOf(const ScenarioResult& r) {
  TraceGroups g;
  g.collision = r.has_collision && r.collision_trace.size() == r.trace.size();
  if (g.collision) {
    for (const CollisionTraceRow& c : r.collision_trace) {
      for (double q : c.arm_q) g.arms = g.arms || q != 0.0;
    }
  }
  if (r.mission_trace.size() == r.trace.size()) {
    for (const MissionReport& m : r.mission_trace) {
      g.estimate = g.estimate || m.has_estimate;
      g.feeding = g.feeding || m.has_feeding;
    }
  }
  return g;
}

template <std::size_t N>
void Append(std::vector<TraceColumn>* out, const TraceColumn (&cols)[N]) {
  out->insert(out->end(), cols, cols + N);
}

// The shortest text that reads back to exactly v (std::to_chars): "0.2",
// not "0.20000000000000001"; "nan" for a non-finite value. Then a comma.
void AppendNumber(std::string* out, double v) {
  char b[32];
  if (std::isfinite(v)) {
    const auto res = std::to_chars(b, b + sizeof(b) - 1, v);
    *res.ptr = ',';
    out->append(b, static_cast<std::size_t>(res.ptr + 1 - b));
  } else {
    *out += "nan,";
  }
}

void AppendInteger(std::string* out, long v) {
  *out += std::to_string(v);
  *out += ',';
}

// Hands the cells of trace row k to `v` (Number, Integer, Text), column by
// column in TraceColumns order: the one place that knows which value each
// column holds.
template <class Visitor>
void VisitTraceRow(const ScenarioResult& r, const TraceGroups& g, std::size_t k, Visitor& v) {
  const TraceRow& row = r.trace[k];
  v.Number(row.t_s);
  v.Number(row.x_m);
  v.Number(row.y_m);
  v.Number(row.yaw_rad);
  v.Number(row.speed_mps);
  v.Number(row.steer_rad);
  v.Number(row.xte_m);
  v.Number(row.speed_cmd_mps);
  v.Number(row.steer_cmd_rad);
  v.Number(row.distance_m);
  v.Integer(row.segment);
  v.Number(row.lateral_speed_mps);
  v.Number(row.yaw_rate_radps);
  v.Number(row.roll_rad);
  v.Number(row.mass_kg);
  v.Number(row.payload_kg);
  v.Number(row.rear_left_wheel_rad);
  v.Number(row.rear_right_wheel_rad);
  v.Number(row.rear_left_radius_m);
  v.Number(row.rear_right_radius_m);
  if (g.collision) {
    const CollisionTraceRow& c = r.collision_trace[k];
    v.Integer(c.contacts);
    v.Number(c.clearance_m);
    v.Number(c.penetration_m);
    if (g.arms) {
      for (double q : c.arm_q) v.Number(q);
    }
  }
  if (g.estimate || g.feeding) {
    const MissionReport& m = r.mission_trace[k];
    if (g.estimate) {
      constexpr double nan = std::numeric_limits<double>::quiet_NaN();
      const bool e = m.has_estimate;
      v.Number(e ? m.estimate.x_m : nan);
      v.Number(e ? m.estimate.y_m : nan);
      v.Number(e ? m.estimate.yaw_rad : nan);
      v.Number(e ? m.var_x_m2 : nan);
      v.Number(e ? m.var_y_m2 : nan);
      v.Number(e ? m.var_yaw_rad2 : nan);
      v.Number(e ? m.cov_xy_m2 : nan);
      v.Number(e ? m.wheel_radius_m : nan);
      v.Number(e ? m.wheel_radius_sigma_m : nan);
      v.Integer(m.radius_passes);
      v.Integer(m.stats.landmark_updates);
      v.Integer(m.stats.wall_updates);
      v.Integer(m.stats.tag_updates);
      v.Integer(m.stats.gnss_updates);
      v.Integer(m.stats.rejected);
    }
    if (g.feeding) {
      v.Text(m.has_feeding ? PhaseName(m.feeding_phase) : "");
      v.Integer(static_cast<long>(m.next_target));
    }
  }
}

// Cells as CSV text, each followed by a comma.
struct CsvCells {
  std::string* out;
  void Number(double x) { AppendNumber(out, x); }
  void Integer(long x) { AppendInteger(out, x); }
  void Text(const char* t) {
    *out += t;
    *out += ',';
  }
};

// Cells into columns.
struct ColumnCells {
  TraceTable* table;
  std::size_t column = 0;
  void Number(double x) { table->numbers[column++].push_back(std::isfinite(x) ? x : std::nan("")); }
  void Integer(long x) { table->numbers[column++].push_back(static_cast<double>(x)); }
  void Text(const char* t) { table->texts[column++].emplace_back(t); }
};

}  // namespace

std::vector<TraceColumn> TraceColumns(const ScenarioResult& r) {
  const TraceGroups g = GroupsOf(r);
  std::vector<TraceColumn> c;
  Append(&c, kBaseColumns);
  if (g.collision) Append(&c, kCollisionColumns);
  if (g.arms) Append(&c, kArmColumns);
  if (g.estimate) Append(&c, kEstimateColumns);
  if (g.feeding) Append(&c, kFeedingColumns);
  return c;
}

void WriteTraceCsv(const std::string& path, const ScenarioResult& r) {
  const TraceGroups g = GroupsOf(r);
  std::string out;
  for (const TraceColumn& c : TraceColumns(r)) {
    out += out.empty() ? "" : ",";
    out += c.name;
  }
  out += '\n';
  out.reserve(r.trace.size() * 400 + out.size());
  CsvCells cells{&out};
  for (std::size_t k = 0; k < r.trace.size(); ++k) {
    VisitTraceRow(r, g, k, cells);
    out.back() = '\n';
  }
  WriteFile(path, out);
}

void WriteSummaryJson(const std::string& path, const LoadedScenario& loaded,
                      const ScenarioResult& r, const PathComparison* val) {
  WriteFile(path, SummaryJson(loaded, r, val));
}

std::string SummaryJson(const LoadedScenario& loaded, const ScenarioResult& r,
                        const PathComparison* val) {
  const RunSummary& s = r.run;
  const Scenario& sc = loaded.scenario;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Json j = Json::object();
  j["status"] = s.ok() ? "ok" : "failed";
  j["end_reason"] = RunStatusName(s.status);
  j["message"] = s.message;
  j["scenario"] = sc.name;
  j["scenario_file"] = loaded.scenario_path;
  // The fields replaced at load (`furrow run --set`), in order: with the
  // file, what this run ran.
  Json overrides = Json::array();
  for (const auto& o : loaded.overrides) {
    Json e = Json::object();
    e["path"] = o.path;
    e["value"] = o.yaml;
    overrides.push_back(std::move(e));
  }
  j["overrides"] = std::move(overrides);
  j["seed"] = sc.seed;
  j["vehicle"] = sc.vehicle.name;
  j["model"] = VehicleModelName(sc.vehicle.model);
  j["reference_point"] = sc.vehicle.reference_point();
  j["controller"] = sc.mission.kind == ControllerKind::kHeadingError ? "heading_error"
                    : sc.mission.kind == ControllerKind::kPlayback   ? "playback"
                    : sc.mission.kind == ControllerKind::kPathTracker ? "path_tracker"
                                                                      : "ekf_heading_error";
  j["sim_time_s"] = Num(DurationSeconds(s.end_time_ns));
  j["wall_time_s"] = Num(s.wall_time_s);
  j["realtime_factor"] = Num(s.realtime_factor());
  j["distance_m"] = Num(r.distance_m);
  j["route_length_m"] = Num(r.route_length_m);
  j["route_complete"] = r.route_complete;
  j["has_route"] = r.has_route;
  j["xte_samples"] = r.xte.samples;
  j["xte_mean_m"] = Num(r.has_route ? r.xte.mean_m() : nan);
  j["xte_rms_m"] = Num(r.has_route ? r.xte.rms_m() : nan);
  j["xte_max_m"] = Num(r.has_route ? r.xte.max_abs_m : nan);
  if (r.has_route) {
    Json segments = Json::array();
    for (std::size_t i = 0; i < r.xte_per_element.size(); ++i) {
      const XteStats& x = r.xte_per_element[i];
      Json e = Json::object();
      e["segment"] = i;
      e["samples"] = x.samples;
      e["xte_mean_m"] = Num(x.samples > 0 ? x.mean_m() : nan);
      e["xte_max_m"] = Num(x.samples > 0 ? x.max_abs_m : nan);
      segments.push_back(std::move(e));
    }
    j["xte_per_segment"] = std::move(segments);
  }
  if (!r.trace.empty()) {
    const TraceRow& last = r.trace.back();
    Json pose = Json::object();
    pose["x_m"] = Num(last.x_m);
    pose["y_m"] = Num(last.y_m);
    pose["yaw_rad"] = Num(last.yaw_rad);
    j["final_pose"] = std::move(pose);
    j["final_payload_kg"] = Num(last.payload_kg);
  }
  Json warnings = Json::array();
  for (const HealthWarning& w : r.warnings) {
    Json e = Json::object();
    e["t_s"] = Num(DurationSeconds(w.t_ns));
    e["kind"] = w.kind == HealthWarning::Kind::kReaderMissing  ? "reader_missing"
                : w.kind == HealthWarning::Kind::kTagMisplaced ? "tag_misplaced"
                                                               : "tag_unread";
    e["reader"] = w.reader;
    e["tag"] = w.tag_id;
    e["value"] = Num(w.value);
    e["message"] = w.message;
    warnings.push_back(std::move(e));
  }
  j["warnings"] = std::move(warnings);
  if (r.has_wheel_radius) {
    const WheelRadiusStats& w = r.wheel_radius;
    const RadiusMode mode = sc.mission.localization.radius_mode;
    Json e = Json::object();
    e["mode"] = mode == RadiusMode::kStatic           ? "static"
                : mode == RadiusMode::kPreCalibration ? "precalibration"
                : mode == RadiusMode::kEstimator      ? "estimator"
                                                      : "dual_tag";
    e["rms_error_m"] = Num(w.rms_error_m);
    e["rms_error_after_3_tags_m"] = Num(w.rms_error_after_3_tags_m);
    e["coverage_2sigma"] = Num(w.coverage_2sigma);
    e["samples_after_3_tags"] = w.samples_after_3_tags;
    e["initial_true_m"] = Num(w.initial_true_m);
    e["final_true_m"] = Num(w.final_true_m);
    e["final_used_m"] = Num(w.final_used_m);
    e["final_sigma_m"] = Num(w.final_sigma_m);
    e["passes_in_window"] = w.passes;
    j["wheel_radius"] = std::move(e);
  }
  if (r.has_feeding) {
    const FeedingMetrics& f = r.feeding;
    Json e = Json::object();
    e["b_tot"] = f.b_tot;
    e["b_suc"] = f.b_suc;
    e["cost"] = Num(f.cost);
    e["landed_kg"] = Num(f.landed_kg);
    e["max_placement_error_m"] = Num(f.max_placement_error_m);
    e["collisions"] = f.collisions;
    e["feeding_time_s"] = Num(f.feeding_time_s);
    e["feeding_time_per_cage_s"] = Num(f.feeding_time_per_cage_s);
    e["deploy_time_s"] = Num(f.deploy_time_s);
    Json errors = Json::array();
    for (double x : f.landing_error_m) errors.push_back(Num(x));
    e["placement_error_m"] = std::move(errors);
    Json rows = Json::array();
    for (int row : f.landing_row) rows.push_back(row);
    e["placement_row"] = std::move(rows);
    j["feeding"] = std::move(e);
  }
  if (r.has_collision) {
    const CollisionMetrics& c = r.collision;
    Json e = Json::object();
    e["checks"] = c.checks;
    e["sweeps"] = c.sweeps;
    e["contacts"] = c.contacts;
    e["first_contact_t_s"] = Num(c.first_contact_t_s);
    e["first_contact_link"] = c.first_contact_link;
    e["first_contact_object"] = c.first_contact_object;
    e["max_penetration_m"] = Num(c.max_penetration_m);
    e["min_clearance_m"] = Num(c.min_clearance_m);
    e["min_clearance_t_s"] = Num(c.min_clearance_t_s);
    e["min_clearance_link"] = c.min_clearance_link;
    e["min_clearance_object"] = c.min_clearance_object;
    e["min_arm_clearance_m"] = Num(c.min_arm_clearance_m);
    j["collision"] = std::move(e);
  }
  if (r.has_coverage) {
    const CoverageMetrics& c = r.coverage;
    Json e = Json::object();
    e["field_area_m2"] = Num(c.field_area_m2);
    e["worked_area_m2"] = Num(c.worked_area_m2);
    e["overlapped_area_m2"] = Num(c.overlapped_area_m2);
    e["missed_area_m2"] = Num(c.missed_area_m2);
    e["working_distance_m"] = Num(c.working_distance_m);
    e["non_working_distance_m"] = Num(c.non_working_distance_m);
    e["operational_time_s"] = Num(c.operational_time_s);
    e["cell_m"] = Num(c.cell_m);
    if (loaded.coverage_field) {
      // The GeoJSON field and the local frame its metres are in.
      const GeoFieldSource& g = *loaded.coverage_field;
      Json fj = Json::object();
      fj["file"] = g.file;
      fj["feature"] = g.feature;
      fj["crs"] = g.crs;
      fj["origin_lon_lat_deg"] = Json::array({g.origin.lon_deg, g.origin.lat_deg});
      fj["origin_from"] = g.origin_given ? "scenario" : "bounding box centre";
      fj["frame"] = "local ENU: x east, y north, metres";
      fj["holes"] = sc.coverage.holes.size();
      e["field"] = std::move(fj);
    }
    j["coverage"] = std::move(e);
  }
  if (r.has_localization) {
    const LocalizationStats& l = r.localization;
    Json e = Json::object();
    e["samples"] = l.samples;
    e["error_mean_m"] = Num(l.mean_m);
    e["error_rms_m"] = Num(l.rms_m);
    e["error_max_m"] = Num(l.max_m);
    e["yaw_error_max_rad"] = Num(l.yaw_max_rad);
    e["predictions"] = l.ekf.predictions;
    e["landmark_updates"] = l.ekf.landmark_updates;
    e["wall_updates"] = l.ekf.wall_updates;
    e["tag_updates"] = l.ekf.tag_updates;
    e["gnss_updates"] = l.ekf.gnss_updates;
    e["rejected"] = l.ekf.rejected;
    j["localization"] = std::move(e);
  }
  if (val != nullptr) {
    Json e = Json::object();
    e["recorded_path"] = loaded.recorded_path_file;
    e["samples"] = val->samples;
    e["skipped"] = val->skipped;
    e["position_error_mean_m"] = Num(val->mean_position_error_m);
    e["position_error_rms_m"] = Num(val->rms_position_error_m);
    e["position_error_max_m"] = Num(val->max_position_error_m);
    e["max_error_time_s"] = Num(val->max_error_time_s);
    e["final_heading_error_rad"] = Num(val->has_heading ? val->final_heading_error_rad : nan);
    j["validation"] = std::move(e);
  }
  if (s.pacing) {
    const PacingStats& p = *s.pacing;
    Json e = Json::object();
    e["target_factor"] = Num(p.target_factor);
    e["deadline_tolerance_s"] = Num(p.deadline_tolerance_s);
    e["instants"] = p.instants;
    e["missed_deadlines"] = p.missed_deadlines;
    e["lateness_mean_s"] = Num(p.lateness_mean_s);
    e["lateness_p50_s"] = Num(p.lateness_p50_s);
    e["lateness_p99_s"] = Num(p.lateness_p99_s);
    e["lateness_max_s"] = Num(p.lateness_max_s);
    e["achieved_factor"] = Num(p.achieved_factor);
    e["window_s"] = Num(p.window_s);
    e["window_factor"] = Num(p.window_factor);
    e["window_factor_min"] = Num(p.window_factor_min);
    e["paced_wall_s"] = Num(p.paced_wall_s);
    j["pacing"] = std::move(e);
  }
  j["instants"] = s.instants;
  j["task_firings"] = s.firings;
  j["control_firings"] = s.control_firings;
  j["input_changes"] = s.input_changes;
  j["state_events"] = s.state_events;
  const IntegratorStats& st = s.integrator;
  Json integ = Json::object();
  integ["method"] = IntegratorMethodName(sc.sim.integrator.method);
  integ["steps"] = st.steps;
  integ["rhs_evals"] = st.rhs_evals;
  integ["jac_evals"] = st.jac_evals;
  integ["error_test_failures"] = st.error_test_failures;
  integ["nonlinear_conv_failures"] = st.nonlinear_conv_failures;
  integ["root_evals"] = st.root_evals;
  integ["roots_found"] = st.roots_found;
  integ["reinits"] = st.reinits;
  integ["stops"] = st.stops;
  integ["interpolations"] = st.interpolations;
  j["integrator"] = std::move(integ);
  Json design = Json::object();
  const DesignParameters params = sc.design_parameters();
  for (const auto& [k, v] : params.values()) design[k] = Num(v);
  j["design_parameters"] = std::move(design);
  return io::DumpJson(j);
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
                  "%d collisions\n",
                  f.b_suc, f.b_tot, f.cost, f.landed_kg, f.max_placement_error_m,
                  f.collisions);
    out += buf;
  }
  if (r.has_collision) {
    const CollisionMetrics& c = r.collision;
    if (c.contacts > 0) {
      std::snprintf(buf, sizeof(buf),
                    "collision     %d contacts, first at t = %.2f s: %s with %s; max "
                    "penetration %.3f m; min clearance %.3f m\n",
                    c.contacts, c.first_contact_t_s, c.first_contact_link.c_str(),
                    c.first_contact_object.c_str(), c.max_penetration_m, c.min_clearance_m);
    } else {
      std::snprintf(buf, sizeof(buf),
                    "collision     no contacts in %ld checks (%ld swept); min clearance "
                    "%.3f m (%s to %s at t = %.2f s)\n",
                    c.checks, c.sweeps, c.min_clearance_m, c.min_clearance_link.c_str(),
                    c.min_clearance_object.c_str(), c.min_clearance_t_s);
    }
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

TraceTable TraceAsColumns(const ScenarioResult& r) {
  const TraceGroups g = GroupsOf(r);
  TraceTable t;
  t.columns = TraceColumns(r);
  t.numbers.resize(t.columns.size());
  t.texts.resize(t.columns.size());
  ColumnCells cells{&t};
  for (std::size_t k = 0; k < r.trace.size(); ++k) {
    cells.column = 0;
    VisitTraceRow(r, g, k, cells);
  }
  return t;
}

namespace {

constexpr TraceColumn kRouteColumns[] = {
    {"s_m", "m", "arc length from the route's start"},
    {"x_m", "m", "route point x (world frame)"},
    {"y_m", "m", "route point y (world frame)"},
    {"heading_rad", "rad", "route heading there"},
    {"segment", "1", "route element (trace.csv's segment)"},
};
constexpr TraceColumn kFeedingCsvColumns[] = {
    {"portion", "1", "portion (cage) index, in driving order"},
    {"row", "1", "cage row: 0 right of the lane, 1 left"},
    {"target_s_m", "m", "placement area's centre along the row"},
    {"landed_s_m", "m", "landed fodder's mass-weighted position along the row (nan if none landed)"},
    {"error_m", "m", "landed_s_m - target_s_m"},
    {"mass_kg", "kg", "fodder landed"},
    {"portion_kg", "kg", "portion asked for"},
    {"tolerance_m", "m", "largest |error_m| that succeeds"},
    {"success", "1", "1 when |error_m| <= tolerance_m and at least 99 % of the portion landed"},
};

std::string Header(const TraceColumn* begin, const TraceColumn* end) {
  std::string h;
  for (const TraceColumn* c = begin; c != end; ++c) {
    h += h.empty() ? "" : ",";
    h += c->name;
  }
  return h + "\n";
}

// {name: {"unit", "meaning"}} for each column.
io::Json ColumnsObject(const std::vector<TraceColumn>& cols) {
  io::Json o = io::Json::object();
  for (const TraceColumn& c : cols) o[c.name] = {{"unit", c.unit}, {"meaning", c.meaning}};
  return o;
}

template <std::size_t N>
io::Json ColumnsObject(const TraceColumn (&cols)[N]) {
  return ColumnsObject(std::vector<TraceColumn>(cols, cols + N));
}

}  // namespace

void WriteRouteCsv(const std::string& path, const Route& route) {
  std::string out = Header(std::begin(kRouteColumns), std::end(kRouteColumns));
  std::string* o = &out;
  const auto& elements = route.elements();
  for (std::size_t i = 0; i < elements.size(); ++i) {
    const RouteElement& e = elements[i];
    const double length = e.length_m();
    // Lines by their ends; arcs every 2 degrees or 0.1 m, whichever is
    // finer, so a plot of the points draws the arc.
    std::size_t n = 1;
    if (e.kind == RouteElement::Kind::kArc) {
      const double pieces = std::max(e.sweep_rad / (kPi / 90.0), length / 0.1);
      n = static_cast<std::size_t>(std::min(std::ceil(pieces), 1e5));
      n = std::max<std::size_t>(n, 1);
    }
    for (std::size_t k = 0; k <= n; ++k) {
      const double s = k == n ? length : length * static_cast<double>(k) / static_cast<double>(n);
      const Vec2 p = k == 0 ? e.start : k == n ? e.stop : e.PointAt(s);
      AppendNumber(o, route.start_s(i) + s);
      AppendNumber(o, p.x());
      AppendNumber(o, p.y());
      AppendNumber(o, e.HeadingAt(s));
      AppendInteger(o, static_cast<long>(i));
      out.back() = '\n';
    }
  }
  WriteFile(path, out);
}

void WriteCoverageJson(const std::string& path, const ScenarioResult& r) {
  if (!r.has_coverage) return;
  const CoverageGrid& g = r.coverage_grid;
  io::Json j = io::Json::object();
  j["origin_m"] = {g.origin.x(), g.origin.y()};
  j["cell_m"] = g.cell_m;
  j["nx"] = g.nx;
  j["ny"] = g.ny;
  j["legend"] = {{"0", "outside"}, {"1", "missed"}, {"2", "worked"}, {"3", "overlapped"}};
  io::Json rows = io::Json::array();
  std::string row;
  for (int y = 0; y < g.ny; ++y) {
    row.assign(static_cast<std::size_t>(g.nx), '0');
    for (int x = 0; x < g.nx; ++x) {
      row[static_cast<std::size_t>(x)] =
          static_cast<char>('0' + g.cells[static_cast<std::size_t>(y) * static_cast<std::size_t>(g.nx) +
                                          static_cast<std::size_t>(x)]);
    }
    rows.push_back(row);
  }
  j["rows"] = std::move(rows);
  WriteFile(path, io::DumpJson(j));
}

void WriteFeedingCsv(const std::string& path, const ScenarioResult& r) {
  if (!r.has_feeding) return;
  const FeedingMetrics& f = r.feeding;
  std::string out = Header(std::begin(kFeedingCsvColumns), std::end(kFeedingCsvColumns));
  std::string* o = &out;
  for (std::size_t i = 0; i < f.landing_error_m.size(); ++i) {
    const double err = f.landing_error_m[i];
    const bool ok = std::isfinite(err) && std::fabs(err) <= f.tolerance_m &&
                    f.landed_portion_kg[i] >= 0.99 * f.portion_kg[i];
    AppendInteger(o, static_cast<long>(i));
    AppendInteger(o, f.landing_row[i]);
    AppendNumber(o, f.target_s_m[i]);
    AppendNumber(o, f.landed_s_m[i]);
    AppendNumber(o, err);
    AppendNumber(o, f.landed_portion_kg[i]);
    AppendNumber(o, f.portion_kg[i]);
    AppendNumber(o, f.tolerance_m);
    AppendInteger(o, ok ? 1 : 0);
    out.back() = '\n';
  }
  WriteFile(path, out);
}

std::string ColumnsJson(const ScenarioResult& r, bool has_route) {
  io::Json j = io::Json::object();
  j["trace.csv"] = ColumnsObject(TraceColumns(r));
  if (has_route) j["route.csv"] = ColumnsObject(kRouteColumns);
  if (r.has_feeding) j["feeding.csv"] = ColumnsObject(kFeedingCsvColumns);
  return io::DumpJson(j);
}

std::vector<std::string> WriteRunFiles(const std::string& dir, const LoadedScenario& loaded,
                                       const ScenarioResult& r,
                                       const PathComparison* validation) {
  namespace fs = std::filesystem;
  std::vector<std::string> written;
  auto file = [&dir](const char* name) { return (fs::path(dir) / name).string(); };
  auto add = [&](const char* name) {
    if (fs::exists(file(name))) written.push_back(file(name));
  };
  const Scenario& sc = loaded.scenario;
  const bool has_route = !sc.mission.waypoints.empty() || !sc.mission.route_elements.empty();
  WriteTraceCsv(file("trace.csv"), r);
  add("trace.csv");
  WriteSummaryJson(file("summary.json"), loaded, r, validation);
  add("summary.json");
  if (has_route) {
    WriteRouteCsv(file("route.csv"), ScenarioRoute(sc));
    add("route.csv");
  }
  WriteFile(file("columns.json"), ColumnsJson(r, has_route));
  add("columns.json");
  WriteSceneJson(file("scene.json"), r);
  add("scene.json");
  WriteCoverageJson(file("coverage.json"), r);
  add("coverage.json");
  WriteFeedingCsv(file("feeding.csv"), r);
  add("feeding.csv");
  return written;
}

}  // namespace furrow
