#include "one_step_solver.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <sstream>

namespace furrow::internal {

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
// Steps of ROS34PW2 with one Jacobian.
constexpr int kJacobianReuse = 4;

// Dormand-Prince 5(4): nodes, coefficients, 5th-order weights (= row 7),
// error weights (5th minus 4th order), and the dense-output coefficients of
// Hairer's DOPRI5.
constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
constexpr double a21 = 1.0 / 5;
constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187,
                 a53 = 64448.0 / 6561, a54 = -212.0 / 729;
constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33,
                 a63 = 46732.0 / 5247, a64 = 49.0 / 176,
                 a65 = -5103.0 / 18656;
constexpr double a71 = 35.0 / 384, a73 = 500.0 / 1113, a74 = 125.0 / 192,
                 a75 = -2187.0 / 6784, a76 = 11.0 / 84;
constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920,
                 e5 = -17253.0 / 339200, e6 = 22.0 / 525, e7 = -1.0 / 40;
constexpr double d1 = -12715105075.0 / 11282082432.0,
                 d3 = 87487479700.0 / 32700410799.0,
                 d4 = -10690763975.0 / 1880347072.0,
                 d5 = 701980252875.0 / 199316789632.0,
                 d6 = -1453857185.0 / 822651844.0,
                 d7 = 69997945.0 / 29380423.0;

// ROS34PW2 (Rang & Angermann 2005), in the form
//   (I - h g J) k_i = h f(y + sum_j alpha_ij k_j) + h J sum_j gamma_ij k_j
//                     + h^2 gsum_i df/dt,
//   y1 = y + sum_i b_i k_i,  error = sum_i (b_i - bhat_i) k_i.
constexpr double rg = 0.43586652150845900;
constexpr double ra21 = 0.87173304301691801;
constexpr double ra31 = 0.84457060015369423, ra32 = -0.11299064236484185;
constexpr double ra41 = 0.0, ra42 = 0.0, ra43 = 1.0;
constexpr double rc21 = -0.87173304301691801;
constexpr double rc31 = -0.90338057013044082, rc32 = 0.054180672388095326;
constexpr double rc41 = 0.24212380706095346, rc42 = -1.2232505839045147,
                 rc43 = 0.54526025533510214;
constexpr double rb1 = rc41, rb2 = rc42, rb3 = 1.0 + rc43, rb4 = rg;
constexpr double rbh1 = 0.37810903145819369, rbh2 = -0.096042292212423178,
                 rbh3 = 0.5, rbh4 = 0.21793326075422950;

}  // namespace

OneStepSolver::OneStepSolver(OdeSystem& system,
                             const IntegratorOptions& options, Kind kind)
    : sys_(system),
      opt_(options),
      kind_(kind),
      n_(system.num_states()),
      nroots_(system.num_roots()) {
  for (Vec* v : {&yn_, &fn_, &yp_, &fp_, &y_ret_, &y1_, &f1_, &tmp_, &err_,
                 &fdt_, &y_mid_}) {
    v->setZero(n_);
  }
  for (Vec& k : k_) k.setZero(n_);
  for (Vec& d : dense_) d.setZero(n_);
  if (kind_ == Kind::kRosenbrockW) {
    jac_.setZero(n_, n_);
    w_.setZero(n_, n_);
    lu_ = Eigen::PartialPivLU<Eigen::MatrixXd>(n_);
  }
  g_lo_.setZero(nroots_);
  g_hi_.setZero(nroots_);
  g_mid_.setZero(nroots_);
  g_save_.setZero(nroots_);
  g_work_.setZero(nroots_);
  root_dir_.assign(static_cast<std::size_t>(nroots_), 0);
}

bool OneStepSolver::Fail(const std::string& why) {
  error_ = why;
  return false;
}

bool OneStepSolver::Rhs(double t, const Vec& y, Vec* f) {
  ++rhs_evals;
  try {
    sys_.Rhs(t, y.data(), f->data());
  } catch (const std::exception& e) {
    return Fail(std::string("right-hand side threw: ") + e.what());
  } catch (...) {
    return Fail("right-hand side threw an unknown exception");
  }
  return true;
}

