// The four-wheel vehicle (the feeding robot's plant) against statics (loads
// sum to the weight, axle shares b/L and a/L), the payload's mass balance,
// the analytic steady-state roll of its roll equation, rolling-radius
// kinematics (distance = R_e x angle), Ackermann geometry, the open
// differential's wheel speeds in a turn, and mirror symmetry.
#include "furrow/plant/four_wheel_vehicle.h"
#include "furrow/plant/vehicle.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "furrow/core/angles.h"
#include "../integrator_methods.h"
#include "plant_test_util.h"

namespace furrow {
namespace {

using testing_util::Simulate;
using V = FourWheelVehicle;

FourWheelParams Feeder() {
  FourWheelParams p;  // the header's defaults: a 350 kg robot, 600 kg tank
  p.front_tyre.unloaded_radius_m = 0.2;
  p.rear_tyre.unloaded_radius_m = 0.2;
  p.front_tyre.vertical_stiffness_n_per_m = 120000.0;
  p.rear_tyre.vertical_stiffness_n_per_m = 120000.0;
  p.front_tyre.cornering_stiffness_n_per_rad = 9000.0;
  p.rear_tyre.cornering_stiffness_n_per_rad = 10000.0;
  p.steering.max_angle_rad = 0.6;
  p.drive.max_speed_mps = 5.0;
  p.drive.time_constant_s = 0.2;
  return p;
}

double Sum(const std::array<double, 4>& a) {
  return std::accumulate(a.begin(), a.end(), 0.0);
}

// At rest the wheel loads sum to the weight (m_0 + m_p) g, split b/L front
// and a/L rear with b, a from the combined CG; R_e = R0 - Fz / (3 k_z).
TEST(FourWheelVehicleTest, LoadsAtRestSumToTheWeight) {
  for (double mp : {0.0, 300.0, 600.0}) {
    FourWheelParams p = Feeder();
    p.payload_initial_kg = mp;
    V car(p);
    std::vector<double> x(V::kNumStates);
    car.InitialState(x.data());
    const V::Wheels w = car.ComputeWheels(x.data());
    const double M = p.mass_kg + mp;
    EXPECT_NEAR(Sum(w.fz), M * kGravity, 1e-9 * M * kGravity) << mp;
    // Combined CG, computed here from the definitions.
    const double xcg = (p.mass_kg * p.cg_x_m + mp * p.payload_cg_x_m) / M;
    const double front = w.fz[kFrontLeft] + w.fz[kFrontRight];
    EXPECT_NEAR(front / (M * kGravity), xcg / p.wheelbase_m, 1e-12);
    PlantOutputs y;
    car.Outputs(0.0, x.data(), &y);
    EXPECT_NEAR(y.wheel_radius_m[kRearLeft],
                0.2 - w.fz[kRearLeft] / (3.0 * 120000.0), 1e-15);
    EXPECT_DOUBLE_EQ(y.mass_kg, M);
  }
}

// radius_change_full_load_m's calibration: the k_z it returns makes the
// plant's own rear radius at rest fall by exactly the change from the empty
// to the full tank, and k_z = (Fz_full - Fz_empty) / (3 change) with the
// loads from the CG definitions, for either axle.
TEST(FourWheelVehicleTest, RadiusChangeCalibrationGivesTheChangeInThePlant) {
  for (double change : {0.001, 0.02, 0.04}) {
    FourWheelParams p = Feeder();
    const RadiusChangeCalibration c =
        FourWheelRadiusChangeCalibration(p, /*rear_axle=*/true, change);
    ASSERT_TRUE(c.loaded);
    auto rear_fz = [&](double mp) {
      const double M = p.mass_kg + mp;
      const double xcg = (p.mass_kg * p.cg_x_m + mp * p.payload_cg_x_m) / M;
      return 0.5 * M * kGravity * (1.0 - xcg / p.wheelbase_m);
    };
    EXPECT_NEAR(c.fz_empty_n, rear_fz(0.0), 1e-9 * c.fz_empty_n);
    EXPECT_NEAR(c.fz_full_n, rear_fz(p.payload_max_kg), 1e-9 * c.fz_full_n);
    EXPECT_NEAR(c.vertical_stiffness_n_per_m,
                (rear_fz(p.payload_max_kg) - rear_fz(0.0)) / (3.0 * change),
                1e-6 * c.vertical_stiffness_n_per_m);
    p.rear_tyre.vertical_stiffness_n_per_m = c.vertical_stiffness_n_per_m;
    auto rear_radius = [&](double mp) {
      FourWheelParams q = p;
      q.payload_initial_kg = mp;
      V car(q);
      std::vector<double> x(V::kNumStates);
      car.InitialState(x.data());
      PlantOutputs y;
      car.Outputs(0.0, x.data(), &y);
      return 0.5 * (y.wheel_radius_m[kRearLeft] + y.wheel_radius_m[kRearRight]);
    };
    EXPECT_NEAR(rear_radius(0.0) - rear_radius(p.payload_max_kg), change, 1e-12)
        << change;
    EXPECT_NEAR(rear_radius(p.payload_max_kg), c.radius_full_m, 1e-12);
  }
  // The front axle likewise: its loads from the CG definitions.
  FourWheelParams p = Feeder();
  const RadiusChangeCalibration f =
      FourWheelRadiusChangeCalibration(p, /*rear_axle=*/false, 0.01);
  ASSERT_TRUE(f.loaded);
  auto front_fz = [&](double mp) {
    const double M = p.mass_kg + mp;
    const double xcg = (p.mass_kg * p.cg_x_m + mp * p.payload_cg_x_m) / M;
    return 0.5 * M * kGravity * xcg / p.wheelbase_m;
  };
  EXPECT_NEAR(f.vertical_stiffness_n_per_m,
              (front_fz(p.payload_max_kg) - front_fz(0.0)) / (3.0 * 0.01),
              1e-6 * f.vertical_stiffness_n_per_m);
}

// Dispensing at q kg/s for t seconds removes q t kg (mass balance), and the
// wheel loads and radii follow the lighter vehicle; the tank stops at empty.
TEST(FourWheelVehicleTest, DispensingChangesMassLoadsAndRadius) {
  FourWheelParams p = Feeder();
  p.payload_initial_kg = 300.0;
  V car(p);
  Controlled u;
  u.dispense_rate_kgps = 2.0;
  car.SetInputs(u);
  const auto x = Simulate(car, 50.0);
  ASSERT_FALSE(x.empty());
  EXPECT_NEAR(x[V::kPayload], 200.0, 1e-6);
  PlantOutputs y;
  car.Outputs(50.0, x.data(), &y);
  EXPECT_NEAR(Sum(y.wheel_load_n), (p.mass_kg + 200.0) * kGravity, 1e-6);
  // Lighter: larger effective radius than at the start.
  std::vector<double> x0(V::kNumStates);
  car.InitialState(x0.data());
  PlantOutputs y0;
  car.Outputs(0.0, x0.data(), &y0);
  EXPECT_GT(y.wheel_radius_m[kRearLeft], y0.wheel_radius_m[kRearLeft]);
  // Running dry: 300 kg at 2 kg/s empties in 150 s and stays at 0.
  V dry(p);
  dry.SetInputs(u);
  const auto xe = Simulate(dry, 400.0);
  ASSERT_FALSE(xe.empty());
  EXPECT_GE(xe[V::kPayload], -1e-6);
  EXPECT_LT(xe[V::kPayload], 0.02);
}

// Steady turning: the roll angle settles where the roll equation's
// acceleration vanishes, phi = H sum(F_y) / (K_r - M g H), and in the steady
// state sum(F_y) = M u r (centripetal force), so phi = H M u r / (K_r - M g H).
TEST(FourWheelVehicleTest, SteadyStateRollMatchesTheRollEquation) {
  FourWheelParams p = Feeder();
  p.payload_initial_kg = 600.0;
  p.initial_speed_mps = 2.0;
  p.initial_steer_rad = 0.2;
  V car(p);
  car.SetInputs(Controlled{2.0, 0.2});
  const auto x = Simulate(car, 40.0);
  ASSERT_FALSE(x.empty());
  const MassProperties m = car.Mass(x[V::kPayload]);
  const V::Wheels w = car.ComputeWheels(x.data());
  const double denom =
      p.roll_stiffness_nm_per_rad - m.mass_kg * kGravity * m.height_m;
  const double phi = x[V::kRoll];
  EXPECT_GT(phi, 0.0);  // left turn: the body rolls right (outward)
  EXPECT_NEAR(phi, m.height_m * w.sum_fy / denom, 1e-6 * std::fabs(phi));
  const double centripetal = m.mass_kg * x[V::kU] * x[V::kR];
  EXPECT_NEAR(phi, m.height_m * centripetal / denom, 0.01 * phi);
  EXPECT_NEAR(x[V::kRollRate], 0.0, 1e-9);
  // The right (outer) wheels carry more load, and the loads' moment about
  // the centre line balances the roll moment the suspension reacts.
  EXPECT_GT(w.fz[kRearRight], w.fz[kRearLeft]);
  const double moment =
      (w.fz[kFrontRight] - w.fz[kFrontLeft]) * p.front_track_m / 2 +
      (w.fz[kRearRight] - w.fz[kRearLeft]) * p.rear_track_m / 2;
  EXPECT_NEAR(moment, p.roll_stiffness_nm_per_rad * phi, 1e-6 * moment);
  EXPECT_NEAR(Sum(w.fz), m.mass_kg * kGravity, 1e-6 * m.mass_kg);
}

// Straight run: the distance travelled equals R_e times the rear wheels'
// rotation (no slip in the rolling direction), and a heavier load turns the
// wheels more often per metre (odometry with R0 reads long).
TEST(FourWheelVehicleTest, DistanceIsRollingRadiusTimesRotation) {
  double revs_per_m[2];
  for (int k = 0; k < 2; ++k) {
    FourWheelParams p = Feeder();
    p.payload_initial_kg = k == 0 ? 0.0 : 600.0;
    p.initial_speed_mps = 0.25;
    V car(p);
    car.SetInputs(Controlled{0.25, 0.0});
    const auto x = Simulate(car, 40.0);
    ASSERT_FALSE(x.empty());
    PlantOutputs y;
    car.Outputs(40.0, x.data(), &y);
    const double dist = x[V::kX] - p.initial_pose.x_m;
    EXPECT_NEAR(dist, 10.0, 1e-6);
    EXPECT_NEAR(dist, y.wheel_radius_m[kRearLeft] * x[V::kWheelRL], 1e-9);
    EXPECT_NEAR(dist, y.wheel_radius_m[kRearRight] * x[V::kWheelRR], 1e-9);
    revs_per_m[k] = x[V::kWheelRL] / (2 * kPi * dist);
  }
  EXPECT_GT(revs_per_m[1], revs_per_m[0]);
}

// Ackermann: both front wheels' axes meet on the rear axle line, so
// cot(d_R) - cot(d_L) = T_f / L for a left turn; equal angles otherwise.
TEST(FourWheelVehicleTest, AckermannGeometry) {
  FourWheelParams p = Feeder();
  p.ackermann = true;
  p.initial_steer_rad = 0.3;
  V car(p);
  std::vector<double> x(V::kNumStates);
  car.InitialState(x.data());
  const V::Wheels w = car.ComputeWheels(x.data());
  EXPECT_GT(w.delta[kFrontLeft], w.delta[kFrontRight]);  // inner turns more
  EXPECT_NEAR(1 / std::tan(w.delta[kFrontRight]) -
                  1 / std::tan(w.delta[kFrontLeft]),
              p.front_track_m / p.wheelbase_m, 1e-12);
  p.ackermann = false;
  V equal(p);
  const V::Wheels we = equal.ComputeWheels(x.data());
  EXPECT_DOUBLE_EQ(we.delta[kFrontLeft], we.delta[kFrontRight]);
}

// Open differential at crawling pace (0.04 m/s, below the blend speed, where
// the model rolls without lateral slip): in a steady left turn the outer
// (right) rear wheel turns faster, in the ratio of the wheels' path radii
// (R + T/2) / (R - T/2) with R = L / tan(delta) the rear-axle radius (times
// the small ratio of their rolling radii, which carry different loads).
TEST(FourWheelVehicleTest, OpenDifferentialWheelSpeedsInATurn) {
  FourWheelParams p = Feeder();
  p.initial_speed_mps = 0.04;
  p.initial_steer_rad = 0.25;
  V car(p);
  car.SetInputs(Controlled{0.04, 0.25});
  testing_util::PlantOde ode(car);
  Integrator integ(ode, testing_util::Tight());
  std::vector<double> x(V::kNumStates);
  car.InitialState(x.data());
  integ.Initialize(0.0, x.data());
  ASSERT_EQ(integ.AdvanceTo(60.0), AdvanceStatus::kReachedStop);
  std::vector<double> xd(V::kNumStates);
  car.Derivatives(60.0, integ.state(), xd.data());
  PlantOutputs y;
  car.Outputs(60.0, integ.state(), &y);
  const double R = p.wheelbase_m / std::tan(0.25), T = p.rear_track_m;
  const double expected = (R + T / 2) / (R - T / 2) *
                          y.wheel_radius_m[kRearLeft] /
                          y.wheel_radius_m[kRearRight];
  EXPECT_NEAR(xd[V::kWheelRR] / xd[V::kWheelRL], expected, 1e-4 * expected);
}

TEST(FourWheelVehicleTest, MirrorSymmetry) {
  std::vector<double> xs[2];
  for (int s = 0; s < 2; ++s) {
    FourWheelParams p = Feeder();
    p.payload_initial_kg = 400.0;
    p.ackermann = true;
    V car(p);
    Controlled u{1.5, s == 0 ? 0.2 : -0.2};
    u.dispense_rate_kgps = 1.0;
    car.SetInputs(u);
    xs[s] = Simulate(car, 15.0);
    ASSERT_FALSE(xs[s].empty());
  }
  for (int k : {V::kX, V::kU, V::kPayload, V::kDistance}) {
    EXPECT_NEAR(xs[0][k], xs[1][k], 1e-6 * (1 + std::fabs(xs[0][k]))) << k;
  }
  for (int k : {V::kY, V::kYaw, V::kV, V::kR, V::kRoll, V::kSteer}) {
    EXPECT_NEAR(xs[0][k], -xs[1][k], 1e-6 * (1 + std::fabs(xs[0][k]))) << k;
  }
  // Left and right wheels swap.
  EXPECT_NEAR(xs[0][V::kWheelRL], xs[1][V::kWheelRR], 1e-6 * xs[0][V::kWheelRL]);
}

// Parked while dispensing: the CG moves in the body as the tank empties,
// but the body itself (its rear axle) does not move.
TEST(FourWheelVehicleTest, DispensingWhileParkedLeavesTheAxlesInPlace) {
  FourWheelParams p = Feeder();
  p.payload_initial_kg = 600.0;
  p.initial_pose = Pose2{2.0, 1.0, 0.7};
  V car(p);
  Controlled u;
  u.dispense_rate_kgps = 5.0;
  car.SetInputs(u);
  const auto x = Simulate(car, 100.0);  // 500 kg out
  ASSERT_FALSE(x.empty());
  auto rear_axle = [&](const std::vector<double>& s) {
    const double b = car.Mass(s[V::kPayload]).b_m;
    return Vec2(s[V::kX] - b * std::cos(s[V::kYaw]),
                s[V::kY] - b * std::sin(s[V::kYaw]));
  };
  std::vector<double> x0(V::kNumStates);
  car.InitialState(x0.data());
  EXPECT_NEAR(x[V::kPayload], 100.0, 1e-6);
  EXPECT_LT((rear_axle(x) - rear_axle(x0)).norm(), 1e-7);
  EXPECT_GT(std::hypot(x[V::kX] - x0[V::kX], x[V::kY] - x0[V::kY]), 0.01);
}

// Driving straight at constant speed while the tank drains fast (600 kg in
// 40 s): the CG moves back in the body by b(0) - b(t) (63 mm), but the
// chassis point (ReferencePose, PlantOutputs::chassis_x_m) stays b(0) ahead
// of the rear axle and advances exactly with the wheel travel (the distance
// state), so a sensor mounted on it sees the body's speed, not the CG's.
TEST(FourWheelVehicleTest, ChassisPointStaysFixedInTheBodyWhileThePayloadDrains) {
  FourWheelParams p = Feeder();
  p.payload_initial_kg = 600.0;
  p.initial_pose = Pose2{2.0, 1.0, 0.7};
  p.initial_speed_mps = 0.25;
  V car(p);
  Controlled u;
  u.speed_cmd_mps = 0.25;
  u.dispense_rate_kgps = 15.0;
  car.SetInputs(u);
  std::vector<double> x0(V::kNumStates);
  car.InitialState(x0.data());
  const double b0 = car.Mass(p.payload_initial_kg).b_m;
  EXPECT_DOUBLE_EQ(car.chassis_to_rear_m(), b0);
  const Pose2 c0 = car.ReferencePose(x0.data());
  EXPECT_EQ(c0.x_m, x0[V::kX]);  // at the initial payload: the CG itself
  EXPECT_EQ(c0.y_m, x0[V::kY]);
  const auto x = Simulate(car, 40.0);
  ASSERT_FALSE(x.empty());
  EXPECT_NEAR(x[V::kPayload], 0.0, 0.02);
  PlantOutputs y;
  car.Outputs(40.0, x.data(), &y);
  const Pose2 c = car.ReferencePose(x.data());
  EXPECT_EQ(y.chassis_x_m, c.x_m);
  EXPECT_EQ(y.chassis_y_m, c.y_m);
  const Vec2 heading(std::cos(0.7), std::sin(0.7));
  const Vec2 rear(y.x_m - y.cg_to_rear_m * heading.x(), y.y_m - y.cg_to_rear_m * heading.y());
  const Vec2 chassis(y.chassis_x_m, y.chassis_y_m);
  const Vec2 cg(y.x_m, y.y_m);
  // The CG has moved in the body; the chassis point has not.
  EXPECT_GT(b0 - y.cg_to_rear_m, 0.06);
  EXPECT_NEAR((chassis - rear).dot(heading), b0, 1e-9);
  // Both advanced along the heading only; the chassis point by the wheel
  // travel, the CG by that less its shift in the body.
  const Vec2 dc = chassis - Vec2(x0[V::kX], x0[V::kY]);
  const Vec2 dg = cg - Vec2(x0[V::kX], x0[V::kY]);
  EXPECT_NEAR(dc.dot(heading), x[V::kDistance], 1e-6);
  EXPECT_NEAR(dc.norm(), x[V::kDistance], 1e-6);
  EXPECT_NEAR(dg.dot(heading), x[V::kDistance] - (b0 - y.cg_to_rear_m), 1e-6);
  EXPECT_NEAR(x[V::kDistance], 0.25 * 40.0, 1e-6);
}

// Ackermann angles keep their sign past the singular steer angle
// atan(2 L / T_f), and mirror exactly.
TEST(FourWheelVehicleTest, AckermannBeyondNinetyDegreesInnerWheel) {
  FourWheelParams p = Feeder();
  p.ackermann = true;
  p.steering.max_angle_rad = 1.5;
  for (double d : {1.3, -1.3}) {
    p.initial_steer_rad = d;
    V car(p);
    std::vector<double> x(V::kNumStates);
    car.InitialState(x.data());
    const V::Wheels w = car.ComputeWheels(x.data());
    EXPECT_GT(w.delta[kFrontLeft] * d, 0.0);
    EXPECT_GT(w.delta[kFrontRight] * d, 0.0);
    EXPECT_NEAR(1 / std::tan(w.delta[kFrontRight]) - 1 / std::tan(w.delta[kFrontLeft]),
                p.front_track_m / p.wheelbase_m, 1e-9);
  }
}

TEST(FourWheelVehicleTest, RejectsARollSpringWeakerThanGravity) {
  FourWheelParams p = Feeder();
  p.roll_stiffness_nm_per_rad = 100.0;
  std::string why;
  EXPECT_FALSE(p.IsValid(&why));
  EXPECT_NE(why.find("roll_stiffness_nm_per_rad"), std::string::npos);
}

}  // namespace
}  // namespace furrow

