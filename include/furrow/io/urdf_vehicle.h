#pragma once
/// @file
/// Vehicle geometry and mass from a URDF file (parsed with urdfdom).
///
/// Conventions read from the kinematic tree (no joint names are required):
/// - steering joints: revolute joints whose axis is vertical (|z| > 0.9 in
///   the root frame); their limits give the steer angle limit
///   (min(|lower|, |upper|)) and, if > 0, the steer rate limit (velocity);
/// - wheel joints: continuous or revolute joints whose axis is lateral
///   (|y| > 0.9 in the root frame); a wheel below a steering joint is a front
///   wheel, any other a rear wheel;
/// - wheelbase = mean x of the front wheel joints - mean x of the rear ones;
///   track = max - min y of the rear wheel joints;
/// - rear wheel radius = radius of the rear wheel link's collision (else
///   visual) cylinder or sphere;
/// - mass = sum of every link's inertial mass.

#include <string>

namespace furrow {

/// What Furrow takes from a vehicle's URDF.
struct UrdfVehicle {
  std::string name;                 ///< The robot's name attribute.
  double wheelbase_m = 0.0;         ///< Rear axle to front axle, > 0.
  double track_m = 0.0;             ///< Rear track width (0 for one wheel).
  double rear_wheel_radius_m = 0.0; ///< Unloaded rear wheel radius, > 0.
  double mass_kg = 0.0;             ///< Total mass, > 0.
  double steer_max_rad = 0.0;       ///< From the steering joint limits.
  double steer_rate_max_radps = 0.0;///< 0 if the URDF gives none.
  int num_steer_joints = 0;
  int num_front_wheels = 0;
  int num_rear_wheels = 0;
};

/// Loads a URDF file. Throws InputError naming the file (and the joint or
/// link at fault) if it cannot be read or parsed or lacks what is needed.
UrdfVehicle LoadUrdfVehicle(const std::string& path);

}  // namespace furrow
