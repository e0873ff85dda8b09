#pragma once
// The scenario sections the control side reads (private to furrow_config
// and furrow_io): one reader per section, each returning its part's
// config. The simulator's loader (src/io/scenario_loader.cc) and the
// controller process's (src/config/mission_loader.cc) both call them, with
// the vehicle and sensor facts each derives its own way.

#include <optional>
#include <string>
#include <vector>

#include "config/yaml_reader.h"
#include "furrow/config/geojson_field.h"
#include "furrow/config/mission_loader.h"
#include "furrow/control/coverage.h"
#include "furrow/control/mission_controller.h"
#include "furrow/core/geometry.h"
#include "furrow/world/world.h"

namespace furrow::io {

/// Periods from 1 microsecond to 1 hour: finer than any sensor or
/// controller of a ground vehicle, and safely above the 1 ns resolution.
inline const Range kPeriodRange = Range::Closed(1e-6, 3600.0);

/// A number for messages (10 significant digits).
std::string Fmt(double v);

/// `rel` relative to the directory of `base_file` (absolute paths as given).
std::string Resolve(const std::string& base_file, const std::string& rel);

/// [x, y].
Vec2 ReadVec2(const Value& v);

/// Map coordinates (waypoints, field and zone corners, the initial pose)
/// within 10,000 km of the origin: far beyond any field, and well inside
/// where a double still resolves millimetres.
inline constexpr double kMaxMapCoordinateM = 1e7;
inline Range MapCoordinate() {
  return Range::Closed(-kMaxMapCoordinateM, kMaxMapCoordinateM);
}
/// A map coordinate: a finite number (that message first), then within
/// MapCoordinate().
inline double ReadMapCoordinate(const Value& v) {
  v.AsDouble();
  return v.AsDouble(MapCoordinate());
}

/// A sequence of at least min_len [x, y] points, each coordinate a
/// MapCoordinate(); with distinct_consecutive a point may not repeat the
/// one before it.
std::vector<Vec2> ReadPoints(const Value& v, std::size_t min_len,
                             bool distinct_consecutive);

/// A tracker method's name ("heading_error", "lateral_error",
/// "line_segment", "pure_pursuit", "stanley").
std::optional<TrackerMethod> ParseMethod(const Value& v);

/// The `initial_pose` mapping ({x_m, y_m, yaw_deg}, each optional, 0 by
/// default), or the origin when the key is absent.
Pose2 ReadInitialPose(const std::optional<Value>& v);

/// The `world` section: a generated cage row and any tags, landmarks and
/// walls given one by one.
World ReadWorld(const Value& v);

/// The vehicle's `arms` section (`arms_section`, absent if not given) for
/// the arms its URDF describes (`urdf`: the vehicle's urdf key, for the
/// error when the section is missing): the joints' acceleration limits,
///   prismatic_acceleration_mps2 (m/s^2) and revolute_acceleration_radps2
///   (rad/s^2), each > 0 and required for the joint types present;
/// set on every joint of *arms. A section for a URDF without arms, or arms
/// without a section, is an error. `vehicle` is the vehicle mapping.
void ReadArmLimits(const std::optional<Value>& arms_section, const Value& vehicle,
                   const Value& urdf, std::vector<ArmChain>* arms);

/// What the controller section is read against: the facts of the vehicle
/// and sensors, the map, the vehicle's initial pose and the scenario file
/// (relative paths are relative to it).
struct ControllerContext {
  const VehicleFacts& vehicle;
  const SensorFacts& sensors;
  const World& world;
  Pose2 initial_pose;
  std::string scenario_file;
};

/// The `controller` section read.
struct ControllerSection {
  MissionConfig mission;
  /// controller.feeding.tolerance_m: how the simulator judges a portion.
  double feeding_tolerance_m = 0.08;
  /// A playback's `commands` key (its file is read by the simulator).
  std::optional<Value> commands;
};

/// Reads the `controller` section (its type's keys only), the localisation
/// and feeding of an EKF controller, and a speed schedule (a mapping or the
/// file it names) keyed on one of the design parameters.
ControllerSection ReadController(const Value& cv, const ControllerContext& ctx);

/// The coverage task a `route.coverage` plan gives (empty field: none).
struct RouteCoverage {
  std::vector<Vec2> field;
  std::vector<std::vector<Vec2>> holes;  ///< Areas inside not to be worked.
  double working_width_m = 0.0;
  std::vector<bool> element_working;
  /// A field read from GeoJSON: its file, feature, CRS and origin.
  std::optional<GeoFieldSource> source;
};

/// Reads the `route` section into the mission's waypoints, elements and
/// per-element methods (and, for a coverage plan, *coverage). `root` is
/// the scenario's root mapping (for the error of a missing route).
void ReadRoute(const std::optional<Value>& rv, const Value& root,
               MissionConfig* mission, RouteCoverage* coverage);

}  // namespace furrow::io
