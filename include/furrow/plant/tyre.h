#pragma once
/// @file
/// Tyre models: lateral force from slip angle (linear, or the Fiala brush
/// model saturating at the friction limit), the friction ellipse for a
/// driven wheel, and the load-dependent effective rolling radius.
///
/// The laws are templates over the scalar type T of the state-dependent
/// arguments (double, or an automatic-differentiation type; see scalar.h),
/// so the models' right-hand sides can be differentiated exactly.
///
/// Sign convention: slip angle alpha = steer - atan2(v_contact_y, |v_contact_x|)
/// (the angle from the wheel's velocity to its heading), and the lateral
/// force has the sign of alpha: F_y = C alpha for small alpha.

#include <cmath>
#include <string>

#include "furrow/core/angles.h"
#include "furrow/core/scalar.h"

namespace furrow {

/// Which lateral tyre law to use.
enum class TyreModel {
  kLinear,  ///< F_y = C alpha: no saturation (linear vehicle theory).
  kFiala,   ///< Brush model: linear at small slip, F_y -> mu Fz at full slide.
};

/// Parameters of one tyre (per wheel).
struct TyreParams {
  double cornering_stiffness_n_per_rad = 20000.0;  ///< C, dF_y/dalpha at 0.
  double vertical_stiffness_n_per_m = 150000.0;    ///< k_z, dFz/d(deflection).
  double unloaded_radius_m = 0.3;                  ///< R_0.

  bool IsValid(std::string* error) const;
};

/// Lateral force of the Fiala brush tyre (Pacejka, Tyre and Vehicle
/// Dynamics, the brush model with a parabolic pressure distribution):
///   z = tan(alpha), z_sl = 3 F_max / C,
///   |z| < z_sl:  F_y = C z - C^2 |z| z / (3 F_max) + C^3 z^3 / (27 F_max^2)
///   otherwise:   F_y = F_max sign(z)
/// with F_max the available lateral friction force (mu Fz, or less when the
/// tyre also carries a longitudinal force). F_max <= 0 gives 0. alpha is
/// clamped to +/-1.5 rad before the tangent.
template <typename T>
T FialaLateralForce(const T& alpha_rad, double c_alpha, const T& f_max) {
  using std::tan;
  if (!(f_max > 0.0)) return T(0.0);
  const T alpha_limited = Clamp(alpha_rad, -1.5, 1.5);
  const T z = tan(alpha_limited);
  const T z_sl = 3.0 * f_max / c_alpha;
  if (Abs(z) >= z_sl) return z > 0.0 ? f_max : T(-f_max);
  return c_alpha * z - c_alpha * c_alpha * Abs(z) * z / (3.0 * f_max) +
         c_alpha * c_alpha * c_alpha * z * z * z / (27.0 * f_max * f_max);
}

/// Lateral force by the selected law: C alpha (linear, ignoring f_max) or
/// FialaLateralForce(alpha, C, f_max).
template <typename T>
T LateralTyreForce(TyreModel model, const T& alpha_rad, double c_alpha,
                   const T& f_max) {
  if (model == TyreModel::kLinear) return c_alpha * alpha_rad;
  return FialaLateralForce(alpha_rad, c_alpha, f_max);
}

/// Friction ellipse: the lateral force still available when the tyre carries
/// longitudinal force f_x, sqrt((mu max(Fz, 0))^2 - f_x^2), and 0 beyond
/// the limit.
template <typename T>
T LateralCapacity(double mu, const T& fz, const T& f_x) {
  using std::sqrt;
  const T total = mu * Max(fz, T(0.0));
  const T rest = total * total - f_x * f_x;
  return rest > 0.0 ? T(sqrt(rest)) : T(0.0);
}

/// Effective rolling radius under vertical load Fz (N):
///   R_e = R_0 - delta / 3,  delta = Fz / k_z  (static deflection),
/// the common approximation for pneumatic tyres (e.g. Rajamani, Vehicle
/// Dynamics and Control, on the effective radius lying between the loaded
/// radius R_0 - delta and R_0). A heavier load shrinks R_e, so a wheel turns
/// more often per metre and odometry that assumes R_0 reads long. Negative
/// loads count as 0.
template <typename T>
T EffectiveRollingRadius(const TyreParams& t, const T& fz) {
  return t.unloaded_radius_m -
         Max(fz, T(0.0)) / (3.0 * t.vertical_stiffness_n_per_m);
}

}  // namespace furrow
