#pragma once
/// @file
/// Elementary functions over a generic scalar type, for the plant models'
/// right-hand sides written once as templates over the scalar: for double
/// each function is exactly its std:: counterpart (bit-identical results),
/// and for an automatic-differentiation type it gives a finite derivative
/// where the std:: form has none (|x| at 0, hypot at the origin, atan2 at
/// (0, 0)) and takes the active branch's derivative at a min/max tie.
///
/// A non-arithmetic scalar type T needs: construction from double (a
/// constant, zero derivative); +, -, *, / with T and with double;
/// comparisons with T and with double; sqrt, sin, cos, tan found by
/// argument-dependent lookup; and a value() member (Eigen's AutoDiffScalar
/// has all of these). Template code must store intermediate results in
/// variables of type T (never `auto`: an expression-template type may
/// refer to temporaries).

#include <algorithm>
#include <cmath>
#include <type_traits>

namespace furrow {

/// Enables a template for non-arithmetic scalar types only, so that the
/// double overloads (the std:: functions) are the only ones for double and
/// integer arguments keep converting to double as before.
template <typename T>
using EnableIfNonArithmetic =
    std::enable_if_t<!std::is_arithmetic_v<T>, int>;

/// The value of a scalar: x itself.
constexpr double ScalarValue(double x) { return x; }
/// The value of a non-arithmetic scalar (its value() member).
template <typename T, EnableIfNonArithmetic<T> = 0>
constexpr double ScalarValue(const T& x) {
  return static_cast<double>(x.value());
}

/// |x|: std::fabs.
inline double Abs(double x) { return std::fabs(x); }
/// |x|, with derivative sign(x) and +1 at x = 0 (the x >= 0 branch).
template <typename T, EnableIfNonArithmetic<T> = 0>
T Abs(const T& x) {
  return x < 0.0 ? T(-x) : x;
}

/// max(a, b): std::max (a unless a < b).
inline double Max(double a, double b) { return std::max(a, b); }
/// max(a, b) as std::max: a unless a < b, with that branch's derivative
/// (a's at a tie).
template <typename T, EnableIfNonArithmetic<T> = 0>
T Max(const T& a, const T& b) {
  return (a < b) ? b : a;
}

/// min(a, b): std::min (a unless b < a).
inline double Min(double a, double b) { return std::min(a, b); }
/// min(a, b) as std::min: a unless b < a, with that branch's derivative
/// (a's at a tie).
template <typename T, EnableIfNonArithmetic<T> = 0>
T Min(const T& a, const T& b) {
  return (b < a) ? b : a;
}

/// sqrt(a^2 + b^2) without overflow or underflow: std::hypot.
inline double Hypot(double a, double b) { return std::hypot(a, b); }
/// sqrt(a^2 + b^2): the value std::hypot of the values, the derivative
/// (a da + b db) / h, and 0 at a = b = 0 (a vehicle at rest) instead of
/// the 0/0 of the chain rule.
template <typename T, EnableIfNonArithmetic<T> = 0>
T Hypot(const T& a, const T& b) {
  const double av = ScalarValue(a), bv = ScalarValue(b);
  const double h = std::hypot(av, bv);
  if (!(h > 0.0) || !std::isfinite(h)) return T(h);
  // h + (a - a0) a0 / h + (b - b0) b0 / h: value exactly h, and the
  // gradient of hypot at (a0, b0).
  const T da = a - T(av), db = b - T(bv);
  return T(h) + (da * (av / h) + db * (bv / h));
}

/// The angle of (x, y) in [-pi, pi]: std::atan2.
inline double Atan2(double y, double x) { return std::atan2(y, x); }
/// The angle of (x, y): the value std::atan2 of the values, the derivative
/// (x dy - y dx) / (x^2 + y^2), and 0 at x = y = 0, where atan2 has no
/// derivative and the chain rule gives 0/0 (also for |(x, y)| < 1e-150,
/// where the gradient, of size 1 / |(x, y)|, would overflow once scaled).
template <typename T, EnableIfNonArithmetic<T> = 0>
T Atan2(const T& y, const T& x) {
  const double yv = ScalarValue(y), xv = ScalarValue(x);
  const double angle = std::atan2(yv, xv);
  const double h = std::hypot(xv, yv);
  if (!(h >= 1e-150) || !std::isfinite(h)) return T(angle);
  // angle + (x0 (y - y0) - y0 (x - x0)) / h^2: value exactly the angle,
  // and the gradient of atan2 at (x0, y0), without squaring x0 or y0.
  const double inv_h = 1.0 / h;
  const double cx = (xv * inv_h) * inv_h, cy = (yv * inv_h) * inv_h;
  const T dy = y - T(yv), dx = x - T(xv);
  return T(angle) + (dy * cx - dx * cy);
}

}  // namespace furrow