bool OneStepSolver::Roots(double t, const Vec& y, Vec* g) {
  if (nroots_ == 0) return true;
  ++root_evals;
  try {
    sys_.Roots(t, y.data(), g->data());
  } catch (const std::exception& e) {
    return Fail(std::string("root function threw: ") + e.what());
  } catch (...) {
    return Fail("root function threw an unknown exception");
  }
  return true;
}

double OneStepSolver::ErrorNorm(const Vec& err, const Vec& y0,
                                const Vec& y1) const {
  double sum = 0.0;
  for (int i = 0; i < n_; ++i) {
    const double sc =
        opt_.abs_tol + opt_.rel_tol * std::max(std::fabs(y0[i]), std::fabs(y1[i]));
    const double r = err[i] / sc;
    sum += r * r;
  }
  return std::sqrt(sum / n_);
}

// Hairer's starting step: from the sizes of y, f(y) and f after a small
// explicit Euler step.
double OneStepSolver::InitialStep() {
  const int order = kind_ == Kind::kDormandPrince ? 5 : 3;
  double dnf = 0.0, dny = 0.0;
  for (int i = 0; i < n_; ++i) {
    const double sk = opt_.abs_tol + opt_.rel_tol * std::fabs(yn_[i]);
    dnf += (fn_[i] / sk) * (fn_[i] / sk);
    dny += (yn_[i] / sk) * (yn_[i] / sk);
  }
  double h = (dnf <= 1e-10 || dny <= 1e-10) ? 1e-6
                                            : 0.01 * std::sqrt(dny / dnf);
  if (opt_.max_step_s > 0.0) h = std::min(h, opt_.max_step_s);
  tmp_ = yn_ + h * fn_;
  if (!Rhs(tn_ + h, tmp_, &f1_)) return -1.0;
  double der2 = 0.0;
  for (int i = 0; i < n_; ++i) {
    const double sk = opt_.abs_tol + opt_.rel_tol * std::fabs(yn_[i]);
    const double d = (f1_[i] - fn_[i]) / sk;
    der2 += d * d;
  }
  der2 = std::sqrt(der2 / n_) / h;
  const double der12 = std::max(std::fabs(der2), std::sqrt(dnf / n_));
  const double h1 = der12 <= 1e-15 ? std::max(1e-6, h * 1e-3)
                                   : std::pow(0.01 / der12, 1.0 / order);
  h = std::min(100.0 * h, h1);
  if (opt_.max_step_s > 0.0) h = std::min(h, opt_.max_step_s);
  return h;
}

void OneStepSolver::Start(double t, const double* x) {
  tn_ = tp_ = t_ret_ = search_from_ = t;
  for (int i = 0; i < n_; ++i) yn_[i] = x[i];
  y_ret_ = yn_;
  have_step_ = false;
  if (!opt_.warm_restart) {
    h_next_ = 0.0;
  } else if (h_restart_ > 0.0) {
    // The step the controller grew to on the smooth stretch before is
    // often too long just after an input change (a rate-limited servo
    // leaves its limit inside the step); start no longer than the step the
    // controller proposed from the error of the first step after the last
    // restart.
    h_next_ = std::min(h_next_, h_restart_);
  }
  first_after_start_ = true;
  facold_ = 1e-4;
  last_rejected_ = false;
  error_.clear();
  // f at the start (the first stage, or Hermite's left slope); a failure
  // here surfaces at the next Advance.
  start_error_.clear();
  if (!Rhs(tn_, yn_, &fn_)) {
    start_error_ = error_;
    fn_.setConstant(std::numeric_limits<double>::quiet_NaN());
  } else if (!Roots(tn_, yn_, &g_lo_)) {
    start_error_ = error_;
  }
  jac_fresh_ = false;
  std::fill(root_dir_.begin(), root_dir_.end(), 0);
}

