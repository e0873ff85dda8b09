#pragma once
/// @file
/// A vehicle: which model it uses, that model's parameters, and its
/// actuators' dead times; and the factory that builds its plant.

#include <array>
#include <memory>
#include <string>

#include <vector>

#include "furrow/core/arm_chain.h"
#include "furrow/core/contract.h"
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
  /// Feeding arms (none, one or two; furrow/plant/arm_plant.h) with their
  /// joint limits, and the body's collision shapes, in the URDF root frame.
  std::vector<ArmChain> arms;
  std::vector<ArmLinkShape> body_shapes;
  /// The URDF root's origin: ahead of the rear axle centre, and above the
  /// ground (ArmMountOf gives it relative to the reference point).
  double urdf_origin_ahead_of_rear_axle_m = 0.0;
  double urdf_origin_height_m = 0.0;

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

/// Builds the plant of the selected model (an ArmedPlant around it when the
/// vehicle has arms); throws ArgumentError if its parameters are invalid.
std::unique_ptr<Plant> MakePlant(const VehicleSpec& spec);

/// Adds the vehicle's design parameters to *d: max_speed_mps and
/// steer_max_rad; per model wheelbase_m, steer_rate_max_radps (kinematic),
/// mass_kg, cg_to_front_m, cg_shift_back_m, friction (dynamic bicycle),
/// payload_initial_kg, rear_wheel_radius_m (four wheel), track_m
/// (differential drive).
void AddVehicleDesignParameters(const VehicleSpec& spec, DesignParameters* d);

/// How far the plant's reference point lies ahead of the rear axle, where
/// a vehicle's odometry measures its speed: b of the dynamic bicycle, b at
/// the initial payload of the four-wheel vehicle (FourWheelVehicle::Mass),
/// 0 for the kinematic bicycle and the differential drive (their reference
/// point is the rear axle's or the wheels' centre).
double ReferenceAheadOfRearAxle(const VehicleSpec& spec);

/// The URDF root frame's origin relative to the plant's reference point
/// (at the initial payload) and the ground: where the arms are mounted.
ArmMount ArmMountOf(const VehicleSpec& spec);

/// The static state of a four-wheel vehicle at rest, level, with no drive
/// force, carrying payload_kg: its wheel loads (N) and effective radii (m),
/// in WheelIndex order, as the plant computes them.
struct StaticWheels {
  std::array<double, 4> fz_n{};
  std::array<double, 4> radius_m{};
};
StaticWheels FourWheelStaticWheels(const FourWheelParams& params,
                                   double payload_kg);

/// The mean effective radius of the two rear tyres at rest with payload_kg.
double FourWheelStaticRearRadius(const FourWheelParams& params,
                                 double payload_kg);

/// The calibration behind a vehicle file's `radius_change_full_load_m`:
/// the vertical stiffness k_z of one axle's tyres whose effective radius
/// (EffectiveRollingRadius, R_e = R_0 - F_z / (3 k_z)) falls by `change_m`
/// between payload 0 and params.payload_max_kg. With F_z0 and F_z1 the
/// tyre's static load (the mean of its axle's two wheels) empty and full,
///   R_e(F_z0) - R_e(F_z1) = (F_z1 - F_z0) / (3 k_z) = change_m,
///   k_z = (F_z1 - F_z0) / (3 change_m).
/// The static loads do not depend on k_z, so `params` may hold any valid
/// placeholder stiffness. When the payload does not load the axle
/// (F_z1 <= F_z0) there is no such k_z: `loaded` is false and the other
/// results are not meaningful; the caller reports it.
struct RadiusChangeCalibration {
  bool loaded = false;                     ///< F_z1 > F_z0.
  double fz_empty_n = 0.0;                 ///< F_z0, N.
  double fz_full_n = 0.0;                  ///< F_z1, N.
  double vertical_stiffness_n_per_m = 0.0; ///< k_z, N/m.
  double radius_full_m = 0.0;              ///< R_e(F_z1) with that k_z, m.
};
RadiusChangeCalibration FourWheelRadiusChangeCalibration(
    const FourWheelParams& params, bool rear_axle, double change_m);

}  // namespace furrow
