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
      {D + a - b, p.b_in_n - p.a_in_n, p.b_in_s - p.a_in_s,
       0.5 * (p.a_in_kg + p.b_in_kg)},  // in-in
      {D - a + b, p.b_out_n - p.a_out_n, p.b_out_s - p.a_out_s,
       0.5 * (p.a_out_kg + p.b_out_kg)},  // out-out
      {D + a + b, p.b_out_n - p.a_in_n, p.b_out_s - p.a_in_s,
       0.5 * (p.a_in_kg + p.b_out_kg)},  // in-out
      {D - a - b, p.b_in_n - p.a_out_n, p.b_in_s - p.a_out_s,
       0.5 * (p.a_out_kg + p.b_in_kg)},  // out-in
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
  if (!std::isfinite(load_sensitivity_prior_m_per_kg))
    return Invalid(error, "load_sensitivity_prior_m_per_kg must be finite");
  if (!(load_sensitivity_sigma_m_per_kg > 0.0) ||
      !std::isfinite(load_sensitivity_sigma_m_per_kg))
    return Invalid(error, "load_sensitivity_sigma_m_per_kg must be > 0");
  return true;
}

namespace {
// W (d - k R(m) n) for one pass's in-in, out-out and in-out distances, W
// the inverse Cholesky factor of their covariance; R(m) = p[0] + p[1] (m -
// m_ref) (p[1] held at 0 by the constant model).
struct PassResidual {
  PassResidual(const std::vector<EdgeDistance>& d, double k, const Eigen::Matrix3d& w,
               double m_ref)
      : k_(k), w_(w) {
    for (int i = 0; i < 3; ++i) {
      d_[i] = d[static_cast<std::size_t>(i)].distance_m;
      n_[i] = d[static_cast<std::size_t>(i)].counts;
      dm_[i] = d[static_cast<std::size_t>(i)].payload_kg - m_ref;
    }
  }
  template <typename T>
  bool operator()(const T* const p, T* residual) const {
    T raw[3];
    for (int i = 0; i < 3; ++i) {
      raw[i] = T(d_[i]) - T(k_) * (p[0] + p[1] * T(dm_[i])) * T(n_[i]);
    }
    for (int i = 0; i < 3; ++i) {
      residual[i] = T(w_(i, 0)) * raw[0] + T(w_(i, 1)) * raw[1] + T(w_(i, 2)) * raw[2];
    }
    return true;
  }
  double d_[3], n_[3], dm_[3];
  double k_;
  Eigen::Matrix3d w_;
};
// (p[index] - mean) / sigma.
struct PriorResidual {
  PriorResidual(int index, double mean, double sigma)
      : index_(index), mean_(mean), sigma_(sigma) {}
  template <typename T>
  bool operator()(const T* const p, T* residual) const {
    residual[0] = (p[index_] - T(mean_)) / T(sigma_);
    return true;
  }
  int index_;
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

  const bool linear = o_.load_model == RadiusLoadModel::kLinear;
  // m_ref: the mean payload of the distances used (in-in, out-out, in-out).
  double m_ref = 0.0;
  if (linear) {
    for (const auto& pass_d : window_) {
      for (int i = 0; i < 3; ++i) m_ref += pass_d[static_cast<std::size_t>(i)].payload_kg;
    }
    m_ref /= 3.0 * static_cast<double>(window_.size());
  }
  const double k = 2.0 * kPi / g_.counts_per_revolution;
  // Start from the previous fit moved to the new m_ref, or from the new
  // pass's closed form for the first.
  double p[2] = {0.0, 0.0};
  if (est_.valid) {
    p[1] = linear ? est_.load_sensitivity_m_per_kg : 0.0;
    p[0] = est_.reference_radius_m + p[1] * (m_ref - est_.reference_payload_kg);
  } else {
    p[0] = ClosedFormRadius(d, g_.counts_per_revolution);
    p[1] = linear ? o_.load_sensitivity_prior_m_per_kg : 0.0;
  }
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
    ceres::CostFunction* cost = new ceres::AutoDiffCostFunction<PassResidual, 3, 2>(
        new PassResidual(pass_d, k, W, m_ref));
    ceres::LossFunction* loss =
        o_.cauchy_scale > 0.0 ? new ceres::CauchyLoss(o_.cauchy_scale) : nullptr;
    problem.AddResidualBlock(cost, loss, p);
  }
  if (o_.prior_sigma_m > 0.0) {
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<PriorResidual, 1, 2>(
                                 new PriorResidual(0, o_.prior_radius_m, o_.prior_sigma_m)),
                             nullptr, p);
  }
  if (linear) {
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<PriorResidual, 1, 2>(new PriorResidual(
            1, o_.load_sensitivity_prior_m_per_kg, o_.load_sensitivity_sigma_m_per_kg)),
        nullptr, p);
  } else {
    // The constant model: k_m is not a parameter.
    problem.SetManifold(p, new ceres::SubsetManifold(2, {1}));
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
  // The covariance of (R_ref, k_m) in the ambient space (the constant
  // model's k_m row and column are 0).
  double c[4] = {0.0, 0.0, 0.0, 0.0};
  ceres::Covariance::Options co;
  ceres::Covariance cov(co);
  std::vector<std::pair<const double*, const double*>> blocks{{p, p}};
  if (cov.Compute(blocks, &problem)) cov.GetCovarianceBlock(p, p, c);
  est_.valid = summary.IsSolutionUsable();
  est_.reference_radius_m = p[0];
  est_.reference_payload_kg = m_ref;
  est_.load_sensitivity_m_per_kg = linear ? p[1] : 0.0;
  est_.var_reference_m2 = std::max(c[0], 0.0);
  est_.cov_reference_sensitivity_m2_per_kg = linear ? c[1] : 0.0;
  est_.var_sensitivity_m2_per_kg2 = linear ? std::max(c[3], 0.0) : 0.0;
  est_.speed_mps = PassSpeed(d);
  est_.passes = static_cast<int>(window_.size());
  const double m_pass =
      0.25 * (pass.a_in_kg + pass.a_out_kg + pass.b_in_kg + pass.b_out_kg);
  const RadiusEstimate at = Predict(m_pass);
  est_.payload_kg = at.payload_kg;
  est_.radius_m = at.radius_m;
  est_.sigma_m = at.sigma_m;
  return est_;
}

RadiusEstimate WheelRadiusEstimator::Predict(double payload_kg) const {
  RadiusEstimate e = est_;
  if (o_.load_model == RadiusLoadModel::kConstant) {
    e.payload_kg = payload_kg;
    e.radius_m = est_.reference_radius_m;
    e.sigma_m = std::sqrt(est_.var_reference_m2);
    return e;
  }
  const double dm = payload_kg - est_.reference_payload_kg;
  e.payload_kg = payload_kg;
  e.radius_m = est_.reference_radius_m + est_.load_sensitivity_m_per_kg * dm;
  const double var = est_.var_reference_m2 +
                     2.0 * dm * est_.cov_reference_sensitivity_m2_per_kg +
                     dm * dm * est_.var_sensitivity_m2_per_kg2;
  e.sigma_m = std::sqrt(std::max(var, 0.0));
  return e;
}

}  // namespace furrow
