// The dynamic bicycle against linear vehicle theory (steady-state cornering:
// yaw-rate gain and understeer gradient), the kinematic limit at low speed,
// start from standstill without jumps, mirror symmetry, rear-axle steering
// geometry and self-convergence under tighter CVODE tolerances.
#include "furrow/plant/dynamic_bicycle.h"

#include <gtest/gtest.h>

#include <cmath>

#include "furrow/core/angles.h"
#include "furrow/core/error.h"
#include "../integrator_methods.h"
#include "plant_test_util.h"

namespace furrow {
namespace {

using testing_util::Simulate;

// A car-like parameter set with marked understeer (independent of any
// vehicle file): m = 1000 kg, L = 2.5 m, a = 1.0 m, b = 1.5 m,
// C_f = C_r = 60 kN/rad per axle.
DynamicBicycleParams CarLike() {
  DynamicBicycleParams p;
  p.mass_kg = 1000.0;
  p.yaw_inertia_kg_m2 = 1500.0;
  p.wheelbase_m = 2.5;
  p.cg_to_front_m = 1.0;
  p.cg_height_m = 0.5;
  p.tyres_per_axle = 2;
  p.front_tyre.cornering_stiffness_n_per_rad = 30000.0;  // x2 per axle
  p.rear_tyre.cornering_stiffness_n_per_rad = 30000.0;
  p.tyre_model = TyreModel::kLinear;
  p.terrain = FrictionMap(1.0);
  p.steering.max_angle_rad = 0.5;
  p.steering.max_rate_radps = 1.0;
  p.steering.time_constant_s = 0.05;
  p.drive.max_speed_mps = 30.0;
  p.drive.time_constant_s = 0.05;
  return p;
}

// Steady-state cornering with linear tyres: yaw rate r = u delta / (L + K u^2)
// with K = m / L (b / C_f - a / C_r) (Rajamani, Vehicle Dynamics and Control,
// steady-state cornering of the bicycle model). Checked within 1 % at three
// speeds, and K recovered from delta - L r / u = K u r within 1 %.
TEST(DynamicBicycleTest, SteadyStateCorneringMatchesLinearTheory) {
  const DynamicBicycleParams base = CarLike();
  const double a = base.a_m(), b = base.b_m(), L = base.wheelbase_m;
  const double cf = 60000.0, cr = 60000.0;
  const double K = base.mass_kg / L * (b / cf - a / cr);
  ASSERT_GT(K, 0.0);  // understeer
  const double delta = 0.01;
  for (double u0 : {5.0, 10.0, 15.0}) {
    DynamicBicycleParams p = base;
    p.initial_speed_mps = u0;
    p.initial_steer_rad = delta;
    DynamicBicycle bike(p);
    bike.SetInputs(Controlled{u0, delta});
    const auto x = Simulate(bike, 30.0);
    ASSERT_FALSE(x.empty());
    const double u = x[DynamicBicycle::kU], r = x[DynamicBicycle::kR];
    const double r_theory = u * delta / (L + K * u * u);
    EXPECT_NEAR(r / r_theory, 1.0, 0.01) << "u = " << u0;
    const double k_measured = (delta - L * r / u) / (u * r);
    EXPECT_NEAR(k_measured / K, 1.0, 0.01) << "u = " << u0;
  }
}

// Without blending, the dynamic path tends to the kinematic one as u -> 0:
// the understeer term K u^2 vanishes. Over the same 8 m of arc, the end
// point's distance from the kinematic CG circle shrinks roughly as u^2.
TEST(DynamicBicycleTest, LowSpeedTendsToKinematicPath) {
  const double delta = 0.1, arc = 8.0;
  const DynamicBicycleParams base = CarLike();
  const double L = base.wheelbase_m, b = base.b_m();
  // Kinematic: the rear axle on radius R = L / tan(delta); the CG at
  // R_cg = sqrt(R^2 + b^2) about the same centre.
  const double R = L / std::tan(delta);
  const double r_cg = std::hypot(R, b);
  std::vector<double> err;
  for (double u0 : {4.0, 2.0, 1.0}) {
    DynamicBicycleParams p = base;
    p.blend_low_mps = p.blend_high_mps = 0.0;  // pure dynamic
    p.tyre_model = TyreModel::kFiala;
    p.initial_speed_mps = u0;
    p.initial_steer_rad = delta;
    DynamicBicycle bike(p);
    bike.SetInputs(Controlled{u0, delta});
    const auto x = Simulate(bike, arc / u0);
    ASSERT_FALSE(x.empty());
    // Centre of the kinematic circle: left of the initial rear axle
    // (at (-b, 0) for a CG start at the origin heading +x), at (-b, R).
    const double d = std::hypot(x[DynamicBicycle::kX] + b,
                                x[DynamicBicycle::kY] - R);
    err.push_back(std::fabs(d - r_cg));
  }
  EXPECT_LT(err[1], err[0] / 2.5);
  EXPECT_LT(err[2], err[1] / 2.5);
  for (double e : err) std::printf("kinematic-path deviation %.6g m\n", e);
  EXPECT_LT(err[2], err[0] / 10.0);  // u^2 scaling predicts /16
}

// From standstill: the state is continuous (no jump in r or v between 1 ms
// samples beyond what the dynamics allow) and at crawling speed the yaw
// rate follows the kinematic u tan(delta) / L through the first-order
// relaxation: with u rising at a_max, r = r_kin - tau_k a_max tan(delta) / L.
TEST(DynamicBicycleTest, StartsFromStandstillWithoutJumps) {
  DynamicBicycleParams p = CarLike();
  p.tyre_model = TyreModel::kFiala;
  p.drive.max_accel_mps2 = 0.5;
  p.initial_steer_rad = 0.2;
  DynamicBicycle bike(p);
  bike.SetInputs(Controlled{3.0, 0.2});
  testing_util::PlantOde ode(bike);
  Integrator integ(ode, testing_util::Tight(1e-9));
  std::vector<double> x(DynamicBicycle::kNumStates);
  bike.InitialState(x.data());
  integ.Initialize(0.0, x.data());
  double prev_r = 0.0, max_jump = 0.0;
  bool checked_kinematic = false;
  for (int i = 1; i <= 8000; ++i) {
    ASSERT_EQ(integ.AdvanceTo(i * 1e-3), AdvanceStatus::kReachedStop);
    const double* s = integ.state();
    for (int k = 0; k < DynamicBicycle::kNumStates; ++k) {
      ASSERT_TRUE(std::isfinite(s[k])) << "state " << k << " at " << i;
    }
    max_jump = std::max(max_jump, std::fabs(s[DynamicBicycle::kR] - prev_r));
    prev_r = s[DynamicBicycle::kR];
    const double u = s[DynamicBicycle::kU];
    if (!checked_kinematic && u > 0.1 && u < 0.2) {
      const double r_kin = u * std::tan(s[DynamicBicycle::kSteer]) / 2.5;
      const double lag = p.kinematic_relaxation_s * p.drive.max_accel_mps2 *
                         std::tan(0.2) / 2.5;
      EXPECT_NEAR(s[DynamicBicycle::kR], r_kin - lag, 0.02 * r_kin);
      checked_kinematic = true;
    }
  }
  EXPECT_TRUE(checked_kinematic);
  // r grows at most at about a_max tan(delta) / L per second: 1e-4 per ms.
  EXPECT_LT(max_jump, 5e-4);
  EXPECT_GT(integ.state()[DynamicBicycle::kU], 3.0 * 0.99);
}

// Mirror symmetry: +delta and -delta give mirrored paths (y, yaw, v, r
// change sign; x and u do not).
TEST(DynamicBicycleTest, MirrorSymmetry) {
  std::vector<double> xs[2];
  for (int s = 0; s < 2; ++s) {
    DynamicBicycleParams p = CarLike();
    p.tyre_model = TyreModel::kFiala;
    DynamicBicycle bike(p);
    const double d = s == 0 ? 0.15 : -0.15;
    bike.SetInputs(Controlled{6.0, d});
    xs[s] = Simulate(bike, 12.0);
    ASSERT_FALSE(xs[s].empty());
  }
  using B = DynamicBicycle;
  for (int k : {B::kX, B::kU, B::kDistance}) {
    EXPECT_NEAR(xs[0][k], xs[1][k], 1e-6 * (1 + std::fabs(xs[0][k]))) << k;
  }
  for (int k : {B::kY, B::kYaw, B::kV, B::kR, B::kSteer}) {
    EXPECT_NEAR(xs[0][k], -xs[1][k], 1e-6 * (1 + std::fabs(xs[0][k]))) << k;
  }
}

// Rear-axle steering: a positive (left) rear steer angle turns the vehicle
// right; at low speed the front axle (the fixed one) runs on the circle of
// radius L / tan(delta) about the instant centre on the front axle line.
TEST(DynamicBicycleTest, RearAxleSteeringTurnsTheWayGeometryPredicts) {
  DynamicBicycleParams p = CarLike();
  p.steer_axle = SteerAxle::kRear;
  p.tyre_model = TyreModel::kFiala;
  const double delta = 0.2, u0 = 0.4;  // below blend_low: kinematic
  p.initial_steer_rad = delta;
  p.initial_speed_mps = u0;
  DynamicBicycle bike(p);
  bike.SetInputs(Controlled{u0, delta});
  const auto x = Simulate(bike, 20.0);
  ASSERT_FALSE(x.empty());
  EXPECT_LT(x[DynamicBicycle::kR], 0.0);  // turning right
  const double yaw = x[DynamicBicycle::kYaw];
  const double a = p.a_m();
  // Front axle centre position.
  const double fx = x[DynamicBicycle::kX] + a * std::cos(yaw);
  const double fy = x[DynamicBicycle::kY] + a * std::sin(yaw);
  // Instant centre: right of the initial front axle (at (a, 0)).
  const double R = p.wheelbase_m / std::tan(delta);
  EXPECT_NEAR(std::hypot(fx - a, fy + R), R, 1e-3 * R);
}

// Self-convergence, for every integration method: tightening the
// tolerance converges the final state onto a reference run (DOPRI5 at
// rtol 1e-12); the error falls as the tolerance does.
class DynamicBicycleMethodTest
    : public testing::TestWithParam<IntegratorOptions::Method> {};

TEST_P(DynamicBicycleMethodTest, TighterToleranceConverges) {
  auto run = [](double rtol, IntegratorOptions::Method m) {
    DynamicBicycleParams p = CarLike();
    p.tyre_model = TyreModel::kFiala;
    DynamicBicycle bike(p);
    bike.SetInputs(Controlled{8.0, 0.12});
    return Simulate(bike, 10.0, rtol, m);
  };
  const auto ref = run(1e-12, IntegratorOptions::Method::kDopri5);
  double prev = 1e9;
  for (double rtol : {1e-4, 1e-6, 1e-8}) {
    const auto x = run(rtol, GetParam());
    ASSERT_FALSE(x.empty());
    const double e = std::hypot(x[0] - ref[0], x[1] - ref[1]);
    EXPECT_LT(e, prev) << "rtol " << rtol;
    prev = e;
  }
  EXPECT_LT(prev, 1e-5);
}

INSTANTIATE_TEST_SUITE_P(
    AllMethods, DynamicBicycleMethodTest,
    testing::ValuesIn(kAllIntegratorMethods), MethodTestName);

TEST(DynamicBicycleTest, RejectsInvalidParameters) {
  DynamicBicycleParams p = CarLike();
  p.cg_shift_back_m = 2.0;  // CG behind the rear axle
  std::string why;
  EXPECT_FALSE(p.IsValid(&why));
  EXPECT_NE(why.find("cg_to_front_m + cg_shift_back_m"), std::string::npos);
  EXPECT_THROW(DynamicBicycle{p}, ArgumentError);
}

}  // namespace
}  // namespace furrow