double OneStepSolver::TryDormandPrince(double h) {
  const double t = tn_;
  const Vec& y = yn_;
  Vec& k1 = k_[0];
  k1 = fn_;
  tmp_ = y + h * a21 * k1;
  if (!Rhs(t + c2 * h, tmp_, &k_[1])) return -1.0;
  tmp_ = y + h * (a31 * k1 + a32 * k_[1]);
  if (!Rhs(t + c3 * h, tmp_, &k_[2])) return -1.0;
  tmp_ = y + h * (a41 * k1 + a42 * k_[1] + a43 * k_[2]);
  if (!Rhs(t + c4 * h, tmp_, &k_[3])) return -1.0;
  tmp_ = y + h * (a51 * k1 + a52 * k_[1] + a53 * k_[2] + a54 * k_[3]);
  if (!Rhs(t + c5 * h, tmp_, &k_[4])) return -1.0;
  tmp_ = y + h * (a61 * k1 + a62 * k_[1] + a63 * k_[2] + a64 * k_[3] +
                  a65 * k_[4]);
  if (!Rhs(t + h, tmp_, &k_[5])) return -1.0;
  y1_ = y + h * (a71 * k1 + a73 * k_[2] + a74 * k_[3] + a75 * k_[4] +
                 a76 * k_[5]);
  if (!Rhs(t + h, y1_, &k_[6])) return -1.0;  // FSAL: f at the new point
  err_ = h * (e1 * k1 + e3 * k_[2] + e4 * k_[3] + e5 * k_[4] + e6 * k_[5] +
              e7 * k_[6]);
  for (int i = 0; i < n_; ++i) {
    if (!std::isfinite(y1_[i]) || !std::isfinite(k_[6][i])) {
      reject_reason_ = "a non-finite state or right-hand side in the step";
      return std::numeric_limits<double>::infinity();
    }
  }
  return ErrorNorm(err_, y, y1_);
}

double OneStepSolver::TryRosenbrock(double h) {
  const double t = tn_;
  const Vec& y = yn_;
  // Jacobian (the system's own, else forward differences) and df/dt. As a
  // W-method ROS34PW2 keeps its order with any matrix in place of J, so J is
  // reused for a few steps (and across restarts, where the inputs changed
  // by one control tick's command) and formed again after a rejected step.
  if (!jac_valid_ || (last_rejected_ && !jac_fresh_) ||
      steps_with_jac_ >= kJacobianReuse) {
    bool own = false;
    try {
      own = sys_.Jacobian(t, y.data(), jac_.data());
    } catch (const std::exception& e) {
      Fail(std::string("Jacobian threw: ") + e.what());
      return -1.0;
    } catch (...) {
      Fail("Jacobian threw an unknown exception");
      return -1.0;
    }
    if (!own) {
      const double srur = std::sqrt(kEps);
      const double scale = opt_.abs_tol / opt_.rel_tol;
      tmp_ = y;
      for (int j = 0; j < n_; ++j) {
        const double inc = srur * std::max(std::fabs(y[j]), scale);
        tmp_[j] = y[j] + inc;
        if (!Rhs(t, tmp_, &f1_)) return -1.0;
        tmp_[j] = y[j];
        jac_.col(j) = (f1_ - fn_) / inc;
      }
    }
    ++jac_evals;
    if (sys_.autonomous()) {
      fdt_.setZero();
    } else {
      const double dt = std::sqrt(kEps) * std::max(std::fabs(t), 1.0);
      if (!Rhs(t + dt, y, &f1_)) return -1.0;
      fdt_ = (f1_ - fn_) / dt;
    }
    if (!jac_.allFinite() || !fdt_.allFinite()) {
      reject_reason_ = "a non-finite Jacobian";
      jac_valid_ = false;
      return std::numeric_limits<double>::infinity();
    }
    jac_valid_ = true;
    jac_fresh_ = true;  // formed at (tn_, yn_): no use forming it again here
    steps_with_jac_ = 0;
  }
  ++steps_with_jac_;
  w_ = -(h * rg) * jac_;
  w_.diagonal().array() += 1.0;
  lu_.compute(w_);
  const double h2 = h * h;
  // Stage 1.
  tmp_ = h * fn_ + (h2 * rg) * fdt_;
  k_[0].noalias() = lu_.solve(tmp_);
  // Stage 2.
  y1_ = y + ra21 * k_[0];
  if (!Rhs(t + ra21 * h, y1_, &f1_)) return -1.0;
  err_ = rc21 * k_[0];  // sum gamma_ij k_j
  tmp_ = h * f1_ + (h2 * (rc21 + rg)) * fdt_;
  tmp_.noalias() += h * (jac_ * err_);
  k_[1].noalias() = lu_.solve(tmp_);
  // Stage 3.
  y1_ = y + ra31 * k_[0] + ra32 * k_[1];
  if (!Rhs(t + (ra31 + ra32) * h, y1_, &f1_)) return -1.0;
  err_ = rc31 * k_[0] + rc32 * k_[1];
  tmp_ = h * f1_ + (h2 * (rc31 + rc32 + rg)) * fdt_;
  tmp_.noalias() += h * (jac_ * err_);
  k_[2].noalias() = lu_.solve(tmp_);
  // Stage 4.
  y1_ = y + ra41 * k_[0] + ra42 * k_[1] + ra43 * k_[2];
  if (!Rhs(t + (ra41 + ra42 + ra43) * h, y1_, &f1_)) return -1.0;
  err_ = rc41 * k_[0] + rc42 * k_[1] + rc43 * k_[2];
  tmp_ = h * f1_ + (h2 * (rc41 + rc42 + rc43 + rg)) * fdt_;
  tmp_.noalias() += h * (jac_ * err_);
  k_[3].noalias() = lu_.solve(tmp_);
  y1_ = y + rb1 * k_[0] + rb2 * k_[1] + rb3 * k_[2] + rb4 * k_[3];
  err_ = (rb1 - rbh1) * k_[0] + (rb2 - rbh2) * k_[1] + (rb3 - rbh3) * k_[2] +
         (rb4 - rbh4) * k_[3];
  if (!y1_.allFinite()) {
    reject_reason_ = "a non-finite state in the step";
    return std::numeric_limits<double>::infinity();
  }
  // f at the new point: Hermite's right slope and the next step's start.
  if (!Rhs(t + h, y1_, &k_[6])) return -1.0;
  if (!k_[6].allFinite()) {
    reject_reason_ = "a non-finite right-hand side at the end of the step";
    return std::numeric_limits<double>::infinity();
  }
  return ErrorNorm(err_, y, y1_);
}

