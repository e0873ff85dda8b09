// Pins the tyre laws of furrow/plant/tyre.h against independent references:
// - Fiala brush force: the small-slip limit F_y ~ C alpha with the relative
//   error bounded by the brush model's own expansion (F / (C z) = 1 - x +
//   x^2 / 3 with x = C |z| / (3 F_max)), saturation at F_max from the
//   sliding angle atan(3 F_max / C) on, continuity there, oddness in alpha,
//   and monotonicity (dF/dz = C (1 - x)^2 >= 0);
// - the linear law F_y = C alpha, which ignores F_max;
// - the friction ellipse, checked on a 3-4-5 right triangle worked by hand;
// - the effective rolling radius R_0 - Fz / (3 k_z), on numbers worked by
//   hand.
#include "furrow/plant/tyre.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace furrow {
namespace {

// A lumped front axle of the dynamic bicycle: two tyres of C = 20 kN/rad,
// 1250 N load each at mu = 0.7: C = 40000 N/rad, F_max = 1750 N.
constexpr double kC = 40000.0;
constexpr double kFmax = 1750.0;

// Small slip: with z = tan(alpha) and x = C z / (3 F_max) the brush law is
// F = C z (1 - x + x^2/3), so (since tan(alpha) >= alpha for alpha >= 0)
//   -x <= F / (C alpha) - 1 <= tan(alpha) / alpha - 1,
// and the relative error is of order C alpha / (3 F_max).
TEST(TyreTest, FialaIsLinearForSmallSlip) {
  for (double alpha : {1e-6, 1e-5, 1e-4, 1e-3, 3e-3}) {
    const double f = FialaLateralForce(alpha, kC, kFmax);
    const double rel = f / (kC * alpha) - 1.0;
    const double x = kC * std::tan(alpha) / (3.0 * kFmax);
    EXPECT_GE(rel, -x) << "alpha = " << alpha;
    EXPECT_LE(rel, std::tan(alpha) / alpha - 1.0) << "alpha = " << alpha;
    // The bound is tight: the leading error term is -C alpha / (3 F_max).
    const double lead = kC * alpha / (3.0 * kFmax);
    EXPECT_LE(std::fabs(rel), 1.01 * lead) << "alpha = " << alpha;
    EXPECT_GE(std::fabs(rel), 0.9 * lead) << "alpha = " << alpha;
  }
  // Slope at the origin is C (central difference).
  const double h = 1e-7;
  const double slope = (FialaLateralForce(h, kC, kFmax) -
                        FialaLateralForce(-h, kC, kFmax)) / (2 * h);
  EXPECT_NEAR(slope, kC, 1e-4 * kC);
}

// From the sliding angle atan(3 F_max / C) on, the whole contact patch
// slides: F = F_max sign(alpha). At the sliding angle the polynomial reaches
// 3 F_max - 3 F_max + F_max = F_max.
TEST(TyreTest, FialaSaturatesAtTheSlidingAngle) {
  const double a_sl = std::atan(3.0 * kFmax / kC);  // 0.1303 rad = 7.47 deg
  EXPECT_NEAR(FialaLateralForce(a_sl, kC, kFmax), kFmax, 1e-9 * kFmax);
  EXPECT_NEAR(FialaLateralForce(-a_sl, kC, kFmax), -kFmax, 1e-9 * kFmax);
  for (double alpha : {a_sl * 1.0001, 0.2, 0.5, 1.0, 1.4, 1.5, 2.0, 3.0}) {
    EXPECT_DOUBLE_EQ(FialaLateralForce(alpha, kC, kFmax), kFmax)
        << "alpha = " << alpha;
    EXPECT_DOUBLE_EQ(FialaLateralForce(-alpha, kC, kFmax), -kFmax)
        << "alpha = " << alpha;
  }
}

// Continuity at the sliding angle: the force just below approaches F_max
// (dF/dz = C (1 - x)^2 vanishes there, so the gap is of third order).
TEST(TyreTest, FialaIsContinuousAtTheSlidingAngle) {
  const double a_sl = std::atan(3.0 * kFmax / kC);
  for (double eps : {1e-3, 1e-4, 1e-6}) {
    const double below = FialaLateralForce(a_sl - eps, kC, kFmax);
    const double above = FialaLateralForce(a_sl + eps, kC, kFmax);
    EXPECT_LE(below, kFmax);
    EXPECT_EQ(above, kFmax);
    // Integrating dF/dz = C (C (z_sl - z) / (3 F_max))^2 from z to z_sl:
    //   F_max - F(z) = C^3 (z_sl - z)^3 / (27 F_max^2),
    // with z_sl - z <= (1 + z_sl^2) eps (the slope of tan).
    const double z_sl = 3.0 * kFmax / kC;
    const double dz = (1.0 + z_sl * z_sl) * eps;
    const double gap = kC * kC * kC * dz * dz * dz / (27.0 * kFmax * kFmax);
    EXPECT_LE(above - below, gap * (1.0 + 1e-6) + 1e-12 * kFmax)
        << "eps = " << eps;
  }
  // Over a fine grid the force never jumps by more than its Lipschitz bound
  // C (1 + tan^2) d(alpha) (dF/dalpha = C (1 - x)^2 (1 + z^2) <= C (1 + z^2)).
  const int n = 20000;
  double prev = FialaLateralForce(-1.5, kC, kFmax);
  for (int i = 1; i <= n; ++i) {
    const double a = -1.5 + 3.0 * i / n;
    const double f = FialaLateralForce(a, kC, kFmax);
    const double z = std::tan(std::fabs(a) + 3.0 / n);
    EXPECT_LE(std::fabs(f - prev), kC * (1 + z * z) * 3.0 / n + 1e-9)
        << "alpha = " << a;
    prev = f;
  }
}

// F(-alpha) = -F(alpha): a tyre slipping left pushes as hard as one
// slipping right.
TEST(TyreTest, FialaIsOdd) {
  for (double alpha : {1e-4, 0.01, 0.05, 0.1, 0.13, 0.3, 1.2}) {
    for (double fmax : {100.0, kFmax, 1e5}) {
      EXPECT_DOUBLE_EQ(FialaLateralForce(-alpha, kC, fmax),
                       -FialaLateralForce(alpha, kC, fmax));
    }
  }
  EXPECT_EQ(FialaLateralForce(0.0, kC, kFmax), 0.0);
}

// Non-decreasing from 0 to beyond the sliding angle (dF/dz = C (1-x)^2).
TEST(TyreTest, FialaIsMonotone) {
  const double a_sl = std::atan(3.0 * kFmax / kC);
  const int n = 10000;
  double prev = FialaLateralForce(0.0, kC, kFmax);
  for (int i = 1; i <= n; ++i) {
    const double a = 1.2 * a_sl * i / n;
    const double f = FialaLateralForce(a, kC, kFmax);
    EXPECT_GE(f, prev - 1e-12 * kFmax) << "alpha = " << a;
    EXPECT_LE(f, kFmax);
    prev = f;
  }
}

// No friction available: no force, whatever the slip.
TEST(TyreTest, FialaWithoutFrictionGivesNoForce) {
  EXPECT_EQ(FialaLateralForce(0.1, kC, 0.0), 0.0);
  EXPECT_EQ(FialaLateralForce(-0.1, kC, -5.0), 0.0);
  EXPECT_EQ(FialaLateralForce(0.1, kC, std::nan("")), 0.0);
}

// The linear law is C alpha whatever F_max (even 0 or far beyond sliding);
// the Fiala selector is FialaLateralForce.
TEST(TyreTest, LinearLawIgnoresFrictionLimit) {
  for (double fmax : {0.0, 10.0, kFmax, 1e9}) {
    for (double alpha : {-0.5, -0.01, 0.0, 0.02, 0.4}) {
      EXPECT_DOUBLE_EQ(LateralTyreForce(TyreModel::kLinear, alpha, kC, fmax),
                       kC * alpha);
    }
  }
  EXPECT_EQ(LateralTyreForce(TyreModel::kFiala, 0.05, kC, kFmax),
            FialaLateralForce(0.05, kC, kFmax));
}

// Friction ellipse with mu Fz = 0.7 * 1000 N = 700 N: a longitudinal force
// of 420 N leaves sqrt(700^2 - 420^2) = 560 N (the 3-4-5 triangle, x 140);
// the full 700 N or more leaves nothing; a negative load carries nothing.
TEST(TyreTest, FrictionEllipse) {
  EXPECT_DOUBLE_EQ(LateralCapacity(0.7, 1000.0, 0.0), 700.0);
  EXPECT_NEAR(LateralCapacity(0.7, 1000.0, 420.0), 560.0, 1e-9);
  EXPECT_NEAR(LateralCapacity(0.7, 1000.0, -420.0), 560.0, 1e-9);
  EXPECT_EQ(LateralCapacity(0.7, 1000.0, 700.0), 0.0);
  EXPECT_EQ(LateralCapacity(0.7, 1000.0, 800.0), 0.0);
  EXPECT_EQ(LateralCapacity(0.7, 1000.0, -800.0), 0.0);
  EXPECT_EQ(LateralCapacity(0.7, -1000.0, 0.0), 0.0);
  // mu = 0.5, Fz = 2600 N: 1300 N total, Fx = 500 N leaves 1200 N (5-12-13).
  EXPECT_NEAR(LateralCapacity(0.5, 2600.0, 500.0), 1200.0, 1e-9);
}

// R_e = R_0 - Fz / (3 k_z), by hand:
//   R_0 = 0.3 m, k_z = 150 kN/m, Fz = 2250 N: delta = 0.015 m, R_e = 0.295 m;
//   R_0 = 0.25 m, k_z = 200 kN/m, Fz = 3000 N: delta = 0.015 m, R_e = 0.245 m.
// It lies between the loaded radius R_0 - delta and R_0; no load (or a
// negative one) leaves R_0.
TEST(TyreTest, EffectiveRollingRadius) {
  TyreParams t;
  t.unloaded_radius_m = 0.3;
  t.vertical_stiffness_n_per_m = 150000.0;
  EXPECT_NEAR(EffectiveRollingRadius(t, 2250.0), 0.295, 1e-15);
  EXPECT_DOUBLE_EQ(EffectiveRollingRadius(t, 0.0), 0.3);
  EXPECT_DOUBLE_EQ(EffectiveRollingRadius(t, -500.0), 0.3);
  TyreParams s;
  s.unloaded_radius_m = 0.25;
  s.vertical_stiffness_n_per_m = 200000.0;
  EXPECT_NEAR(EffectiveRollingRadius(s, 3000.0), 0.245, 1e-15);
  for (double fz : {100.0, 1000.0, 5000.0}) {
    const double delta = fz / s.vertical_stiffness_n_per_m;
    const double re = EffectiveRollingRadius(s, fz);
    EXPECT_LT(re, s.unloaded_radius_m);
    EXPECT_GT(re, s.unloaded_radius_m - delta);
  }
}

}  // namespace
}  // namespace furrow
