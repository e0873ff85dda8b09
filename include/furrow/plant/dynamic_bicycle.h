#pragma once
/// @file
/// Dynamic bicycle, 3 DOF (longitudinal, lateral, yaw) at the centre of
/// gravity (thesis ch. 2, "CT modelling"; Rajamani, Vehicle Dynamics and
/// Control, ch. 2): the two wheels of an axle are lumped into one.
///
/// Reference point: the CG. Geometry: wheelbase L, CG at a = a0 + dcg behind
/// the front axle (the thesis' backward CG shift dcg) and b = L - a ahead of
/// the rear one, CG height h.
/// States x = [x, y, yaw, u, v, r, steer, distance, front wheel angle,
///             rear wheel angle, drive force (torque mode; else 0)].
/// Inputs: Controlled::speed_cmd_mps (or drive_torque_cmd_nm in torque
/// mode), Controlled::steer_cmd_rad.
///
/// Axle loads (static, plus longitudinal transfer from the drive force):
///   N = m g,  dN = h F_d / L,  N_f = (b / L) N - dN,  N_r = (a / L) N + dN.
/// Drive: the speed servo's force F_d = m DriveAccel(u_c, u), or in torque
/// mode the lagged force state (actuators.h), acts on the driven axle (the
/// one not steered), limited by traction |F_x| <= mu N_driven.
/// Tyres: front wheel at (a, 0), rear at (-b, 0); slip angles and forces by
/// wheel_contact.h; lateral force by the linear or Fiala law with the
/// axle's cornering stiffness (tyres per axle times per-tyre C) and the
/// friction-ellipse capacity. Equations of motion:
///   m (u' - v r) = F_x,f + F_x,r,   m (v' + u r) = F_y,f + F_y,r,
///   I_z r' = a F_y,f - b F_y,r      (body-frame forces, F_y,f = F_yw cos d)
///   x' = u cos(yaw) - v sin(yaw),   y' = u sin(yaw) + v cos(yaw),  yaw' = r.
/// Low speed: slip angles are undefined at u = 0, so below blend_high the
/// lateral states relax towards the kinematic bicycle's values
///   r_k = u (tan d_f - tan d_r) / L,   v_k = b r_k + u tan d_r
/// with time constant tau_k, blended with the dynamic derivatives by a C1
/// weight w(|u|) (0 below blend_low, 1 above blend_high). The state never
/// jumps; only its derivative is blended. Set blend_low = blend_high = 0 to
/// switch the blending off.
/// Wheels: each axle's wheel turns at u_w / R_e(N_axle / tyres per axle).

#include <cmath>
#include <string>

#include "furrow/core/geometry.h"
#include "furrow/core/scalar.h"
#include "furrow/plant/actuators.h"
#include "furrow/plant/kinematic_bicycle.h"
#include "furrow/plant/plant.h"
#include "furrow/plant/terrain.h"
#include "furrow/plant/tyre.h"
#include "furrow/plant/wheel_contact.h"

namespace furrow {

/// Standard gravity, m/s^2.
inline constexpr double kGravity = 9.80665;

/// Parameters of DynamicBicycle.
struct DynamicBicycleParams {
  SteerAxle steer_axle = SteerAxle::kFront;  ///< Steered axle; the other
                                             ///< one is driven.
  double mass_kg = 250.0;             ///< m, > 0.
  double yaw_inertia_kg_m2 = 120.0;   ///< I_z about the CG, > 0.
  double wheelbase_m = 1.2;           ///< L, > 0.
  double cg_to_front_m = 0.6;         ///< a0, in (0, L).
  double cg_shift_back_m = 0.0;       ///< dcg: a = a0 + dcg, in (0, L).
  double cg_height_m = 0.4;           ///< h, >= 0.
  TyreParams front_tyre;              ///< Per tyre.
  TyreParams rear_tyre;               ///< Per tyre.
  int tyres_per_axle = 2;             ///< 1 or 2.
  TyreModel tyre_model = TyreModel::kFiala;
  FrictionMap terrain{0.7};           ///< Surface friction.
  SteeringParams steering;
  DriveParams drive;
  double blend_low_mps = 0.3;         ///< Below: kinematic.
  double blend_high_mps = 0.6;        ///< Above: dynamic.
  double kinematic_relaxation_s = 0.05;  ///< tau_k, > 0.
  Pose2 initial_pose;                 ///< CG pose.
  double initial_speed_mps = 0.0;
  double initial_steer_rad = 0.0;

