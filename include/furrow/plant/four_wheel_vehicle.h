#pragma once
/// @file
/// Four-wheel vehicle with roll, load transfer and a changing payload (the
/// thesis' mink-feeding robot, ch. 2 "Animal Feeding System"): front steer
/// with equal left and right angles (trapezoid steering) or Ackermann
/// angles, rear drive through an open differential.
///
/// Reference point: the current CG (it moves as the payload changes).
/// Chassis point (PlantOutputs::chassis_x_m, ReferencePose): the body point
/// that is the CG at the initial payload, b(0) ahead of the rear axle:
///   chassis = CG - (b(t) - b(0)) (cos yaw, sin yaw).
/// It is fixed in the body, so the sensors (tag readers, camera, GNSS
/// antenna), the arms' mount and the collision shapes are placed from it:
/// otherwise a dual-tag pass would measure R (1 + b'/u) instead of R.
/// States x = [x, y, yaw, u, v, r, roll, roll_rate, steer, payload_kg,
///             wheel angle FL, FR, RL, RR, distance, drive force (torque
///             mode; else 0)].
/// Inputs: Controlled::speed_cmd_mps (or drive_torque_cmd_nm in torque
/// mode), steer_cmd_rad, dispense_rate_kgps.
///
/// Mass properties, with the payload a point mass m_p at (x_p, z_p) (x from
/// the rear axle, z above ground) and the empty vehicle m_0 at (x_0, h_0):
///   M = m_0 + m_p,  x_cg = (m_0 x_0 + m_p x_p) / M,  b = x_cg,  a = L - b,
///   H = (m_0 h_0 + m_p z_p) / M,
///   I_z = I_z0 + m_0 (x_0 - x_cg)^2 + m_p (x_p - x_cg)^2,
///   I_roll = I_x0 + m_0 (h_0 - H)^2 + m_p (z_p - H)^2
/// (about the CG: with the lateral equation written for the CG's
/// acceleration below, this is the inertia the roll equation takes).
/// Payload: m_p' = -q min(1, m_p/eps) with q = dispense_rate_kgps >= 0 and
/// eps = 0.01 kg (the tank cannot go below empty). As fodder leaves, the CG
/// moves in the body by b' = m_p' (x_p - x_cg) / M; the position rates carry
/// that term along the heading, so the axles do not move while parked.
/// Roll (thesis eq. dd_roll_calc, with + roll = right side down, ISO 8855):
///   I_roll phi'' = H sum(F_y) - (K_r - M g H) phi - C_r phi'
/// Motion (thesis eqs. d_u_calc, d_v_calc, dd_yaw_calc, in body axes):
///   M (u' - v r) = sum(F_x),   M (v' + u r - H phi'') = sum(F_y),
///   I_z r' = sum(x_i F_y,i - y_i F_x,i)
/// Wheel loads: static axle loads M g b / L (front) and M g a / L (rear)
/// shared left/right; longitudinal transfer H F_d / L from front to rear
/// under the drive force F_d; the roll moment the suspension reacts,
/// M_roll = K_r phi + C_r phi', shared between the axles in proportion to
/// their static loads and balanced on each by a load difference across its
/// track, dF = share M_roll / T_axle, to the right side. The loads sum to
/// M g, and their moment about the centre line equals M_roll.
/// Tyres: per wheel, wheel_contact.h slip and the linear or Fiala law, with
/// the friction ellipse on the driven wheels. The open differential gives
/// both rear wheels the same drive force F_d / 2, limited by the wheel with
/// less grip: |F| <= min(mu_RL N_RL, mu_RR N_RR).
/// Steering: equal angles d on both front wheels, or Ackermann:
///   tan d_L = L tan d / (L - (T_f/2) tan d),
///   tan d_R = L tan d / (L + (T_f/2) tan d)
/// (with atan2, so the inner wheel stays right past 90 degrees).
/// Wheels turn at u_w / R_e(Fz_i) (tyre.h), so a heavier load, a smaller
/// radius and more revolutions per metre.
/// Low-speed blend as in DynamicBicycle (kinematic v, r at the CG).

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "furrow/core/scalar.h"
#include "furrow/plant/actuators.h"
#include "furrow/plant/dynamic_bicycle.h"
#include "furrow/plant/plant.h"
#include "furrow/plant/terrain.h"
#include "furrow/plant/tyre.h"
#include "furrow/plant/wheel_contact.h"

