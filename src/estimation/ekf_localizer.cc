#include "furrow/estimation/ekf_localizer.h"

#include <Eigen/LU>
#include <cmath>

#include "furrow/core/angles.h"
#include "furrow/core/error.h"
#include "furrow/core/validity.h"

namespace furrow {
namespace {

// S(a) = sin(a)/a and S'(a), by series near 0 (continuous at a = 0).
double Sinc(double a) {
  if (std::fabs(a) < 1e-4) return 1.0 - a * a / 6.0;
  return std::sin(a) / a;
}
double SincPrime(double a) {
  if (std::fabs(a) < 1e-4) return -a / 3.0 + a * a * a / 30.0;
  return (a * std::cos(a) - std::sin(a)) / (a * a);
}

}  // namespace

bool EkfOptions::IsValid(std::string* error) const {
  if (!(speed_noise_mps >= 0))
    return InvalidField(error, "speed_noise_mps", speed_noise_mps, ">= 0");
  if (!(yaw_rate_noise_radps >= 0))
    return InvalidField(error, "yaw_rate_noise_radps", yaw_rate_noise_radps,
                        ">= 0");
  if (!(position_random_walk_m2_per_s >= 0))
    return InvalidField(error, "position_random_walk_m2_per_s",
                        position_random_walk_m2_per_s, ">= 0");
  if (!(yaw_random_walk_rad2_per_s >= 0))
    return InvalidField(error, "yaw_random_walk_rad2_per_s",
                        yaw_random_walk_rad2_per_s, ">= 0");
  if (!(gate_2d > 0)) return InvalidField(error, "gate_2d", gate_2d, ">= 0");
  return true;
}

EkfLocalizer::EkfLocalizer(const EkfOptions& options) : o_(options) {
  std::string why;
  if (!o_.IsValid(&why)) throw ArgumentError("EKF: " + why);
}

void EkfLocalizer::Reset(const State& s, const Cov& p) {
  s_ = s;
  s_(2) = WrapToPi(s_(2));
  p_ = p;
}

EkfLocalizer::State EkfLocalizer::Motion(const State& s, double u, double w,
                                         double dt, Eigen::Matrix3d* F,
                                         Eigen::Matrix<double, 3, 2>* G,
                                         double d) {
  const double th = w * dt, half = 0.5 * th;
  const double sc = Sinc(half), scp = SincPrime(half);
  const double c = std::cos(s(2) + half), sn = std::sin(s(2) + half);
  const double c0 = std::cos(s(2)), s0 = std::sin(s(2));
  const double c1 = std::cos(s(2) + th), s1 = std::sin(s(2) + th);
  State out;
  out(0) = s(0) + u * dt * c * sc + d * (c1 - c0);
  out(1) = s(1) + u * dt * sn * sc + d * (s1 - s0);
  out(2) = WrapToPi(s(2) + th);
  if (F != nullptr) {
    *F << 1, 0, -u * dt * sn * sc + d * (s0 - s1),  //
        0, 1, u * dt * c * sc + d * (c1 - c0),      //
        0, 0, 1;
  }
  if (G != nullptr) {
    // d(half)/dw = dt / 2; d(th)/dw = dt.
    *G << dt * c * sc, u * dt * (-sn * sc + c * scp) * 0.5 * dt - d * s1 * dt,
        dt * sn * sc, u * dt * (c * sc + sn * scp) * 0.5 * dt + d * c1 * dt,
        0, dt;
  }
  return out;
}

void EkfLocalizer::Predict(double u, double w, double dt) {
  if (!(dt > 0.0)) return;
  Eigen::Matrix3d F;
  Eigen::Matrix<double, 3, 2> G;
  s_ = Motion(s_, u, w, dt, &F, &G, o_.reference_ahead_m);
  Eigen::Matrix2d Q = Eigen::Matrix2d::Zero();
  Q(0, 0) = o_.speed_noise_mps * o_.speed_noise_mps;
  Q(1, 1) = o_.yaw_rate_noise_radps * o_.yaw_rate_noise_radps;
  Eigen::Matrix3d Qa = Eigen::Matrix3d::Zero();
  Qa(0, 0) = Qa(1, 1) = o_.position_random_walk_m2_per_s * dt;
  Qa(2, 2) = o_.yaw_random_walk_rad2_per_s * dt;
  p_ = F * p_ * F.transpose() + G * Q * G.transpose() + Qa;
}

Eigen::Vector2d EkfLocalizer::LandmarkModel(const State& s, const Vec2& l,
                                            const Vec2& c,
                                            Eigen::Matrix<double, 2, 3>* H) {
  const double cy = std::cos(s(2)), sy = std::sin(s(2));
  const Vec2 pc(s(0) + cy * c.x() - sy * c.y(), s(1) + sy * c.x() + cy * c.y());
  const Vec2 d = l - pc;
  const double r2 = d.squaredNorm(), r = std::sqrt(r2);
  // d(pc)/dyaw = (-sy cx - cy cy_, cy cx - sy cy_)
  const double dpx = -sy * c.x() - cy * c.y(), dpy = cy * c.x() - sy * c.y();
  if (H != nullptr) {
    (*H)(0, 0) = -d.x() / r;
    (*H)(0, 1) = -d.y() / r;
    (*H)(0, 2) = -(d.x() * dpx + d.y() * dpy) / r;
    (*H)(1, 0) = d.y() / r2;
    (*H)(1, 1) = -d.x() / r2;
    (*H)(1, 2) = (-d.x() * dpy + d.y() * dpx) / r2 - 1.0;
  }
  return Eigen::Vector2d(r, WrapToPi(std::atan2(d.y(), d.x()) - s(2)));
}

Eigen::Vector2d EkfLocalizer::WallModel(const State& s, const Vec2& w0,
                                        double aw, const Vec2& c,
                                        Eigen::Matrix<double, 2, 3>* H) {
  const double cy = std::cos(s(2)), sy = std::sin(s(2));
  const Vec2 pc(s(0) + cy * c.x() - sy * c.y(), s(1) + sy * c.x() + cy * c.y());
  const Vec2 n(-std::sin(aw), std::cos(aw));
  const double dpx = -sy * c.x() - cy * c.y(), dpy = cy * c.x() - sy * c.y();
  if (H != nullptr) {
    *H << n.x(), n.y(), n.x() * dpx + n.y() * dpy,  //
        0, 0, -1;
  }
  return Eigen::Vector2d(n.dot(pc - w0), WrapToPi(aw - s(2)));
}

Eigen::Vector2d EkfLocalizer::TagModel(const State& s, const Vec2& t,
                                       Eigen::Matrix<double, 2, 3>* H) {
  const double cy = std::cos(s(2)), sy = std::sin(s(2));
  const double dx = t.x() - s(0), dy = t.y() - s(1);
  if (H != nullptr) {
    *H << -cy, -sy, -sy * dx + cy * dy,  //
        sy, -cy, -cy * dx - sy * dy;
  }
  return Eigen::Vector2d(cy * dx + sy * dy, -sy * dx + cy * dy);
}

Eigen::Vector2d EkfLocalizer::GnssModel(const State& s, const Vec2& c,
                                        Eigen::Matrix<double, 2, 3>* H) {
  const double cy = std::cos(s(2)), sy = std::sin(s(2));
  if (H != nullptr) {
    *H << 1, 0, -sy * c.x() - cy * c.y(),  //
        0, 1, cy * c.x() - sy * c.y();
  }
  return Eigen::Vector2d(s(0) + cy * c.x() - sy * c.y(),
                         s(1) + sy * c.x() + cy * c.y());
}

EkfUpdate EkfLocalizer::Correct(const Eigen::Vector2d& z,
                                const Eigen::Vector2d& h,
                                const Eigen::Matrix<double, 2, 3>& H,
                                const Eigen::Matrix2d& R, int angle_index) {
  Eigen::Vector2d nu = z - h;
  if (angle_index >= 0) nu(angle_index) = WrapToPi(nu(angle_index));
  const Eigen::Matrix2d S = H * p_ * H.transpose() + R;
  const Eigen::Matrix2d Si = S.inverse();
  EkfUpdate u;
  u.mahalanobis2 = nu.dot(Si * nu);
  if (!(u.mahalanobis2 <= o_.gate_2d)) return u;
  const Eigen::Matrix<double, 3, 2> K = p_ * H.transpose() * Si;
  s_ += K * nu;
  s_(2) = WrapToPi(s_(2));
  // Joseph form keeps P symmetric positive definite.
  const Eigen::Matrix3d I_KH = Eigen::Matrix3d::Identity() - K * H;
  p_ = I_KH * p_ * I_KH.transpose() + K * R * K.transpose();
  u.accepted = true;
  return u;
}

EkfUpdate EkfLocalizer::UpdateLandmark(const Vec2& l, const Vec2& c,
                                       double range, double bearing,
                                       double rs, double bs) {
  Eigen::Matrix<double, 2, 3> H;
  const Eigen::Vector2d h = LandmarkModel(s_, l, c, &H);
  return Correct(Eigen::Vector2d(range, bearing), h, H,
                 Eigen::Vector2d(rs * rs, bs * bs).asDiagonal(), 1);
}

EkfUpdate EkfLocalizer::UpdateWall(const Vec2& w0, double aw, const Vec2& c,
                                   double dist, double angle, double ds,
                                   double as) {
  Eigen::Matrix<double, 2, 3> H;
  const Eigen::Vector2d h = WallModel(s_, w0, aw, c, &H);
  return Correct(Eigen::Vector2d(dist, angle), h, H,
                 Eigen::Vector2d(ds * ds, as * as).asDiagonal(), 1);
}

EkfUpdate EkfLocalizer::UpdateTag(const Vec2& t, const Vec2& z, double sx,
                                  double sy) {
  Eigen::Matrix<double, 2, 3> H;
  const Eigen::Vector2d h = TagModel(s_, t, &H);
  return Correct(Eigen::Vector2d(z.x(), z.y()), h, H,
                 Eigen::Vector2d(sx * sx, sy * sy).asDiagonal(), -1);
}

EkfUpdate EkfLocalizer::UpdateGnss(const Vec2& z, const Vec2& c, double sigma) {
  Eigen::Matrix<double, 2, 3> H;
  const Eigen::Vector2d h = GnssModel(s_, c, &H);
  return Correct(Eigen::Vector2d(z.x(), z.y()), h, H,
                 Eigen::Matrix2d::Identity() * sigma * sigma, -1);
}

}  // namespace furrow
