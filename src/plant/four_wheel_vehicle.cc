#include "furrow/plant/four_wheel_vehicle.h"

#include <cmath>

#include "autodiff_jacobian.h"
#include "furrow/core/error.h"
#include "furrow/core/validity.h"

namespace furrow {

bool FourWheelParams::IsValid(std::string* error) const {
  auto pos = [](double v) { return v > 0.0 && std::isfinite(v); };
  if (!pos(mass_kg)) return InvalidField(error, "mass_kg", mass_kg, "> 0");
  if (!pos(wheelbase_m))
    return InvalidField(error, "wheelbase_m", wheelbase_m, "> 0");
  if (!(cg_x_m > 0.0 && cg_x_m < wheelbase_m))
    return InvalidField(error, "cg_x_m", cg_x_m, "in (0, wheelbase_m)");
  if (!(payload_cg_x_m > 0.0 && payload_cg_x_m < wheelbase_m))
    return InvalidField(error, "payload_cg_x_m", payload_cg_x_m,
                        "in (0, wheelbase_m)");
  if (!(cg_height_m >= 0.0))
    return InvalidField(error, "cg_height_m", cg_height_m, ">= 0");
  if (!(payload_cg_z_m >= 0.0))
    return InvalidField(error, "payload_cg_z_m", payload_cg_z_m, ">= 0");
  if (!pos(yaw_inertia_kg_m2))
    return InvalidField(error, "yaw_inertia_kg_m2", yaw_inertia_kg_m2, "> 0");
  if (!pos(roll_inertia_kg_m2))
    return InvalidField(error, "roll_inertia_kg_m2", roll_inertia_kg_m2, "> 0");
  if (!pos(front_track_m))
    return InvalidField(error, "front_track_m", front_track_m, "> 0");
  if (!pos(rear_track_m))
    return InvalidField(error, "rear_track_m", rear_track_m, "> 0");
  if (!(payload_max_kg >= 0.0))
    return InvalidField(error, "payload_max_kg", payload_max_kg, ">= 0");
  if (!(payload_initial_kg >= 0.0 && payload_initial_kg <= payload_max_kg))
    return InvalidField(error, "payload_initial_kg", payload_initial_kg,
                        "in [0, payload_max_kg]");
  // Roll stability: the roll spring must beat gravity's overturning moment
  // at the heaviest load and highest CG.
  const double m_full = mass_kg + payload_max_kg;
  const double h_full =
      (mass_kg * cg_height_m + payload_max_kg * payload_cg_z_m) / m_full;
  if (!(roll_stiffness_nm_per_rad > m_full * kGravity * h_full))
    return InvalidField(
        error, "roll_stiffness_nm_per_rad", roll_stiffness_nm_per_rad,
        "> M g H at full load (else the body rolls over statically)");
  if (!(roll_damping_nms_per_rad >= 0.0))
    return InvalidField(error, "roll_damping_nms_per_rad",
                        roll_damping_nms_per_rad, ">= 0");
  std::string why;
  if (!front_tyre.IsValid(&why) || !rear_tyre.IsValid(&why)) {
    if (error != nullptr) *error = "tyre " + why;
    return false;
  }
  if (!steering.IsValid(error) || !drive.IsValid(error)) return false;
  if (!pos(kinematic_relaxation_s))
    return InvalidField(error, "kinematic_relaxation_s", kinematic_relaxation_s,
                        "> 0");
  if (!(std::fabs(initial_steer_rad) <= steering.max_angle_rad))
    return InvalidField(error, "initial_steer_rad", initial_steer_rad,
                        "within the steering angle limit");
  return true;
}

namespace {
FourWheelParams Checked(const FourWheelParams& p) {
  std::string why;
  if (!p.IsValid(&why)) throw ArgumentError("four-wheel vehicle: " + why);
  return p;
}
}  // namespace

FourWheelVehicle::FourWheelVehicle(const FourWheelParams& params)
    : p_(Checked(params)),
      // Contact points relative to the rear-axle centre (fixed in the body,
      // unlike the CG).
      contacts_(p_.terrain, {Vec2(p_.wheelbase_m, p_.front_track_m / 2),
                             Vec2(p_.wheelbase_m, -p_.front_track_m / 2),
                             Vec2(0.0, p_.rear_track_m / 2),
                             Vec2(0.0, -p_.rear_track_m / 2)}) {
  const MassProperties mp = Mass(p_.payload_initial_kg);
  b0_m_ = mp.b_m;
  const auto& q = p_.initial_pose;
  contacts_.Update(q.x_m - mp.b_m * std::cos(q.yaw_rad),
                   q.y_m - mp.b_m * std::sin(q.yaw_rad), q.yaw_rad);
}

void FourWheelVehicle::InitialState(double* x) const {
  for (int i = 0; i < kNumStates; ++i) x[i] = 0.0;
  x[kX] = p_.initial_pose.x_m;
  x[kY] = p_.initial_pose.y_m;
  x[kYaw] = p_.initial_pose.yaw_rad;
  x[kU] = p_.initial_speed_mps;
  x[kSteer] = p_.initial_steer_rad;
  x[kPayload] = p_.payload_initial_kg;
  const MassProperties mp = Mass(x[kPayload]);
  x[kR] = x[kU] * std::tan(x[kSteer]) / p_.wheelbase_m;
  x[kV] = mp.b_m * x[kR];
}

bool FourWheelVehicle::Jacobian(double /*t_s*/, const double* x,
                                double* jac) const {
  ForwardJacobian<kNumStates>(
      x, jac, [this](const auto* xa, auto* fa) { DerivativesT(xa, fa); });
  return true;
}

void FourWheelVehicle::Outputs(double t_s, const double* x,
                               PlantOutputs* y) const {
  const Wheels w = ComputeWheels(x);
  y->t_s = t_s;
  y->x_m = x[kX];
  y->y_m = x[kY];
  y->yaw_rad = WrapToPi(x[kYaw]);
  y->speed_mps = x[kU];
  y->lateral_speed_mps = x[kV];
  y->steer_rad = 0.5 * (w.delta[kFrontLeft] + w.delta[kFrontRight]);
  y->yaw_rate_radps = x[kR];
  y->roll_rad = x[kRoll];
  y->roll_rate_radps = x[kRollRate];
  y->distance_m = x[kDistance];
  y->mass_kg = w.mass.mass_kg;
  y->payload_kg = std::max(x[kPayload], 0.0);
  y->cg_to_front_m = w.mass.a_m;
  y->cg_to_rear_m = w.mass.b_m;
  const Pose2 chassis = ReferencePose(x);
  y->chassis_x_m = chassis.x_m;
  y->chassis_y_m = chassis.y_m;
  for (int i = 0; i < 4; ++i) {
    const TyreParams& tp = i < 2 ? p_.front_tyre : p_.rear_tyre;
    y->wheel_angle_rad[i] = x[kWheelFL + i];
    y->wheel_load_n[i] = w.fz[i];
    y->wheel_radius_m[i] = EffectiveRollingRadius(tp, w.fz[i]);
    y->wheel_mu[i] = contacts_.Mu(i);
  }
}

Pose2 FourWheelVehicle::ReferencePose(const double* x) const {
  const double shift = Mass(x[kPayload]).b_m - b0_m_;
  return Pose2{x[kX] - shift * std::cos(x[kYaw]), x[kY] - shift * std::sin(x[kYaw]),
               x[kYaw]};
}

void FourWheelVehicle::Roots(double, const double* x, double* g) const {
  const double b = Mass(x[kPayload]).b_m;
  contacts_.Roots(x[kX] - b * std::cos(x[kYaw]), x[kY] - b * std::sin(x[kYaw]),
                  x[kYaw], g);
}

bool FourWheelVehicle::UpdateModes(double, const double* x) {
  const double b = Mass(x[kPayload]).b_m;
  return contacts_.Update(x[kX] - b * std::cos(x[kYaw]),
                          x[kY] - b * std::sin(x[kYaw]), x[kYaw]);
}

}  // namespace furrow
