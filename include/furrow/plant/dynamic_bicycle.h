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

#include <string>

#include "furrow/core/geometry.h"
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
  void Derivatives(double t_s, const double* x, double* xdot) const override;
  void Outputs(double t_s, const double* x, PlantOutputs* y) const override;
  int num_roots() const override { return contacts_.num_roots(); }
  void Roots(double t_s, const double* x, double* g) const override;
  bool UpdateModes(double t_s, const double* x) override;

  const DynamicBicycleParams& params() const { return p_; }

  /// Internal quantities at a state, for outputs and tests.
  struct Forces {
    double n_front = 0, n_rear = 0;      // axle loads, N
    double fx_front = 0, fx_rear = 0;    // wheel-frame longitudinal, N
    double fy_front = 0, fy_rear = 0;    // wheel-frame lateral, N
    double alpha_front = 0, alpha_rear = 0;
    double u_w_front = 0, u_w_rear = 0;
    double drive_accel = 0;              // servo demand, m/s^2
    double weight = 0;                   // blend weight w
  };
  Forces ComputeForces(const double* x) const;

 private:
  DynamicBicycleParams p_;
  ContactFriction contacts_;  // 0: front axle centre, 1: rear axle centre
  Controlled u_;
};

}  // namespace furrow