void OneStepSolver::Interpolate(double t, Vec* out) const {
  const double h = tn_ - tp_;
  if (h <= 0.0 || t >= tn_) {
    *out = yn_;
    return;
  }
  if (t <= tp_) {
    *out = yp_;
    return;
  }
  const double s = (t - tp_) / h;
  if (kind_ == Kind::kDormandPrince) {
    const double s1 = 1.0 - s;
    *out = dense_[0] +
           s * (dense_[1] + s1 * (dense_[2] + s * (dense_[3] + s1 * dense_[4])));
    return;
  }
  // Cubic Hermite through (tp_, yp_, fp_) and (tn_, yn_, fn_).
  const double s2 = s * s, s3 = s2 * s;
  const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s;
  const double h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
  *out = h00 * yp_ + (h10 * h) * fp_ + h01 * yn_ + (h11 * h) * fn_;
}

bool OneStepSolver::LocateRoot() {
  if (nroots_ == 0) return false;
  // Searches (search_from_, tn_] of the last accepted step; g_lo_ holds g
  // at search_from_.
  double tlo = std::max(tp_, search_from_);
  double thi = tn_;
  if (!(thi > tlo)) return false;
  if (!Roots(thi, yn_, &g_hi_)) return false;
  auto crosses = [](double a, double b) {
    return (a < 0.0 && b > 0.0) || (a > 0.0 && b < 0.0) ||
           (a != 0.0 && b == 0.0);
  };
  bool any = false;
  for (int i = 0; i < nroots_; ++i) any = any || crosses(g_lo_[i], g_hi_[i]);
  if (!any) {
    g_lo_ = g_hi_;
    search_from_ = tn_;
    return false;
  }
  const double ttol =
      100.0 * kEps * (std::fabs(tn_) + std::fabs(tn_ - tp_));
  Vec& g_lo = g_work_;  // preallocated: the sizes match, no allocation
  g_lo = g_lo_;
  double wlo = 1.0, whi = 1.0;  // Illinois weights
  int side = 0;
  for (int iter = 0; iter < 200 && thi - tlo > ttol; ++iter) {
    // Secant estimate of the earliest crossing.
    double tmid = thi;
    for (int i = 0; i < nroots_; ++i) {
      if (!crosses(g_lo[i], g_hi_[i])) continue;
      const double gl = wlo * g_lo[i], gh = whi * g_hi_[i];
      double ts = thi - g_hi_[i] * whi * (thi - tlo) / (gh - gl);
      if (!(ts > tlo) || !(ts < thi)) ts = 0.5 * (tlo + thi);
      tmid = std::min(tmid, ts);
    }
    const double guard = 0.5 * ttol;
    tmid = std::clamp(tmid, tlo + guard, thi - guard);
    Interpolate(tmid, &y_mid_);
    if (!Roots(tmid, y_mid_, &g_mid_)) return false;
    bool left = false;
    for (int i = 0; i < nroots_; ++i) left = left || crosses(g_lo[i], g_mid_[i]);
    if (left) {
      thi = tmid;
      g_hi_ = g_mid_;
      whi = 1.0;
      wlo = side == -1 ? 0.5 * wlo : 1.0;
      side = -1;
    } else {
      tlo = tmid;
      g_lo = g_mid_;
      wlo = 1.0;
      whi = side == 1 ? 0.5 * whi : 1.0;
      side = 1;
    }
  }
  for (int i = 0; i < nroots_; ++i) {
    const bool c = crosses(g_lo[i], g_hi_[i]);
    root_dir_[static_cast<std::size_t>(i)] =
        !c ? 0 : (g_hi_[i] > g_lo[i] ? 1 : -1);
  }
  t_root_ = thi;
  g_lo_ = g_hi_;  // the search goes on from the root
  search_from_ = thi;
  return true;
}

