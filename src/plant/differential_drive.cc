#include "furrow/plant/differential_drive.h"

#include <cmath>

#include "autodiff_jacobian.h"
#include "furrow/core/error.h"
#include "furrow/core/validity.h"

namespace furrow {

bool DifferentialDriveParams::IsValid(std::string* error) const {
  auto pos = [](double v) { return v > 0.0 && std::isfinite(v); };
  if (!pos(mass_kg)) return InvalidField(error, "mass_kg", mass_kg, "> 0");
  if (!pos(yaw_inertia_kg_m2))
    return InvalidField(error, "yaw_inertia_kg_m2", yaw_inertia_kg_m2, "> 0");
  if (!pos(track_m)) return InvalidField(error, "track_m", track_m, "> 0");
  if (wheel_x_m.empty())
    return InvalidField(error, "wheel_x_m (count)", 0,
                        "at least one wheel per side");
  if (!pos(wheel_radius_m))
    return InvalidField(error, "wheel_radius_m", wheel_radius_m, "> 0");
  if (!(lateral_friction >= 0.0))
    return InvalidField(error, "lateral_friction", lateral_friction, ">= 0");
  if (!pos(slip_speed_mps))
    return InvalidField(error, "slip_speed_mps", slip_speed_mps, "> 0");
  if (!pos(virtual_wheelbase_m))
    return InvalidField(error, "virtual_wheelbase_m", virtual_wheelbase_m,
                        "> 0");
  return drive.IsValid(error);
}

namespace {
DifferentialDriveParams Checked(const DifferentialDriveParams& p) {
  std::string why;
  if (!p.IsValid(&why)) throw ArgumentError("differential drive: " + why);
  return p;
}
std::vector<Vec2> ContactPoints(const DifferentialDriveParams& p) {
  std::vector<Vec2> pts;
  for (double x : p.wheel_x_m) pts.emplace_back(x, p.track_m / 2);
  for (double x : p.wheel_x_m) pts.emplace_back(x, -p.track_m / 2);
  return pts;
}
}  // namespace

DifferentialDrive::DifferentialDrive(const DifferentialDriveParams& params)
    : p_(Checked(params)), contacts_(p_.terrain, ContactPoints(p_)) {
  const auto& q = p_.initial_pose;
  contacts_.Update(q.x_m, q.y_m, q.yaw_rad);
}

void DifferentialDrive::InitialState(double* x) const {
  for (int i = 0; i < kNumStates; ++i) x[i] = 0.0;
  x[kX] = p_.initial_pose.x_m;
  x[kY] = p_.initial_pose.y_m;
  x[kYaw] = p_.initial_pose.yaw_rad;
  x[kU] = x[kSpeedL] = x[kSpeedR] = p_.initial_speed_mps;
}

void DifferentialDrive::SideCommands(double* left, double* right) const {
  if (p_.speed_steer_commands) {
    const double w =
        u_.speed_cmd_mps * std::tan(u_.steer_cmd_rad) / p_.virtual_wheelbase_m;
    *left = u_.speed_cmd_mps - w * p_.track_m / 2;
    *right = u_.speed_cmd_mps + w * p_.track_m / 2;
  } else {
    *left = u_.left_speed_cmd_mps;
    *right = u_.right_speed_cmd_mps;
  }
}

bool DifferentialDrive::Jacobian(double /*t_s*/, const double* x,
                                 double* jac) const {
  ForwardJacobian<kNumStates>(
      x, jac, [this](const auto* xa, auto* fa) { DerivativesT(xa, fa); });
  return true;
}

void DifferentialDrive::Outputs(double t_s, const double* x,
                                PlantOutputs* y) const {
  y->t_s = t_s;
  y->x_m = x[kX];
  y->y_m = x[kY];
  y->chassis_x_m = x[kX];  // the reference point is fixed in the body
  y->chassis_y_m = x[kY];
  y->yaw_rad = WrapToPi(x[kYaw]);
  y->speed_mps = x[kU];
  y->lateral_speed_mps = x[kV];
  y->steer_rad = 0.0;
  y->yaw_rate_radps = x[kR];
  y->roll_rad = y->roll_rate_radps = 0.0;
  y->distance_m = x[kDistance];
  y->mass_kg = p_.mass_kg;
  y->payload_kg = 0.0;
  y->cg_to_front_m = y->cg_to_rear_m = 0.0;
  const double n_each =
      p_.mass_kg * kGravity / static_cast<double>(2 * p_.wheel_x_m.size());
  // Front pair = the left and right wheels of the first axle, rear pair =
  // those of the last one (the same wheels for a two-wheel robot).
  const std::size_t last = p_.wheel_x_m.size() - 1;
  const std::size_t nl = p_.wheel_x_m.size();
  y->wheel_angle_rad = {x[kWheelL], x[kWheelR], x[kWheelL], x[kWheelR]};
  y->wheel_load_n = {n_each, n_each, n_each, n_each};
  y->wheel_radius_m.fill(p_.wheel_radius_m);
  y->wheel_mu = {contacts_.Mu(0), contacts_.Mu(nl), contacts_.Mu(last),
                 contacts_.Mu(nl + last)};
}

void DifferentialDrive::Roots(double, const double* x, double* g) const {
  contacts_.Roots(x[kX], x[kY], x[kYaw], g);
}

bool DifferentialDrive::UpdateModes(double, const double* x) {
  return contacts_.Update(x[kX], x[kY], x[kYaw]);
}

}  // namespace furrow
