#pragma once
/// @file
/// Loading a scenario file (YAML) and the vehicle it names (YAML + URDF).
///
/// Every mapping is read strictly: unknown keys, duplicate keys, wrong types
/// and out-of-range numbers are errors (InputError) whose message names the
/// file, line, column, the dotted field, the value and what was expected.
/// Relative paths inside a file are relative to that file's directory.
/// The schema is documented in config/scenarios/README.md.

#include <string>

#include "furrow/io/urdf_vehicle.h"
#include <optional>

#include "furrow/sim/path_comparison.h"
#include "furrow/sim/scenario_runner.h"

namespace furrow {

/// Publishing settings from the scenario's optional `lcm` section.
struct LcmSettings {
  std::string channel = "FURROW_STATE";  ///< Channel of the vehicle state.
  double rate_hz = 20.0;                 ///< Publishing rate, > 0.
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
};

/// Loads and checks a scenario file. Throws InputError.
LoadedScenario LoadScenario(const std::string& path);

}  // namespace furrow
