#include "furrow/sim/cvode_integrator.h"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <cstdlib>
#include <exception>
#include <sstream>
#include <string>
#include <utility>

#include "furrow/core/error.h"

namespace furrow {

bool IntegratorOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& msg) {
    if (error != nullptr) *error = msg;
    return false;
  };
  if (!(rel_tol > 0.0) || !std::isfinite(rel_tol)) {
    return fail("rel_tol = " + std::to_string(rel_tol) + ", expected > 0");
  }
  if (!(abs_tol > 0.0) || !std::isfinite(abs_tol)) {
    return fail("abs_tol = " + std::to_string(abs_tol) + ", expected > 0");
  }
  if (!(max_step_s >= 0.0) || !std::isfinite(max_step_s)) {
    return fail("max_step_s = " + std::to_string(max_step_s) +
                ", expected >= 0 (0 for no limit)");
  }
  if (max_num_steps <= 0) {
    return fail("max_num_steps = " + std::to_string(max_num_steps) +
                ", expected > 0");
  }
  return true;
}

struct CvodeIntegrator::Impl {
  OdeSystem* system = nullptr;
  IntegratorOptions options;
  int n = 0;
  int nroots = 0;
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
  void* mem = nullptr;
  bool initialized = false;
  double t = 0.0;
  std::vector<int> root_info;
  std::string error;           // message of the last failure
  std::string callback_error;  // exception text from Rhs/Roots
  IntegratorStats base;        // counters from before the last re-init
  long dq_rhs_evals = 0;       // evaluations for the Jacobian (all time)

