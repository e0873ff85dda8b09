// The trapezoidal joint profile against its closed form: the rest-to-rest
// times of the triangle and trapezoid cases, the limits held at every
// instant, the state continuous across a new command, and the position
// equal to the integral of the velocity (checked by a fine midpoint sum,
// independent of the profile's own phase formulas).

#include "furrow/plant/joint_motion.h"

#include <gtest/gtest.h>

#include <cmath>

namespace furrow {
namespace {

TEST(TrapezoidalMotionTest, RestToRestTimesAreTheClosedForm) {
  // Trapezoid: D = 0.8 m at v_max 0.5 m/s, a_max 1 m/s^2: T = D/v + v/a.
  TrapezoidalMotion m(0.0, 0.5, 1.0);
  m.Command(2.0, 0.8);
  EXPECT_NEAR(m.ArrivalTime() - 2.0, 0.8 / 0.5 + 0.5 / 1.0, 1e-12);
  EXPECT_NEAR(m.At(2.0 + 0.25).v, 0.25, 1e-12);     // accelerating
  EXPECT_NEAR(m.At(2.0 + 1.0).v, 0.5, 1e-12);       // cruising
  EXPECT_NEAR(m.At(2.0 + 0.5).q, 0.125, 1e-12);     // a t^2 / 2
  EXPECT_DOUBLE_EQ(m.At(10.0).q, 0.8);
  EXPECT_EQ(m.At(10.0).v, 0.0);
  // Triangle: D = 0.1 m never reaches v_max: T = 2 sqrt(D / a).
  TrapezoidalMotion t(0.3, 0.5, 1.0);
  t.Command(0.0, 0.2);
  EXPECT_NEAR(t.ArrivalTime(), 2.0 * std::sqrt(0.1 / 1.0), 1e-12);
  EXPECT_NEAR(t.At(std::sqrt(0.1)).v, -std::sqrt(0.1), 1e-12);  // peak, moving down
  EXPECT_NEAR(t.At(std::sqrt(0.1)).q, 0.25, 1e-12);            // half way
}

// Commands at awkward moments (mid-acceleration, moving away, past the
// point where it could stop): the state never jumps, the limits hold and
// the joint ends at rest at the last target.
TEST(TrapezoidalMotionTest, RetargetingKeepsTheStateContinuousAndWithinLimits) {
  const double vmax = 0.6, amax = 1.5;
  TrapezoidalMotion m(0.0, vmax, amax);
  const double commands[][2] = {{0.0, 1.0}, {0.4, -0.5}, {1.1, 0.3}, {1.3, 0.29},
                                {2.0, 2.0}, {3.5, 1.9}};
  const double dt = 1e-5;
  std::size_t next = 0;
  JointState prev = m.At(0.0);
  double integral = prev.q;
  for (double t = 0.0; t < 9.0; t += dt) {
    if (next < std::size(commands) && t >= commands[next][0]) {
      const JointState before = m.At(t);
      m.Command(t, commands[next][1]);
      const JointState after = m.At(t);
      EXPECT_NEAR(after.q, before.q, 1e-12);
      EXPECT_NEAR(after.v, before.v, 1e-12);
      ++next;
    }
    const JointState s = m.At(t + dt);
    ASSERT_LE(std::fabs(s.v), vmax + 1e-9) << t;
    ASSERT_LE(std::fabs(s.a), amax + 1e-12) << t;
    // Velocity continuous (acceleration bounded): no step bigger than a dt.
    ASSERT_LE(std::fabs(s.v - prev.v), amax * dt + 1e-9) << t;
    integral += 0.5 * (prev.v + s.v) * dt;  // trapezoid rule on v(t)
    ASSERT_NEAR(s.q, integral, 1e-6) << t;
    prev = s;
  }
  EXPECT_EQ(next, std::size(commands));
  EXPECT_DOUBLE_EQ(m.At(9.0).q, 1.9);
  EXPECT_EQ(m.At(9.0).v, 0.0);
}

// A command behind a joint moving fast toward it: it brakes at a_max to
// rest past the target, then comes back; the overshoot is v^2 / (2 a) - D.
TEST(TrapezoidalMotionTest, OvershootIsTheStoppingDistance) {
  TrapezoidalMotion m(0.0, 1.0, 2.0);
  m.Command(0.0, 5.0);
  const double t_cruise = 1.0;  // at full speed after 0.5 s
  ASSERT_NEAR(m.At(t_cruise).v, 1.0, 1e-12);
  const double q = m.At(t_cruise).q;
  m.Command(t_cruise, q + 0.1);  // stopping distance 0.25 m > 0.1 m
  double farthest = q;
  for (double t = t_cruise; t < t_cruise + 3.0; t += 1e-4) farthest = std::fmax(farthest, m.At(t).q);
  EXPECT_NEAR(farthest - q, 0.25, 1e-6);
  EXPECT_NEAR(m.At(t_cruise + 10.0).q, q + 0.1, 1e-12);
}

}  // namespace
}  // namespace furrow
