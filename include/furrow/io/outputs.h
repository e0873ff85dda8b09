#pragma once
/// @file
/// Run outputs: trace.csv (one row per logging period, SI units) and
/// summary.json (status, times, tracking metrics, real-time pacing when
/// paced, integrator counters, design parameters).

#include <cstdint>
#include <string>
#include <vector>

#include "furrow/io/scenario_loader.h"
#include "furrow/sim/path_comparison.h"
#include "furrow/sim/scenario_runner.h"

namespace furrow {

/// Columns of trace.csv, in order.
/// x, y are the vehicle model's reference point (summary.json names it:
/// the fixed-axle centre for the kinematic bicycle, the CG otherwise).
inline constexpr const char* kTraceHeader =
    "t,x,y,yaw,speed,steer,xte,speed_cmd,steer_cmd,distance,segment,"
    "lateral_speed,yaw_rate,roll,mass,payload,rear_left_wheel_angle,"
    "rear_right_wheel_angle,rear_left_radius,rear_right_radius";

/// The columns a run with collision checks adds (contacts begun so far, the
/// clearance at the instant, m), and those a run whose arms moved adds
/// (true joint positions, m or rad).
inline constexpr const char* kTraceCollisionColumns = ",contacts,clearance";
inline constexpr const char* kTraceArmColumns = ",arm_a_q1,arm_a_q2,arm_b_q1,arm_b_q2";

/// The vehicle's collision shapes at its first feeding instant with the
/// arms deployed and the world's objects, as JSON text (empty when the run
/// has none): {"t_s", "clearance_m", "robot": [...], "objects": [...]},
/// each shape {"name", "kind" ("box" or "cylinder"), "size" [x, y, z] (a
/// cylinder's [r, r, length]), "position" [x, y, z], "rotation" (3 x 3,
/// rows)}, world frame, m. `furrow plot` draws it (scene.json of a run,
/// scenes/ of a study).
std::string SceneJson(const ScenarioResult& result);
/// Writes SceneJson(result) to `path` when it is not empty; throws
/// std::runtime_error naming the path if it cannot be written.
void WriteSceneJson(const std::string& path, const ScenarioResult& result);

/// One column of a run's CSV files: its header name, its unit ("1" for a
/// count or an index, "" for text) and what it holds.
struct TraceColumn {
  const char* name;
  const char* unit;
  const char* meaning;
};

/// The columns of this run's trace.csv, in order: kTraceHeader's, then
/// with collision checks `contacts, clearance` and, where the arms moved,
/// the joint positions; with an estimator (EKF controller) its estimate,
/// covariance diagonal and x-y term, the odometry's wheel radius with its
/// sigma and dual-tag passes, and the cumulative corrections by kind
/// (landmark, wall, tag, GNSS, rejected); with a feeding sequence its
/// phase (text) and next cage.
std::vector<TraceColumn> TraceColumns(const ScenarioResult& result);

/// Writes the trace as CSV with the TraceColumns(result) header row. Each double is written as the
/// shortest text that reads back to it exactly (std::to_chars), non-finite
/// ones as "nan".
/// Throws std::runtime_error naming the path if it cannot be written.
void WriteTraceCsv(const std::string& path, const ScenarioResult& result);

/// Writes the planned route as CSV (`s_m,x_m,y_m,heading_rad,segment`):
/// each line element by its two ends, each arc every 2 degrees or 0.1 m,
/// whichever is finer; a point shared by two elements appears once for
/// each. Throws std::runtime_error naming the path if it cannot be written.
void WriteRouteCsv(const std::string& path, const Route& route);

/// Writes the coverage grid (has_coverage; else nothing) as JSON:
/// {"origin_m": [x, y], "cell_m", "nx", "ny", "legend": {"0": "outside",
/// "1": "missed", "2": "worked", "3": "overlapped"}, "rows": [ny strings of
/// nx digits]}; rows[j][i] is the cell with centre origin + ((i + 0.5)
/// cell_m, (j + 0.5) cell_m) (CoverageGrid).
void WriteCoverageJson(const std::string& path, const ScenarioResult& result);

/// Writes one row per feeding portion (has_feeding; else nothing):
/// `portion,row,target_s_m,landed_s_m,error_m,mass_kg,portion_kg,tolerance_m,success`.
void WriteFeedingCsv(const std::string& path, const ScenarioResult& result);

/// columns.json: {"trace.csv": {column: {"unit", "meaning"}}, and the same
/// for route.csv (when the run has a route) and feeding.csv (has_feeding)}.
std::string ColumnsJson(const ScenarioResult& result, bool has_route);

/// The names of every file WriteRunFiles may write, and of the report
/// and plots made from them (`furrow run --force` removes these).
inline constexpr const char* kRunFileNames[] = {
    "trace.csv",   "summary.json",  "columns.json", "route.csv",
    "scene.json",  "coverage.json", "feeding.csv",  "report.html"};

/// Writes every file of a run directory `dir` (which must exist):
/// trace.csv, summary.json, columns.json, and where the run has them
/// route.csv, scene.json, coverage.json and feeding.csv. Returns the paths
/// written. Throws std::runtime_error naming the file that failed.
std::vector<std::string> WriteRunFiles(const std::string& dir, const LoadedScenario& loaded,
                                       const ScenarioResult& result,
                                       const PathComparison* validation = nullptr);

/// Writes summary.json. Throws std::runtime_error naming the path on failure.
/// A paced run (RunSummary::pacing) adds "pacing": {target_factor,
/// deadline_tolerance_s, instants, missed_deadlines, lateness_mean_s,
/// lateness_p50_s, lateness_p99_s, lateness_max_s, achieved_factor,
/// window_s, window_factor, window_factor_min, paced_wall_s}.
/// `validation` is the model-versus-recording comparison, when the
/// scenario has a recorded path.
void WriteSummaryJson(const std::string& path, const LoadedScenario& loaded,
                      const ScenarioResult& result,
                      const PathComparison* validation = nullptr);

/// The short human summary printed by `furrow run` (with a `pacing` line
/// for a paced run).
std::string HumanSummary(const LoadedScenario& loaded,
                         const ScenarioResult& result,
                         const PathComparison* validation = nullptr);

}  // namespace furrow
