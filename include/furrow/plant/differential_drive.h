#pragma once
/// @file
/// Differential (skid) steering: a vehicle with no steered wheels, turned by
/// driving its left and right sides at different speeds; its wheels must
/// slide sideways to turn, which lateral skid friction resists.
///
/// Reference point: the CG, at the centre of the wheel pattern in y and at
/// x = 0 of the wheels' positions x_i (given relative to the CG).
/// States x = [x, y, yaw, u, v, r, s_L, s_R, wheel angle L, wheel angle R,
///             distance], s_L and s_R the left and right wheel surface speeds.
/// Inputs: Controlled::left_speed_cmd_mps and right_speed_cmd_mps; or, in
/// speed-and-steer mode, speed_cmd_mps and steer_cmd_rad mapped through a
/// virtual wheelbase L_v to a yaw-rate demand w = u tan(steer) / L_v and
///   s_L,c = u - w T / 2,   s_R,c = u + w T / 2.
/// Wheel speed servos: s' = clamp((clamp(s_c, -s_max, s_max) - s) / tau,
/// -a_max, a_max).
/// Contact forces per wheel i (side speed s_i, contact velocity (c_x, c_y)
/// from wheel_contact.h, load N_i static with the CG at the pattern centre):
///   F_x,i = mu N_i sat((s_i - c_x) / v_s),   F_y,i = -mu_lat N_i sat(c_y / v_s)
/// a regularised Coulomb law (sat = clamp to [-1, 1]; v_s = slip_speed_mps).
/// Motion: m (u' - v r) = sum F_x,  m (v' + u r) = sum F_y,
///         I_z r' = sum (x_i F_y,i - y_i F_x,i).
/// Without lateral resistance and slip the body moves as the ideal
/// differential drive: u = (s_L + s_R) / 2, r = (s_R - s_L) / T.
/// Wheel angles: theta' = s / R for each side.

#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "furrow/core/geometry.h"
#include "furrow/core/scalar.h"
#include "furrow/plant/actuators.h"
#include "furrow/plant/dynamic_bicycle.h"
#include "furrow/plant/plant.h"
#include "furrow/plant/terrain.h"
#include "furrow/plant/wheel_contact.h"

namespace furrow {

/// Parameters of DifferentialDrive.
struct DifferentialDriveParams {
  double mass_kg = 50.0;             ///< m, > 0.
  double yaw_inertia_kg_m2 = 3.0;    ///< I_z about the CG, > 0.
  double track_m = 0.5;              ///< T, > 0.
  /// Wheel x positions relative to the CG on each side (one entry per axle;
  /// {0} for a two-wheel robot on casters, {+l/2, -l/2} for skid steer).
  std::vector<double> wheel_x_m{0.3, -0.3};
  double wheel_radius_m = 0.15;      ///< R, > 0.
  FrictionMap terrain{0.8};          ///< Longitudinal friction mu.
  double lateral_friction = 0.6;     ///< mu_lat, >= 0.
  double slip_speed_mps = 0.05;      ///< v_s, > 0.
  DriveParams drive;                 ///< Per-side servo (max speed, lag,
                                     ///< max acceleration).
  bool speed_steer_commands = false; ///< Map speed and steer to the sides.
  double virtual_wheelbase_m = 0.5;  ///< L_v for that mapping.
  Pose2 initial_pose;
  double initial_speed_mps = 0.0;

  bool IsValid(std::string* error) const;
};

/// The differential-drive plant; see the file comment for its equations.
class DifferentialDrive final : public Plant {
 public:
  enum StateIndex {
    kX = 0, kY, kYaw, kU, kV, kR, kSpeedL, kSpeedR, kWheelL, kWheelR,
    kDistance, kNumStates
  };

  explicit DifferentialDrive(const DifferentialDriveParams& params);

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
  /// At rest the distance rate hypot(u, v) contributes 0; the saturations
  /// contribute their active branch.
  bool Jacobian(double t_s, const double* x, double* jac) const override;
  void Outputs(double t_s, const double* x, PlantOutputs* y) const override;
  int num_roots() const override { return contacts_.num_roots(); }
  void Roots(double t_s, const double* x, double* g) const override;
  bool UpdateModes(double t_s, const double* x) override;

  const DifferentialDriveParams& params() const { return p_; }
  /// Left and right side speed demands for the held inputs.
  void SideCommands(double* left, double* right) const;

 private:
  DifferentialDriveParams p_;
  ContactFriction contacts_;  // per wheel: left wheels then right wheels
  Controlled u_;
};

template <typename T>
void DifferentialDrive::DerivativesT(const T* x, T* xd) const {
  using std::cos;
  using std::sin;
  const T u = x[kU], v = x[kV], r = x[kR], yaw = x[kYaw];
  const std::size_t n_axle = p_.wheel_x_m.size();
  const double n_each =
      p_.mass_kg * kGravity / static_cast<double>(2 * n_axle);
  T fx(0.0), fy(0.0), mz(0.0);
  for (std::size_t side = 0; side < 2; ++side) {
    const T s = x[side == 0 ? kSpeedL : kSpeedR];
    const double yi = side == 0 ? p_.track_m / 2 : -p_.track_m / 2;
    for (std::size_t k = 0; k < n_axle; ++k) {
      const double xi = p_.wheel_x_m[k];
      const WheelSlipT<T> c = ComputeWheelSlip(u, v, r, xi, yi, T(0.0));
      const double mu = contacts_.Mu(side * n_axle + k);
      const T f_long = mu * n_each *
                       Clamp(T((s - c.u_w) / p_.slip_speed_mps), -1.0, 1.0);
      const T f_lat = -p_.lateral_friction * n_each *
                      Clamp(T(c.v_w / p_.slip_speed_mps), -1.0, 1.0);
      fx += f_long;
      fy += f_lat;
      mz += xi * f_lat - yi * f_long;
    }
  }
  double cl = 0.0, cr = 0.0;
  SideCommands(&cl, &cr);
  xd[kX] = u * cos(yaw) - v * sin(yaw);
  xd[kY] = u * sin(yaw) + v * cos(yaw);
  xd[kYaw] = r;
  xd[kU] = v * r + fx / p_.mass_kg;
  xd[kV] = -u * r + fy / p_.mass_kg;
  xd[kR] = mz / p_.yaw_inertia_kg_m2;
  xd[kSpeedL] = DriveAccel(p_.drive, cl, x[kSpeedL]);
  xd[kSpeedR] = DriveAccel(p_.drive, cr, x[kSpeedR]);
  xd[kWheelL] = x[kSpeedL] / p_.wheel_radius_m;
  xd[kWheelR] = x[kSpeedR] / p_.wheel_radius_m;
  xd[kDistance] = Hypot(u, v);
}

}  // namespace furrow
