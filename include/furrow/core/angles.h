#pragma once
/// @file
/// Angle helpers. All angles are radians unless a name says otherwise.

#include <cmath>
#include <numbers>

namespace furrow {

inline constexpr double kPi = std::numbers::pi;

/// Degrees to radians.
constexpr double DegToRad(double deg) { return deg * kPi / 180.0; }

/// Radians to degrees.
constexpr double RadToDeg(double rad) { return rad * 180.0 / kPi; }

/// Wraps an angle to (-pi, pi].
inline double WrapToPi(double a) {
  double w = std::remainder(a, 2.0 * kPi);  // in [-pi, pi]
  if (w <= -kPi) w += 2.0 * kPi;
  return w;
}

/// Clamps v to [lo, hi].
constexpr double Clamp(double v, double lo, double hi) {
  return v < lo ? lo : (v > hi ? hi : v);
}

}  // namespace furrow
