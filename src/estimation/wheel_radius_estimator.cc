#include "furrow/estimation/wheel_radius_estimator.h"

#include <ceres/ceres.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/LU>

#include <cmath>

#include "furrow/core/angles.h"
#include "furrow/core/error.h"
#include "furrow/core/validity.h"

namespace furrow {

std::vector<EdgeDistance> PassDistances(const TagPass& p, const DualReaderGeometry& g) {
  const double D = g.spacing_m, a = g.a_half_length_m, b = g.b_half_length_m;
  return {
      {D + a - b, p.b_in_n - p.a_in_n, p.b_in_s - p.a_in_s},     // in-in
      {D - a + b, p.b_out_n - p.a_out_n, p.b_out_s - p.a_out_s}, // out-out
      {D + a + b, p.b_out_n - p.a_in_n, p.b_out_s - p.a_in_s},   // in-out
      {D - a - b, p.b_in_n - p.a_out_n, p.b_in_s - p.a_out_s},   // out-in
  };
}

double ClosedFormRadius(const std::vector<EdgeDistance>& d, int cpr) {
  const double k = 2.0 * kPi / cpr;
  double num = 0.0, den = 0.0;
  for (const EdgeDistance& e : d) {
    num += e.distance_m * e.counts;
    den += e.counts * e.counts;
  }
  if (!(den > 0.0)) throw ArgumentError("closed-form radius: no encoder counts");
  return num / (k * den);
}

double PassSpeed(const std::vector<EdgeDistance>& d) {
  double num = 0.0, den = 0.0;
  for (const EdgeDistance& e : d) {
    num += e.distance_m * e.time_s;
    den += e.time_s * e.time_s;
  }
  return den > 0.0 ? num / den : 0.0;
}

bool WheelRadiusOptions::IsValid(std::string* error) const {
  if (window_passes < 1) return Invalid(error, "window_passes must be >= 1");
  if (!(cauchy_scale >= 0.0))
    return Invalid(error, "cauchy_scale must be >= 0");
  if (!(edge_sigma_m > 0.0)) return Invalid(error, "edge_sigma_m must be > 0");
  if (!(prior_sigma_m >= 0.0))
    return Invalid(error, "prior_sigma_m must be >= 0");
  return true;
}

namespace {
// W (d - k R n) for one pass's in-in, out-out and in-out distances, W the
// inverse Cholesky factor of their covariance.
struct PassResidual {
  PassResidual(const std::vector<EdgeDistance>& d, double k, const Eigen::Matrix3d& w)
      : k_(k), w_(w) {
    for (int i = 0; i < 3; ++i) {
      d_[i] = d[static_cast<std::size_t>(i)].distance_m;
      n_[i] = d[static_cast<std::size_t>(i)].counts;
    }
  }
  template <typename T>
  bool operator()(const T* const r, T* residual) const {
    T raw[3];
    for (int i = 0; i < 3; ++i) raw[i] = T(d_[i]) - T(k_) * r[0] * T(n_[i]);
    for (int i = 0; i < 3; ++i) {
      residual[i] = T(w_(i, 0)) * raw[0] + T(w_(i, 1)) * raw[1] + T(w_(i, 2)) * raw[2];
    }
    return true;
  }
  double d_[3], n_[3];
  double k_;
  Eigen::Matrix3d w_;
};
struct PriorResidual {
  PriorResidual(double mean, double sigma) : mean_(mean), sigma_(sigma) {}
  template <typename T>
  bool operator()(const T* const r, T* residual) const {
    residual[0] = (r[0] - T(mean_)) / T(sigma_);
    return true;
  }
  double mean_, sigma_;
};
}  // namespace

WheelRadiusEstimator::WheelRadiusEstimator(const DualReaderGeometry& g,
                                           const WheelRadiusOptions& o)
    : g_(g), o_(o) {
  std::string why;
  if (!o_.IsValid(&why)) throw ArgumentError("wheel radius estimator: " + why);
  if (!(g.spacing_m > g.a_half_length_m + g.b_half_length_m)) {
    throw ArgumentError("wheel radius estimator: reader spacing must exceed "
                        "the zones' half lengths");
  }
  if (g.counts_per_revolution < 1) {
    throw ArgumentError("wheel radius estimator: counts_per_revolution must be >= 1");
  }
}

RadiusEstimate WheelRadiusEstimator::AddPass(const TagPass& pass) {
  std::vector<EdgeDistance> d = PassDistances(pass, g_);
  for (const EdgeDistance& e : d) {
    if (!(e.counts > 0.0)) return est_;  // not a forward pass: ignore it
  }
  window_.push_back(d);
  while (static_cast<int>(window_.size()) > o_.window_passes) window_.pop_front();

  const double k = 2.0 * kPi / g_.counts_per_revolution;
  double r = est_.valid ? est_.radius_m : ClosedFormRadius(d, g_.counts_per_revolution);
  // Edges (A_in, A_out, B_in, B_out) to in-in, out-out, in-out.
  Eigen::Matrix<double, 3, 4> C;
  C << -1, 0, 1, 0,  //
      0, -1, 0, 1,   //
      -1, 0, 0, 1;
  const Eigen::Matrix3d cov_d = o_.edge_sigma_m * o_.edge_sigma_m * C * C.transpose();
  const Eigen::Matrix3d L = cov_d.llt().matrixL();
  const Eigen::Matrix3d W = L.inverse();
  ceres::Problem problem;
  for (const auto& pass_d : window_) {
    ceres::CostFunction* cost = new ceres::AutoDiffCostFunction<PassResidual, 3, 1>(
        new PassResidual(pass_d, k, W));
    ceres::LossFunction* loss =
        o_.cauchy_scale > 0.0 ? new ceres::CauchyLoss(o_.cauchy_scale) : nullptr;
    problem.AddResidualBlock(cost, loss, &r);
  }
  if (o_.prior_sigma_m > 0.0) {
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<PriorResidual, 1, 1>(
                                 new PriorResidual(o_.prior_radius_m, o_.prior_sigma_m)),
                             nullptr, &r);
  }
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = 50;
  so.function_tolerance = 1e-14;
  so.gradient_tolerance = 1e-16;
  so.parameter_tolerance = 1e-14;
  so.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  double sigma = 0.0;
  ceres::Covariance::Options co;
  ceres::Covariance cov(co);
  std::vector<std::pair<const double*, const double*>> blocks{{&r, &r}};
  if (cov.Compute(blocks, &problem)) {
    double c = 0.0;
    cov.GetCovarianceBlock(&r, &r, &c);
    sigma = std::sqrt(std::max(c, 0.0));
  }
  est_.valid = summary.IsSolutionUsable();
  est_.radius_m = r;
  est_.sigma_m = sigma;
  est_.speed_mps = PassSpeed(d);
  est_.passes = static_cast<int>(window_.size());
  return est_;
}

}  // namespace furrow
