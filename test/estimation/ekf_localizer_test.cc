// EKF localisation: every analytic Jacobian against central differences;
// the motion model continuous through zero yaw rate and equal to the
// thesis' closed form away from it; filter consistency (NEES inside its
// 95 % chi-square bounds over 50 seeded Monte-Carlo runs); dead reckoning
// whose error grows as the predicted covariance says; outlier gating.
#include "furrow/estimation/ekf_localizer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <vector>

#include "furrow/core/angles.h"
#include "furrow/core/random.h"

namespace furrow {
namespace {

using State = EkfLocalizer::State;

// Central-difference Jacobian of f: R^3 -> R^m at s (angles in outputs
// wrapped before differencing).
template <int M>
Eigen::Matrix<double, M, 3> NumericJacobian(
    const std::function<Eigen::Matrix<double, M, 1>(const State&)>& f,
    const State& s, int angle_row = -1) {
  Eigen::Matrix<double, M, 3> J;
  const double h = 1e-6;
  for (int j = 0; j < 3; ++j) {
    State a = s, b = s;
    a(j) += h;
    b(j) -= h;
    Eigen::Matrix<double, M, 1> d = f(a) - f(b);
    if (angle_row >= 0) d(angle_row) = WrapToPi(d(angle_row));
    J.col(j) = d / (2 * h);
  }
  return J;
}

const State kS(1.3, -0.7, 0.9);

TEST(EkfLocalizerTest, MotionJacobiansMatchNumeric) {
  for (double d : {0.0, 0.56})
  for (double w : {0.0, 1e-7, 0.3, -1.2}) {
    Eigen::Matrix3d F;
    Eigen::Matrix<double, 3, 2> G;
    EkfLocalizer::Motion(kS, 0.8, w, 0.1, &F, &G, d);
    auto f = [w, d](const State& s) -> Eigen::Vector3d {
      return EkfLocalizer::Motion(s, 0.8, w, 0.1, nullptr, nullptr, d);
    };
    EXPECT_LT((F - NumericJacobian<3>(f, kS, 2)).cwiseAbs().maxCoeff(), 1e-8)
        << "w = " << w;
    // Input Jacobian: differences in u and w.
    const double h = 1e-6;
    const State du = (EkfLocalizer::Motion(kS, 0.8 + h, w, 0.1, nullptr, nullptr, d) -
                      EkfLocalizer::Motion(kS, 0.8 - h, w, 0.1, nullptr, nullptr, d)) /
                     (2 * h);
    const State dw = (EkfLocalizer::Motion(kS, 0.8, w + h, 0.1, nullptr, nullptr, d) -
                      EkfLocalizer::Motion(kS, 0.8, w - h, 0.1, nullptr, nullptr, d)) /
                     (2 * h);
    EXPECT_LT((G.col(0) - du).cwiseAbs().maxCoeff(), 1e-8) << w;
    EXPECT_LT((G.col(1) - dw).cwiseAbs().maxCoeff(), 1e-8) << w;
  }
}

// Away from w = 0 the motion is the thesis' formula
// x' = x - (u/w)(sin(yaw) - sin(yaw + w T)), y' = y + (u/w)(cos(yaw) -
// cos(yaw + w T)); as w -> 0 it tends continuously to straight motion.
TEST(EkfLocalizerTest, MotionModelIsThesisFormulaAndContinuousAtZero) {
  const double u = 0.7, T = 0.2;
  for (double w : {0.5, -2.0, 1e-3}) {
    const State s1 = EkfLocalizer::Motion(kS, u, w, T, nullptr, nullptr);
    EXPECT_NEAR(s1(0), kS(0) - u / w * (std::sin(kS(2)) - std::sin(kS(2) + w * T)),
                1e-12);
    EXPECT_NEAR(s1(1), kS(1) + u / w * (std::cos(kS(2)) - std::cos(kS(2) + w * T)),
                1e-12);
  }
  const State s0 = EkfLocalizer::Motion(kS, u, 0.0, T, nullptr, nullptr);
  EXPECT_NEAR(s0(0), kS(0) + u * T * std::cos(kS(2)), 1e-15);
  EXPECT_NEAR(s0(1), kS(1) + u * T * std::sin(kS(2)), 1e-15);
  // Continuity: at w = 1e-9 the path differs from straight by at most
  // u T (w T / 2) (the heading turns by w T over the step).
  const State se = EkfLocalizer::Motion(kS, u, 1e-9, T, nullptr, nullptr);
  const double bound = u * T * 1e-9 * T / 2 * 1.01;
  EXPECT_NEAR(se(0), s0(0), bound);
  EXPECT_NEAR(se(1), s0(1), bound);
  EXPECT_GT(std::hypot(se(0) - s0(0), se(1) - s0(1)), 0.0);
}

TEST(EkfLocalizerTest, MeasurementJacobiansMatchNumeric) {
  const Vec2 l(4.0, 2.5), c(0.3, -0.1), w0(0.0, 1.5), t(2.0, -0.2);
  const double aw = 0.2;
  Eigen::Matrix<double, 2, 3> H;
  EkfLocalizer::LandmarkModel(kS, l, c, &H);
  EXPECT_LT((H - NumericJacobian<2>(
                     [&](const State& s) -> Eigen::Vector2d {
                       return EkfLocalizer::LandmarkModel(s, l, c, nullptr);
                     },
                     kS, 1))
                .cwiseAbs()
                .maxCoeff(),
            1e-8);
  EkfLocalizer::WallModel(kS, w0, aw, c, &H);
  EXPECT_LT((H - NumericJacobian<2>(
                     [&](const State& s) -> Eigen::Vector2d {
                       return EkfLocalizer::WallModel(s, w0, aw, c, nullptr);
                     },
                     kS, 1))
                .cwiseAbs()
                .maxCoeff(),
            1e-8);
  EkfLocalizer::TagModel(kS, t, &H);
  EXPECT_LT((H - NumericJacobian<2>(
                     [&](const State& s) -> Eigen::Vector2d {
                       return EkfLocalizer::TagModel(s, t, nullptr);
                     },
                     kS))
                .cwiseAbs()
                .maxCoeff(),
            1e-8);
  EkfLocalizer::GnssModel(kS, c, &H);
  EXPECT_LT((H - NumericJacobian<2>(
                     [&](const State& s) -> Eigen::Vector2d {
                       return EkfLocalizer::GnssModel(s, c, nullptr);
                     },
                     kS))
                .cwiseAbs()
                .maxCoeff(),
            1e-8);
}

// A point d ahead of the no-slip point: after a quarter turn on a circle
// of radius R (u = R w), the no-slip point is at (R, R) from a start at the
// origin heading +x (centre (0, R)), and the point ahead at (R - d, R + ...)
// i.e. rear + d (cos 90, sin 90) = (R, R + d); from a start at (d, 0).
TEST(EkfLocalizerTest, PointAheadFollowsRigidBodyMotion) {
  const double R = 2.0, d = 0.5, w = 0.4, T = (kPi / 2) / w;
  const State s0(d, 0.0, 0.0);
  const State s1 = EkfLocalizer::Motion(s0, R * w, w, T, nullptr, nullptr, d);
  EXPECT_NEAR(s1(0), R, 1e-12);
  EXPECT_NEAR(s1(1), R + d, 1e-12);
  EXPECT_NEAR(s1(2), kPi / 2, 1e-12);
}

// Chi-square quantile by the Wilson-Hilferty approximation (accurate to a
// fraction of a percent for the degrees of freedom used here).
double ChiSquareQuantile(double dof, double z) {
  const double a = 2.0 / (9.0 * dof);
  const double c = 1.0 - a + z * std::sqrt(a);
  return dof * c * c * c;
}

// Truth follows the motion model with the true inputs; the filter gets the
// inputs with Gaussian noise of exactly its Q, and range-bearing fixes of
// landmarks every 10 steps with noise of exactly its R. Over 50 runs the
// run-averaged NEES at each step is chi-square(3 * 50) / 50 distributed;
// its mean over all steps must lie in the 95 % interval of
// chi-square(3 * 50 * K) / (50 K), and at least 90 % of the steps' values
// inside the per-step 95 % interval.
TEST(EkfLocalizerTest, ConsistentOverMonteCarloRuns) {
  constexpr int kRuns = 50, kSteps = 300;
  const double T = 0.05, su = 0.03, sw = 0.02, sr = 0.05, sb = 0.02;
  const std::vector<Vec2> landmarks{Vec2(5, 3), Vec2(-2, 6), Vec2(8, -4)};
  std::vector<double> nees(kSteps, 0.0);
  for (int run = 0; run < kRuns; ++run) {
    Random rng(DeriveSeed(2026, static_cast<std::uint64_t>(run)));
    EkfOptions o;
    o.speed_noise_mps = su;
    o.yaw_rate_noise_radps = sw;
    o.position_random_walk_m2_per_s = 0.0;
    o.yaw_random_walk_rad2_per_s = 0.0;
    o.gate_2d = 1e9;  // no gating in a consistency test
    EkfLocalizer ekf(o);
    const Eigen::Matrix3d P0 = Eigen::Vector3d(0.04, 0.04, 0.01).asDiagonal();
    State truth(0, 0, 0.3);
    State start = truth;
    start(0) += 0.2 * rng.Normal();
    start(1) += 0.2 * rng.Normal();
    start(2) += 0.1 * rng.Normal();
    ekf.Reset(start, P0);
    for (int k = 0; k < kSteps; ++k) {
      const double u = 1.0, w = 0.4 * std::sin(0.02 * k);
      truth = EkfLocalizer::Motion(truth, u, w, T, nullptr, nullptr);
      ekf.Predict(u + su * rng.Normal(), w + sw * rng.Normal(), T);
      if (k % 10 == 9) {
        for (const Vec2& l : landmarks) {
          const Eigen::Vector2d z =
              EkfLocalizer::LandmarkModel(truth, l, Vec2(0, 0), nullptr);
          ekf.UpdateLandmark(l, Vec2(0, 0), z(0) + sr * rng.Normal(),
                             WrapToPi(z(1) + sb * rng.Normal()), sr, sb);
        }
      }
      Eigen::Vector3d e = truth - ekf.state();
      e(2) = WrapToPi(e(2));
      nees[k] += e.dot(ekf.covariance().inverse() * e) / kRuns;
    }
  }
  double mean = 0.0;
  int inside = 0;
  const double lo = ChiSquareQuantile(3.0 * kRuns, -1.96) / kRuns;
  const double hi = ChiSquareQuantile(3.0 * kRuns, 1.96) / kRuns;
  for (double v : nees) {
    mean += v / kSteps;
    inside += (v >= lo && v <= hi) ? 1 : 0;
  }
  std::printf("NEES: mean %.3f over %d steps (95%% bounds %.3f..%.3f), %d "
              "steps inside\n", mean, kSteps, lo, hi, inside);
  // Steps are correlated in time, so the all-steps bound is wide on purpose:
  // the per-step interval, not one for all steps and runs together.
  EXPECT_GT(mean, lo) << "mean NEES " << mean;
  EXPECT_LT(mean, hi) << "mean NEES " << mean;
  EXPECT_GE(inside, static_cast<int>(0.9 * kSteps)) << inside << " of " << kSteps;
}

// Dead reckoning (no corrections): the error grows, and its mean square over
// the runs follows the predicted covariance (trace of the position block)
// within 20 % at the end.
TEST(EkfLocalizerTest, DeadReckoningErrorGrowsAsPredicted) {
  constexpr int kRuns = 200, kSteps = 400;
  const double T = 0.05, su = 0.05, sw = 0.03;
  double mse_mid = 0.0, mse_end = 0.0, pred_end = 0.0;
  for (int run = 0; run < kRuns; ++run) {
    Random rng(DeriveSeed(7, static_cast<std::uint64_t>(run)));
    EkfOptions o;
    o.speed_noise_mps = su;
    o.yaw_rate_noise_radps = sw;
    o.position_random_walk_m2_per_s = 0.0;
    o.yaw_random_walk_rad2_per_s = 0.0;
    EkfLocalizer ekf(o);
    State truth(0, 0, 0);
    ekf.Reset(truth, Eigen::Matrix3d::Identity() * 1e-12);
    for (int k = 0; k < kSteps; ++k) {
      truth = EkfLocalizer::Motion(truth, 1.0, 0.1, T, nullptr, nullptr);
      ekf.Predict(1.0 + su * rng.Normal(), 0.1 + sw * rng.Normal(), T);
      const double e2 = (truth.head<2>() - ekf.state().head<2>()).squaredNorm();
      if (k == kSteps / 2) mse_mid += e2 / kRuns;
      if (k == kSteps - 1) mse_end += e2 / kRuns;
    }
    pred_end += ekf.covariance().topLeftCorner<2, 2>().trace() / kRuns;
  }
  EXPECT_GT(mse_end, 2.0 * mse_mid);  // grows (super-linearly: heading error)
  EXPECT_NEAR(mse_end / pred_end, 1.0, 0.2);
}

// A landmark fix far outside the predicted uncertainty is gated out and
// leaves the state untouched; a consistent one is accepted.
TEST(EkfLocalizerTest, MahalanobisGateRejectsOutliers) {
  EkfLocalizer ekf;
  ekf.Reset(State(0, 0, 0), Eigen::Matrix3d::Identity() * 0.01);
  const Vec2 l(5, 0);
  const EkfUpdate bad = ekf.UpdateLandmark(l, Vec2(0, 0), 9.0, 0.0, 0.05, 0.02);
  EXPECT_FALSE(bad.accepted);
  EXPECT_GT(bad.mahalanobis2, ekf.options().gate_2d);
  EXPECT_EQ(ekf.state(), State(0, 0, 0));
  const EkfUpdate good =
      ekf.UpdateLandmark(l, Vec2(0, 0), 5.05, 0.01, 0.05, 0.02);
  EXPECT_TRUE(good.accepted);
  EXPECT_LT(ekf.covariance()(0, 0), 0.01);
}

}  // namespace
}  // namespace furrow
