#include "furrow/plant/vehicle.h"

#include "furrow/core/error.h"

namespace furrow {

const char* VehicleModelName(VehicleModel m) {
  switch (m) {
    case VehicleModel::kKinematicBicycle: return "kinematic_bicycle";
    case VehicleModel::kDynamicBicycle: return "dynamic_bicycle";
    case VehicleModel::kFourWheel: return "four_wheel";
    case VehicleModel::kDifferentialDrive: return "differential_drive";
  }
  return "unknown";
}

const char* VehicleSpec::reference_point() const {
  if (model == VehicleModel::kKinematicBicycle) {
    return kinematic.steer_axle == SteerAxle::kFront ? "rear_axle"
                                                     : "front_axle";
  }
  return "cg";
}

void VehicleSpec::SetInitial(const Pose2& pose, double speed) {
  kinematic.initial_pose = dynamic.initial_pose = pose;
  four_wheel.initial_pose = differential.initial_pose = pose;
  kinematic.initial_speed_mps = dynamic.initial_speed_mps = speed;
  four_wheel.initial_speed_mps = differential.initial_speed_mps = speed;
}

double VehicleSpec::max_speed_mps() const {
  switch (model) {
    case VehicleModel::kKinematicBicycle: return kinematic.speed_max_mps;
    case VehicleModel::kDynamicBicycle: return dynamic.drive.max_speed_mps;
    case VehicleModel::kFourWheel: return four_wheel.drive.max_speed_mps;
    case VehicleModel::kDifferentialDrive:
      return differential.drive.max_speed_mps;
  }
  return 0.0;
}

double VehicleSpec::max_steer_rad() const {
  switch (model) {
    case VehicleModel::kKinematicBicycle: return kinematic.steer_max_rad;
    case VehicleModel::kDynamicBicycle: return dynamic.steering.max_angle_rad;
    case VehicleModel::kFourWheel: return four_wheel.steering.max_angle_rad;
    case VehicleModel::kDifferentialDrive: return 0.0;
  }
  return 0.0;
}

double VehicleSpec::rear_wheel_radius_m() const {
  switch (model) {
    case VehicleModel::kKinematicBicycle: return 0.0;
    case VehicleModel::kDynamicBicycle:
      return dynamic.rear_tyre.unloaded_radius_m;
    case VehicleModel::kFourWheel:
      return four_wheel.rear_tyre.unloaded_radius_m;
    case VehicleModel::kDifferentialDrive: return differential.wheel_radius_m;
  }
  return 0.0;
}

double VehicleSpec::mass_kg() const {
  switch (model) {
    case VehicleModel::kKinematicBicycle: return 0.0;
    case VehicleModel::kDynamicBicycle: return dynamic.mass_kg;
    case VehicleModel::kFourWheel: return four_wheel.mass_kg;
    case VehicleModel::kDifferentialDrive: return differential.mass_kg;
  }
  return 0.0;
}

bool VehicleSpec::IsValid(std::string* error) const {
  if (steer_dead_time_ns < 0 || drive_dead_time_ns < 0) {
    if (error != nullptr) *error = "actuator dead time must be >= 0";
    return false;
  }
  switch (model) {
    case VehicleModel::kKinematicBicycle: return kinematic.IsValid(error);
    case VehicleModel::kDynamicBicycle: return dynamic.IsValid(error);
    case VehicleModel::kFourWheel: return four_wheel.IsValid(error);
    case VehicleModel::kDifferentialDrive: return differential.IsValid(error);
  }
  return false;
}

std::unique_ptr<Plant> MakePlant(const VehicleSpec& spec) {
  switch (spec.model) {
    case VehicleModel::kKinematicBicycle:
      return std::make_unique<KinematicBicycle>(spec.kinematic);
    case VehicleModel::kDynamicBicycle:
      return std::make_unique<DynamicBicycle>(spec.dynamic);
    case VehicleModel::kFourWheel:
      return std::make_unique<FourWheelVehicle>(spec.four_wheel);
    case VehicleModel::kDifferentialDrive:
      return std::make_unique<DifferentialDrive>(spec.differential);
  }
  throw ArgumentError("unknown vehicle model");
}

}  // namespace furrow
