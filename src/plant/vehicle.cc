#include "furrow/plant/vehicle.h"

#include "furrow/core/error.h"
#include "furrow/core/validity.h"
#include "furrow/plant/arm_plant.h"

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
    return Invalid(error, "actuator dead time must be >= 0");
  }
  switch (model) {
    case VehicleModel::kKinematicBicycle: return kinematic.IsValid(error);
    case VehicleModel::kDynamicBicycle: return dynamic.IsValid(error);
    case VehicleModel::kFourWheel: return four_wheel.IsValid(error);
    case VehicleModel::kDifferentialDrive: return differential.IsValid(error);
  }
  return false;
}

namespace {

std::unique_ptr<Plant> MakeVehiclePlant(const VehicleSpec& spec) {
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

}  // namespace

std::unique_ptr<Plant> MakePlant(const VehicleSpec& spec) {
  std::unique_ptr<Plant> p = MakeVehiclePlant(spec);
  if (spec.arms.empty()) return p;
  return std::make_unique<ArmedPlant>(std::move(p), spec.arms);
}

ArmMount ArmMountOf(const VehicleSpec& spec) {
  return ArmMount{spec.urdf_origin_ahead_of_rear_axle_m - ReferenceAheadOfRearAxle(spec),
                  spec.urdf_origin_height_m};
}

void AddVehicleDesignParameters(const VehicleSpec& spec, DesignParameters* d) {
  d->Set("max_speed_mps", spec.max_speed_mps());
  d->Set("steer_max_rad", spec.max_steer_rad());
  if (spec.model == VehicleModel::kKinematicBicycle) {
    d->Set("wheelbase_m", spec.kinematic.wheelbase_m);
    d->Set("steer_rate_max_radps", spec.kinematic.steer_rate_max_radps);
  }
  if (spec.model == VehicleModel::kDynamicBicycle) {
    const auto& p = spec.dynamic;
    d->Set("wheelbase_m", p.wheelbase_m);
    d->Set("mass_kg", p.mass_kg);
    d->Set("cg_to_front_m", p.cg_to_front_m);
    d->Set("cg_shift_back_m", p.cg_shift_back_m);
    d->Set("friction", p.terrain.default_mu());
  }
  if (spec.model == VehicleModel::kFourWheel) {
    const auto& p = spec.four_wheel;
    d->Set("wheelbase_m", p.wheelbase_m);
    d->Set("mass_kg", p.mass_kg);
    d->Set("payload_initial_kg", p.payload_initial_kg);
    d->Set("friction", p.terrain.default_mu());
    d->Set("rear_wheel_radius_m", p.rear_tyre.unloaded_radius_m);
  }
  if (spec.model == VehicleModel::kDifferentialDrive) {
    d->Set("track_m", spec.differential.track_m);
    d->Set("mass_kg", spec.differential.mass_kg);
  }
}

double ReferenceAheadOfRearAxle(const VehicleSpec& spec) {
  switch (spec.model) {
    case VehicleModel::kDynamicBicycle:
      return spec.dynamic.b_m();
    case VehicleModel::kFourWheel:
      return FourWheelVehicle(spec.four_wheel)
          .Mass(spec.four_wheel.payload_initial_kg)
          .b_m;
    default:
      return 0.0;
  }
}

StaticWheels FourWheelStaticWheels(const FourWheelParams& params,
                                   double payload_kg) {
  FourWheelParams p = params;
  p.payload_initial_kg = payload_kg;
  p.initial_speed_mps = 0.0;
  p.initial_steer_rad = 0.0;
  const FourWheelVehicle v(p);
  std::array<double, FourWheelVehicle::kNumStates> x{};
  v.InitialState(x.data());
  StaticWheels s;
  s.fz_n = v.ComputeWheels(x.data()).fz;
  PlantOutputs y;
  v.Outputs(0.0, x.data(), &y);
  s.radius_m = y.wheel_radius_m;
  return s;
}

double FourWheelStaticRearRadius(const FourWheelParams& params,
                                 double payload_kg) {
  const StaticWheels s = FourWheelStaticWheels(params, payload_kg);
  return 0.5 * (s.radius_m[kRearLeft] + s.radius_m[kRearRight]);
}

RadiusChangeCalibration FourWheelRadiusChangeCalibration(
    const FourWheelParams& params, bool rear_axle, double change_m) {
  const StaticWheels empty = FourWheelStaticWheels(params, 0.0);
  const StaticWheels full = FourWheelStaticWheels(params, params.payload_max_kg);
  const int left = rear_axle ? kRearLeft : kFrontLeft;
  const int right = rear_axle ? kRearRight : kFrontRight;
  RadiusChangeCalibration c;
  c.fz_empty_n = 0.5 * (empty.fz_n[left] + empty.fz_n[right]);
  c.fz_full_n = 0.5 * (full.fz_n[left] + full.fz_n[right]);
  c.loaded = c.fz_full_n > c.fz_empty_n;
  if (!c.loaded) return c;
  c.vertical_stiffness_n_per_m = (c.fz_full_n - c.fz_empty_n) / (3.0 * change_m);
  TyreParams t = rear_axle ? params.rear_tyre : params.front_tyre;
  t.vertical_stiffness_n_per_m = c.vertical_stiffness_n_per_m;
  c.radius_full_m = EffectiveRollingRadius(t, c.fz_full_n);
  return c;
}

}  // namespace furrow
