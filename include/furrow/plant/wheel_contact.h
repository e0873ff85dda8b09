#pragma once
/// @file
/// Rigid-body wheel kinematics and the friction mode of each contact point.
///
/// A wheel at body position (x_i, y_i) from the reference point, steered by
/// delta_i, on a body moving with (u, v, r):
///   contact velocity (body)  c = (u - y_i r, v + x_i r)
///   in the wheel frame       u_w =  cos(d) c_x + sin(d) c_y
///                            v_w = -sin(d) c_x + cos(d) c_y
///   slip angle               alpha = -atan2(v_w, |u_w|)
/// (alpha has the sign of the lateral force the tyre produces; the form
/// with |u_w| keeps it right when reversing). A force (F_xw, F_yw) in the
/// wheel frame acts on the body as F_x = cos(d) F_xw - sin(d) F_yw,
/// F_y = sin(d) F_xw + cos(d) F_yw, with yaw moment x_i F_y - y_i F_x.
/// Both are templates over the scalar type (core/scalar.h), so that the
/// models can be differentiated; at u_w = v_w = 0 (a wheel at rest) the
/// slip angle is 0 with a zero derivative.

#include <cmath>
#include <vector>

#include "furrow/core/geometry.h"
#include "furrow/core/scalar.h"
#include "furrow/plant/terrain.h"

namespace furrow {

/// Wheel-frame contact velocity and slip angle, in scalar type T.
template <typename T>
struct WheelSlipT {
  T u_w = T(0.0);    ///< Along the wheel plane, m/s.
  T v_w = T(0.0);    ///< Across the wheel plane, m/s.
  T alpha = T(0.0);  ///< Slip angle, rad.
};
/// Wheel-frame contact velocity and slip angle.
using WheelSlip = WheelSlipT<double>;

/// ComputeWheelSlip with the steer angle's cosine c and sine s given (a
/// model that needs them twice computes them once; the same values give
/// the same result).
template <typename T, typename G>
WheelSlipT<T> ComputeWheelSlipCS(const T& u, const T& v, const T& r,
                                 const G& x_i, const G& y_i, const T& c,
                                 const T& s) {
  const T cx = u - y_i * r;
  const T cy = v + x_i * r;
  WheelSlipT<T> w;
  w.u_w = c * cx + s * cy;
  w.v_w = -s * cx + c * cy;
  w.alpha = -Atan2(w.v_w, Abs(w.u_w));
  return w;
}

/// Contact kinematics of one wheel; see the file comment. T is the scalar
/// of the motion (u, v, r) and steer, G that of the wheel position (double
/// for a fixed position, or T where it moves with a state).
template <typename T, typename G>
WheelSlipT<T> ComputeWheelSlip(const T& u, const T& v, const T& r,
                               const G& x_i, const G& y_i, const T& delta) {
  using std::cos;
  using std::sin;
  return ComputeWheelSlipCS(u, v, r, x_i, y_i, T(cos(delta)), T(sin(delta)));
}

/// A body-frame force and its yaw moment, in scalar type T.
template <typename T>
struct BodyForceT {
  T fx = T(0.0), fy = T(0.0), mz = T(0.0);
};
/// A body-frame force and its yaw moment.
using BodyForce = BodyForceT<double>;

/// WheelForceOnBody with the steer angle's cosine c and sine s given.
template <typename T, typename G>
BodyForceT<T> WheelForceOnBodyCS(const T& f_xw, const T& f_yw, const T& c,
                                 const T& s, const G& x_i, const G& y_i) {
  BodyForceT<T> f;
  f.fx = c * f_xw - s * f_yw;
  f.fy = s * f_xw + c * f_yw;
  f.mz = x_i * f.fy - y_i * f.fx;
  return f;
}

/// Rotates a wheel-frame force into the body frame and adds its moment
/// (file comment); T and G as for ComputeWheelSlip.
template <typename T, typename G>
BodyForceT<T> WheelForceOnBody(const T& f_xw, const T& f_yw, const T& delta,
                               const G& x_i, const G& y_i) {
  using std::cos;
  using std::sin;
  return WheelForceOnBodyCS(f_xw, f_yw, T(cos(delta)), T(sin(delta)), x_i,
                            y_i);
}

/// The friction region under each of a set of body-fixed contact points,
/// switched only at state events. Root function (i, k) is the signed
/// distance of point i to region k's boundary.
class ContactFriction {
 public:
  /// points: contact positions in the body frame relative to the plant's
  /// reference point. The map is copied.
  ContactFriction(const FrictionMap& map, std::vector<Vec2> points)
      : map_(map), points_(std::move(points)),
        region_(points_.size(), -1) {}

  int num_roots() const {
    return static_cast<int>(points_.size()) * map_.num_regions();
  }
  /// World position of point i for the pose (x, y, yaw).
  Vec2 WorldPoint(std::size_t i, double x, double y, double yaw) const {
    const double c = std::cos(yaw), s = std::sin(yaw);
    return Vec2(x + c * points_[i].x() - s * points_[i].y(),
                y + s * points_[i].x() + c * points_[i].y());
  }
  /// Writes the root functions for the pose.
  void Roots(double x, double y, double yaw, double* g) const {
    const int nr = map_.num_regions();
    for (std::size_t i = 0; i < points_.size(); ++i) {
      const Vec2 p = WorldPoint(i, x, y, yaw);
      for (int k = 0; k < nr; ++k) g[i * nr + k] = map_.SignedDistance(k, p);
    }
  }
  /// Re-evaluates the region under each point; true if any changed.
  bool Update(double x, double y, double yaw) {
    bool changed = false;
    for (std::size_t i = 0; i < points_.size(); ++i) {
      const int r = map_.RegionAt(WorldPoint(i, x, y, yaw));
      changed = changed || r != region_[i];
      region_[i] = r;
    }
    return changed;
  }
  /// Friction coefficient under point i (its current mode).
  double Mu(std::size_t i) const { return map_.Mu(region_[i]); }
  const FrictionMap& map() const { return map_; }

 private:
  FrictionMap map_;
  std::vector<Vec2> points_;
  std::vector<int> region_;
};

}  // namespace furrow
