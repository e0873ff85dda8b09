#include "furrow/sim/integrator.h"

#include <arkode/arkode_erkstep.h>
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <limits>
#include <sstream>
#include <string>
#include <utility>

#include "furrow/core/error.h"
#include "furrow/core/validity.h"
#include "one_step_solver.h"

namespace furrow {

const char* IntegratorMethodName(IntegratorOptions::Method m) {
  switch (m) {
    case IntegratorOptions::Method::kErk: return "erk";
    case IntegratorOptions::Method::kAdams: return "adams";
    case IntegratorOptions::Method::kBdf: return "bdf";
    case IntegratorOptions::Method::kDopri5: return "dopri5";
    case IntegratorOptions::Method::kRos34pw2: return "ros34pw2";
  }
  return "unknown";
}

bool IntegratorOptions::IsValid(std::string* error) const {
  if (!(rel_tol > 0.0) || !std::isfinite(rel_tol)) {
    return InvalidField(error, "rel_tol", rel_tol, "> 0");
  }
  if (!(abs_tol > 0.0) || !std::isfinite(abs_tol)) {
    return InvalidField(error, "abs_tol", abs_tol, "> 0");
  }
  if (!(max_step_s >= 0.0) || !std::isfinite(max_step_s) ||
      (max_step_s != 0.0 && max_step_s < kMinMaxStepS)) {
    return InvalidField(error, "max_step_s", max_step_s,
                        "0 (no limit) or >= 1e-6 s");
  }
  if (max_num_steps <= 0) {
    return Invalid(error, "max_num_steps = " + std::to_string(max_num_steps) +
                              ", expected > 0");
  }
  if (method != Method::kErk && method != Method::kAdams &&
      method != Method::kBdf && method != Method::kDopri5 &&
      method != Method::kRos34pw2) {
    return Invalid(error,
                   "method = " + std::to_string(static_cast<int>(method)) +
                       ", expected dopri5, ros34pw2, erk, adams or bdf");
  }
  return true;
}

struct Integrator::Impl {
  OdeSystem* system = nullptr;
  IntegratorOptions options;
  // Which package steps: CVODE (Adams, BDF), ARKODE's ERKStep, or one of
  // Furrow's one-step methods (own).
  bool erk = false;
  // Furrow's own one-step methods (Dormand-Prince, ROS34PW2).
  std::unique_ptr<internal::OneStepSolver> own;
  int n = 0;
  int nroots = 0;
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
  SUNNonlinearSolver NLS = nullptr;
  void* mem = nullptr;
  bool initialized = false;
  double t = 0.0;
  std::vector<int> root_info;
  std::string error;           // message of the last failure
  std::string callback_error;  // exception text from Rhs/Roots
  IntegratorStats base;        // counters from before the last re-init
  // The solver stepped since the last (re-)initialisation: only then are
  // its counters its own (CVODE resets its Jacobian count, and ARKODE its
  // root-function count, at the first step after a restart, not at the
  // restart itself).
  bool advanced = false;
  double last_h = 0.0;         // last accepted step (for warm restarts)
  long dq_rhs_evals = 0;       // evaluations for the Jacobian (all time)
  long own_jac_evals = 0;      // Jacobians from the system (all time)

  ~Impl() {
    if (mem != nullptr) {
      if (erk) {
        ERKStepFree(&mem);
      } else {
        CVodeFree(&mem);
      }
    }
    if (NLS != nullptr) SUNNonlinSolFree(NLS);
    if (LS != nullptr) SUNLinSolFree(LS);
    if (A != nullptr) SUNMatDestroy(A);
    if (y != nullptr) N_VDestroy(y);
    if (ctx != nullptr) SUNContext_Free(&ctx);
  }

  static int RhsTrampoline(realtype t, N_Vector y, N_Vector ydot, void* ud) {
    auto* self = static_cast<Impl*>(ud);
    try {
      const double* x = N_VGetArrayPointer(y);
      double* xd = N_VGetArrayPointer(ydot);
      self->system->Rhs(t, x, xd);
      for (int i = 0; i < self->n; ++i) {
        if (!std::isfinite(xd[i])) {
          std::ostringstream os;
          os << "right-hand side component " << i << " is " << xd[i]
             << " at t = " << t << " s";
          self->callback_error = os.str();
          return 1;  // recoverable: the solver retries with a smaller step
        }
      }
      return 0;
    } catch (const std::exception& e) {
      self->callback_error = std::string("right-hand side threw: ") + e.what();
      return -1;
    } catch (...) {
      self->callback_error = "right-hand side threw an unknown exception";
      return -1;
    }
  }

