#pragma once
// Furrow's own one-step solvers behind Integrator (internal header): the
// explicit Dormand-Prince 5(4) pair and the linearly implicit Rosenbrock-W
// method ROS34PW2, with the same contract as the SUNDIALS methods (stop
// time, dense output at an output time before it, root location, warm
// restart, failures as statuses). They work on the state in place with
// work space allocated once, so a step costs the right-hand sides and a
// few loops over the state, not a library's vector dispatch.
//
// Dormand-Prince 5(4) (Dormand & Prince 1980; Hairer, Norsett & Wanner,
// Solving ODEs I, II.5): 7 stages, first same as last (6 right-hand sides
// per step), local extrapolation (the 5th-order solution is kept), error
// from the embedded 4th-order one, the step-size controller and the
// continuous extension of order 4 of Hairer's DOPRI5.
//
// ROS34PW2 (Rang & Angermann, BIT 45, 2005): a 4-stage Rosenbrock-W method
// of order 3 with an embedded order-2 solution, stiffly accurate and
// L-stable. Each step solves with W = I - h gamma J (dense LU, partial
// pivoting); J is the system's own Jacobian (OdeSystem::Jacobian) or
// forward differences; as a W-method its order does not depend on J being
// exact. A time derivative of f (non-autonomous systems) enters by a
// forward difference in t. Dense output: cubic Hermite through the two
// ends of the step (order 3, as the method).
//
// Roots: after each accepted step the root functions are evaluated at its
// end; a sign change against the start is located on the dense output by
// the Illinois variant of regula falsi to a time tolerance of
// 100 eps (|t| + |h|), and reported at the end of the final bracket (where
// the function has already changed sign), as CVODE does.

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "furrow/sim/integrator.h"

namespace furrow::internal {

/// Outcome of OneStepSolver::Advance.
enum class OneStepResult { kReached, kRoot, kFailure };

/// One of Furrow's one-step methods; see the file comment.
class OneStepSolver {
 public:
  enum class Kind { kDormandPrince, kRosenbrockW };

  OneStepSolver(OdeSystem& system, const IntegratorOptions& options,
                Kind kind);

  /// Starts (or restarts) at (t, x). A restart keeps the step size the
  /// solver would have tried next when warm_restart is set.
  void Start(double t, const double* x);

  /// Integrates towards t_out (> time()) without stepping past t_stop
  /// (>= t_out). On return, time()/state() are at t_out, at a located root,
  /// or where it failed.
  OneStepResult Advance(double t_out, double t_stop);

  double time() const { return t_ret_; }
  const double* state() const { return y_ret_.data(); }
  const std::vector<int>& roots() const { return root_dir_; }
  const std::string& error() const { return error_; }
  /// Counters; steps, rhs, jac, etf are kept over restarts.
  long steps = 0, rhs_evals = 0, jac_evals = 0, error_test_failures = 0,
       root_evals = 0;

 private:
  using Vec = Eigen::VectorXd;
  bool Rhs(double t, const Vec& y, Vec* f);
  bool Roots(double t, const Vec& y, Vec* g);
  double ErrorNorm(const Vec& err, const Vec& y0, const Vec& y1) const;
  double InitialStep();
  // One attempt of a step of size h from (tn_, yn_): writes the candidate
  // into y1_ and returns its error norm (< 0: the right-hand side failed).
  double TryDormandPrince(double h);
  double TryRosenbrock(double h);
  // Dense output on the last accepted step [tp_, tn_] at t, into *out.
  void Interpolate(double t, Vec* out) const;
  // Looks for a root in the last accepted step after search_from_; true
  // if found (then t_root_ and root_dir_ are set, and the search goes on
  // from t_root_).
  bool LocateRoot();
  OneStepResult ReturnRoot();
  // Returns kFailure with time()/state() where the solver stands.
  OneStepResult FailHere();
  bool Fail(const std::string& why);

  OdeSystem& sys_;
  IntegratorOptions opt_;
  Kind kind_;
  int n_;
  int nroots_;
  // Current accepted point (tn_, yn_, fn_ = f(tn_, yn_)), the previous one
  // (tp_, yp_, fp_) for dense output, and the returned point.
  double tn_ = 0.0, tp_ = 0.0, t_ret_ = 0.0;
  Vec yn_, fn_, yp_, fp_, y_ret_;
  bool have_step_ = false;  // [tp_, tn_] is an accepted step
  double h_next_ = 0.0;     // step to try next (0: estimate)
  double facold_ = 1e-4;    // DOPRI5's controller memory
  double h_restart_ = 0.0;  // first step accepted after the last restart
  bool first_after_start_ = true;
  bool last_rejected_ = false;
  int rejections_in_a_row_ = 0;
  // Stages and work vectors.
  Vec k_[7];
  Vec y1_, f1_, tmp_, err_, dense_[5];
  // Rosenbrock: Jacobian, W's LU, df/dt.
  Eigen::MatrixXd jac_, w_;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu_;
  Vec fdt_;
  bool jac_valid_ = false;
  bool jac_fresh_ = false;  // formed at the current point (tn_, yn_)
  int steps_with_jac_ = 0;
  // Roots: values at tp_ (start of the searched interval) and tn_.
  Vec g_lo_, g_hi_, g_mid_, y_mid_, g_save_, g_work_;
  double search_from_ = 0.0;  // roots are searched after this time
  double t_root_ = 0.0;       // the last root located
  std::vector<int> root_dir_;
  std::string error_;        // a failure's message (empty: none)
  std::string start_error_;  // a failure in Start, reported by Advance
  const char* reject_reason_ = nullptr;  // why the last trial step was
                                         // rejected, if not the error test
};

}  // namespace furrow::internal
