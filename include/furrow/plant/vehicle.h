#pragma once
/// @file
/// A vehicle: which model it uses, that model's parameters, and its
/// actuators' dead times; and the factory that builds its plant.

#include <memory>
#include <string>

#include "furrow/core/time.h"
#include "furrow/plant/differential_drive.h"
#include "furrow/plant/dynamic_bicycle.h"
#include "furrow/plant/four_wheel_vehicle.h"
#include "furrow/plant/kinematic_bicycle.h"
#include "furrow/plant/plant.h"

namespace furrow {

/// The vehicle models.
enum class VehicleModel {
  kKinematicBicycle,   ///< KinematicBicycle
  kDynamicBicycle,     ///< DynamicBicycle
  kFourWheel,          ///< FourWheelVehicle
  kDifferentialDrive,  ///< DifferentialDrive
};

/// "kinematic_bicycle", "dynamic_bicycle", "four_wheel", "differential_drive".
const char* VehicleModelName(VehicleModel m);

/// Everything needed to build a vehicle's plant. Only the parameters of the
/// selected model are used.
struct VehicleSpec {
  std::string name;
  VehicleModel model = VehicleModel::kKinematicBicycle;
  KinematicBicycleParams kinematic;
  DynamicBicycleParams dynamic;
  FourWheelParams four_wheel;
  DifferentialDriveParams differential;
  TimeNs steer_dead_time_ns = 0;  ///< Steering actuator dead time.
  TimeNs drive_dead_time_ns = 0;  ///< Drive actuator dead time.

  /// The model's reference point for x, y in outputs ("rear_axle",
  /// "front_axle" or "cg").
  const char* reference_point() const;
  /// Sets the initial pose and speed of the selected model.
  void SetInitial(const Pose2& pose, double speed_mps);
  /// Limits of the selected model (steer 0 for differential drive).
  double max_speed_mps() const;
  double max_steer_rad() const;
  /// Nominal (unloaded) rear wheel radius and total mass (empty).
  double rear_wheel_radius_m() const;
  double mass_kg() const;
  /// The selected model's parameter check.
  bool IsValid(std::string* error) const;
};

/// Builds the plant of the selected model; throws ArgumentError if its
/// parameters are invalid.
std::unique_ptr<Plant> MakePlant(const VehicleSpec& spec);

}  // namespace furrow
