#pragma once
/// @file
/// Tyre models: lateral force from slip angle (linear, or the Fiala brush
/// model saturating at the friction limit), the friction ellipse for a
/// driven wheel, and the load-dependent effective rolling radius.
///
/// Sign convention: slip angle alpha = steer - atan2(v_contact_y, |v_contact_x|)
/// (the angle from the wheel's velocity to its heading), and the lateral
/// force has the sign of alpha: F_y = C alpha for small alpha.

#include <algorithm>
#include <cmath>
#include <string>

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
/// tyre also carries a longitudinal force). F_max <= 0 gives 0.
inline double FialaLateralForce(double alpha_rad, double c_alpha,
                                double f_max) {
  if (!(f_max > 0.0)) return 0.0;
  const double z = std::tan(std::clamp(alpha_rad, -1.5, 1.5));
  const double z_sl = 3.0 * f_max / c_alpha;
  if (std::fabs(z) >= z_sl) return z > 0.0 ? f_max : -f_max;
  return c_alpha * z - c_alpha * c_alpha * std::fabs(z) * z / (3.0 * f_max) +
         c_alpha * c_alpha * c_alpha * z * z * z / (27.0 * f_max * f_max);
}

/// Lateral force by the selected law; the linear law ignores f_max.
inline double LateralTyreForce(TyreModel model, double alpha_rad,
                               double c_alpha, double f_max) {
  if (model == TyreModel::kLinear) return c_alpha * alpha_rad;
  return FialaLateralForce(alpha_rad, c_alpha, f_max);
}

/// Friction ellipse: the lateral force still available when the tyre carries
/// longitudinal force f_x, sqrt((mu Fz)^2 - f_x^2), and 0 beyond the limit.
inline double LateralCapacity(double mu, double fz, double f_x) {
  const double total = mu * std::max(fz, 0.0);
  const double rest = total * total - f_x * f_x;
  return rest > 0.0 ? std::sqrt(rest) : 0.0;
}

/// Effective rolling radius under vertical load Fz (N):
///   R_e = R_0 - delta / 3,  delta = Fz / k_z  (static deflection),
/// the common approximation for pneumatic tyres (e.g. Rajamani, Vehicle
/// Dynamics and Control, on the effective radius lying between the loaded
/// radius R_0 - delta and R_0). A heavier load shrinks R_e, so a wheel turns
/// more often per metre and odometry that assumes R_0 reads long.
inline double EffectiveRollingRadius(const TyreParams& t, double fz) {
  return t.unloaded_radius_m -
         std::max(fz, 0.0) / (3.0 * t.vertical_stiffness_n_per_m);
}

}  // namespace furrow