  // Dense Jacobian for BDF's Newton iteration: the system's own (exact, by
  // automatic differentiation in the plants) when it has one; otherwise
  // forward differences, column by column, into CVODE's matrix. CVODE's own
  // difference-quotient Jacobian clones an N_Vector on every call; this one
  // uses the work vectors CVODE hands in, so the step loop allocates
  // nothing. Increment per column: sqrt(eps) * max(|x_j|, abs_tol /
  // rel_tol), the tolerances' notion of a state's scale.
  static int JacTrampoline(realtype t, N_Vector y, N_Vector fy, SUNMatrix J,
                           void* ud, N_Vector tmp1, N_Vector tmp2,
                           N_Vector /*tmp3*/) {
    auto* self = static_cast<Impl*>(ud);
    const double* x = N_VGetArrayPointer(y);
    try {
      // A dense SUNMatrix stores its columns contiguously (column-major).
      double* data = SUNDenseMatrix_Data(J);
      if (self->system->Jacobian(t, x, data)) {
        ++self->own_jac_evals;
        for (int k = 0; k < self->n * self->n; ++k) {
          if (!std::isfinite(data[k])) {
            self->callback_error = "Jacobian entry " + std::to_string(k) +
                                   " is not finite at t = " +
                                   std::to_string(t) + " s";
            return 1;
          }
        }
        return 0;
      }
      const double* f0 = N_VGetArrayPointer(fy);
      double* xp = N_VGetArrayPointer(tmp1);
      double* f1 = N_VGetArrayPointer(tmp2);
      const double srur = std::sqrt(std::numeric_limits<double>::epsilon());
      const double scale = self->options.abs_tol / self->options.rel_tol;
      for (int i = 0; i < self->n; ++i) xp[i] = x[i];
      for (int j = 0; j < self->n; ++j) {
        const double inc = srur * std::max(std::fabs(x[j]), scale);
        xp[j] = x[j] + inc;
        self->system->Rhs(t, xp, f1);
        ++self->dq_rhs_evals;
        xp[j] = x[j];
        double* col = SUNDenseMatrix_Column(J, j);
        for (int i = 0; i < self->n; ++i) {
          col[i] = (f1[i] - f0[i]) / inc;
          if (!std::isfinite(col[i])) return 1;
        }
      }
    } catch (const std::exception& e) {
      self->callback_error = std::string("right-hand side threw: ") + e.what();
      return -1;
    } catch (...) {
      self->callback_error = "the Jacobian threw an unknown exception";
      return -1;
    }
    return 0;
  }

  static int RootTrampoline(realtype t, N_Vector y, realtype* g, void* ud) {
    auto* self = static_cast<Impl*>(ud);
    try {
      self->system->Roots(t, N_VGetArrayPointer(y), g);
      return 0;
    } catch (const std::exception& e) {
      self->callback_error = std::string("root function threw: ") + e.what();
      return -1;
    } catch (...) {
      self->callback_error = "root function threw an unknown exception";
      return -1;
    }
  }

  static void ErrHandler(int code, const char* module,
                         const char* function, char* msg, void* ud) {
    // Warnings (code > 0) are not failures; skipping them keeps the step
    // loop free of allocations.
    if (code > 0) return;
    auto* self = static_cast<Impl*>(ud);
    self->error = std::string(module) + "::" + function + ": " + msg;
  }

  void Check(int flag, const char* what) {
    if (flag < 0) {
      throw std::runtime_error(std::string("SUNDIALS setup failed in ") +
                               what + " (flag " + std::to_string(flag) +
                               "): " + error);
    }
  }

  // Counters since the last (re-)initialisation (CVODE) or since the start
  // (ARKODE: ERKStepReset keeps them).
  IntegratorStats Current() const {
    IntegratorStats s;
    if (own != nullptr) {
      s.steps = own->steps;
      s.rhs_evals = own->rhs_evals;
      s.jac_evals = own->jac_evals;
      s.error_test_failures = own->error_test_failures;
      s.root_evals = own->root_evals;
      return s;
    }
    if (mem == nullptr || !initialized) return s;
    if (erk) {
      long nfe = 0;
      ERKStepGetNumSteps(mem, &s.steps);
      ERKStepGetNumRhsEvals(mem, &nfe);
      s.rhs_evals = nfe;
      ERKStepGetNumErrTestFails(mem, &s.error_test_failures);
      if (nroots > 0) ERKStepGetNumGEvals(mem, &s.root_evals);
      return s;
    }
    CVodeGetNumSteps(mem, &s.steps);
    CVodeGetNumRhsEvals(mem, &s.rhs_evals);
    if (options.method == IntegratorOptions::Method::kBdf) {
      CVodeGetNumJacEvals(mem, &s.jac_evals);  // Adams has no linear solver
    }
    CVodeGetNumErrTestFails(mem, &s.error_test_failures);
    CVodeGetNumNonlinSolvConvFails(mem, &s.nonlinear_conv_failures);
    if (nroots > 0) CVodeGetNumGEvals(mem, &s.root_evals);
    return s;
  }

