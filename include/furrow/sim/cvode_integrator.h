#pragma once
/// @file
/// A RAII wrapper around SUNDIALS CVODE (SUNContext, serial N_Vector, dense
/// matrix and dense linear solver). SUNDIALS types stay in the .cc file.
///
/// Contract with the co-simulator:
/// - AdvanceTo(t_stop) integrates with CVodeSetStopTime(t_stop), so the
///   solver never steps past the next event; it returns at t_stop exactly,
///   or earlier at a located root of the system's root functions, or on
///   failure.
/// - Reinitialize(t, x) restarts the solver (CVodeReInit) where a plant input
///   changed discontinuously; the history of the multistep method is dropped.
/// - A failure (error-test or convergence failures, too much work, a
///   right-hand side that throws or returns non-finite values) is reported as
///   a status with the time reached and CVODE's message; it never aborts.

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
  /// Number of root functions (0 for none).
  virtual int num_roots() const { return 0; }
  /// Writes g(t, x) into g (length num_roots()).
  virtual void Roots(double /*t_sec*/, const double* /*x*/, double* /*g*/) {}
};

/// Options for CvodeIntegrator; plain struct, every field has a default.
struct IntegratorOptions {
  enum class Method { kBdf, kAdams };
  /// Linear multistep family: BDF (stiff, default) or Adams-Moulton.
  Method method = Method::kBdf;
  /// Relative tolerance, > 0.
  double rel_tol = 1e-6;
  /// Absolute tolerance (scalar, every state), > 0.
  double abs_tol = 1e-9;
  /// Largest internal step in seconds; 0 for no limit.
  double max_step_s = 0.0;
  /// Maximum number of internal steps per AdvanceTo call, > 0.
  long max_num_steps = 100000;

  /// True if every field is in range; otherwise false with a message naming
  /// the field, its value and the expected range in *error (if non-null).
  bool IsValid(std::string* error) const;
};

/// Counters accumulated over the integrator's life (across re-inits).
struct IntegratorStats {
  long steps = 0;                    ///< Internal steps taken.
  long rhs_evals = 0;                ///< Right-hand-side evaluations, those
                                     ///< for the Jacobian included.
  long jac_evals = 0;                ///< Dense Jacobians formed (by forward
                                     ///< differences).
  long error_test_failures = 0;      ///< Local error test failures.
  long nonlinear_conv_failures = 0;  ///< Nonlinear solver convergence fails.
  long root_evals = 0;               ///< Root function evaluations.
  long reinits = 0;                  ///< Calls to Reinitialize.
  long roots_found = 0;              ///< State events located.
};

/// Outcome of AdvanceTo.
enum class AdvanceStatus {
  kReachedStop,  ///< Reached t_stop exactly.
  kRoot,         ///< Stopped at a root of g before t_stop.
  kFailure,      ///< CVODE failed; see error_message().
};

/// CVODE integrator for an OdeSystem. Not copyable; movable.
class CvodeIntegrator {
 public:
  /// Creates the solver for `system` (kept by reference; must outlive this).
  /// Throws ArgumentError if options are invalid.
  CvodeIntegrator(OdeSystem& system, const IntegratorOptions& options);
  ~CvodeIntegrator();
  CvodeIntegrator(CvodeIntegrator&&) noexcept;
  CvodeIntegrator& operator=(CvodeIntegrator&&) noexcept;
  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;

  /// Sets the initial time and state (first call) or restarts there.
  void Initialize(double t0_sec, const double* x0);
  /// Restarts the solver at (t, x) after a discontinuous input change.
  void Reinitialize(double t_sec, const double* x);

  /// Integrates from the current time towards t_stop_sec (> current time)
  /// without stepping past it. On kRoot, roots() lists which root functions
  /// changed sign (+1 rising, -1 falling, 0 none). In every case the current
  /// time and state are where the solver stopped.
  AdvanceStatus AdvanceTo(double t_stop_sec);

  /// Current time and state.
  double time() const;
  const double* state() const;
  /// Direction of each root function's crossing at the last kRoot return.
  const std::vector<int>& roots() const;
  /// CVODE's message for the last failure (empty if none).
  const std::string& error_message() const;
  /// Solver counters so far.
  IntegratorStats stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace furrow
