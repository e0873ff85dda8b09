#include "furrow/plant/four_wheel_vehicle.h"

#include <cmath>

#include "furrow/core/error.h"

namespace furrow {

bool FourWheelParams::IsValid(std::string* error) const {
  auto fail = [error](const std::string& f, double v, const char* e) {
    if (error != nullptr) *error = f + " = " + std::to_string(v) + ", expected " + e;
    return false;
  };
  auto pos = [](double v) { return v > 0.0 && std::isfinite(v); };
  if (!pos(mass_kg)) return fail("mass_kg", mass_kg, "> 0");
  if (!pos(wheelbase_m)) return fail("wheelbase_m", wheelbase_m, "> 0");
  if (!(cg_x_m > 0.0 && cg_x_m < wheelbase_m))
    return fail("cg_x_m", cg_x_m, "in (0, wheelbase_m)");
  if (!(payload_cg_x_m > 0.0 && payload_cg_x_m < wheelbase_m))
    return fail("payload_cg_x_m", payload_cg_x_m, "in (0, wheelbase_m)");
  if (!(cg_height_m >= 0.0)) return fail("cg_height_m", cg_height_m, ">= 0");
  if (!(payload_cg_z_m >= 0.0))
    return fail("payload_cg_z_m", payload_cg_z_m, ">= 0");
  if (!pos(yaw_inertia_kg_m2))
    return fail("yaw_inertia_kg_m2", yaw_inertia_kg_m2, "> 0");
  if (!pos(roll_inertia_kg_m2))
    return fail("roll_inertia_kg_m2", roll_inertia_kg_m2, "> 0");
  if (!pos(front_track_m)) return fail("front_track_m", front_track_m, "> 0");
  if (!pos(rear_track_m)) return fail("rear_track_m", rear_track_m, "> 0");
  if (!(payload_max_kg >= 0.0))
    return fail("payload_max_kg", payload_max_kg, ">= 0");
  if (!(payload_initial_kg >= 0.0 && payload_initial_kg <= payload_max_kg))
    return fail("payload_initial_kg", payload_initial_kg, "in [0, payload_max_kg]");
  // Roll stability: the roll spring must beat gravity's overturning moment
  // at the heaviest load and highest CG.
  const double m_full = mass_kg + payload_max_kg;
  const double h_full =
      (mass_kg * cg_height_m + payload_max_kg * payload_cg_z_m) / m_full;
  if (!(roll_stiffness_nm_per_rad > m_full * kGravity * h_full))
    return fail("roll_stiffness_nm_per_rad", roll_stiffness_nm_per_rad,
                "> M g H at full load (else the body rolls over statically)");
  if (!(roll_damping_nms_per_rad >= 0.0))
    return fail("roll_damping_nms_per_rad", roll_damping_nms_per_rad, ">= 0");
  std::string why;
  if (!front_tyre.IsValid(&why) || !rear_tyre.IsValid(&why)) {
    if (error != nullptr) *error = "tyre " + why;
    return false;
  }
  if (!steering.IsValid(error) || !drive.IsValid(error)) return false;
  if (!pos(kinematic_relaxation_s))
    return fail("kinematic_relaxation_s", kinematic_relaxation_s, "> 0");
  if (!(std::fabs(initial_steer_rad) <= steering.max_angle_rad))
    return fail("initial_steer_rad", initial_steer_rad,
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
  const auto& q = p_.initial_pose;
  contacts_.Update(q.x_m - mp.b_m * std::cos(q.yaw_rad),
                   q.y_m - mp.b_m * std::sin(q.yaw_rad), q.yaw_rad);
}

MassProperties FourWheelVehicle::Mass(double mp) const {
  mp = std::max(mp, 0.0);
  MassProperties m;
  const double m0 = p_.mass_kg;
  m.mass_kg = m0 + mp;
  const double xcg = (m0 * p_.cg_x_m + mp * p_.payload_cg_x_m) / m.mass_kg;
  m.b_m = xcg;
  m.a_m = p_.wheelbase_m - xcg;
  m.height_m = (m0 * p_.cg_height_m + mp * p_.payload_cg_z_m) / m.mass_kg;
  const double dx0 = p_.cg_x_m - xcg, dxp = p_.payload_cg_x_m - xcg;
  m.yaw_inertia_kg_m2 = p_.yaw_inertia_kg_m2 + m0 * dx0 * dx0 + mp * dxp * dxp;
  const double dz0 = p_.cg_height_m - m.height_m;
  const double dzp = p_.payload_cg_z_m - m.height_m;
  m.roll_inertia_kg_m2 = p_.roll_inertia_kg_m2 + m0 * dz0 * dz0 + mp * dzp * dzp;
  return m;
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

FourWheelVehicle::Wheels FourWheelVehicle::ComputeWheels(const double* x) const {
  Wheels w;
  const MassProperties mp = Mass(x[kPayload]);
  w.mass = mp;
  const double M = mp.mass_kg, a = mp.a_m, b = mp.b_m, H = mp.height_m;
  const double L = p_.wheelbase_m, tf = p_.front_track_m, tr = p_.rear_track_m;
  const double u = x[kU], v = x[kV], r = x[kR];
  const double phi = x[kRoll], phid = x[kRollRate];

  // Steer angles.
  const double d = x[kSteer];
  double dl = d, dr = d;
  if (p_.ackermann && std::fabs(d) > 1e-12) {
    const double t = std::tan(d);
    // atan2 keeps the inner wheel's angle right beyond 90 degrees.
    dl = std::atan2(L * t, L - 0.5 * tf * t);
    dr = std::atan2(L * t, L + 0.5 * tf * t);
    if (t < 0.0) {
      dl = -std::atan2(-L * t, L - 0.5 * tf * t);
      dr = -std::atan2(-L * t, L + 0.5 * tf * t);
    }
  }
  w.delta = {dl, dr, 0.0, 0.0};
  w.x = {a, a, -b, -b};
  w.y = {tf / 2, -tf / 2, tr / 2, -tr / 2};

  // Loads.
  const double fd = p_.drive.mode == DriveMode::kTorque
                        ? x[kDriveForce]
                        : M * DriveAccel(p_.drive, u_.speed_cmd_mps, u);
  w.drive_force = fd;
  const double n = M * kGravity;
  const double nf = n * b / L, nr = n * a / L;
  const double dlong = H * fd / L;
  // The roll moment the suspension reacts, shared between the axles in
  // proportion to their static loads; each axle's share is balanced by a
  // load difference across its own track: dF_axle = share M_roll / T_axle
  // (more load on the right when the body rolls right).
  const double m_roll = p_.roll_stiffness_nm_per_rad * phi +
                        p_.roll_damping_nms_per_rad * phid;
  const double share_f = b / L, share_r = a / L;
  const double df_f = share_f * m_roll / tf, df_r = share_r * m_roll / tr;
  w.fz = {0.5 * nf - 0.5 * dlong - df_f, 0.5 * nf - 0.5 * dlong + df_f,
          0.5 * nr + 0.5 * dlong - df_r, 0.5 * nr + 0.5 * dlong + df_r};
  for (double& f : w.fz) f = std::max(f, 0.0);

  // Open differential: equal force, limited by the wheel with less grip.
  const double grip = std::min(contacts_.Mu(kRearLeft) * w.fz[kRearLeft],
                               contacts_.Mu(kRearRight) * w.fz[kRearRight]);
  const double each = Clamp(0.5 * fd, -grip, grip);
  w.fx_w = {0.0, 0.0, each, each};

  for (int i = 0; i < 4; ++i) {
    const WheelSlip s = ComputeWheelSlip(u, v, r, w.x[i], w.y[i], w.delta[i]);
    w.u_w[i] = s.u_w;
    const TyreParams& tp = i < 2 ? p_.front_tyre : p_.rear_tyre;
    const double cap = LateralCapacity(contacts_.Mu(i), w.fz[i], w.fx_w[i]);
    w.fy_w[i] = LateralTyreForce(p_.tyre_model, s.alpha,
                                 tp.cornering_stiffness_n_per_rad, cap);
    const BodyForce bf =
        WheelForceOnBody(w.fx_w[i], w.fy_w[i], w.delta[i], w.x[i], w.y[i]);
    w.sum_fx += bf.fx;
    w.sum_fy += bf.fy;
    w.sum_mz += bf.mz;
  }
  return w;
}

void FourWheelVehicle::Derivatives(double /*t_s*/, const double* x,
                                   double* xd) const {
  const Wheels w = ComputeWheels(x);
  const MassProperties& mp = w.mass;
  const double M = mp.mass_kg, H = mp.height_m, L = p_.wheelbase_m;
  const double u = x[kU], v = x[kV], r = x[kR], yaw = x[kYaw];
  const double phi = x[kRoll], phid = x[kRollRate];

  const double phidd =
      (H * w.sum_fy -
       (p_.roll_stiffness_nm_per_rad - M * kGravity * H) * phi -
       p_.roll_damping_nms_per_rad * phid) /
      mp.roll_inertia_kg_m2;
  const double u_dyn = v * r + w.sum_fx / M;
  const double v_dyn = -u * r + w.sum_fy / M + H * phidd;
  const double r_dyn = w.sum_mz / mp.yaw_inertia_kg_m2;

  const double r_kin = u * std::tan(x[kSteer]) / L;
  const double v_kin = mp.b_m * r_kin;
  const double u_kin = (w.fx_w[kRearLeft] + w.fx_w[kRearRight]) / M;
  const double bw = BlendWeight(std::fabs(u), p_.blend_low_mps, p_.blend_high_mps);
  const double tk = p_.kinematic_relaxation_s;

  // The CG moves in the body as fodder leaves: b' = m_p' (x_p - x_cg) / M
  // along the heading, so that the body (its axles) stays where it is.
  const double q = std::max(u_.dispense_rate_kgps, 0.0);
  const double mp_rate = -q * std::min(1.0, std::max(x[kPayload], 0.0) / 0.01);
  const double b_rate = mp_rate * (p_.payload_cg_x_m - mp.b_m) / M;
  xd[kX] = u * std::cos(yaw) - v * std::sin(yaw) + b_rate * std::cos(yaw);
  xd[kY] = u * std::sin(yaw) + v * std::cos(yaw) + b_rate * std::sin(yaw);
  xd[kYaw] = r;
  xd[kU] = bw * u_dyn + (1.0 - bw) * u_kin;
  xd[kV] = bw * v_dyn + (1.0 - bw) * (v_kin - v) / tk;
  xd[kR] = bw * r_dyn + (1.0 - bw) * (r_kin - r) / tk;
  xd[kRoll] = phid;
  xd[kRollRate] = phidd;
  xd[kSteer] = SteerRate(p_.steering, u_.steer_cmd_rad, x[kSteer]);
  xd[kPayload] = mp_rate;
  for (int i = 0; i < 4; ++i) {
    const TyreParams& tp = i < 2 ? p_.front_tyre : p_.rear_tyre;
    xd[kWheelFL + i] = w.u_w[i] / EffectiveRollingRadius(tp, w.fz[i]);
  }
  xd[kDistance] = std::hypot(u, v);
  xd[kDriveForce] = p_.drive.mode == DriveMode::kTorque
                        ? DriveForceRate(p_.drive, u_.drive_torque_cmd_nm,
                                         p_.rear_tyre.unloaded_radius_m, M,
                                         x[kDriveForce])
                        : 0.0;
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
  for (int i = 0; i < 4; ++i) {
    const TyreParams& tp = i < 2 ? p_.front_tyre : p_.rear_tyre;
    y->wheel_angle_rad[i] = x[kWheelFL + i];
    y->wheel_load_n[i] = w.fz[i];
    y->wheel_radius_m[i] = EffectiveRollingRadius(tp, w.fz[i]);
    y->wheel_mu[i] = contacts_.Mu(i);
  }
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
