#pragma once
/// @file
/// Kinematic bicycle (the LEGO micro-tractor's plant) with first-order drive
/// and steering actuators, steering the front axle (tractors) or the rear
/// axle (combine harvesters). The reference point is the centre of the
/// axle that is not steered: the rear axle for front steering, the front
/// axle for rear steering.
///
/// States x = [x_m, y_m, yaw_rad, steer_rad, speed_mps, distance_m]:
///   x'     = u cos(yaw)
///   y'     = u sin(yaw)
///   yaw'   = s u tan(steer) / L,   s = +1 front steering, -1 rear steering
///   steer' = clamp((clamp(steer_cmd, -steer_max, steer_max) - steer) / tau_s,
///                  -steer_rate_max, steer_rate_max)
///   u'     = clamp((clamp(speed_cmd, -speed_max, speed_max) - u) / tau_d,
///                  -accel_max, accel_max)
///   s'     = |u|
/// where u is the reference point's speed and L the wheelbase (thesis, LEGO
/// case: x' = cos(psi) u, y' = sin(psi) u, psi' = tan(delta_f) u / L). With
/// rear steering a wheel turned left (steer > 0) swings the tail left and so
/// turns the vehicle right, about the same turning radius L / tan(steer).
/// Inputs: Controlled::speed_cmd_mps, Controlled::steer_cmd_rad.

#include <cmath>
#include <string>

#include "furrow/core/angles.h"
#include "furrow/core/geometry.h"
#include "furrow/core/scalar.h"
#include "furrow/plant/plant.h"

namespace furrow {

/// Which axle steers.
enum class SteerAxle { kFront, kRear };

/// Parameters of KinematicBicycle (an immutable model).
struct KinematicBicycleParams {
  SteerAxle steer_axle = SteerAxle::kFront;  ///< Steered axle.
  double wheelbase_m = 0.18;              ///< L, > 0.
  double steer_max_rad = DegToRad(30.0);  ///< Steer angle limit, in (0, pi/2).
  double steer_rate_max_radps = DegToRad(120.0);  ///< Steer rate limit, > 0.
  double steer_time_constant_s = 0.05;    ///< Steering servo lag, > 0.
  double speed_max_mps = 1.0;             ///< Speed demand limit, > 0.
  double drive_time_constant_s = 0.1;     ///< Drive lag, > 0.
  double accel_max_mps2 = 1.0e9;          ///< Drive acceleration limit, > 0.
  Pose2 initial_pose;                     ///< Initial reference pose.
  double initial_speed_mps = 0.0;         ///< Initial speed.
  double initial_steer_rad = 0.0;         ///< Initial steer angle.

  /// False with a message naming the field, value and range if invalid.
  bool IsValid(std::string* error) const;
};

/// The kinematic bicycle plant; see the file comment for its equations.
class KinematicBicycle final : public Plant {
 public:
  enum StateIndex { kX = 0, kY, kYaw, kSteer, kSpeed, kDistance, kNumStates };

  /// Throws ArgumentError if params are invalid.
  explicit KinematicBicycle(const KinematicBicycleParams& params);

  int num_states() const override { return kNumStates; }
  void InitialState(double* x) const override;
  void SetInputs(const Controlled& u) override { u_ = u; }
  /// Writes x' = f(x, u) (the file comment's equations) for the held inputs.
  void Derivatives(double /*t_s*/, const double* x,
                   double* xdot) const override {
    DerivativesT(x, xdot);
  }
  /// The right-hand side f(x, u) in scalar type T (double, or an
  /// automatic-differentiation type for Jacobian(); core/scalar.h), for the
  /// held inputs. |u| contributes sign(u), +1 at u = 0, to the Jacobian.
  template <typename T>
  void DerivativesT(const T* x, T* xdot) const;
  /// Writes df/dx at x (column-major, jac[i + j * kNumStates]) by
  /// forward-mode automatic differentiation of DerivativesT; returns true.
  bool Jacobian(double t_s, const double* x, double* jac) const override;
  void Outputs(double t_s, const double* x, PlantOutputs* y) const override;

  const KinematicBicycleParams& params() const { return p_; }

 private:
  KinematicBicycleParams p_;
  Controlled u_;
};

template <typename T>
void KinematicBicycle::DerivativesT(const T* x, T* xdot) const {
  using std::cos;
  using std::sin;
  using std::tan;
  const T u = x[kSpeed];
  const T yaw = x[kYaw];
  const T steer = x[kSteer];
  xdot[kX] = u * cos(yaw);
  xdot[kY] = u * sin(yaw);
  const double sign = p_.steer_axle == SteerAxle::kFront ? 1.0 : -1.0;
  xdot[kYaw] = sign * u * tan(steer) / p_.wheelbase_m;
  const double steer_target =
      Clamp(u_.steer_cmd_rad, -p_.steer_max_rad, p_.steer_max_rad);
  const T steer_rate = (steer_target - steer) / p_.steer_time_constant_s;
  xdot[kSteer] =
      Clamp(steer_rate, -p_.steer_rate_max_radps, p_.steer_rate_max_radps);
  const double speed_target =
      Clamp(u_.speed_cmd_mps, -p_.speed_max_mps, p_.speed_max_mps);
  const T accel = (speed_target - u) / p_.drive_time_constant_s;
  xdot[kSpeed] = Clamp(accel, -p_.accel_max_mps2, p_.accel_max_mps2);
  xdot[kDistance] = Abs(u);
}

}  // namespace furrow