  ~Impl() {
    if (mem != nullptr) CVodeFree(&mem);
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
          return 1;  // recoverable: CVODE retries with a smaller step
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

  // Dense Jacobian by forward differences, column by column, into CVODE's
  // matrix. CVODE's own difference-quotient Jacobian clones an N_Vector on
  // every call; this one uses the work vectors CVODE hands in, so the step
  // loop allocates nothing. Increment per column: sqrt(eps) * max(|x_j|,
  // abs_tol / rel_tol), the tolerances' notion of a state's scale.
  static int JacTrampoline(realtype t, N_Vector y, N_Vector fy, SUNMatrix J,
                           void* ud, N_Vector tmp1, N_Vector tmp2,
                           N_Vector /*tmp3*/) {
    auto* self = static_cast<Impl*>(ud);
    const double* x = N_VGetArrayPointer(y);
    const double* f0 = N_VGetArrayPointer(fy);
    double* xp = N_VGetArrayPointer(tmp1);
    double* f1 = N_VGetArrayPointer(tmp2);
    const double srur = std::sqrt(std::numeric_limits<double>::epsilon());
    const double scale = self->options.abs_tol / self->options.rel_tol;
    for (int i = 0; i < self->n; ++i) xp[i] = x[i];
    try {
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
    }
  }

  static void ErrHandler(int /*code*/, const char* module,
                         const char* function, char* msg, void* ud) {
    auto* self = static_cast<Impl*>(ud);
    self->error = std::string(module) + "::" + function + ": " + msg;
  }

  void Check(int flag, const char* what) {
    if (flag < 0) {
      throw std::runtime_error(std::string("CVODE setup failed in ") + what +
                               " (flag " + std::to_string(flag) + "): " +
                               error);
    }
  }

  IntegratorStats Current() const {
    IntegratorStats s;
    if (mem == nullptr || !initialized) return s;
    CVodeGetNumSteps(mem, &s.steps);
    CVodeGetNumRhsEvals(mem, &s.rhs_evals);
    CVodeGetNumJacEvals(mem, &s.jac_evals);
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
};

CvodeIntegrator::CvodeIntegrator(OdeSystem& system,
                                 const IntegratorOptions& options)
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
  m.n = system.num_states();
  m.nroots = system.num_roots();
  m.root_info.assign(static_cast<std::size_t>(m.nroots), 0);
  if (SUNContext_Create(nullptr, &m.ctx) != 0) {
    throw std::runtime_error("SUNContext_Create failed");
  }
  m.y = N_VNew_Serial(m.n, m.ctx);
  N_VConst(0.0, m.y);
  m.mem = CVodeCreate(
      options.method == IntegratorOptions::Method::kBdf ? CV_BDF : CV_ADAMS,
      m.ctx);
  if (m.y == nullptr || m.mem == nullptr) {
    throw std::runtime_error("CVODE allocation failed");
  }
  m.Check(CVodeSetErrHandlerFn(m.mem, &Impl::ErrHandler, &m),
          "CVodeSetErrHandlerFn");
}

CvodeIntegrator::~CvodeIntegrator() = default;
CvodeIntegrator::CvodeIntegrator(CvodeIntegrator&&) noexcept = default;
CvodeIntegrator& CvodeIntegrator::operator=(CvodeIntegrator&&) noexcept =
    default;

void CvodeIntegrator::Initialize(double t0_sec, const double* x0) {
  Impl& m = *impl_;
  if (m.initialized) {
    Reinitialize(t0_sec, x0);
    return;
  }
  double* y = N_VGetArrayPointer(m.y);
  for (int i = 0; i < m.n; ++i) y[i] = x0[i];
  m.Check(CVodeInit(m.mem, &Impl::RhsTrampoline, t0_sec, m.y), "CVodeInit");
  m.Check(CVodeSetUserData(m.mem, &m), "CVodeSetUserData");
  m.Check(CVodeSStolerances(m.mem, m.options.rel_tol, m.options.abs_tol),
          "CVodeSStolerances");
  m.A = SUNDenseMatrix(m.n, m.n, m.ctx);
  m.LS = SUNLinSol_Dense(m.y, m.A, m.ctx);
  if (m.A == nullptr || m.LS == nullptr) {
    throw std::runtime_error("CVODE dense linear solver allocation failed");
  }
  m.Check(CVodeSetLinearSolver(m.mem, m.LS, m.A), "CVodeSetLinearSolver");
  m.Check(CVodeSetJacFn(m.mem, &Impl::JacTrampoline), "CVodeSetJacFn");
  m.Check(CVodeSetMaxNumSteps(m.mem, m.options.max_num_steps),
          "CVodeSetMaxNumSteps");
  if (m.options.max_step_s > 0.0) {
    m.Check(CVodeSetMaxStep(m.mem, m.options.max_step_s), "CVodeSetMaxStep");
  }
  if (m.nroots > 0) {
    m.Check(CVodeRootInit(m.mem, m.nroots, &Impl::RootTrampoline),
            "CVodeRootInit");
  }
  m.t = t0_sec;
  m.initialized = true;
}

void CvodeIntegrator::Reinitialize(double t_sec, const double* x) {
  Impl& m = *impl_;
  if (!m.initialized) {
    Initialize(t_sec, x);
    return;
  }
  m.Accumulate();
  double* y = N_VGetArrayPointer(m.y);
  for (int i = 0; i < m.n; ++i) y[i] = x[i];
  m.Check(CVodeReInit(m.mem, t_sec, m.y), "CVodeReInit");
  m.t = t_sec;
  ++m.base.reinits;
}

AdvanceStatus CvodeIntegrator::AdvanceTo(double t_stop_sec) {
  Impl& m = *impl_;
  if (!m.initialized) throw ArgumentError("integrator: AdvanceTo before Initialize");
  if (!(t_stop_sec > m.t)) {
    throw ArgumentError("integrator: stop time " + std::to_string(t_stop_sec) +
                        " s is not after the current time " +
                        std::to_string(m.t) + " s");
  }
  m.error.clear();
  m.callback_error.clear();
  int flag = CVodeSetStopTime(m.mem, t_stop_sec);
  if (flag < 0) {
    m.error = "CVodeSetStopTime: " + m.error;
    return AdvanceStatus::kFailure;
  }
  double t_reached = m.t;
  flag = CVode(m.mem, t_stop_sec, m.y, &t_reached, CV_NORMAL);
  m.t = t_reached;
  if (flag == CV_ROOT_RETURN) {
    CVodeGetRootInfo(m.mem, m.root_info.data());
    ++m.base.roots_found;
    return AdvanceStatus::kRoot;
  }
  if (flag >= 0) {
    m.t = t_stop_sec;  // CV_TSTOP_RETURN (or CV_SUCCESS at tout == tstop)
    return AdvanceStatus::kReachedStop;
  }
  char* name = CVodeGetReturnFlagName(flag);
  std::string msg = name != nullptr ? name : "CV_UNKNOWN";
  std::free(name);
  if (!m.error.empty()) msg += ": " + m.error;
  if (!m.callback_error.empty()) msg += " (" + m.callback_error + ")";
  m.error = msg;
  return AdvanceStatus::kFailure;
}

double CvodeIntegrator::time() const { return impl_->t; }
const double* CvodeIntegrator::state() const {
  return N_VGetArrayPointer(impl_->y);
}
const std::vector<int>& CvodeIntegrator::roots() const {
  return impl_->root_info;
}
const std::string& CvodeIntegrator::error_message() const {
  return impl_->error;
}
IntegratorStats CvodeIntegrator::stats() const {
  IntegratorStats s = impl_->base;
  IntegratorStats c = impl_->Current();
  s.steps += c.steps;
  s.rhs_evals += c.rhs_evals + impl_->dq_rhs_evals;
  s.jac_evals += c.jac_evals;
  s.error_test_failures += c.error_test_failures;
  s.nonlinear_conv_failures += c.nonlinear_conv_failures;
  s.root_evals += c.root_evals;
  return s;
}

}  // namespace furrow
