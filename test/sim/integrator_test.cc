// The CVODE wrapper against exact solutions, its stop-time, root-finding and
// failure contracts.
#include "furrow/sim/integrator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "furrow/core/error.h"
#include "../integrator_methods.h"

namespace furrow {
namespace {

class Decay final : public OdeSystem {
 public:
  int num_states() const override { return 1; }
  void Rhs(double t, const double* x, double* xd) override {
    xd[0] = -x[0];
    max_t = std::max(max_t, t);
  }
  double max_t = 0.0;
};

class Oscillator final : public OdeSystem {  // x'' = -w^2 x
 public:
  explicit Oscillator(double w) : w_(w) {}
  int num_states() const override { return 2; }
  void Rhs(double, const double* x, double* xd) override {
    xd[0] = x[1];
    xd[1] = -w_ * w_ * x[0];
  }

 private:
  double w_;
};

IntegratorOptions Opts(IntegratorOptions::Method m, double rtol) {
  IntegratorOptions o;
  o.method = m;
  o.rel_tol = rtol;
  o.abs_tol = rtol * 1e-2;
  o.max_num_steps = 1000000;
  return o;
}

class MethodTest : public testing::TestWithParam<IntegratorOptions::Method> {};

// x' = -x, x(0) = 1: x(t) = exp(-t). The global error stays within a small
// multiple of the tolerance, and shrinks as the tolerance is tightened.
TEST_P(MethodTest, DecayMatchesExactSolution) {
  double prev_err = 1.0;
  for (double rtol : {1e-4, 1e-6, 1e-8}) {
    Decay sys;
    Integrator integ(sys, Opts(GetParam(), rtol));
    const double x0 = 1.0;
    integ.Initialize(0.0, &x0);
    double err = 0.0;
    for (int i = 1; i <= 50; ++i) {
      const double t = 0.1 * i;
      ASSERT_EQ(integ.AdvanceTo(t), AdvanceStatus::kReachedStop);
      EXPECT_DOUBLE_EQ(integ.time(), t);
      err = std::max(err, std::fabs(integ.state()[0] - std::exp(-t)));
    }
    EXPECT_LT(err, 50 * rtol) << "rtol " << rtol;
    // It does not grow as the tolerance tightens (a method with local
    // extrapolation may already be far below the looser tolerance).
    EXPECT_LE(err, 1.1 * prev_err) << "rtol " << rtol;
    prev_err = err;
  }
}

// Harmonic oscillator: x = cos(w t), v = -w sin(w t); energy conserved.
TEST_P(MethodTest, HarmonicOscillatorMatchesExactSolution) {
  const double w = 2.0, rtol = 1e-8;
  Oscillator sys(w);
  Integrator integ(sys, Opts(GetParam(), rtol));
  const double x0[2] = {1.0, 0.0};
  integ.Initialize(0.0, x0);
  for (int i = 1; i <= 100; ++i) {
    const double t = 0.1 * i;  // a little over three periods
    ASSERT_EQ(integ.AdvanceTo(t), AdvanceStatus::kReachedStop);
    EXPECT_NEAR(integ.state()[0], std::cos(w * t), 2000 * rtol);
    EXPECT_NEAR(integ.state()[1], -w * std::sin(w * t), 4000 * rtol);
  }
  const IntegratorStats s = integ.stats();
  EXPECT_GT(s.steps, 0);
  EXPECT_GE(s.rhs_evals, s.steps);
}

INSTANTIATE_TEST_SUITE_P(
    AllMethods, MethodTest,
    testing::ValuesIn(kAllIntegratorMethods), MethodTestName);

// With a stop time the right-hand side is never evaluated past it.
TEST_P(MethodTest, NeverStepsPastTheStopTime) {
  Decay sys;
  IntegratorOptions o;
  o.method = GetParam();
  Integrator integ(sys, o);
  const double x0 = 1.0;
  integ.Initialize(0.0, &x0);
  for (double t : {0.013, 0.5, 0.5000001, 3.0}) {
    ASSERT_EQ(integ.AdvanceTo(t), AdvanceStatus::kReachedStop);
    EXPECT_EQ(integ.time(), t);
    EXPECT_LE(sys.max_t, t);
  }
  EXPECT_THROW(integ.AdvanceTo(2.0), ArgumentError);  // not after now
}

// Re-initialisation restarts from a new state, counters carry over.
TEST_P(MethodTest, ReinitializeRestarts) {
  Decay sys;
  Integrator integ(sys, Opts(GetParam(), 1e-9));
  const double x0 = 1.0;
  integ.Initialize(0.0, &x0);
  ASSERT_EQ(integ.AdvanceTo(1.0), AdvanceStatus::kReachedStop);
  const long steps_before = integ.stats().steps;
  const double x1 = 2.0;
  integ.Reinitialize(1.0, &x1);
  ASSERT_EQ(integ.AdvanceTo(2.0), AdvanceStatus::kReachedStop);
  EXPECT_NEAR(integ.state()[0], 2.0 * std::exp(-1.0), 1e-7);
  EXPECT_GT(integ.stats().steps, steps_before);
  EXPECT_EQ(integ.stats().reinits, 1);
}

// Root finding: x' = 1 from 0 crosses g = x - 0.5 at t = 0.5 (rising) and
// g2 = 0.8 - x at t = 0.8 (falling).
class Ramp final : public OdeSystem {
 public:
  int num_states() const override { return 1; }
  void Rhs(double, const double*, double* xd) override { xd[0] = 1.0; }
  int num_roots() const override { return 2; }
  void Roots(double, const double* x, double* g) override {
    g[0] = x[0] - 0.5;
    g[1] = 0.8 - x[0];
  }
};

TEST_P(MethodTest, LocatesRoots) {
  Ramp sys;
  Integrator integ(sys, Opts(GetParam(), 1e-10));
  const double x0 = 0.0;
  integ.Initialize(0.0, &x0);
  ASSERT_EQ(integ.AdvanceTo(1.0), AdvanceStatus::kRoot);
  EXPECT_NEAR(integ.time(), 0.5, 1e-9);
  EXPECT_EQ(integ.roots()[0], 1);
  EXPECT_EQ(integ.roots()[1], 0);
  ASSERT_EQ(integ.AdvanceTo(1.0), AdvanceStatus::kRoot);
  EXPECT_NEAR(integ.time(), 0.8, 1e-9);
  EXPECT_EQ(integ.roots()[1], -1);
  ASSERT_EQ(integ.AdvanceTo(1.0), AdvanceStatus::kReachedStop);
  EXPECT_EQ(integ.stats().roots_found, 2);
}

// x' = x^2, x(0) = 1 blows up at t = 1: a failure status with a message and
// the time reached, not an abort.
class BlowUp final : public OdeSystem {
 public:
  int num_states() const override { return 1; }
  void Rhs(double, const double* x, double* xd) override { xd[0] = x[0] * x[0]; }
};

// Every method reports the blow-up as a failure near t = 1 (a one-step
// method with relative error control may get to within roundoff of it).
TEST_P(MethodTest, FailureIsAStatus) {
  BlowUp sys;
  IntegratorOptions o;
  o.method = GetParam();
  o.max_num_steps = 5000;
  Integrator integ(sys, o);
  const double x0 = 1.0;
  integ.Initialize(0.0, &x0);
  EXPECT_EQ(integ.AdvanceTo(2.0), AdvanceStatus::kFailure);
  EXPECT_LT(integ.time(), 1.001);
  EXPECT_GT(integ.time(), 0.9);
  EXPECT_FALSE(integ.error_message().empty());
  const bool cvode = GetParam() == IntegratorOptions::Method::kBdf ||
                     GetParam() == IntegratorOptions::Method::kAdams;
  if (cvode) {
    EXPECT_NE(integ.error_message().find("CV_"), std::string::npos)
        << integ.error_message();
  }
}

class Throws final : public OdeSystem {
 public:
  int num_states() const override { return 1; }
  void Rhs(double t, const double*, double* xd) override {
    if (t > 0.3) throw std::runtime_error("model broke");
    xd[0] = 0.0;
  }
};

TEST_P(MethodTest, ThrowingRightHandSideIsAFailure) {
  Throws sys;
  IntegratorOptions o;
  o.method = GetParam();
  Integrator integ(sys, o);
  const double x0 = 1.0;
  integ.Initialize(0.0, &x0);
  EXPECT_EQ(integ.AdvanceTo(1.0), AdvanceStatus::kFailure);
  EXPECT_NE(integ.error_message().find("model broke"), std::string::npos)
      << integ.error_message();
}


// Output times before the stop time come from the dense output: within the
// tolerance of the exact solution and of an integrator stopped at each of
// them, at exactly the asked times, and the solver is stopped only at the
// stop times.
TEST_P(MethodTest, DenseOutputAgreesWithStoppedIntegration) {
  const double w = 2.0, rtol = 1e-8;
  Oscillator a(w), b(w);
  Integrator dense(a, Opts(GetParam(), rtol));
  Integrator stopped(b, Opts(GetParam(), rtol));
  const double x0[2] = {1.0, 0.0};
  dense.Initialize(0.0, x0);
  stopped.Initialize(0.0, x0);
  double worst = 0.0;
  for (int k = 1; k <= 500; ++k) {
    const double t = k / 100.0;                 // a sample every 10 ms
    const double t_stop = ((k + 4) / 5) / 20.0;  // a stop every 50 ms
    ASSERT_EQ(dense.AdvanceTo(t, t_stop), AdvanceStatus::kReachedStop);
    ASSERT_EQ(stopped.AdvanceTo(t), AdvanceStatus::kReachedStop);
    EXPECT_EQ(dense.time(), t);
    for (int i = 0; i < 2; ++i) {
      worst = std::max(worst, std::fabs(dense.state()[i] - stopped.state()[i]));
    }
    EXPECT_NEAR(dense.state()[0], std::cos(w * t), 2000 * rtol);
    EXPECT_NEAR(dense.state()[1], -w * std::sin(w * t), 4000 * rtol);
  }
  EXPECT_LT(worst, 2000 * rtol);
  EXPECT_EQ(dense.stats().stops, 100);
  EXPECT_EQ(dense.stats().interpolations, 400);
  EXPECT_EQ(stopped.stats().stops, 500);
}

// A root between two output times before the stop time is located, and
// the output time after it is still reached exactly.
TEST_P(MethodTest, LocatesRootsBetweenDenseOutputs) {
  Ramp sys;
  Integrator integ(sys, Opts(GetParam(), 1e-10));
  const double x0 = 0.0;
  integ.Initialize(0.0, &x0);
  ASSERT_EQ(integ.AdvanceTo(0.3, 1.0), AdvanceStatus::kReachedStop);
  EXPECT_NEAR(integ.state()[0], 0.3, 1e-9);
  ASSERT_EQ(integ.AdvanceTo(0.6, 1.0), AdvanceStatus::kRoot);
  EXPECT_NEAR(integ.time(), 0.5, 1e-9);
  EXPECT_EQ(integ.roots()[0], 1);
  ASSERT_EQ(integ.AdvanceTo(0.6, 1.0), AdvanceStatus::kReachedStop);
  EXPECT_EQ(integ.time(), 0.6);
  ASSERT_EQ(integ.AdvanceTo(0.9, 1.0), AdvanceStatus::kRoot);
  EXPECT_NEAR(integ.time(), 0.8, 1e-9);
  EXPECT_EQ(integ.roots()[1], -1);
  ASSERT_EQ(integ.AdvanceTo(1.0, 1.0), AdvanceStatus::kReachedStop);
  EXPECT_NEAR(integ.state()[0], 1.0, 1e-9);
  EXPECT_EQ(integ.stats().roots_found, 2);
}

// A stiff linear system x' = A x with eigenvalues -1 and -1000: the
// Jacobian methods use the system's own Jacobian, and every method stays
// within tolerance of the exact solution.
class StiffLinear final : public OdeSystem {
 public:
  int num_states() const override { return 2; }
  void Rhs(double, const double* x, double* xd) override {
    xd[0] = -x[0];
    xd[1] = 999.0 * x[0] - 1000.0 * x[1];
  }
  bool Jacobian(double, const double*, double* jac) override {
    ++jacobians;
    jac[0] = -1.0;    // d f0 / d x0
    jac[1] = 999.0;   // d f1 / d x0
    jac[2] = 0.0;     // d f0 / d x1
    jac[3] = -1000.0; // d f1 / d x1
    return true;
  }
  long jacobians = 0;
};

TEST_P(MethodTest, StiffSystemWithItsOwnJacobian) {
  StiffLinear sys;
  IntegratorOptions o = Opts(GetParam(), 1e-7);
  Integrator integ(sys, o);
  const double x0[2] = {1.0, 2.0};
  integ.Initialize(0.0, x0);
  for (int k = 1; k <= 20; ++k) {
    const double t = 0.25 * k;
    ASSERT_EQ(integ.AdvanceTo(t), AdvanceStatus::kReachedStop)
        << integ.error_message();
    // x0 = e^-t, x1 = e^-t + e^-1000t.
    EXPECT_NEAR(integ.state()[0], std::exp(-t), 1e-5);
    EXPECT_NEAR(integ.state()[1], std::exp(-t) + std::exp(-1000 * t), 1e-5);
  }
  const auto m = GetParam();
  const bool uses_jacobian = m == IntegratorOptions::Method::kBdf ||
                             m == IntegratorOptions::Method::kRos34pw2;
  EXPECT_EQ(sys.jacobians > 0, uses_jacobian);
  EXPECT_EQ(integ.stats().jac_evals > 0, uses_jacobian);
}


// x' = 1 - x from 0, with a right-hand side that is NaN beyond x = 1.001
// (a trial stage of a long step overshoots there, is rejected and retried
// with a smaller step) and a root at x = 0.5 (t = ln 2): the rejection is
// not a failure.
class GuardedApproach final : public OdeSystem {
 public:
  int num_states() const override { return 1; }
  void Rhs(double, const double* x, double* xd) override {
    if (x[0] > 1.001) {
      ++nan_trials;
      xd[0] = std::numeric_limits<double>::quiet_NaN();
      return;
    }
    xd[0] = 1.0 - x[0];
  }
  long nan_trials = 0;
  int num_roots() const override { return 1; }
  void Roots(double, const double* x, double* g) override { g[0] = x[0] - 0.5; }
};

TEST_P(MethodTest, RejectedNonFiniteTrialStepIsNotAFailure) {
  if (GetParam() == IntegratorOptions::Method::kErk) {
    // ARKODE 6.4's ERKStep cannot recover from a failing right-hand side at
    // the end of a step (its first-same-as-last evaluation):
    // ARK_UNREC_RHSFUNC_ERR.
    GTEST_SKIP() << "ERKStep does not recover from a failed FSAL evaluation";
  }
  GuardedApproach sys;
  IntegratorOptions o = Opts(GetParam(), 1e-4);
  Integrator integ(sys, o);
  const double x0 = 0.0;
  integ.Initialize(0.0, &x0);
  ASSERT_EQ(integ.AdvanceTo(40.0), AdvanceStatus::kRoot)
      << integ.error_message() << " at t = " << integ.time();
  EXPECT_NEAR(integ.time(), std::log(2.0), 1e-3);  // rel_tol 1e-4
  ASSERT_EQ(integ.AdvanceTo(40.0), AdvanceStatus::kReachedStop)
      << integ.error_message() << " at t = " << integ.time();
  EXPECT_NEAR(integ.state()[0], 1.0, 1e-3);
  RecordProperty("nan_trials", static_cast<int>(sys.nan_trials));
}

// A stop time one rounding step after the current time (a restart at a
// root located just before an instant) is reached, not a failure.
TEST_P(MethodTest, ReachesAStopTimeOneUlpAway) {
  Decay sys;
  Integrator integ(sys, Opts(GetParam(), 1e-8));
  const double x0 = 1.0;
  integ.Initialize(0.0, &x0);
  ASSERT_EQ(integ.AdvanceTo(1.0), AdvanceStatus::kReachedStop);
  const double x1 = integ.state()[0];
  integ.Reinitialize(1.0, &x1);
  const double t1 = std::nextafter(1.0, 2.0);
  ASSERT_EQ(integ.AdvanceTo(t1), AdvanceStatus::kReachedStop)
      << integ.error_message();
  EXPECT_EQ(integ.time(), t1);
  EXPECT_NEAR(integ.state()[0], std::exp(-1.0), 1e-7);
}

// Counters are not counted twice by two restarts without a step between.
TEST_P(MethodTest, BackToBackRestartsCountOnce) {
  Ramp sys;
  Integrator integ(sys, Opts(GetParam(), 1e-8));
  const double x0 = 0.0;
  integ.Initialize(0.0, &x0);
  ASSERT_EQ(integ.AdvanceTo(0.3), AdvanceStatus::kReachedStop);
  const IntegratorStats before = integ.stats();
  const double x1 = integ.state()[0];
  integ.Reinitialize(0.3, &x1);
  integ.Reinitialize(0.3, &x1);
  const IntegratorStats after = integ.stats();
  EXPECT_EQ(after.steps, before.steps);
  EXPECT_EQ(after.jac_evals, before.jac_evals);
  // A restart may evaluate f and g once at its point (the one-step methods
  // do), never more.
  EXPECT_LE(after.rhs_evals, before.rhs_evals + 2);
  EXPECT_GE(after.rhs_evals, before.rhs_evals);
  EXPECT_LE(after.root_evals, before.root_evals + 2);
  EXPECT_GE(after.root_evals, before.root_evals);
  EXPECT_EQ(after.reinits, before.reinits + 2);
}

TEST(IntegratorTest, OptionsAreChecked) {
  IntegratorOptions o;
  o.rel_tol = -1;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("rel_tol"), std::string::npos);
  Decay sys;
  EXPECT_THROW(Integrator(sys, o), ArgumentError);
}

}  // namespace
}  // namespace furrow
