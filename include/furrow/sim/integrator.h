#pragma once
/// @file
/// The ODE integrator of the co-simulator: a RAII wrapper around SUNDIALS
/// (SUNContext, serial N_Vector) offering three methods; SUNDIALS types stay
/// in the .cc file.
///
/// Methods (IntegratorOptions::method):
/// - kErk: ARKODE ERKStep, the explicit adaptive Dormand-Prince 5(4) pair. A
///   one-step method: a restart loses no history, so a new command every
///   control tick costs one or two steps. No Jacobian, no linear algebra.
///   The default: the vehicle models are not stiff at their parameters.
/// - kAdams: CVODE Adams-Moulton (orders 1-12) with the fixed-point
///   nonlinear solver: no Jacobian, no LU. Cheap per step on long smooth
///   stretches, but a restart goes back to order 1.
/// - kBdf: CVODE BDF (orders 1-5) with Newton iteration and a dense direct
///   linear solver. The Jacobian is the system's own (OdeSystem::Jacobian:
///   the plants give it exactly, by automatic differentiation) or, where the
///   system has none, forward differences. For stiff cases: very short
///   actuator lags, very stiff tyres.
///
/// Contract with the co-simulator:
/// - AdvanceTo(t_out, t_stop) integrates towards t_out without ever taking a
///   step past t_stop (the next instant where the plant may change). If the
///   solver's steps pass t_out (< t_stop), the state at t_out comes from the
///   method's dense output (CVODE's Nordsieck history, ARKODE's Hermite
///   interpolant), within the integration tolerance; the solver keeps its
///   history and step size, so sampling the state costs no restart. It
///   returns at t_out, or earlier at a located root of the system's root
///   functions, or on failure.
/// - Reinitialize(t, x) restarts the solver where a plant input changed
///   discontinuously (CVodeReInit or ERKStepReset). With
///   IntegratorOptions::warm_restart, the first step tried after it is the
///   last step the solver accepted (limited to max_step_s) instead of the
///   solver's own small estimate; the error test still rejects a step that
///   is too long.
/// - A failure (error-test or convergence failures, too much work, a
///   right-hand side that throws or returns non-finite values) is reported as
///   a status with the time reached and the solver's message; it never
///   aborts.
/// - After Initialize, AdvanceTo and Reinitialize allocate no heap memory
///   (pinned for every method by the co-simulator's no-allocation tests).

#include <memory>
#include <string>
#include <vector>

namespace furrow {

/// A first-order ODE system x' = f(t, x) with optional root functions g(t, x)
/// whose sign changes are state events.
class OdeSystem {
 public:
  virtual ~OdeSystem() = default;
  /// Number of states, > 0.
  virtual int num_states() const = 0;
  /// Writes f(t, x) into xdot (length num_states()). May throw; the
  /// integrator turns an exception into a failure status.
  virtual void Rhs(double t_sec, const double* x, double* xdot) = 0;
  /// Writes the Jacobian df/dx at (t, x) into jac, dense and column-major
  /// (jac[i + j n] = d f_i / d x_j, n = num_states()), and returns true; or
  /// returns false when the system has no Jacobian of its own (the BDF
  /// method then forms one by forward differences).
  virtual bool Jacobian(double /*t_sec*/, const double* /*x*/,
                        double* /*jac*/) {
    return false;
  }
  /// True when f does not depend on t (the linearly implicit method then
  /// skips its df/dt term). False, the safe default, for any system.
  virtual bool autonomous() const { return false; }
  /// Number of root functions (0 for none).
  virtual int num_roots() const { return 0; }
  /// Writes g(t, x) into g (length num_roots()).
  virtual void Roots(double /*t_sec*/, const double* /*x*/, double* /*g*/) {}
};

/// Options for Integrator; plain struct, every field has a default.
struct IntegratorOptions {
  /// Integration method; see the file comment for when to use which.
  enum class Method {
    kErk,    ///< ARKODE ERKStep, Dormand-Prince 5(4) (explicit, one-step).
    kAdams,  ///< CVODE Adams-Moulton with fixed-point iteration.
    kBdf,    ///< CVODE BDF with Newton and a dense Jacobian (stiff).
    kDopri5,   ///< Furrow's Dormand-Prince 5(4) (explicit, one-step).
    kRos34pw2, ///< Furrow's Rosenbrock-W ROS34PW2 (linearly implicit,
               ///< one-step, L-stable: stiff).
  };
  /// The method; Furrow's Dormand-Prince by default (chosen by
  /// measurement: docs/performance.md). Stiff models: kRos34pw2.
  Method method = Method::kDopri5;
  /// Relative tolerance, > 0.
  double rel_tol = 1e-6;
  /// Absolute tolerance (scalar, every state), > 0.
  double abs_tol = 1e-9;
  /// Largest internal step in seconds: 0 for no limit, else at least
  /// kMinMaxStepS (a smaller bound cannot reach a control tick within
  /// max_num_steps, and approaches the steps the solvers refuse).
  double max_step_s = 0.0;
  static constexpr double kMinMaxStepS = 1e-6;
  /// Maximum number of internal steps per AdvanceTo call, > 0.
  long max_num_steps = 100000;
  /// After a re-initialisation, try the last accepted step size first
  /// instead of the solver's small initial estimate.
  bool warm_restart = true;