  double a_m() const { return cg_to_front_m + cg_shift_back_m; }
  double b_m() const { return wheelbase_m - a_m(); }
  bool IsValid(std::string* error) const;
};

/// The dynamic bicycle plant; see the file comment for its equations.
class DynamicBicycle final : public Plant {
 public:
  enum StateIndex {
    kX = 0, kY, kYaw, kU, kV, kR, kSteer, kDistance, kFrontWheel, kRearWheel,
    kDriveForce, kNumStates
  };

  /// Throws ArgumentError if params are invalid.
  explicit DynamicBicycle(const DynamicBicycleParams& params);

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
  /// clamps and max() contribute their active branch.
  bool Jacobian(double t_s, const double* x, double* jac) const override;
  void Outputs(double t_s, const double* x, PlantOutputs* y) const override;
  int num_roots() const override { return contacts_.num_roots(); }
  void Roots(double t_s, const double* x, double* g) const override;
  bool UpdateModes(double t_s, const double* x) override;

  const DynamicBicycleParams& params() const { return p_; }

  /// Internal quantities at a state, for outputs and tests, in scalar T.
  template <typename T>
  struct ForcesT {
    T n_front = T(0.0), n_rear = T(0.0);    // axle loads, N
    T fx_front = T(0.0), fx_rear = T(0.0);  // wheel-frame longitudinal, N
    T fy_front = T(0.0), fy_rear = T(0.0);  // wheel-frame lateral, N
    T alpha_front = T(0.0), alpha_rear = T(0.0);
    T u_w_front = T(0.0), u_w_rear = T(0.0);
    T drive_accel = T(0.0);                 // servo demand, m/s^2
    T weight = T(0.0);                      // blend weight w
  };
  /// Internal quantities at a state, for outputs and tests.
  using Forces = ForcesT<double>;
  /// Axle loads, tyre forces, slip angles, drive demand and blend weight at
  /// state x (the file comment's equations).
  Forces ComputeForces(const double* x) const { return ComputeForcesT(x); }
  /// ComputeForces in scalar type T.
  template <typename T>
  ForcesT<T> ComputeForcesT(const T* x) const;

  /// Cosine, sine and tangent of the front and rear road-wheel angles (the
  /// axle not steered has exactly 1, 0, 0: the values cos, sin and tan
  /// return at 0). The right-hand side needs them twice; computed once.
  template <typename T>
  struct SteerTrigT {
    T cf = T(1.0), sf = T(0.0), tf = T(0.0);
    T cr = T(1.0), sr = T(0.0), tr = T(0.0);
  };
  template <typename T>
  SteerTrigT<T> SteerTrig(const T* x) const;
  /// ComputeForcesT with the steer trigonometry given.
  template <typename T>
  ForcesT<T> ComputeForcesT(const T* x, const SteerTrigT<T>& trig) const;

