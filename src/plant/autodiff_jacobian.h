#pragma once
// Forward-mode automatic differentiation of a plant's right-hand side,
// written once as a template over the scalar type (DerivativesT): each
// state carries its derivatives with respect to all n states in Eigen's
// AutoDiffScalar over a fixed-size vector, so a Jacobian costs one
// evaluation and no heap allocation. Private to src/plant: the AutoDiff
// header stays out of the public headers (and so out of users' compiles).
#include <array>

#include <unsupported/Eigen/AutoDiff>

namespace furrow {

/// A scalar with its derivatives with respect to N states.
template <int N>
using AutoDiffState = Eigen::AutoDiffScalar<Eigen::Matrix<double, N, 1>>;

/// Seeds x as the N independent variables, calls rhs(x_ad, xdot_ad) (which
/// writes the N derivatives in AutoDiffState<N>), and writes the Jacobian
/// d xdot_i / d x_j column-major to jac[i + j * N].
template <int N, typename Rhs>
void ForwardJacobian(const double* x, double* jac, const Rhs& rhs) {
  using Ad = AutoDiffState<N>;
  std::array<Ad, N> xa;
  std::array<Ad, N> fa;
  for (int j = 0; j < N; ++j) {
    xa[j] = Ad(x[j], N, j);
    fa[j] = Ad(0.0);
  }
  rhs(xa.data(), fa.data());
  for (int j = 0; j < N; ++j) {
    for (int i = 0; i < N; ++i) jac[i + j * N] = fa[i].derivatives()[j];
  }
}

}  // namespace furrow
