#pragma once
/// @file
/// Four-wheel vehicle with roll, load transfer and a changing payload (the
/// thesis' mink-feeding robot, ch. 2 "Animal Feeding System"): front steer
/// with equal left and right angles (trapezoid steering) or Ackermann
/// angles, rear drive through an open differential.
///
/// Reference point: the current CG (it moves as the payload changes).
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

#include <string>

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

/// Mass properties for a payload mass.
struct MassProperties {
  double mass_kg, a_m, b_m, height_m, yaw_inertia_kg_m2, roll_inertia_kg_m2;
};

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
  void Derivatives(double t_s, const double* x, double* xdot) const override;
  void Outputs(double t_s, const double* x, PlantOutputs* y) const override;
  int num_roots() const override { return contacts_.num_roots(); }
  void Roots(double t_s, const double* x, double* g) const override;
  bool UpdateModes(double t_s, const double* x) override;

  const FourWheelParams& params() const { return p_; }
  /// Mass properties with payload m_p.
  MassProperties Mass(double payload_kg) const;

  /// Per-wheel quantities at a state (WheelIndex order), for outputs/tests.
  struct Wheels {
    std::array<double, 4> fz{}, fx_w{}, fy_w{}, delta{}, u_w{}, x{}, y{};
    double sum_fx = 0, sum_fy = 0, sum_mz = 0, drive_force = 0;
    MassProperties mass{};
  };
  Wheels ComputeWheels(const double* x) const;

 private:
  FourWheelParams p_;
  ContactFriction contacts_;  // wheel contact points from the rear axle
  Controlled u_;
};

}  // namespace furrow
