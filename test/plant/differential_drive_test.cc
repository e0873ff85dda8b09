// Pins the differential (skid) drive of furrow/plant/differential_drive.h
// against independent references:
// - equal side speeds from rest: the closed-form response of the two lags in
//   series (wheel servo tau, then the body pulled by the linear part of the
//   regularised Coulomb law, rate k = mu g / v_s), a straight path along
//   the initial heading, v = r = 0;
// - one axle at the CG with side speeds held: the steady state of the
//   documented equations worked by hand, which is the ideal differential
//   drive r = (s_R - s_L) / T exactly and u = (s_L + s_R) / 2 less the
//   slip delta = u r^2 v_s^2 / (mu mu_lat g^2) that carries the centripetal
//   force;
// - mirror symmetry (swapping the sides mirrors the path: y -> -y,
//   yaw -> -yaw);
// - skid steer with axles ahead and behind the CG turns slower than the
//   ideal (lateral scrub resists the turn);
// - the speed-and-steer mapping, by numbers worked by hand, and its steady
//   yaw rate u tan(steer) / L_v.
#include "furrow/plant/differential_drive.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "furrow/sim/integrator.h"
#include "plant_test_util.h"

namespace furrow {
namespace {

using DD = DifferentialDrive;

using testing_util::PlantOde;

IntegratorOptions Tight() {
  IntegratorOptions o;
  o.rel_tol = 1e-11;
  o.abs_tol = 1e-13;
  o.max_num_steps = 1000000;
  return o;
}

using State = std::vector<double>;

// Integrates the plant with inputs held and returns the state at each time.
std::vector<State> Simulate(const DifferentialDriveParams& p,
                            const Controlled& c,
                            const std::vector<double>& times) {
  DD plant(p);
  plant.SetInputs(c);
  PlantOde ode(plant);
  Integrator integ(ode, Tight());
  State x(DD::kNumStates);
  plant.InitialState(x.data());
  integ.Initialize(0.0, x.data());
  std::vector<State> out;
  for (double t : times) {
    EXPECT_EQ(integ.AdvanceTo(t), AdvanceStatus::kReachedStop)
        << integ.error_message();
    out.emplace_back(integ.state(), integ.state() + DD::kNumStates);
  }
  return out;
}

Controlled Sides(double left, double right) {
  Controlled c;
  c.left_speed_cmd_mps = left;
  c.right_speed_cmd_mps = right;
  return c;
}

// (a) Equal side demands S from rest. Each side's servo gives
// s(t) = S (1 - e^{-lambda t}), lambda = 1 / tau. With v = r = 0 every wheel
// has c_x = u, and while |s - u| < v_s the longitudinal forces sum to
// mu m g (s - u) / v_s, so u' = k (s - u), k = mu g / v_s, whose solution
// from u(0) = 0 is
//   u(t) = S [1 - (k e^{-lambda t} - lambda e^{-k t}) / (k - lambda)],
//   integral of u = S [t - ((k/lambda)(1 - e^{-lambda t})
//                           - (lambda/k)(1 - e^{-k t})) / (k - lambda)].
// (s - u peaks near S lambda / k ~ 0.02 S < v_s for S = 1.) By the left-right
// symmetry nothing turns: the CG runs straight along the initial heading.
TEST(DifferentialDriveTest, EqualSidesDriveStraight) {
  DifferentialDriveParams p;  // defaults: mu = 0.8, v_s = 0.05, tau = 0.3
  p.initial_pose = Pose2{1.0, 2.0, 0.7};
  const double S = 1.0;
  const double lambda = 1.0 / p.drive.time_constant_s;
  const double k = p.terrain.default_mu() * kGravity / p.slip_speed_mps;
  const std::vector<double> times = {0.01, 0.05, 0.2, 0.5, 1.0, 3.0, 8.0};
  const auto xs = Simulate(p, Sides(S, S), times);
  for (std::size_t i = 0; i < times.size(); ++i) {
    const double t = times[i];
    const State& x = xs[i];
    const double el = std::exp(-lambda * t), ek = std::exp(-k * t);
    const double u = S * (1 - (k * el - lambda * ek) / (k - lambda));
    const double dist =
        S * (t - ((k / lambda) * (1 - el) - (lambda / k) * (1 - ek)) /
                     (k - lambda));
    EXPECT_NEAR(x[DD::kSpeedL], S * (1 - el), 1e-9) << "t = " << t;
    EXPECT_NEAR(x[DD::kSpeedR], S * (1 - el), 1e-9) << "t = " << t;
    EXPECT_NEAR(x[DD::kU], u, 1e-8) << "t = " << t;
    EXPECT_NEAR(x[DD::kV], 0.0, 1e-12) << "t = " << t;
    EXPECT_NEAR(x[DD::kR], 0.0, 1e-12) << "t = " << t;
    EXPECT_NEAR(x[DD::kYaw], 0.7, 1e-12) << "t = " << t;
    const double dx = x[DD::kX] - 1.0, dy = x[DD::kY] - 2.0;
    const double along = dx * std::cos(0.7) + dy * std::sin(0.7);
    const double across = -dx * std::sin(0.7) + dy * std::cos(0.7);
    EXPECT_NEAR(along, dist, 1e-8) << "t = " << t;
    EXPECT_NEAR(across, 0.0, 1e-12) << "t = " << t;
    EXPECT_NEAR(x[DD::kDistance], dist, 1e-8) << "t = " << t;
  }
  EXPECT_NEAR(xs.back()[DD::kU], S, 1e-6);  // u -> S
}

// Steady state of one axle at the CG (wheel_x = {0}, contact velocities
// c_x = u -/+ r T / 2, c_y = v on both sides), worked from the equations:
//   r' = 0:  (T/2)(F_R - F_L) = 0          -> equal slips s_i - c_x,i = delta
//                                           -> s_R - s_L = r T exactly;
//   v' = 0:  -mu_lat m g v / v_s = m u r   -> v = -u r v_s / (mu_lat g);
//   u' = 0:  mu m g delta / v_s = -m v r   -> delta = u r^2 v_s^2
//                                                     / (mu mu_lat g^2),
// so r = (s_R - s_L) / T and u = (s_L + s_R) / 2 - delta: the ideal
// differential drive up to the slip delta that carries the centripetal force.
TEST(DifferentialDriveTest, SingleAxleIsTheIdealDifferentialDrive) {
  DifferentialDriveParams p;
  p.wheel_x_m = {0.0};
  p.lateral_friction = 5.0;
  p.initial_speed_mps = 0.5;
  const double sl = 0.4, sr = 0.6;
  const double mu = p.terrain.default_mu(), g = kGravity;
  const double vs = p.slip_speed_mps, ml = p.lateral_friction;
  const double r_ideal = (sr - sl) / p.track_m;  // 0.4 rad/s
  const double u_ideal = 0.5 * (sl + sr);        // 0.5 m/s
  const double delta = u_ideal * r_ideal * r_ideal * vs * vs / (mu * ml * g * g);
  const auto xs = Simulate(p, Sides(sl, sr), {29.0, 30.0});
  for (const State& x : xs) {
    EXPECT_NEAR(x[DD::kR], r_ideal, 1e-9);
    // Within the slip-regularisation bound, on the side of less speed...
    EXPECT_LT(x[DD::kU], u_ideal);
    EXPECT_LE(u_ideal - x[DD::kU], 1.01 * delta);  // delta = 5.2e-7 m/s
    // ...and equal to the worked steady state.
    const double u = x[DD::kU];
    const double d_u = u * r_ideal * r_ideal * vs * vs / (mu * ml * g * g);
    EXPECT_NEAR(u, u_ideal - d_u, 1e-10);
    EXPECT_NEAR(x[DD::kV], -u * r_ideal * vs / (ml * g), 1e-9);
  }
  // Steady: the body-frame state no longer moves.
  EXPECT_NEAR(xs[0][DD::kU], xs[1][DD::kU], 1e-11);
  EXPECT_NEAR(xs[0][DD::kYaw] + r_ideal, xs[1][DD::kYaw], 1e-9);
}

// (c) Swapping the side demands mirrors the motion in the x-z plane:
// x(t) and u(t) unchanged, y, yaw, v, r negated.
TEST(DifferentialDriveTest, SwappingSidesMirrorsThePath) {
  DifferentialDriveParams p;  // skid steer, two axles
  std::vector<double> times;
  for (int i = 1; i <= 20; ++i) times.push_back(0.5 * i);
  const auto a = Simulate(p, Sides(0.3, 0.7), times);
  const auto b = Simulate(p, Sides(0.7, 0.3), times);
  for (std::size_t i = 0; i < times.size(); ++i) {
    EXPECT_NEAR(a[i][DD::kX], b[i][DD::kX], 1e-9) << "t = " << times[i];
    EXPECT_NEAR(a[i][DD::kY], -b[i][DD::kY], 1e-9) << "t = " << times[i];
    EXPECT_NEAR(a[i][DD::kYaw], -b[i][DD::kYaw], 1e-9) << "t = " << times[i];
    EXPECT_NEAR(a[i][DD::kU], b[i][DD::kU], 1e-9);
    EXPECT_NEAR(a[i][DD::kV], -b[i][DD::kV], 1e-9);
    EXPECT_NEAR(a[i][DD::kR], -b[i][DD::kR], 1e-9);
  }
  EXPECT_GT(a.back()[DD::kYaw], 1.0);  // it did turn (left, faster right side)
}

// (d) Skid steer with axles 0.2 m ahead and behind the CG: turning makes the
// wheels scrub sideways against mu_lat, which resists the yaw; the steady
// yaw rate stays below the ideal (s_R - s_L) / T but has its sign.
TEST(DifferentialDriveTest, SkidSteerTurnsSlowerThanIdeal) {
  DifferentialDriveParams p;
  p.wheel_x_m = {0.2, -0.2};
  p.lateral_friction = 0.6;
  const double sl = 0.3, sr = 0.7;
  const double r_ideal = (sr - sl) / p.track_m;  // 0.8 rad/s
  const auto xs = Simulate(p, Sides(sl, sr), {19.0, 20.0});
  const double r = xs.back()[DD::kR];
  EXPECT_NEAR(xs[0][DD::kR], r, 1e-6);  // steady
  EXPECT_GT(r, 0.0);
  EXPECT_LT(r, 0.99 * r_ideal) << "no turning resistance";

  // The same vehicle with every wheel on the axle through the CG has no
  // scrub moment and reaches the ideal rate: the resistance is the scrub.
  p.wheel_x_m = {0.0, 0.0};
  const auto ideal = Simulate(p, Sides(sl, sr), {20.0});
  EXPECT_NEAR(ideal.back()[DD::kR], r_ideal, 1e-8);
}

// (e) Speed-and-steer mode: w = u tan(steer) / L_v, s_L = u - w T / 2,
// s_R = u + w T / 2. By hand, u = 1 m/s, steer = 0.3 rad, L_v = T = 0.5 m:
// tan(0.3) = 0.309336249609623, w = 0.618672499219246 rad/s,
// w T / 2 = 0.154668124804812, so s_L = 0.845331875195188 and
// s_R = 1.154668124804812 m/s.
TEST(DifferentialDriveTest, SpeedAndSteerModeMapsToSides) {
  DifferentialDriveParams p;
  p.speed_steer_commands = true;
  p.virtual_wheelbase_m = 0.5;
  p.track_m = 0.5;
  DD dd(p);
  Controlled c;
  c.speed_cmd_mps = 1.0;
  c.steer_cmd_rad = 0.3;
  c.left_speed_cmd_mps = 9.0;  // ignored in this mode
  c.right_speed_cmd_mps = -9.0;
  dd.SetInputs(c);
  double l = 0, r = 0;
  dd.SideCommands(&l, &r);
  EXPECT_NEAR(l, 0.845331875195188, 1e-14);
  EXPECT_NEAR(r, 1.154668124804812, 1e-14);
  c.steer_cmd_rad = -0.3;  // mirrored
  dd.SetInputs(c);
  dd.SideCommands(&l, &r);
  EXPECT_NEAR(l, 1.154668124804812, 1e-14);
  EXPECT_NEAR(r, 0.845331875195188, 1e-14);
  c.steer_cmd_rad = 0.0;  // straight: both sides at u
  dd.SetInputs(c);
  dd.SideCommands(&l, &r);
  EXPECT_DOUBLE_EQ(l, 1.0);
  EXPECT_DOUBLE_EQ(r, 1.0);
  c.speed_cmd_mps = 0.0;  // no speed, no turn (w is proportional to u)
  c.steer_cmd_rad = 0.3;
  dd.SetInputs(c);
  dd.SideCommands(&l, &r);
  EXPECT_DOUBLE_EQ(l, 0.0);
  EXPECT_DOUBLE_EQ(r, 0.0);

  // Side mode passes the side demands through and ignores speed and steer.
  p.speed_steer_commands = false;
  DD sides(p);
  c = Sides(0.25, 0.75);
  c.speed_cmd_mps = 1.0;
  c.steer_cmd_rad = 0.3;
  sides.SetInputs(c);
  sides.SideCommands(&l, &r);
  EXPECT_EQ(l, 0.25);
  EXPECT_EQ(r, 0.75);
}

// End to end in speed-and-steer mode on the ideal single axle: the steady
// yaw rate is the demand w = u tan(steer) / L_v (that of a kinematic bicycle
// of wheelbase L_v), since r = (s_R - s_L) / T exactly (see above).
TEST(DifferentialDriveTest, SpeedAndSteerModeTurnsAtTheDemandedRate) {
  DifferentialDriveParams p;
  p.speed_steer_commands = true;
  p.wheel_x_m = {0.0};
  p.lateral_friction = 5.0;
  p.initial_speed_mps = 0.5;
  Controlled c;
  c.speed_cmd_mps = 0.5;
  c.steer_cmd_rad = 0.3;
  const double w = 0.5 * std::tan(0.3) / p.virtual_wheelbase_m;
  const auto xs = Simulate(p, c, {30.0});
  EXPECT_NEAR(xs.back()[DD::kR], w, 1e-9);
  const double delta = 0.5 * w * w * p.slip_speed_mps * p.slip_speed_mps /
                       (p.terrain.default_mu() * p.lateral_friction *
                        kGravity * kGravity);
  EXPECT_NEAR(xs.back()[DD::kU], 0.5, 1.01 * delta);
}

}  // namespace
}  // namespace furrow