  void Accumulate() {
    IntegratorStats c = Current();
    base.steps += c.steps;
    base.rhs_evals += c.rhs_evals;
    base.jac_evals += c.jac_evals;
    base.error_test_failures += c.error_test_failures;
    base.nonlinear_conv_failures += c.nonlinear_conv_failures;
    base.root_evals += c.root_evals;
  }

  // The last step the solver accepted (0 before the first).
  double LastStep() const {
    double h = 0.0;
    if (erk) {
      ERKStepGetLastStep(mem, &h);
    } else {
      CVodeGetLastStep(mem, &h);
    }
    return std::isfinite(h) ? std::fabs(h) : 0.0;
  }

  void InitCvode(double t0) {
    const bool bdf = options.method == IntegratorOptions::Method::kBdf;
    mem = CVodeCreate(bdf ? CV_BDF : CV_ADAMS, ctx);
    if (mem == nullptr) throw std::runtime_error("CVODE allocation failed");
    Check(CVodeSetErrHandlerFn(mem, &Impl::ErrHandler, this),
          "CVodeSetErrHandlerFn");
    Check(CVodeInit(mem, &Impl::RhsTrampoline, t0, y), "CVodeInit");
    Check(CVodeSetUserData(mem, this), "CVodeSetUserData");
    Check(CVodeSStolerances(mem, options.rel_tol, options.abs_tol),
          "CVodeSStolerances");
    if (bdf) {
      A = SUNDenseMatrix(n, n, ctx);
      LS = SUNLinSol_Dense(y, A, ctx);
      if (A == nullptr || LS == nullptr) {
        throw std::runtime_error("CVODE dense linear solver allocation failed");
      }
      Check(CVodeSetLinearSolver(mem, LS, A), "CVodeSetLinearSolver");
      Check(CVodeSetJacFn(mem, &Impl::JacTrampoline), "CVodeSetJacFn");
    } else {
      // Adams: functional (fixed-point) iteration, no Jacobian, no LU.
      NLS = SUNNonlinSol_FixedPoint(y, 0, ctx);
      if (NLS == nullptr) {
        throw std::runtime_error("CVODE fixed-point solver allocation failed");
      }
      Check(CVodeSetNonlinearSolver(mem, NLS), "CVodeSetNonlinearSolver");
    }
    Check(CVodeSetMaxNumSteps(mem, options.max_num_steps),
          "CVodeSetMaxNumSteps");
    if (options.max_step_s > 0.0) {
      Check(CVodeSetMaxStep(mem, options.max_step_s), "CVodeSetMaxStep");
    }
    if (nroots > 0) {
      Check(CVodeRootInit(mem, nroots, &Impl::RootTrampoline),
            "CVodeRootInit");
      Check(CVodeSetNoInactiveRootWarn(mem), "CVodeSetNoInactiveRootWarn");
    }
  }

