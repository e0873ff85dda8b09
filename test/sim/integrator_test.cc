// The CVODE wrapper against exact solutions, its stop-time, root-finding and
// failure contracts.
#include "furrow/sim/integrator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "furrow/core/error.h"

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
    EXPECT_LT(err, prev_err) << "rtol " << rtol;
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

INSTANTIATE_TEST_SUITE_P(BdfAndAdams, MethodTest,
                         testing::Values(IntegratorOptions::Method::kBdf,
                                         IntegratorOptions::Method::kAdams));

// With a stop time the right-hand side is never evaluated past it.
TEST(IntegratorTest, NeverStepsPastTheStopTime) {
  Decay sys;
  IntegratorOptions o;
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
TEST(IntegratorTest, ReinitializeRestarts) {
  Decay sys;
  Integrator integ(sys, Opts(IntegratorOptions::Method::kBdf, 1e-9));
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

TEST(IntegratorTest, LocatesRoots) {
  Ramp sys;
  Integrator integ(sys, Opts(IntegratorOptions::Method::kBdf, 1e-10));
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

TEST(IntegratorTest, FailureIsAStatus) {
  BlowUp sys;
  IntegratorOptions o;
  o.max_num_steps = 5000;
  Integrator integ(sys, o);
  const double x0 = 1.0;
  integ.Initialize(0.0, &x0);
  EXPECT_EQ(integ.AdvanceTo(2.0), AdvanceStatus::kFailure);
  EXPECT_LT(integ.time(), 1.0);
  EXPECT_GT(integ.time(), 0.9);
  EXPECT_FALSE(integ.error_message().empty());
  EXPECT_NE(integ.error_message().find("CV_"), std::string::npos)
      << integ.error_message();
}

class Throws final : public OdeSystem {
 public:
  int num_states() const override { return 1; }
  void Rhs(double t, const double*, double* xd) override {
    if (t > 0.3) throw std::runtime_error("model broke");
    xd[0] = 0.0;
  }
};

TEST(IntegratorTest, ThrowingRightHandSideIsAFailure) {
  Throws sys;
  Integrator integ(sys, IntegratorOptions{});
  const double x0 = 1.0;
  integ.Initialize(0.0, &x0);
  EXPECT_EQ(integ.AdvanceTo(1.0), AdvanceStatus::kFailure);
  EXPECT_NE(integ.error_message().find("model broke"), std::string::npos)
      << integ.error_message();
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