 private:
  DynamicBicycleParams p_;
  ContactFriction contacts_;  // 0: front axle centre, 1: rear axle centre
  Controlled u_;
};

template <typename T>
DynamicBicycle::SteerTrigT<T> DynamicBicycle::SteerTrig(const T* x) const {
  using std::cos;
  using std::sin;
  using std::tan;
  SteerTrigT<T> t;
  const T& d = x[kSteer];
  if (p_.steer_axle == SteerAxle::kFront) {
    t.cf = cos(d);
    t.sf = sin(d);
    t.tf = tan(d);
  } else {
    t.cr = cos(d);
    t.sr = sin(d);
    t.tr = tan(d);
  }
  return t;
}

template <typename T>
DynamicBicycle::ForcesT<T> DynamicBicycle::ComputeForcesT(const T* x) const {
  return ComputeForcesT(x, SteerTrig(x));
}

template <typename T>
DynamicBicycle::ForcesT<T> DynamicBicycle::ComputeForcesT(
    const T* x, const SteerTrigT<T>& trig) const {
  ForcesT<T> f;
  const double a = p_.a_m(), b = p_.b_m(), L = p_.wheelbase_m;
  const double m = p_.mass_kg;
  const bool front_steer = p_.steer_axle == SteerAxle::kFront;
  const T u = x[kU], v = x[kV], r = x[kR];

  if (p_.drive.mode == DriveMode::kTorque) {
    f.drive_accel = x[kDriveForce] / m;
  } else {
    f.drive_accel = DriveAccel(p_.drive, u_.speed_cmd_mps, u);
  }
  const T fd = m * f.drive_accel;
  const double n = m * kGravity;
  const T dn = p_.cg_height_m * fd / L;
  f.n_front = Max(T(n * b / L - dn), T(0.0));
  f.n_rear = Max(T(n * a / L + dn), T(0.0));
  const double mu_f = contacts_.Mu(0), mu_r = contacts_.Mu(1);
  // The driven axle is the one not steered.
  if (front_steer) {
    f.fx_rear = Clamp(fd, -mu_r * f.n_rear, mu_r * f.n_rear);
  } else {
    f.fx_front = Clamp(fd, -mu_f * f.n_front, mu_f * f.n_front);
  }
  const WheelSlipT<T> sf =
      ComputeWheelSlipCS(u, v, r, a, 0.0, trig.cf, trig.sf);
  const WheelSlipT<T> sr =
      ComputeWheelSlipCS(u, v, r, -b, 0.0, trig.cr, trig.sr);
  f.alpha_front = sf.alpha;
  f.alpha_rear = sr.alpha;
  f.u_w_front = sf.u_w;
  f.u_w_rear = sr.u_w;
  const double k = static_cast<double>(p_.tyres_per_axle);
  f.fy_front = LateralTyreForce(p_.tyre_model, sf.alpha,
                                k * p_.front_tyre.cornering_stiffness_n_per_rad,
                                LateralCapacity(mu_f, f.n_front, f.fx_front));
  f.fy_rear = LateralTyreForce(p_.tyre_model, sr.alpha,
                               k * p_.rear_tyre.cornering_stiffness_n_per_rad,
                               LateralCapacity(mu_r, f.n_rear, f.fx_rear));
  f.weight = BlendWeight(Abs(u), p_.blend_low_mps, p_.blend_high_mps);
  return f;
}

template <typename T>
void DynamicBicycle::DerivativesT(const T* x, T* xd) const {
  using std::cos;
  using std::sin;
  const SteerTrigT<T> trig = SteerTrig(x);
  const ForcesT<T> f = ComputeForcesT(x, trig);
  const double a = p_.a_m(), b = p_.b_m(), L = p_.wheelbase_m;
  const double m = p_.mass_kg;
  const bool front_steer = p_.steer_axle == SteerAxle::kFront;
  const T d = x[kSteer];
  const T u = x[kU], v = x[kV], r = x[kR], yaw = x[kYaw];

  const BodyForceT<T> bf =
      WheelForceOnBodyCS(f.fx_front, f.fy_front, trig.cf, trig.sf, a, 0.0);
  const BodyForceT<T> br =
      WheelForceOnBodyCS(f.fx_rear, f.fy_rear, trig.cr, trig.sr, -b, 0.0);
  const T u_dyn = v * r + (bf.fx + br.fx) / m;
  const T v_dyn = -u * r + (bf.fy + br.fy) / m;
  const T r_dyn = (bf.mz + br.mz) / p_.yaw_inertia_kg_m2;

  const T r_kin = u * (trig.tf - trig.tr) / L;
  const T v_kin = b * r_kin + u * trig.tr;
  const T u_kin = (f.fx_front + f.fx_rear) / m;
  const T w = f.weight;
  const double tk = p_.kinematic_relaxation_s;

  const T cy = cos(yaw), sy = sin(yaw);
  xd[kX] = u * cy - v * sy;
  xd[kY] = u * sy + v * cy;
  xd[kYaw] = r;
  xd[kU] = w * u_dyn + (1.0 - w) * u_kin;
  xd[kV] = w * v_dyn + (1.0 - w) * (v_kin - v) / tk;
  xd[kR] = w * r_dyn + (1.0 - w) * (r_kin - r) / tk;
  xd[kSteer] = SteerRate(p_.steering, u_.steer_cmd_rad, d);
  xd[kDistance] = Hypot(u, v);
  const double k = static_cast<double>(p_.tyres_per_axle);
  xd[kFrontWheel] =
      f.u_w_front / EffectiveRollingRadius(p_.front_tyre, T(f.n_front / k));
  xd[kRearWheel] =
      f.u_w_rear / EffectiveRollingRadius(p_.rear_tyre, T(f.n_rear / k));
  const double r_drive = front_steer ? p_.rear_tyre.unloaded_radius_m
                                     : p_.front_tyre.unloaded_radius_m;
  xd[kDriveForce] = p_.drive.mode == DriveMode::kTorque
                        ? DriveForceRate(p_.drive, u_.drive_torque_cmd_nm,
                                         r_drive, T(m), x[kDriveForce])
                        : T(0.0);
}

}  // namespace furrow