  /// True if every field is in range; otherwise false with a message naming
  /// the field, its value and the expected range in *error (if non-null).
  bool IsValid(std::string* error) const;
};

/// "dopri5", "ros34pw2", "erk", "adams" or "bdf".
const char* IntegratorMethodName(IntegratorOptions::Method m);

/// Counters accumulated over the integrator's life (across re-inits).
struct IntegratorStats {
  long steps = 0;                    ///< Internal steps taken.
  long rhs_evals = 0;                ///< Right-hand-side evaluations, those
                                     ///< for the Jacobian included.
  long jac_evals = 0;                ///< Dense Jacobians formed (the
                                     ///< system's own, or by forward
                                     ///< differences; BDF only).
  long error_test_failures = 0;      ///< Local error test failures.
  long nonlinear_conv_failures = 0;  ///< Nonlinear solver convergence fails.
  long root_evals = 0;               ///< Root function evaluations.
  long reinits = 0;                  ///< Calls to Reinitialize.
  long roots_found = 0;              ///< State events located.
  long stops = 0;                    ///< Returns at a stop time (the solver
                                     ///< held at an instant).
  long interpolations = 0;           ///< Returns at an output time before
                                     ///< the stop time, by dense output.
};

/// Outcome of AdvanceTo.
enum class AdvanceStatus {
  kReachedStop,  ///< Reached the output time exactly.
  kRoot,         ///< Stopped at a root of g before the output time.
  kFailure,      ///< The solver failed; see error_message().
};

/// ODE integrator for an OdeSystem. Not copyable; movable.
class Integrator {
 public:
  /// Creates the solver for `system` (kept by reference; must outlive this).
  /// Throws ArgumentError if options are invalid.
  Integrator(OdeSystem& system, const IntegratorOptions& options);
  ~Integrator();
  Integrator(Integrator&&) noexcept;
  Integrator& operator=(Integrator&&) noexcept;
  Integrator(const Integrator&) = delete;
  Integrator& operator=(const Integrator&) = delete;

  /// Sets the initial time and state (first call) or restarts there.
  void Initialize(double t0_sec, const double* x0);
  /// Restarts the solver at (t, x) after a discontinuous input change.
  void Reinitialize(double t_sec, const double* x);

  /// Integrates from the current time towards t_out_sec (> current time)
  /// without stepping past t_stop_sec (>= t_out_sec). On kRoot, roots()
  /// lists which root functions changed sign (+1 rising, -1 falling, 0
  /// none). In every case time() and state() are where it returned (the
  /// output time, the root, or where it failed).
  AdvanceStatus AdvanceTo(double t_out_sec, double t_stop_sec);
  /// AdvanceTo(t_stop_sec, t_stop_sec): integrate to a stop time.
  AdvanceStatus AdvanceTo(double t_stop_sec) {
    return AdvanceTo(t_stop_sec, t_stop_sec);
  }

  /// Current time and state.
  double time() const;
  const double* state() const;
  /// Direction of each root function's crossing at the last kRoot return.
  const std::vector<int>& roots() const;
  /// The solver's message for the last failure (empty if none).
  const std::string& error_message() const;
  /// Solver counters so far.
  IntegratorStats stats() const;
  /// The method in use.
  IntegratorOptions::Method method() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace furrow
