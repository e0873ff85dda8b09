#include "furrow/plant/kinematic_bicycle.h"

#include <limits>

#include "autodiff_jacobian.h"
#include "furrow/core/error.h"
#include "furrow/core/validity.h"

namespace furrow {

bool KinematicBicycleParams::IsValid(std::string* error) const {
  auto finite = [](double v) { return std::isfinite(v); };
  if (!(wheelbase_m > 0.0) || !finite(wheelbase_m))
    return InvalidField(error, "wheelbase_m", wheelbase_m, "> 0");
  if (!(steer_max_rad > 0.0 && steer_max_rad < kPi / 2))
    return InvalidField(error, "steer_max_rad", steer_max_rad, "in (0, pi/2)");
  if (!(steer_rate_max_radps > 0.0) || !finite(steer_rate_max_radps))
    return InvalidField(error, "steer_rate_max_radps", steer_rate_max_radps,
                        "> 0");
  if (!(steer_time_constant_s > 0.0) || !finite(steer_time_constant_s))
    return InvalidField(error, "steer_time_constant_s", steer_time_constant_s,
                        "> 0");
  if (!(speed_max_mps > 0.0) || !finite(speed_max_mps))
    return InvalidField(error, "speed_max_mps", speed_max_mps, "> 0");
  if (!(drive_time_constant_s > 0.0) || !finite(drive_time_constant_s))
    return InvalidField(error, "drive_time_constant_s", drive_time_constant_s,
                        "> 0");
  if (!(accel_max_mps2 > 0.0))
    return InvalidField(error, "accel_max_mps2", accel_max_mps2, "> 0");
  if (!finite(initial_pose.x_m) || !finite(initial_pose.y_m) ||
      !finite(initial_pose.yaw_rad))
    return InvalidField(error, "initial_pose", initial_pose.x_m,
                        "finite values");
  if (!(std::fabs(initial_steer_rad) <= steer_max_rad))
    return InvalidField(error, "initial_steer_rad", initial_steer_rad,
                        "within +/- steer_max_rad");
  if (!finite(initial_speed_mps))
    return InvalidField(error, "initial_speed_mps", initial_speed_mps,
                        "finite");
  return true;
}

KinematicBicycle::KinematicBicycle(const KinematicBicycleParams& params)
    : p_(params) {
  std::string why;
  if (!p_.IsValid(&why)) throw ArgumentError("kinematic bicycle: " + why);
}

void KinematicBicycle::InitialState(double* x) const {
  x[kX] = p_.initial_pose.x_m;
  x[kY] = p_.initial_pose.y_m;
  x[kYaw] = p_.initial_pose.yaw_rad;
  x[kSteer] = p_.initial_steer_rad;
  x[kSpeed] = p_.initial_speed_mps;
  x[kDistance] = 0.0;
}

bool KinematicBicycle::Jacobian(double /*t_s*/, const double* x,
                                double* jac) const {
  ForwardJacobian<kNumStates>(
      x, jac, [this](const auto* xa, auto* fa) { DerivativesT(xa, fa); });
  return true;
}

void KinematicBicycle::Outputs(double t_s, const double* x,
                               PlantOutputs* y) const {
  y->t_s = t_s;
  y->x_m = x[kX];
  y->y_m = x[kY];
  y->chassis_x_m = x[kX];  // the reference point is fixed in the body
  y->chassis_y_m = x[kY];
  y->yaw_rad = WrapToPi(x[kYaw]);
  y->speed_mps = x[kSpeed];
  y->steer_rad = x[kSteer];
  const double sign = p_.steer_axle == SteerAxle::kFront ? 1.0 : -1.0;
  y->yaw_rate_radps =
      sign * x[kSpeed] * std::tan(x[kSteer]) / p_.wheelbase_m;
  y->distance_m = x[kDistance];
  y->lateral_speed_mps = 0.0;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  y->wheel_angle_rad.fill(nan);
  y->wheel_load_n.fill(nan);
  y->wheel_radius_m.fill(nan);
  y->wheel_mu.fill(nan);
}

}  // namespace furrow