namespace furrow {

/// Parameters of FourWheelVehicle (the empty vehicle and its payload).
struct FourWheelParams {
  double mass_kg = 350.0;            ///< m_0, empty, > 0.
  double cg_x_m = 0.5;               ///< x_0, empty CG ahead of rear axle.
  double cg_height_m = 0.45;         ///< h_0, empty CG height.
  double yaw_inertia_kg_m2 = 150.0;  ///< I_z0 about the empty CG.
  double roll_inertia_kg_m2 = 40.0;  ///< I_x0 about the empty CG.
  double wheelbase_m = 1.2;          ///< L.
  double front_track_m = 0.8;        ///< T_f.
  double rear_track_m = 0.8;         ///< T_r.
  TyreParams front_tyre;
  TyreParams rear_tyre;
  TyreModel tyre_model = TyreModel::kFiala;
  FrictionMap terrain{0.7};
  double roll_stiffness_nm_per_rad = 60000.0;  ///< K_r, > M g H.
  double roll_damping_nms_per_rad = 3000.0;    ///< C_r, >= 0.
  double payload_max_kg = 600.0;     ///< Tank capacity.
  double payload_initial_kg = 0.0;   ///< In [0, max].
  double payload_cg_x_m = 0.6;       ///< x_p ahead of rear axle.
  double payload_cg_z_m = 0.6;       ///< z_p above ground.
  bool ackermann = false;            ///< Ackermann angles, else equal.
  SteeringParams steering;
  DriveParams drive;
  double blend_low_mps = 0.05;
  double blend_high_mps = 0.15;
  double kinematic_relaxation_s = 0.05;
  Pose2 initial_pose;                ///< CG pose.
  double initial_speed_mps = 0.0;
  double initial_steer_rad = 0.0;

  bool IsValid(std::string* error) const;
};

/// Mass properties for a payload mass (file comment), in scalar type T.
template <typename T>
struct MassPropertiesT {
  T mass_kg, a_m, b_m, height_m, yaw_inertia_kg_m2, roll_inertia_kg_m2;
};
/// Mass properties for a payload mass.
using MassProperties = MassPropertiesT<double>;

/// The four-wheel plant; see the file comment for its equations.
class FourWheelVehicle final : public Plant {
 public:
  enum StateIndex {
    kX = 0, kY, kYaw, kU, kV, kR, kRoll, kRollRate, kSteer, kPayload,
    kWheelFL, kWheelFR, kWheelRL, kWheelRR, kDistance, kDriveForce,
    kNumStates
  };

  /// Throws ArgumentError if params are invalid.
  explicit FourWheelVehicle(const FourWheelParams& params);

  int num_states() const override { return kNumStates; }
  void InitialState(double* x) const override;
  void SetInputs(const Controlled& u) override { u_ = u; }
  /// Writes x' = f(x, u) (the file comment's equations) for the held inputs
  /// and the current friction modes.
  void Derivatives(double /*t_s*/, const double* x,
                   double* xdot) const override {
    DerivativesT(x, xdot);
  }
  /// The right-hand side f(x, u) in scalar type T (double, or an
  /// automatic-differentiation type for Jacobian(); core/scalar.h), for the
  /// held inputs and the current friction modes.
  template <typename T>
  void DerivativesT(const T* x, T* xdot) const;
  /// Writes df/dx at x (column-major, jac[i + j * kNumStates]) by
  /// forward-mode automatic differentiation of DerivativesT; returns true.
  /// At rest the distance rate hypot(u, v) and the slip angles contribute 0;
  /// clamps, min() and max() contribute their active branch.
  bool Jacobian(double t_s, const double* x, double* jac) const override;
  void Outputs(double t_s, const double* x, PlantOutputs* y) const override;
  int num_roots() const override { return contacts_.num_roots(); }
  void Roots(double t_s, const double* x, double* g) const override;
  bool UpdateModes(double t_s, const double* x) override;
  /// The chassis point's pose (file comment), not the CG's: what the
  /// sensors' root functions take.
  Pose2 ReferencePose(const double* x) const override;

  const FourWheelParams& params() const { return p_; }
  /// b(0): the chassis point's distance ahead of the rear axle (the CG's at
  /// the initial payload).
  double chassis_to_rear_m() const { return b0_m_; }
  /// Mass properties with payload m_p (negative counts as 0).
  MassProperties Mass(double payload_kg) const { return MassT(payload_kg); }
  /// Mass in scalar type T.
  template <typename T>
  MassPropertiesT<T> MassT(const T& payload_kg) const;

