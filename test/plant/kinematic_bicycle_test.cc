// The kinematic bicycle against analytic solutions: the constant-steer
// circle, the first-order drive lag, and the rate-limited steering servo.
#include "furrow/plant/kinematic_bicycle.h"

#include <gtest/gtest.h>

#include <cmath>

#include "furrow/core/angles.h"
#include "furrow/core/error.h"
#include "furrow/sim/integrator.h"
#include "plant_test_util.h"

namespace furrow {
namespace {

using testing_util::PlantOde;

IntegratorOptions Tight() {
  IntegratorOptions o;
  o.rel_tol = 1e-11;
  o.abs_tol = 1e-13;
  o.max_num_steps = 1000000;
  return o;
}

// At constant speed u and steer delta the rear axle stays on the circle of
// radius R = L / tan(delta) centred at (0, R) (starting at the origin heading
// +x), and after one lap (T = 2 pi R / u) is back at its start.
TEST(KinematicBicycleTest, ConstantSteerCircleAndFullLap) {
  KinematicBicycleParams p;
  p.wheelbase_m = 0.18;
  p.steer_max_rad = 0.5;
  const double delta = 0.3, u = 0.25;
  p.initial_steer_rad = delta;  // actuators already at their commands
  p.initial_speed_mps = u;
  KinematicBicycle bike(p);
  bike.SetInputs(Controlled{u, delta});
  const double R = p.wheelbase_m / std::tan(delta);
  const double T = 2 * kPi * R / u;

  PlantOde ode(bike);
  Integrator integ(ode, Tight());
  double x0[KinematicBicycle::kNumStates];
  bike.InitialState(x0);
  integ.Initialize(0.0, x0);
  double worst = 0.0;
  for (int i = 1; i <= 100; ++i) {
    ASSERT_EQ(integ.AdvanceTo(T * i / 100.0), AdvanceStatus::kReachedStop);
    const double* x = integ.state();
    const double r = std::hypot(x[0] - 0.0, x[1] - R);
    worst = std::max(worst, std::fabs(r - R));
  }
  EXPECT_LT(worst, 1e-6);
  const double* x = integ.state();
  EXPECT_LT(std::hypot(x[0], x[1]), 1e-6);
  EXPECT_NEAR(x[KinematicBicycle::kYaw], 2 * kPi, 1e-6);
  EXPECT_NEAR(x[KinematicBicycle::kDistance], 2 * kPi * R, 1e-6);
}

// Drive lag: u(t) = U (1 - exp(-t/tau)), x(t) = U (t - tau (1 - exp(-t/tau))).
TEST(KinematicBicycleTest, FirstOrderDriveLag) {
  KinematicBicycleParams p;
  p.drive_time_constant_s = 0.2;
  KinematicBicycle bike(p);
  const double U = 0.3;
  bike.SetInputs(Controlled{U, 0.0});
  PlantOde ode(bike);
  Integrator integ(ode, Tight());
  double x0[KinematicBicycle::kNumStates];
  bike.InitialState(x0);
  integ.Initialize(0.0, x0);
  for (double t : {0.05, 0.2, 0.7, 2.0}) {
    ASSERT_EQ(integ.AdvanceTo(t), AdvanceStatus::kReachedStop);
    const double e = std::exp(-t / 0.2);
    EXPECT_NEAR(integ.state()[KinematicBicycle::kSpeed], U * (1 - e), 1e-8);
    EXPECT_NEAR(integ.state()[KinematicBicycle::kX], U * (t - 0.2 * (1 - e)),
                1e-8);
    EXPECT_NEAR(integ.state()[KinematicBicycle::kY], 0.0, 1e-12);
  }
}

// Steering servo: a step demand beyond the angle limit is clamped to the
// limit; the angle first moves at the rate limit (steer = rate * t) until the
// lag takes over at steer = target - rate * tau, then approaches the target
// exponentially with time constant tau.
TEST(KinematicBicycleTest, SteeringRateAndAngleLimits) {
  KinematicBicycleParams p;
  p.steer_max_rad = 0.5236;
  p.steer_rate_max_radps = 2.0;
  p.steer_time_constant_s = 0.05;
  KinematicBicycle bike(p);
  bike.SetInputs(Controlled{0.0, 1.2});  // demand beyond the limit
  PlantOde ode(bike);
  Integrator integ(ode, Tight());
  double x0[KinematicBicycle::kNumStates];
  bike.InitialState(x0);
  integ.Initialize(0.0, x0);
  const double target = 0.5236, rate = 2.0, tau = 0.05;
  const double t1 = (target - rate * tau) / rate;  // end of the rate limit
  ASSERT_EQ(integ.AdvanceTo(0.1), AdvanceStatus::kReachedStop);
  EXPECT_NEAR(integ.state()[KinematicBicycle::kSteer], rate * 0.1, 1e-8);
  for (double t : {0.25, 0.4, 1.0}) {
    ASSERT_EQ(integ.AdvanceTo(t), AdvanceStatus::kReachedStop);
    const double expect = target - rate * tau * std::exp(-(t - t1) / tau);
    EXPECT_NEAR(integ.state()[KinematicBicycle::kSteer], expect, 1e-7);
  }
  EXPECT_LE(integ.state()[KinematicBicycle::kSteer], target);
}

TEST(KinematicBicycleTest, RejectsInvalidParameters) {
  KinematicBicycleParams p;
  p.wheelbase_m = -0.2;
  try {
    KinematicBicycle bike(p);
    FAIL() << "expected ArgumentError";
  } catch (const ArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("wheelbase_m"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("-0.2"), std::string::npos);
  }
  p = KinematicBicycleParams();
  p.steer_max_rad = 1.7;
  EXPECT_THROW(KinematicBicycle{p}, ArgumentError);
}

}  // namespace
}  // namespace furrow

