#pragma once
/// @file
/// Loading a scenario file (YAML) and the vehicle it names (YAML + URDF).
///
/// Every mapping is read strictly: unknown keys, duplicate keys, wrong types
/// and out-of-range numbers are errors (InputError) whose message names the
/// file, line, column, the dotted field, the value and what was expected.
/// Relative paths inside a file are relative to that file's directory.
/// The schema is documented in config/scenarios/README.md.

#include <optional>
#include <string>
#include <vector>

#include "furrow/config/geojson_field.h"
#include "furrow/config/mission_loader.h"
#include "furrow/io/urdf_vehicle.h"
#include "furrow/sim/path_comparison.h"
#include "furrow/sim/scenario_runner.h"

namespace furrow {

/// Publishing settings from the scenario's optional `lcm` section.
struct LcmSettings {
  std::string channel = "FURROW_STATE";  ///< Channel of the vehicle state.
  double rate_hz = 20.0;                 ///< Publishing rate, > 0.
};

/// One replaced field of a scenario: `path` is dotted keys from the scenario
/// root ("controller.cruise_speed_mps", "world.cage_row.tag_spacing_m",
/// "sensors.tag_readers.0.half_length_m": an integer segment indexes a
/// sequence; "vehicle.tyres.rear.radius_change_full_load_m" reaches into the
/// vehicle file when `vehicle:` names a file). `yaml` is the new value as YAML
/// text ("0.3", "static", "[1.0, 2.0]", "{x_m: 1}"; `null` or `~` removes the
/// key). `origin` says where the override came from, for error messages (e.g.
/// "study.yaml:12 design parameter 'speed'").
struct ScenarioOverride {
  std::string path;
  std::string yaml;
  std::string origin;
};

/// A loaded scenario and where its parts came from.
struct LoadedScenario {
  Scenario scenario;
  LcmSettings lcm;
  std::string scenario_path;
  std::string vehicle_path;  ///< Vehicle YAML (empty if inline).
  std::string urdf_path;
  UrdfVehicle urdf;
  double wheel_radius_m = 0.0;      ///< Rear wheel radius from the URDF.
  double mass_kg = 0.0;             ///< Vehicle mass from the URDF.
  std::string commands_path;        ///< Playback command file, if any.
  std::string recorded_path_file;   ///< Recorded path file, if any.
  std::optional<RecordedPath> recorded_path;  ///< For model validation.
  /// The overrides it was loaded with (LoadScenario(path, overrides)), in
  /// order; summary.json records them.
  std::vector<ScenarioOverride> overrides;
  /// A coverage field read from GeoJSON (route.coverage.field.geojson):
  /// its file, feature, CRS and the local frame's origin.
  std::optional<GeoFieldSource> coverage_field;
};

/// Loads and checks a scenario file. Throws InputError.
LoadedScenario LoadScenario(const std::string& path);


/// Loads a scenario with some fields replaced: the overrides are applied, in
/// order, to freshly parsed YAML trees (the files are not changed) before the
/// strict reader reads them, so every check applies to the new values. A
/// `vehicle.` path goes into the vehicle file's tree when `vehicle` names a
/// file (after the overrides of the other paths, so `vehicle` itself may be
/// replaced first), and into the inline mapping otherwise. Missing mapping
/// keys along a path are created. Throws InputError naming the override's
/// origin, its path and the problem for a path through a scalar, an index
/// that is not an integer or out of range, an empty path or key, and empty
/// or unparsable YAML text; an error on an overridden value names the field,
/// the value and the override's origin ("(set by override ...)"), and any
/// other error ends with the list of overrides applied. Thread-safe: several
/// threads may load the same file at once (no shared mutable state).
LoadedScenario LoadScenario(const std::string& path,
                            const std::vector<ScenarioOverride>& overrides);

/// The facts a controller knows of a loaded scenario's vehicle, as the
/// simulator derives them from its plant models: what its controller
/// section was read against (furrow-controller reads the same facts from
/// the vehicle's files, config/mission_loader.h; rear_radius_by_payload it
/// does not have).
VehicleFacts ControllerVehicleFacts(const LoadedScenario& loaded);

/// The facts a controller knows of a scenario's sensors.
SensorFacts ControllerSensorFacts(const Scenario& scenario);

}  // namespace furrow
