#pragma once
/// @file
/// Actuator laws shared by the vehicle models (the continuous-time parts;
/// dead time on an actuator is a delay of the command applied by the
/// co-simulator, see CoSimOptions).
///
/// Steering servo (angle delta, command delta_c):
///   delta' = clamp((clamp(delta_c, -delta_max, delta_max) - delta) / tau_s,
///                  -rate_max, rate_max)
/// i.e. a first-order lag whose rate is limited, tracking a command clamped
/// to the angle limit (so delta never leaves [-delta_max, delta_max]).
/// Drive speed servo (speed u, command u_c): the force a speed controller
/// with time constant tau_d asks for, limited by the drive's acceleration:
///   F_d = clamp(m (clamp(u_c, -u_max, u_max) - u) / tau_d, -m a_max, m a_max)
/// (the kinematic bicycle applies the same law to its speed directly).
/// Torque mode (dynamic models): the drive force is a state F with a
/// first-order lag towards the commanded wheel torque over the driven
/// wheels' unloaded radius, F' = (T_c / R_0 - F) / tau_d, limited to
/// |T_c / R_0| <= m a_max.
/// The laws are templates over the scalar type T of their state arguments
/// (double, or an automatic-differentiation type; see core/scalar.h); the
/// commands are held inputs, always double.

#include <cmath>
#include <string>

#include "furrow/core/angles.h"
#include "furrow/core/scalar.h"

namespace furrow {

/// Steering actuator parameters.
struct SteeringParams {
  double max_angle_rad = DegToRad(30.0);  ///< delta_max, in (0, pi/2).
  double max_rate_radps = DegToRad(60.0); ///< rate_max, > 0.
  double time_constant_s = 0.1;           ///< tau_s, > 0.

  bool IsValid(std::string* error) const;
};

/// How the drive is commanded.
enum class DriveMode {
  kSpeed,   ///< Controlled::speed_cmd_mps through a speed servo.
  kTorque,  ///< Controlled::drive_torque_cmd_nm through a torque lag.
};

/// Drive actuator parameters.
struct DriveParams {
  DriveMode mode = DriveMode::kSpeed;  ///< Speed or torque command.
  double max_speed_mps = 2.0;        ///< u_max, > 0.
  double time_constant_s = 0.3;      ///< tau_d, > 0.
  double max_accel_mps2 = 1.0e9;     ///< a_max, > 0 (default: no limit).

  bool IsValid(std::string* error) const;
};

/// Steering servo rate delta' (the file comment's law) at angle delta, for
/// the command held as a double.
template <typename T>
T SteerRate(const SteeringParams& p, double command_rad, const T& angle_rad) {
  const double target = Clamp(command_rad, -p.max_angle_rad, p.max_angle_rad);
  const T rate = (target - angle_rad) / p.time_constant_s;
  return Clamp(rate, -p.max_rate_radps, p.max_rate_radps);
}

/// Drive servo acceleration F_d / m (m/s^2) at speed u:
/// clamp((clamp(u_c, -u_max, u_max) - u) / tau_d, -a_max, a_max).
template <typename T>
T DriveAccel(const DriveParams& p, double command_mps, const T& speed_mps) {
  const double target = Clamp(command_mps, -p.max_speed_mps, p.max_speed_mps);
  const T accel = (target - speed_mps) / p.time_constant_s;
  return Clamp(accel, -p.max_accel_mps2, p.max_accel_mps2);
}

/// Torque-mode drive force rate F' for wheel torque command t_c on wheels
/// of radius r_0, vehicle mass m (a state of some models, hence T):
/// F' = (clamp(t_c / r_0, -m a_max, m a_max) - F) / tau_d.
template <typename T>
T DriveForceRate(const DriveParams& p, double torque_cmd_nm, double radius_m,
                 const T& mass_kg, const T& force_n) {
  const T limit = mass_kg * p.max_accel_mps2;
  const T target = Clamp(T(torque_cmd_nm / radius_m), -limit, limit);
  return (target - force_n) / p.time_constant_s;
}

/// Smooth blend weight in [0, 1]: 0 at or below lo, 1 at or above hi,
/// C1-continuous between (3 s^2 - 2 s^3). With hi <= lo it is a step at lo
/// (1 for |speed| > lo, used to switch blending off with lo = hi = 0).
template <typename T>
T BlendWeight(const T& speed_abs, double lo, double hi) {
  if (hi <= lo) return T(speed_abs > lo ? 1.0 : (lo <= 0.0 ? 1.0 : 0.0));
  const T s = Clamp(T((speed_abs - lo) / (hi - lo)), 0.0, 1.0);
  return s * s * (3.0 - 2.0 * s);
}

}  // namespace furrow
