#pragma once
/// @file
/// EKF localisation of a ground vehicle, state s = (x, y, yaw), in the
/// deployable controller library (thesis ch. 2, "Sensor fusion").
///
/// Prediction: the thesis' velocity motion model, driven by the speed u
/// (from the wheel encoders) and the yaw rate w (from the IMU) over a step
/// T. With th = w T it is written in the form that is continuous at w = 0:
///   x' = x + u T cos(yaw + th/2) S(th/2)
///   y' = y + u T sin(yaw + th/2) S(th/2)
///   yaw' = yaw + th,             S(a) = sin(a) / a (S(0) = 1),
/// identical to x' = x - (u/w)(sin(yaw) - sin(yaw + w T)), ... for w != 0.
/// That is the motion of a point without lateral slip (the rear-axle centre
/// of a front-steered vehicle, u its speed). When the estimated point lies
/// d ahead of it (the CG, d = b), its displacement adds
///   d (cos(yaw + th) - cos(yaw), sin(yaw + th) - sin(yaw)).
/// Covariance: P' = F P F^T + G Q G^T + Q_add T, with F = ds'/ds and
/// G = ds'/d(u, w) analytic, Q = diag(sigma_u^2, sigma_w^2).
/// Corrections (event based, each with an analytic Jacobian H and a
/// Mahalanobis gate: rejected when nu^T S^-1 nu exceeds the gate):
/// - landmark range and bearing from a sensor at body offset c:
///     p_c = p + R(yaw) c,  d = l - p_c,  z = (|d|, atan2(d_y, d_x) - yaw)
/// - side wall, a line through w0 with direction angle a_w:
///     z = (n . (p_c - w0), a_w - yaw),  n = (-sin a_w, cos a_w)
///     (signed distance, + when the sensor is left of the line)
/// - tag detection: the tag's position in the body frame,
///     z = R(-yaw) (t - p)
/// - GNSS position of an antenna at body offset c: z = p + R(yaw) c.

#include <Eigen/Core>
#include <Eigen/LU>
#include <string>

#include "furrow/core/geometry.h"

namespace furrow {

/// Options of EkfLocalizer (plain struct; every field has a default).
struct EkfOptions {
  double speed_noise_mps = 0.02;     ///< sigma_u of the speed input.
  double yaw_rate_noise_radps = 0.01;///< sigma_w of the yaw-rate input.
  double position_random_walk_m2_per_s = 1e-6;  ///< Q_add, x and y.
  double yaw_random_walk_rad2_per_s = 1e-7;     ///< Q_add, yaw.
  /// Gate on the squared Mahalanobis distance of a (two-dimensional)
  /// innovation: the chi-square 99.9 % point for 2 degrees of freedom.
  double gate_2d = 13.82;
  /// d: how far the estimated point lies ahead of the no-slip point whose
  /// speed the odometry measures (0 for the rear-axle centre; b for the CG).
  double reference_ahead_m = 0.0;

  bool IsValid(std::string* error) const;

  friend bool operator==(const EkfOptions&, const EkfOptions&) = default;
};

/// Outcome of one correction.
struct EkfUpdate {
  bool accepted = false;      ///< False if gated out.
  double mahalanobis2 = 0.0;  ///< nu^T S^-1 nu.
};

/// Extended Kalman filter for (x, y, yaw). Allocation-free after
/// construction (fixed-size Eigen types).
class EkfLocalizer {
 public:
  using State = Eigen::Vector3d;
  using Cov = Eigen::Matrix3d;

  explicit EkfLocalizer(const EkfOptions& options = {});

  /// Sets the state and covariance.
  void Reset(const State& s, const Cov& p);

  /// Prediction over dt_s with speed u and yaw rate w.
  void Predict(double u_mps, double w_radps, double dt_s);

  /// Landmark at l seen from body offset c with range and bearing.
  EkfUpdate UpdateLandmark(const Vec2& landmark, const Vec2& sensor_offset,
                           double range_m, double bearing_rad,
                           double range_sigma_m, double bearing_sigma_rad);
  /// Side wall (line through w0, direction angle wall_angle) seen from body
  /// offset c: signed distance and relative angle.
  EkfUpdate UpdateWall(const Vec2& w0, double wall_angle_rad,
                       const Vec2& sensor_offset, double distance_m,
                       double angle_rad, double distance_sigma_m,
                       double angle_sigma_rad);
  /// Tag at known position t observed at body-frame position z, with
  /// standard deviations along and across the body.
  EkfUpdate UpdateTag(const Vec2& tag, const Vec2& z_body, double sigma_x_m,
                      double sigma_y_m);
  /// GNSS position z of an antenna at body offset c.
  EkfUpdate UpdateGnss(const Vec2& z, const Vec2& antenna_offset,
                       double sigma_m);

  const State& state() const { return s_; }
  const Cov& covariance() const { return p_; }
  Pose2 pose() const { return Pose2{s_(0), s_(1), s_(2)}; }
  const EkfOptions& options() const { return o_; }

  // Models and their Jacobians, public for tests and reuse.
  /// s' = f(s, u, w, T); F = df/ds, G = df/d(u, w) if non-null.
  static State Motion(const State& s, double u, double w, double dt,
                      Eigen::Matrix3d* F, Eigen::Matrix<double, 3, 2>* G,
                      double ahead_m = 0.0);
  /// Landmark range-bearing model and its Jacobian.
  static Eigen::Vector2d LandmarkModel(const State& s, const Vec2& l,
                                       const Vec2& c,
                                       Eigen::Matrix<double, 2, 3>* H);
  /// Wall distance-angle model and its Jacobian.
  static Eigen::Vector2d WallModel(const State& s, const Vec2& w0, double aw,
                                   const Vec2& c,
                                   Eigen::Matrix<double, 2, 3>* H);
  /// Tag body-frame position model and its Jacobian.
  static Eigen::Vector2d TagModel(const State& s, const Vec2& t,
                                  Eigen::Matrix<double, 2, 3>* H);
  /// GNSS antenna position model and its Jacobian.
  static Eigen::Vector2d GnssModel(const State& s, const Vec2& c,
                                   Eigen::Matrix<double, 2, 3>* H);

 private:
  /// Generic 2-D correction; `angle_index` >= 0 wraps that component of
  /// the innovation to (-pi, pi].
  EkfUpdate Correct(const Eigen::Vector2d& z, const Eigen::Vector2d& h,
                    const Eigen::Matrix<double, 2, 3>& H,
                    const Eigen::Matrix2d& R, int angle_index);

  EkfOptions o_;
  State s_ = State::Zero();
  Cov p_ = Cov::Identity();
};

}  // namespace furrow