namespace furrow {
namespace {

// Rear-axle steering: a left (positive) rear steer angle turns the vehicle
// right, and the reference point (the front axle) runs on the circle of
// radius L / tan(delta) centred to its right.
TEST(KinematicBicycleTest, RearAxleSteeringTurnsRight) {
  KinematicBicycleParams p;
  p.wheelbase_m = 3.0;
  p.steer_axle = SteerAxle::kRear;
  const double delta = 0.25, u = 1.0;
  p.initial_steer_rad = delta;
  p.initial_speed_mps = u;
  KinematicBicycle bike(p);
  bike.SetInputs(Controlled{u, delta});
  PlantOde ode(bike);
  Integrator integ(ode, Tight());
  double x0[KinematicBicycle::kNumStates];
  bike.InitialState(x0);
  integ.Initialize(0.0, x0);
  const double R = p.wheelbase_m / std::tan(delta);
  for (int i = 1; i <= 20; ++i) {
    ASSERT_EQ(integ.AdvanceTo(i * 1.0), AdvanceStatus::kReachedStop);
    const double* x = integ.state();
    EXPECT_NEAR(std::hypot(x[0], x[1] + R), R, 1e-6);
  }
  EXPECT_LT(integ.state()[KinematicBicycle::kYaw], 0.0);
}

// Mirror symmetry: +delta and -delta give mirrored paths.
TEST(KinematicBicycleTest, MirrorSymmetry) {
  double end[2][KinematicBicycle::kNumStates];
  for (int s = 0; s < 2; ++s) {
    KinematicBicycle bike{KinematicBicycleParams{}};
    bike.SetInputs(Controlled{0.3, s == 0 ? 0.4 : -0.4});
    PlantOde ode(bike);
    Integrator integ(ode, Tight());
    double x0[KinematicBicycle::kNumStates];
    bike.InitialState(x0);
    integ.Initialize(0.0, x0);
    ASSERT_EQ(integ.AdvanceTo(7.0), AdvanceStatus::kReachedStop);
    for (int k = 0; k < KinematicBicycle::kNumStates; ++k) {
      end[s][k] = integ.state()[k];
    }
  }
  EXPECT_NEAR(end[0][KinematicBicycle::kX], end[1][KinematicBicycle::kX], 1e-9);
  EXPECT_NEAR(end[0][KinematicBicycle::kY], -end[1][KinematicBicycle::kY], 1e-9);
  EXPECT_NEAR(end[0][KinematicBicycle::kYaw], -end[1][KinematicBicycle::kYaw],
              1e-9);
}

}  // namespace
}  // namespace furrow
