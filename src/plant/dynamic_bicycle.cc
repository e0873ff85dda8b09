#include "furrow/plant/dynamic_bicycle.h"

#include <cmath>

#include "autodiff_jacobian.h"
#include "furrow/core/error.h"
#include "furrow/core/validity.h"

namespace furrow {

bool DynamicBicycleParams::IsValid(std::string* error) const {
  auto pos = [](double v) { return v > 0.0 && std::isfinite(v); };
  if (!pos(mass_kg)) return InvalidField(error, "mass_kg", mass_kg, "> 0");
  if (!pos(yaw_inertia_kg_m2))
    return InvalidField(error, "yaw_inertia_kg_m2", yaw_inertia_kg_m2, "> 0");
  if (!pos(wheelbase_m))
    return InvalidField(error, "wheelbase_m", wheelbase_m, "> 0");
  if (!(a_m() > 0.0 && a_m() < wheelbase_m))
    return InvalidField(error, "cg_to_front_m + cg_shift_back_m", a_m(),
                        "in (0, wheelbase_m)");
  if (!(cg_height_m >= 0.0) || !std::isfinite(cg_height_m))
    return InvalidField(error, "cg_height_m", cg_height_m, ">= 0");
  if (tyres_per_axle < 1 || tyres_per_axle > 2)
    return InvalidField(error, "tyres_per_axle", tyres_per_axle, "1 or 2");
  std::string why;
  if (!front_tyre.IsValid(&why)) {
    if (error != nullptr) *error = "front tyre " + why;
    return false;
  }
  if (!rear_tyre.IsValid(&why)) {
    if (error != nullptr) *error = "rear tyre " + why;
    return false;
  }
  if (!steering.IsValid(error) || !drive.IsValid(error)) return false;
  if (!(blend_low_mps >= 0.0) || !(blend_high_mps >= 0.0))
    return InvalidField(error, "blend_low_mps", blend_low_mps, ">= 0");
  if (!pos(kinematic_relaxation_s))
    return InvalidField(error, "kinematic_relaxation_s", kinematic_relaxation_s,
                        "> 0");
  if (!(std::fabs(initial_steer_rad) <= steering.max_angle_rad))
    return InvalidField(error, "initial_steer_rad", initial_steer_rad,
                        "within the steering angle limit");
  return true;
}

namespace {
DynamicBicycleParams Checked(const DynamicBicycleParams& p) {
  std::string why;
  if (!p.IsValid(&why)) throw ArgumentError("dynamic bicycle: " + why);
  return p;
}
}  // namespace

DynamicBicycle::DynamicBicycle(const DynamicBicycleParams& params)
    : p_(Checked(params)),
      contacts_(p_.terrain, {Vec2(p_.a_m(), 0.0), Vec2(-p_.b_m(), 0.0)}) {
  const auto& q = p_.initial_pose;
  contacts_.Update(q.x_m, q.y_m, q.yaw_rad);
}

void DynamicBicycle::InitialState(double* x) const {
  for (int i = 0; i < kNumStates; ++i) x[i] = 0.0;
  x[kX] = p_.initial_pose.x_m;
  x[kY] = p_.initial_pose.y_m;
  x[kYaw] = p_.initial_pose.yaw_rad;
  x[kU] = p_.initial_speed_mps;
  x[kSteer] = p_.initial_steer_rad;
  // Start on the kinematic solution, so that a start at speed is steady.
  const bool front = p_.steer_axle == SteerAxle::kFront;
  const double df = front ? x[kSteer] : 0.0, dr = front ? 0.0 : x[kSteer];
  x[kR] = x[kU] * (std::tan(df) - std::tan(dr)) / p_.wheelbase_m;
  x[kV] = p_.b_m() * x[kR] + x[kU] * std::tan(dr);
}

bool DynamicBicycle::Jacobian(double /*t_s*/, const double* x,
                              double* jac) const {
  ForwardJacobian<kNumStates>(
      x, jac, [this](const auto* xa, auto* fa) { DerivativesT(xa, fa); });
  return true;
}

void DynamicBicycle::Outputs(double t_s, const double* x,
                             PlantOutputs* y) const {
  const Forces f = ComputeForces(x);
  const double k = static_cast<double>(p_.tyres_per_axle);
  y->t_s = t_s;
  y->x_m = x[kX];
  y->y_m = x[kY];
  y->chassis_x_m = x[kX];  // the reference point is fixed in the body
  y->chassis_y_m = x[kY];
  y->yaw_rad = WrapToPi(x[kYaw]);
  y->speed_mps = x[kU];
  y->lateral_speed_mps = x[kV];
  y->steer_rad = x[kSteer];
  y->yaw_rate_radps = x[kR];
  y->roll_rad = 0.0;
  y->roll_rate_radps = 0.0;
  y->distance_m = x[kDistance];
  y->mass_kg = p_.mass_kg;
  y->payload_kg = 0.0;
  y->cg_to_front_m = p_.a_m();
  y->cg_to_rear_m = p_.b_m();
  const double rf = EffectiveRollingRadius(p_.front_tyre, f.n_front / k);
  const double rr = EffectiveRollingRadius(p_.rear_tyre, f.n_rear / k);
  y->wheel_angle_rad = {x[kFrontWheel], x[kFrontWheel], x[kRearWheel],
                        x[kRearWheel]};
  y->wheel_load_n = {f.n_front / k, f.n_front / k, f.n_rear / k, f.n_rear / k};
  y->wheel_radius_m = {rf, rf, rr, rr};
  y->wheel_mu = {contacts_.Mu(0), contacts_.Mu(0), contacts_.Mu(1),
                 contacts_.Mu(1)};
}

void DynamicBicycle::Roots(double, const double* x, double* g) const {
  contacts_.Roots(x[kX], x[kY], x[kYaw], g);
}

bool DynamicBicycle::UpdateModes(double, const double* x) {
  return contacts_.Update(x[kX], x[kY], x[kYaw]);
}

}  // namespace furrow
