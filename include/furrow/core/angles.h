#pragma once
/// @file
/// Angle helpers. All angles are radians unless a name says otherwise.

#include <cmath>
#include <numbers>
#include <type_traits>

#include "furrow/core/scalar.h"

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

/// Clamps v to [lo, hi] for a non-arithmetic scalar type (scalar.h; the
/// bounds may be doubles), with the derivative of the branch taken: 0
/// beyond a bound, v's inside and at a bound.
template <typename T, EnableIfNonArithmetic<T> = 0>
T Clamp(const T& v, const std::type_identity_t<T>& lo,
        const std::type_identity_t<T>& hi) {
  return v < lo ? lo : (v > hi ? hi : v);
}

}  // namespace furrow