namespace furrow {
namespace {

// Torque mode: a constant wheel torque T on the driven axle gives a drive
// force F = (T / R0)(1 - exp(-t / tau)) (first-order lag), so on a straight
// line without resistances u(t) = (F0 / m)(t - tau (1 - exp(-t / tau))).
TEST(DynamicBicycleTest, TorqueModeAcceleratesAsTheLagPredicts) {
  DynamicBicycleParams p = CarLike();
  p.drive.mode = DriveMode::kTorque;
  p.drive.time_constant_s = 0.4;
  p.rear_tyre.unloaded_radius_m = 0.3;
  DynamicBicycle bike(p);
  Controlled c;
  c.drive_torque_cmd_nm = 600.0;  // F0 = 2000 N, 2 m/s^2 on 1000 kg
  bike.SetInputs(c);
  for (double t : {0.5, 2.0, 4.0}) {
    const auto x = Simulate(bike, t);
    ASSERT_FALSE(x.empty());
    const double f0 = 600.0 / 0.3, tau = 0.4;
    const double u = f0 / p.mass_kg * (t - tau * (1 - std::exp(-t / tau)));
    EXPECT_NEAR(x[DynamicBicycle::kU], u, 1e-7 * (1 + u)) << t;
    EXPECT_NEAR(x[DynamicBicycle::kDriveForce], f0 * (1 - std::exp(-t / tau)),
                1e-6 * f0);
  }
}

}  // namespace
}  // namespace furrow
