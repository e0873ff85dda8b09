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
/// - mass = sum of every link's inertial mass; the CG is the mass-weighted
///   mean of the links' inertial origins; the yaw and roll inertias are
///   about that CG: sum of R I_i R^T + m_i (|d_i|^2 E - d_i d_i^T) (parallel
///   axis), d_i from the CG to link i's inertial origin;
/// - a vehicle without steering joints (differential drive) has all its
///   wheels as "rear" wheels and a wheelbase of 0.

#include <string>
#include <vector>

namespace furrow {

/// One wheel joint found in the URDF.
struct UrdfWheel {
  std::string joint;
  double x_m = 0.0, y_m = 0.0, z_m = 0.0;  ///< Joint origin, root frame.
  double radius_m = 0.0;                   ///< 0 if the link has no
                                           ///< cylinder or sphere.
  bool steered = false;                    ///< Below a steering joint.
};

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
  double front_track_m = 0.0;        ///< Front track (0 if one wheel).
  double front_wheel_radius_m = 0.0; ///< Front wheel radius (0 if none).
  double rear_axle_x_m = 0.0;        ///< Mean x of the rear wheel joints.
  double cg_x_m = 0.0, cg_y_m = 0.0, cg_z_m = 0.0;  ///< Combined CG.
  double yaw_inertia_kg_m2 = 0.0;    ///< I_zz about the CG.
  double roll_inertia_kg_m2 = 0.0;   ///< I_xx about the CG.
  std::vector<UrdfWheel> wheels;     ///< Every wheel joint.
};

/// Loads a URDF file. Throws InputError naming the file (and the joint or
/// link at fault) if it cannot be read or parsed or lacks what is needed.
/// A file parsed before is not parsed again while its size and
/// modification time are unchanged (a study runs one vehicle thousands of
/// times); thread-safe.
UrdfVehicle LoadUrdfVehicle(const std::string& path);

}  // namespace furrow
