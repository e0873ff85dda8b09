#pragma once
/// @file
/// The control side's reading of a scenario file: its `controller`, `route`
/// and `world` (map) sections into the MissionConfig a MissionController
/// runs, without the simulator (furrow-controller links furrow::control,
/// furrow::world, this library and yaml-cpp; no plant, SUNDIALS, NLopt or
/// urdfdom).
///
/// A controller also knows some facts about the vehicle it drives and the
/// sensors fitted to it (its wheelbase and steer limit, where the odometry's
/// axle lies, the encoders' resolution, where the camera sits, ...). The
/// simulator derives them from its plant models (io/scenario_loader.h);
/// LoadMissionConfig reads them from the same files: the vehicle's YAML and
/// URDF (config/urdf_description.h) and the `sensors` section. Both then
/// read the controller's sections with the same code, so the simulator and
/// the controller process build the same MissionConfig from one file.
///
/// Two values exist only in the simulator, because they come from its tyre
/// model: `precalibration: auto` and `wheel_radius_m: auto` (the plant's own
/// static rear radius by payload). A controller process refuses them with
/// an error at the key; give the measured table or radius instead.

#include <string>
#include <utility>
#include <vector>

#include "furrow/core/arm_chain.h"

#include "furrow/control/mission_controller.h"
#include "furrow/core/contract.h"
#include "furrow/core/geometry.h"
#include "furrow/world/world.h"

namespace furrow {

/// What a controller knows of the vehicle it drives.
struct VehicleFacts {
  /// The vehicle model's name ("kinematic_bicycle", "dynamic_bicycle",
  /// "four_wheel", "differential_drive"), for messages and checks.
  std::string model;
  bool has_wheel_rotation = true;  ///< False for the kinematic bicycle.
  bool four_wheel = false;         ///< Carries a payload that varies.
  bool speed_drive = true;         ///< The drive takes speed commands.
  double max_speed_mps = 1.0;      ///< drive.max_speed_mps.
  /// The trackers' steer limit: the vehicle's, or a virtual 60 degrees for
  /// a differential drive (its steer command is a yaw-rate demand).
  double tracker_steer_max_rad = 0.0;
  /// The path trackers' wheelbase (the virtual one of a differential
  /// drive).
  double tracker_wheelbase_m = 0.0;
  /// Rear axle to the plant's reference point (the CG of the dynamic
  /// models, at the initial payload), where the odometry's speed is
  /// measured.
  double reference_ahead_m = 0.0;
  double rear_wheel_radius_m = 0.0;  ///< Unloaded, from the URDF.
  double payload_initial_kg = 0.0;   ///< four_wheel only.
  double payload_max_kg = 0.0;       ///< four_wheel only.
  /// The static rear effective radius at 0, 10, ..., 100 % of
  /// payload_max_kg (the plant's tyre model); empty where it is not known
  /// (a controller process).
  std::vector<std::pair<double, double>> rear_radius_by_payload;
  /// The vehicle's design parameters and the pose sensor's period (what a
  /// controller.speed_schedule may be keyed on).
  DesignParameters design_parameters;
  /// Feeding arms from the URDF, with the acceleration limits of the
  /// vehicle's `arms` section, and where they are mounted (the URDF root
  /// relative to the reference point at the initial payload).
  std::vector<ArmChain> arms;
  ArmMount arm_mount;

  friend bool operator==(const VehicleFacts&, const VehicleFacts&) = default;
};

/// One tag reader's zone, as the controller knows it.
struct ReaderFacts {
  Vec2 mount_offset_m{0.0, 0.0};
  double half_length_m = 0.05, half_width_m = 0.10;

  friend bool operator==(const ReaderFacts&, const ReaderFacts&) = default;
};

/// What a controller knows of the sensors fitted.
struct SensorFacts {
  bool has_gnss = false, has_imu = false, has_encoders = false,
       has_vision = false, has_radius_estimator = false;
  int counts_per_revolution = 0;
  Vec2 vision_mount_offset_m{0.0, 0.0};
  double range_noise_m = 0.0, bearing_noise_rad = 0.0,
         wall_distance_noise_m = 0.0, wall_angle_noise_rad = 0.0;
  Vec2 gnss_antenna_offset_m{0.0, 0.0};
  double gnss_noise_m = 0.0;
  double imu_rate_noise_radps = 0.0;
  std::vector<ReaderFacts> tag_readers;

  friend bool operator==(const SensorFacts&, const SensorFacts&) = default;
};

/// A scenario's controller as the control side loads it.
struct LoadedMission {
  std::string name;           ///< The scenario's name.
  std::string scenario_path;
  MissionConfig mission;
  VehicleFacts vehicle;       ///< As read from the vehicle's files.
  SensorFacts sensors;        ///< As read from the `sensors` section.
  World world;                ///< The map.
};

/// Reads a scenario file's controller, route and map (see the file
/// comment). Throws InputError (file, line, field, value, expectation) for
/// what it reads; sections the controller does not use are not checked
/// here (the simulator's loader checks them).
LoadedMission LoadMissionConfig(const std::string& scenario_path);

}  // namespace furrow