namespace furrow {
namespace {

// The roll equation's steady state in a turn, and self-convergence onto a
// tight reference, for every integration method (the four-wheel model is
// stiff at low speed, where the explicit methods take small steps).
class FourWheelMethodTest
    : public testing::TestWithParam<IntegratorOptions::Method> {};

TEST_P(FourWheelMethodTest, SteadyRollAndConvergenceForEveryMethod) {
  auto run = [](double rtol, IntegratorOptions::Method m, double speed) {
    FourWheelParams p = Feeder();
    p.payload_initial_kg = 600.0;
    p.initial_speed_mps = speed;
    p.initial_steer_rad = 0.2;
    FourWheelVehicle car(p);
    car.SetInputs(Controlled{speed, 0.2});
    auto x = testing_util::Simulate(car, 20.0, rtol, m);
    return std::make_pair(x, car.Mass(x.empty() ? 0.0 : x[V::kPayload]));
  };
  // Steady roll at 2 m/s: phi = H sum(F_y) / (K_r - M g H).
  {
    const auto [x, m] = run(1e-8, GetParam(), 2.0);
    ASSERT_FALSE(x.empty());
    FourWheelParams p = Feeder();
    p.payload_initial_kg = 600.0;
    FourWheelVehicle car(p);
    car.SetInputs(Controlled{2.0, 0.2});
    const V::Wheels w = car.ComputeWheels(x.data());
    const double denom =
        p.roll_stiffness_nm_per_rad - m.mass_kg * kGravity * m.height_m;
    EXPECT_NEAR(x[V::kRoll], m.height_m * w.sum_fy / denom,
                1e-5 * std::fabs(x[V::kRoll]));
  }
  // Convergence at 0.25 m/s (the stiff feeding speed).
  const auto ref = run(1e-11, IntegratorOptions::Method::kDopri5, 0.25).first;
  double prev = 1e9;
  for (double rtol : {1e-4, 1e-6, 1e-8}) {
    const auto x = run(rtol, GetParam(), 0.25).first;
    ASSERT_FALSE(x.empty());
    const double e = std::hypot(x[0] - ref[0], x[1] - ref[1]);
    EXPECT_LT(e, std::max(prev, 1e-9)) << "rtol " << rtol;
    prev = e;
  }
  EXPECT_LT(prev, 5e-5);  // on 5 m driven: 1e-5 relative
}

INSTANTIATE_TEST_SUITE_P(
    AllMethods, FourWheelMethodTest,
    testing::ValuesIn(kAllIntegratorMethods), MethodTestName);

}  // namespace
}  // namespace furrow
