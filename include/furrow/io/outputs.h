#pragma once
/// @file
/// Run outputs: trace.csv (one row per logging period, SI units) and
/// summary.json (status, times, tracking metrics, real-time pacing when
/// paced, integrator counters, design parameters).

#include <cstdint>
#include <string>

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

/// Writes the trace as CSV with the kTraceHeader header row (and the
/// columns above, where they apply). Each double is written as the
/// shortest text that reads back to it exactly (std::to_chars), non-finite
/// ones as "nan".
/// Throws std::runtime_error naming the path if it cannot be written.
void WriteTraceCsv(const std::string& path, const ScenarioResult& result);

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