  /// Per-wheel quantities at a state (WheelIndex order), for outputs/tests,
  /// in scalar type T.
  template <typename T>
  struct WheelsT {
    std::array<T, 4> fz{}, fx_w{}, fy_w{}, delta{}, u_w{}, x{}, y{};
    T sum_fx = T(0.0), sum_fy = T(0.0), sum_mz = T(0.0),
      drive_force = T(0.0);
    MassPropertiesT<T> mass{};
  };
  /// Per-wheel quantities at a state (WheelIndex order), for outputs/tests.
  using Wheels = WheelsT<double>;
  /// Steer angles, loads, tyre forces and their resultant at state x (the
  /// file comment's equations).
  Wheels ComputeWheels(const double* x) const { return ComputeWheelsT(x); }
  /// ComputeWheels in scalar type T.
  template <typename T>
  WheelsT<T> ComputeWheelsT(const T* x) const;

 private:
  FourWheelParams p_;
  double b0_m_ = 0.0;  // b at the initial payload
  ContactFriction contacts_;  // wheel contact points from the rear axle
  Controlled u_;
};

template <typename T>
MassPropertiesT<T> FourWheelVehicle::MassT(const T& payload_kg) const {
  const T mp = Max(payload_kg, T(0.0));
  MassPropertiesT<T> m;
  const double m0 = p_.mass_kg;
  m.mass_kg = m0 + mp;
  const T xcg = (m0 * p_.cg_x_m + mp * p_.payload_cg_x_m) / m.mass_kg;
  m.b_m = xcg;
  m.a_m = p_.wheelbase_m - xcg;
  m.height_m = (m0 * p_.cg_height_m + mp * p_.payload_cg_z_m) / m.mass_kg;
  const T dx0 = p_.cg_x_m - xcg, dxp = p_.payload_cg_x_m - xcg;
  m.yaw_inertia_kg_m2 = p_.yaw_inertia_kg_m2 + m0 * dx0 * dx0 + mp * dxp * dxp;
  const T dz0 = p_.cg_height_m - m.height_m;
  const T dzp = p_.payload_cg_z_m - m.height_m;
  m.roll_inertia_kg_m2 =
      p_.roll_inertia_kg_m2 + m0 * dz0 * dz0 + mp * dzp * dzp;
  return m;
}

template <typename T>
FourWheelVehicle::WheelsT<T> FourWheelVehicle::ComputeWheelsT(
    const T* x) const {
  using std::tan;
  WheelsT<T> w;
  const MassPropertiesT<T> mp = MassT(x[kPayload]);
  w.mass = mp;
  const T M = mp.mass_kg, a = mp.a_m, b = mp.b_m, H = mp.height_m;
  const double L = p_.wheelbase_m, tf = p_.front_track_m, tr = p_.rear_track_m;
  const T u = x[kU], v = x[kV], r = x[kR];
  const T phi = x[kRoll], phid = x[kRollRate];

  // Steer angles.
  const T d = x[kSteer];
  T dl = d, dr = d;
  if (p_.ackermann && Abs(d) > 1e-12) {
    const T t = tan(d);
    // atan2 keeps the inner wheel's angle right beyond 90 degrees.
    dl = Atan2(T(L * t), T(L - 0.5 * tf * t));
    dr = Atan2(T(L * t), T(L + 0.5 * tf * t));
    if (t < 0.0) {
      dl = -Atan2(T(-L * t), T(L - 0.5 * tf * t));
      dr = -Atan2(T(-L * t), T(L + 0.5 * tf * t));
    }
  }
  w.delta = {dl, dr, T(0.0), T(0.0)};
  w.x = {a, a, T(-b), T(-b)};
  w.y = {T(tf / 2), T(-tf / 2), T(tr / 2), T(-tr / 2)};

  // Loads.
  const T fd = p_.drive.mode == DriveMode::kTorque
                   ? x[kDriveForce]
                   : T(M * DriveAccel(p_.drive, u_.speed_cmd_mps, u));
  w.drive_force = fd;
  const T n = M * kGravity;
  const T nf = n * b / L, nr = n * a / L;
  const T dlong = H * fd / L;
  // The roll moment the suspension reacts, shared between the axles in
  // proportion to their static loads; each axle's share is balanced by a
  // load difference across its own track: dF_axle = share M_roll / T_axle
  // (more load on the right when the body rolls right).
  const T m_roll = p_.roll_stiffness_nm_per_rad * phi +
                   p_.roll_damping_nms_per_rad * phid;
  const T share_f = b / L, share_r = a / L;
  const T df_f = share_f * m_roll / tf, df_r = share_r * m_roll / tr;
  w.fz = {T(0.5 * nf - 0.5 * dlong - df_f), T(0.5 * nf - 0.5 * dlong + df_f),
          T(0.5 * nr + 0.5 * dlong - df_r), T(0.5 * nr + 0.5 * dlong + df_r)};
  for (T& f : w.fz) f = Max(f, T(0.0));

  // Open differential: equal force, limited by the wheel with less grip.
  const T grip = Min(T(contacts_.Mu(kRearLeft) * w.fz[kRearLeft]),
                     T(contacts_.Mu(kRearRight) * w.fz[kRearRight]));
  const T each = Clamp(T(0.5 * fd), -grip, grip);
  w.fx_w = {T(0.0), T(0.0), each, each};

  for (int i = 0; i < 4; ++i) {
    const WheelSlipT<T> s =
        ComputeWheelSlip(u, v, r, w.x[i], w.y[i], w.delta[i]);
    w.u_w[i] = s.u_w;
    const TyreParams& tp = i < 2 ? p_.front_tyre : p_.rear_tyre;
    const T cap = LateralCapacity(contacts_.Mu(i), w.fz[i], w.fx_w[i]);
    w.fy_w[i] = LateralTyreForce(p_.tyre_model, s.alpha,
                                 tp.cornering_stiffness_n_per_rad, cap);
    const BodyForceT<T> bf =
        WheelForceOnBody(w.fx_w[i], w.fy_w[i], w.delta[i], w.x[i], w.y[i]);
    w.sum_fx += bf.fx;
    w.sum_fy += bf.fy;
    w.sum_mz += bf.mz;
  }
  return w;
}

template <typename T>
void FourWheelVehicle::DerivativesT(const T* x, T* xd) const {
  using std::cos;
  using std::sin;
  using std::tan;
  const WheelsT<T> w = ComputeWheelsT(x);
  const MassPropertiesT<T>& mp = w.mass;
  const T M = mp.mass_kg, H = mp.height_m;
  const double L = p_.wheelbase_m;
  const T u = x[kU], v = x[kV], r = x[kR], yaw = x[kYaw];
  const T phi = x[kRoll], phid = x[kRollRate];

  const T phidd =
      (H * w.sum_fy -
       (p_.roll_stiffness_nm_per_rad - M * kGravity * H) * phi -
       p_.roll_damping_nms_per_rad * phid) /
      mp.roll_inertia_kg_m2;
  const T u_dyn = v * r + w.sum_fx / M;
  const T v_dyn = -u * r + w.sum_fy / M + H * phidd;
  const T r_dyn = w.sum_mz / mp.yaw_inertia_kg_m2;

  const T r_kin = u * tan(x[kSteer]) / L;
  const T v_kin = mp.b_m * r_kin;
  const T u_kin = (w.fx_w[kRearLeft] + w.fx_w[kRearRight]) / M;
  const T bw = BlendWeight(Abs(u), p_.blend_low_mps, p_.blend_high_mps);
  const double tk = p_.kinematic_relaxation_s;

  // The CG moves in the body as fodder leaves: b' = m_p' (x_p - x_cg) / M
  // along the heading, so that the body (its axles) stays where it is.
  const double q = std::max(u_.dispense_rate_kgps, 0.0);
  const T mp_rate = -q * Min(T(1.0), T(Max(x[kPayload], T(0.0)) / 0.01));
  const T b_rate = mp_rate * (p_.payload_cg_x_m - mp.b_m) / M;
  xd[kX] = u * cos(yaw) - v * sin(yaw) + b_rate * cos(yaw);
  xd[kY] = u * sin(yaw) + v * cos(yaw) + b_rate * sin(yaw);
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
  xd[kDistance] = Hypot(u, v);
  xd[kDriveForce] = p_.drive.mode == DriveMode::kTorque
                        ? DriveForceRate(p_.drive, u_.drive_torque_cmd_nm,
                                         p_.rear_tyre.unloaded_radius_m, M,
                                         x[kDriveForce])
                        : T(0.0);
}

}  // namespace furrow