OneStepResult OneStepSolver::FailHere() {
  t_ret_ = tn_;
  y_ret_ = yn_;
  return OneStepResult::kFailure;
}

OneStepResult OneStepSolver::ReturnRoot() {
  t_ret_ = t_root_;
  Interpolate(t_root_, &y_ret_);
  return OneStepResult::kRoot;
}

OneStepResult OneStepSolver::Advance(double t_out, double t_stop) {
  error_.clear();
  std::fill(root_dir_.begin(), root_dir_.end(), 0);
  if (!start_error_.empty()) {
    Fail(start_error_ + " (at the start, t = " + std::to_string(tn_) + " s)");
    return FailHere();
  }
  if (!fn_.allFinite()) {
    Fail("right-hand side not finite at the start, t = " +
         std::to_string(tn_) + " s");
    return FailHere();
  }
  // A root still inside the last step, after the one returned before.
  if (have_step_ && search_from_ < tn_) {
    const double from = search_from_;
    g_save_ = g_lo_;
    if (LocateRoot()) {
      if (t_root_ <= t_out) return ReturnRoot();
      search_from_ = from;  // after t_out: found again by a later call
      g_lo_ = g_save_;
    }
    if (!error_.empty()) return FailHere();
  }
  long nsteps = 0;
  while (tn_ < t_out) {
    if (++nsteps > opt_.max_num_steps) {
      Fail("too much work: " + std::to_string(opt_.max_num_steps) +
           " steps before t = " + std::to_string(t_out) + " s");
      t_ret_ = tn_;
      y_ret_ = yn_;
      return OneStepResult::kFailure;
    }
    double h = h_next_;
    if (!(h > 0.0)) {
      h = InitialStep();
      if (h < 0.0) {
        t_ret_ = tn_;
        y_ret_ = yn_;
        return OneStepResult::kFailure;
      }
    }
    if (opt_.max_step_s > 0.0) h = std::min(h, opt_.max_step_s);
    // Never past the stop time; land on it exactly.
    bool to_stop = false;
    if (tn_ + h >= t_stop - 4.0 * kEps * std::fabs(t_stop)) {
      h = t_stop - tn_;
      to_stop = true;
    } else if (tn_ + 1.1 * h > t_stop) {
      h = 0.5 * (t_stop - tn_);  // two equal steps rather than a sliver
    }
    const double hmin = 16.0 * kEps * std::max(std::fabs(tn_), 1.0);
    if (h < hmin && !to_stop) {  // a sliver up to the stop time is taken
      Fail("step size " + std::to_string(h) + " s below the minimum at t = " +
           std::to_string(tn_) + " s");
      t_ret_ = tn_;
      y_ret_ = yn_;
      return OneStepResult::kFailure;
    }
    const double err = kind_ == Kind::kDormandPrince ? TryDormandPrince(h)
                                                     : TryRosenbrock(h);
    if (err < 0.0) {  // the right-hand side or Jacobian threw
      t_ret_ = tn_;
      y_ret_ = yn_;
      return OneStepResult::kFailure;
    }
    const bool dp = kind_ == Kind::kDormandPrince;
    if (!(err <= 1.0)) {
      ++error_test_failures;
      if (std::isfinite(err)) reject_reason_ = nullptr;
      if (++rejections_in_a_row_ >= 10) {
        Fail("the error test failed 10 times in a row at t = " +
             std::to_string(tn_) + " s with step " + std::to_string(h) +
             " s" +
             (reject_reason_ != nullptr
                  ? std::string(" (last: ") + reject_reason_ + ")"
                  : std::string()));
        t_ret_ = tn_;
        y_ret_ = yn_;
        return OneStepResult::kFailure;
      }
      const double fac = std::isfinite(err)
                             ? std::max(0.2, 0.9 * std::pow(err, dp ? -0.2 : -1.0 / 3.0))
                             : 0.25;
      h_next_ = h * std::min(1.0, fac);
      last_rejected_ = true;
      continue;
    }
    // Accepted.
    ++steps;
    jac_fresh_ = false;
    rejections_in_a_row_ = 0;

    double fac;
    if (dp) {
      // DOPRI5's PI controller (beta = 0.04).
      const double fac11 = std::pow(std::max(err, 1e-10), 0.2 - 0.04 * 0.75);
      fac = fac11 / std::pow(facold_, 0.04) / 0.9;
      fac = std::clamp(fac, 0.1, 5.0);  // h grows at most 10x, shrinks 5x
      facold_ = std::max(err, 1e-4);
      fac = 1.0 / fac;
    } else {
      fac = std::clamp(0.9 * std::pow(std::max(err, 1e-10), -1.0 / 3.0), 0.2,
                       5.0);
    }
    if (last_rejected_) fac = std::min(fac, 1.0);
    last_rejected_ = false;
    const double h_prop = h * fac;
    if (first_after_start_) {
      h_restart_ = h_prop;
      first_after_start_ = false;
    }
    tp_ = tn_;
    yp_ = yn_;
    fp_ = fn_;
    tn_ = to_stop ? t_stop : tn_ + h;
    yn_ = y1_;
    fn_ = k_[6];
    have_step_ = true;
    // A step cut short by the stop time keeps the step size the error
    // allowed before the cut, for the next interval.
    h_next_ = to_stop ? std::max(h_prop, h_next_ > 0.0 ? h_next_ : h_prop)
                      : h_prop;
    if (dp) {
      const Vec& ydiff = tmp_;
      tmp_ = yn_ - yp_;
      dense_[0] = yp_;
      dense_[1] = ydiff;
      dense_[2] = h * fp_ - ydiff;
      dense_[3] = ydiff - h * fn_ - dense_[2];
      dense_[4] = h * (d1 * k_[0] + d3 * k_[2] + d4 * k_[3] + d5 * k_[4] +
                       d6 * k_[5] + d7 * k_[6]);
    }
    if (nroots_ > 0) {
      const double from = search_from_;
      g_save_ = g_lo_;
      if (LocateRoot()) {
        if (t_root_ <= t_out) return ReturnRoot();
        // A root after the output time: return at t_out first; a later
        // call finds it again.
        search_from_ = from;
        g_lo_ = g_save_;
      }
      if (!error_.empty()) return FailHere();
    }
  }
  if (tn_ == t_out) {
    t_ret_ = tn_;
    y_ret_ = yn_;
  } else {
    t_ret_ = t_out;
    Interpolate(t_out, &y_ret_);
  }
  return OneStepResult::kReached;
}

}  // namespace furrow::internal