  void InitErk(double t0) {
    mem = ERKStepCreate(&Impl::RhsTrampoline, t0, y, ctx);
    if (mem == nullptr) throw std::runtime_error("ARKODE allocation failed");
    Check(ERKStepSetErrHandlerFn(mem, &Impl::ErrHandler, this),
          "ERKStepSetErrHandlerFn");
    Check(ERKStepSetUserData(mem, this), "ERKStepSetUserData");
    Check(ERKStepSStolerances(mem, options.rel_tol, options.abs_tol),
          "ERKStepSStolerances");
    Check(ERKStepSetTableNum(mem, ARKODE_DORMAND_PRINCE_7_4_5),
          "ERKStepSetTableNum");
    Check(ERKStepSetMaxNumSteps(mem, options.max_num_steps),
          "ERKStepSetMaxNumSteps");
    if (options.max_step_s > 0.0) {
      Check(ERKStepSetMaxStep(mem, options.max_step_s), "ERKStepSetMaxStep");
    }
    if (nroots > 0) {
      Check(ERKStepRootInit(mem, nroots, &Impl::RootTrampoline),
            "ERKStepRootInit");
      Check(ERKStepSetNoInactiveRootWarn(mem), "ERKStepSetNoInactiveRootWarn");
    }
  }
};

Integrator::Integrator(OdeSystem& system, const IntegratorOptions& options)
    : impl_(std::make_unique<Impl>()) {
  std::string why;
  if (!options.IsValid(&why)) throw ArgumentError("integrator: " + why);
  if (system.num_states() <= 0) {
    throw ArgumentError("integrator: system has " +
                        std::to_string(system.num_states()) + " states");
  }
  Impl& m = *impl_;
  m.system = &system;
  m.options = options;
  m.erk = options.method == IntegratorOptions::Method::kErk;
  if (options.method == IntegratorOptions::Method::kDopri5 ||
      options.method == IntegratorOptions::Method::kRos34pw2) {
    m.own = std::make_unique<internal::OneStepSolver>(
        system, options,
        options.method == IntegratorOptions::Method::kDopri5
            ? internal::OneStepSolver::Kind::kDormandPrince
            : internal::OneStepSolver::Kind::kRosenbrockW);
  }
  m.n = system.num_states();
  m.nroots = system.num_roots();
  m.root_info.assign(static_cast<std::size_t>(m.nroots), 0);
  if (SUNContext_Create(nullptr, &m.ctx) != 0) {
    throw std::runtime_error("SUNContext_Create failed");
  }
  m.y = N_VNew_Serial(m.n, m.ctx);
  if (m.y == nullptr) throw std::runtime_error("N_Vector allocation failed");
  // Fused vector operations: one loop for a linear combination of a
  // Runge-Kutta method's stages instead of one N_VLinearSum per stage (the
  // solvers' work vectors are cloned from y and inherit them).
  if (N_VEnableFusedOps_Serial(m.y, SUNTRUE) != 0) {
    throw std::runtime_error("N_VEnableFusedOps_Serial failed");
  }
  N_VConst(0.0, m.y);
}

Integrator::~Integrator() = default;
Integrator::Integrator(Integrator&&) noexcept = default;
Integrator& Integrator::operator=(Integrator&&) noexcept = default;

void Integrator::Initialize(double t0_sec, const double* x0) {
  Impl& m = *impl_;
  if (m.initialized) {
    Reinitialize(t0_sec, x0);
    return;
  }
  double* y = N_VGetArrayPointer(m.y);
  for (int i = 0; i < m.n; ++i) y[i] = x0[i];
  if (m.own != nullptr) {
    m.own->Start(t0_sec, x0);
  } else if (m.erk) {
    m.InitErk(t0_sec);
  } else {
    m.InitCvode(t0_sec);
  }
  m.t = t0_sec;
  m.initialized = true;
}

void Integrator::Reinitialize(double t_sec, const double* x) {
  Impl& m = *impl_;
  if (!m.initialized) {
    Initialize(t_sec, x);
    return;
  }
  if (m.own != nullptr) {
    m.own->Start(t_sec, x);
    m.t = t_sec;
    ++m.base.reinits;
    return;
  }
  // Warm restart: the first step tried is the last one accepted (0 lets the
  // solver estimate it, as before the first step).
  double h0 = m.options.warm_restart ? m.last_h : 0.0;
  if (m.options.max_step_s > 0.0) h0 = std::min(h0, m.options.max_step_s);
  double* y = N_VGetArrayPointer(m.y);
  for (int i = 0; i < m.n; ++i) y[i] = x[i];
  if (m.erk) {
    // ARKODE's reset keeps the step counters and continues from the step
    // size it would have taken next (the warm restart is its own; h0 only
    // matters before the first step), but restarts the root function
    // counter.
    if (m.advanced) m.base.root_evals += m.Current().root_evals;
    m.Check(ERKStepReset(m.mem, t_sec, m.y), "ERKStepReset");
  } else {
    if (m.advanced) m.Accumulate();
    m.Check(CVodeSetInitStep(m.mem, h0), "CVodeSetInitStep");  // 0: estimate
    m.Check(CVodeReInit(m.mem, t_sec, m.y), "CVodeReInit");
  }
  m.t = t_sec;
  m.advanced = false;
  ++m.base.reinits;
}

AdvanceStatus Integrator::AdvanceTo(double t_out_sec, double t_stop_sec) {
  Impl& m = *impl_;
  if (!m.initialized) {
    throw ArgumentError("integrator: AdvanceTo before Initialize");
  }
  if (!(t_out_sec > m.t)) {
    throw ArgumentError("integrator: output time " + std::to_string(t_out_sec) +
                        " s is not after the current time " +
                        std::to_string(m.t) + " s");
  }
  if (!(t_stop_sec >= t_out_sec)) {
    throw ArgumentError("integrator: stop time " + std::to_string(t_stop_sec) +
                        " s is before the output time " +
                        std::to_string(t_out_sec) + " s");
  }
  m.error.clear();
  m.callback_error.clear();
  if (m.own != nullptr) {
    const internal::OneStepResult r = m.own->Advance(t_out_sec, t_stop_sec);
    m.t = m.own->time();
    if (r == internal::OneStepResult::kRoot) {
      m.root_info = m.own->roots();
      ++m.base.roots_found;
      return AdvanceStatus::kRoot;
    }
    if (r == internal::OneStepResult::kReached) {
      m.t = t_out_sec;
      if (t_out_sec == t_stop_sec) {
        ++m.base.stops;
      } else {
        ++m.base.interpolations;
      }
      return AdvanceStatus::kReachedStop;
    }
    m.error = std::string(IntegratorMethodName(m.options.method)) + ": " +
              m.own->error();
    return AdvanceStatus::kFailure;
  }
  int flag = m.erk ? ERKStepSetStopTime(m.mem, t_stop_sec)
                   : CVodeSetStopTime(m.mem, t_stop_sec);
  if (flag < 0) {
    m.error = "SetStopTime: " + m.error;
    return AdvanceStatus::kFailure;
  }
  double t_reached = m.t;
  bool root = false, ok = false;
  if (m.erk) {
    flag = ERKStepEvolve(m.mem, t_out_sec, m.y, &t_reached, ARK_NORMAL);
    root = flag == ARK_ROOT_RETURN;
    ok = flag >= 0;
  } else {
    flag = CVode(m.mem, t_out_sec, m.y, &t_reached, CV_NORMAL);
    root = flag == CV_ROOT_RETURN;
    ok = flag >= 0;
  }
  m.t = t_reached;
  m.advanced = true;
  if (const double h = m.LastStep(); h > 0.0) m.last_h = h;
  if (root) {
    if (m.erk) {
      ERKStepGetRootInfo(m.mem, m.root_info.data());
    } else {
      CVodeGetRootInfo(m.mem, m.root_info.data());
    }
    ++m.base.roots_found;
    return AdvanceStatus::kRoot;
  }
  if (ok) {
    // At the stop time (TSTOP_RETURN), or at the output time before it
    // (SUCCESS, from the dense output when the step passed it).
    m.t = t_out_sec;
    if (t_out_sec == t_stop_sec) {
      ++m.base.stops;
    } else {
      ++m.base.interpolations;
    }
    return AdvanceStatus::kReachedStop;
  }
  std::string msg;
  if (m.erk) {
    char* name = ERKStepGetReturnFlagName(flag);
    msg = name != nullptr ? name : "ARK_UNKNOWN";
    std::free(name);
  } else {
    char* name = CVodeGetReturnFlagName(flag);
    msg = name != nullptr ? name : "CV_UNKNOWN";
    std::free(name);
  }
  if (!m.error.empty()) msg += ": " + m.error;
  if (!m.callback_error.empty()) msg += " (" + m.callback_error + ")";
  m.error = msg;
  return AdvanceStatus::kFailure;
}

double Integrator::time() const { return impl_->t; }
const double* Integrator::state() const {
  if (impl_->own != nullptr) return impl_->own->state();
  return N_VGetArrayPointer(impl_->y);
}
const std::vector<int>& Integrator::roots() const { return impl_->root_info; }
const std::string& Integrator::error_message() const { return impl_->error; }
IntegratorOptions::Method Integrator::method() const {
  return impl_->options.method;
}
IntegratorStats Integrator::stats() const {
  IntegratorStats s = impl_->base;
  // After a restart and before the next step, CVODE's and ARKODE's
  // counters still hold what was accumulated already.
  const bool fresh_restart = impl_->own == nullptr && !impl_->advanced &&
                             s.reinits > 0;
  IntegratorStats c = fresh_restart ? IntegratorStats{} : impl_->Current();
  if (fresh_restart && impl_->erk) {
    // ERKStep's counters other than root evaluations run over its life.
    c = impl_->Current();
    c.root_evals = 0;
  }
  s.steps += c.steps;
  s.rhs_evals += c.rhs_evals + impl_->dq_rhs_evals;
  s.jac_evals += c.jac_evals;
  s.error_test_failures += c.error_test_failures;
  s.nonlinear_conv_failures += c.nonlinear_conv_failures;
  s.root_evals += c.root_evals;
  return s;
}

}  // namespace furrow
