// Dual-tag-reader rolling radius: synthetic passes of a vehicle with a known
// radius. Without noise the Ceres estimate equals it to 1e-9 m and agrees
// with the closed form; with encoder quantisation and edge-time noise the
// error lies inside the reported 95 % interval in at least 95 % of seeded
// trials; a misread edge is held off by the robust loss. With a radius
// linear in the payload (a draining tank), the load model recovers R_0 and
// k_m within their reported sigmas, its prediction at the current payload
// lies within 2 sigma in 95-99.9 % of seeded trials, and with a constant
// load it is the one-parameter window.
#include "furrow/estimation/wheel_radius_estimator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "furrow/core/angles.h"
#include "furrow/core/error.h"
#include "furrow/core/random.h"

namespace furrow {
namespace {

// A vehicle at constant speed v passes a tag at x_t = 0 with reader A at
// body x = D/2 and B at -D/2. Position along the path s(t) = s0 + v t; the
// tag meets A's front edge when s + D/2 + a = 0, etc. The reader reports
// the edge with a time error N(0, sigma_t), and the encoder count is read
// at the reported instant: n = G_o s(t_rep) / (2 pi R) + phase, floor'ed
// when quantised (the phase, uniform per pass, is the encoder's offset).
TagPass Synthetic(double R, double v, const DualReaderGeometry& g, Random* rng,
                  bool quantise, double sigma_t, double s0) {
  const double D = g.spacing_m, a = g.a_half_length_m, b = g.b_half_length_m;
  const double phase = rng != nullptr ? rng->Uniform() : 0.0;
  auto at = [&](double body_x, double* t, double* n) {
    const double s = -body_x;  // vehicle travel s with s + body_x = 0
    const double t_true = (s - s0) / v;
    *t = t_true + (rng != nullptr ? rng->Normal(0.0, sigma_t) : 0.0);
    const double s_rep = s0 + v * *t;
    const double counts = g.counts_per_revolution * s_rep / (2 * kPi * R) + phase;
    *n = quantise ? std::floor(counts) : counts;
  };
  TagPass p;
  at(D / 2 + a, &p.a_in_s, &p.a_in_n);
  at(D / 2 - a, &p.a_out_s, &p.a_out_n);
  at(-D / 2 + b, &p.b_in_s, &p.b_in_n);
  at(-D / 2 - b, &p.b_out_s, &p.b_out_n);
  return p;
}

DualReaderGeometry Geometry() {
  DualReaderGeometry g;
  g.spacing_m = 0.9;
  g.a_half_length_m = 0.05;
  g.b_half_length_m = 0.05;
  g.counts_per_revolution = 1024;
  return g;
}

TEST(WheelRadiusEstimatorTest, ExactWithoutNoiseAndAgreesWithClosedForm) {
  const DualReaderGeometry g = Geometry();
  const double R = 0.19734;
  const TagPass p = Synthetic(R, 0.25, g, nullptr, false, 0.0, -3.0);
  const auto d = PassDistances(p, g);
  EXPECT_NEAR(ClosedFormRadius(d, g.counts_per_revolution), R, 1e-12);
  EXPECT_NEAR(PassSpeed(d), 0.25, 1e-12);
  WheelRadiusOptions o;
  WheelRadiusEstimator est(g, o);
  const RadiusEstimate e = est.AddPass(p);
  ASSERT_TRUE(e.valid);
  EXPECT_NEAR(e.radius_m, R, 1e-9);
  EXPECT_NEAR(e.radius_m, ClosedFormRadius(d, g.counts_per_revolution), 1e-9);
}

// Units: the closed form gives metres, and scales with the geometry: a
// twice larger reader spacing with the same counts means a twice larger R.
TEST(WheelRadiusEstimatorTest, ClosedFormScalesAsARadius) {
  std::vector<EdgeDistance> d{{0.9, 740.0, 3.6}, {1.0, 822.0, 4.0}};
  const double r1 = ClosedFormRadius(d, 1024);
  for (auto& e : d) e.distance_m *= 2;
  EXPECT_NEAR(ClosedFormRadius(d, 1024), 2 * r1, 1e-12);
}

TEST(WheelRadiusEstimatorTest, CoverageOfTheReportedInterval) {
  const DualReaderGeometry g = Geometry();
  const double R = 0.2, v = 0.25, sigma_t = 0.002;
  // sigma_e of one edge: its quantised count (uniform, variance 1/12 of a
  // count) and its reported time.
  const double k = 2 * kPi * R / g.counts_per_revolution;
  WheelRadiusOptions o;
  o.window_passes = 5;
  o.cauchy_scale = 0.0;
  o.edge_sigma_m = std::sqrt(k * k / 12.0 + v * v * sigma_t * sigma_t);
  int inside = 0;
  const int trials = 400;
  for (int trial = 0; trial < trials; ++trial) {
    Random rng(DeriveSeed(99, static_cast<std::uint64_t>(trial)));
    WheelRadiusEstimator est(g, o);
    RadiusEstimate e;
    for (int pass = 0; pass < 5; ++pass) {
      e = est.AddPass(Synthetic(R, v, g, &rng, true, sigma_t,
                                -3.0 - 2.0 * pass - rng.Uniform()));
    }
    ASSERT_TRUE(e.valid);
    if (std::fabs(e.radius_m - R) <= 1.96 * e.sigma_m) ++inside;
  }
  std::printf("inside the 95%% interval: %d of %d trials\n", inside, trials);
  EXPECT_GE(inside, static_cast<int>(0.95 * trials));
}

// A radius that grows as the tank empties (5 mm over 20 passes, with
// quantisation and timing noise): the sliding window follows it, within
// 1 mm RMS from the third pass on.
TEST(WheelRadiusEstimatorTest, TracksAGrowingRadius) {
  const DualReaderGeometry g = Geometry();
  WheelRadiusOptions o;
  o.window_passes = 3;
  o.edge_sigma_m = 0.0008;
  WheelRadiusEstimator est(g, o);
  Random rng(5);
  double sum2 = 0.0;
  int n = 0;
  for (int pass = 0; pass < 20; ++pass) {
    const double R = 0.195 + 0.005 * pass / 19.0;
    const RadiusEstimate e =
        est.AddPass(Synthetic(R, 0.25, g, &rng, true, 0.002, -3.0 - 2.0 * pass - rng.Uniform()));
    if (pass >= 2) {
      sum2 += (e.radius_m - R) * (e.radius_m - R);
      ++n;
    }
  }
  EXPECT_LT(std::sqrt(sum2 / n), 1e-3);
}

TEST(WheelRadiusEstimatorTest, RobustLossHoldsOffAMisreadEdge) {
  const DualReaderGeometry g = Geometry();
  const double R = 0.2;
  WheelRadiusOptions o;
  o.window_passes = 5;
  o.edge_sigma_m = 0.001;
  o.cauchy_scale = 2.0;
  WheelRadiusEstimator est(g, o);
  for (int pass = 0; pass < 4; ++pass) est.AddPass(Synthetic(R, 0.25, g, nullptr, false, 0.0, -3.0 - pass));
  TagPass bad = Synthetic(R, 0.25, g, nullptr, false, 0.0, -8.0);
  bad.b_out_n += 40.0;  // a late out-edge: 40 counts (5 cm) too many
  const RadiusEstimate e = est.AddPass(bad);
  EXPECT_NEAR(e.radius_m, R, 2e-4);
}


// A vehicle at constant speed v with a tank draining at rho kg per metre
// of travel passes a tag as in Synthetic, but its radius follows the
// payload: R(s) = R0 + k_m m(s), m(s) = m0 - rho (s - s0) (clamped at 0
// is not needed here). The counts are the exact integral of the wheel's
// rotation, n(s) = G_o / (2 pi) int_{s0}^{s} ds' / R(s') + phase, i.e.
// -(G_o / (2 pi B)) ln((A - B (s - s0)) / A) with R = A - B (s - s0),
// A = R0 + k_m m0, B = k_m rho; the booked payload at an edge is m at the
// reported instant.
TagPass SyntheticLoaded(double R0, double k_m, double m0, double rho, double v,
                        const DualReaderGeometry& g, Random* rng, double sigma_t,
                        double s0) {
  const double D = g.spacing_m, a = g.a_half_length_m, b = g.b_half_length_m;
  const double phase = rng->Uniform();
  const double A = R0 + k_m * m0, B = k_m * rho;
  auto at = [&](double body_x, double* t, double* n, double* kg) {
    const double s = -body_x;
    const double t_true = (s - s0) / v;
    *t = t_true + rng->Normal(0.0, sigma_t);
    const double ds = v * *t;  // travel since s0 at the reported instant
    const double turns =
        std::fabs(B) > 0.0 ? -std::log((A - B * ds) / A) / B : ds / A;
    *n = std::floor(g.counts_per_revolution * turns / (2 * kPi) + phase);
    *kg = m0 - rho * ds;
  };
  TagPass p;
  at(D / 2 + a, &p.a_in_s, &p.a_in_n, &p.a_in_kg);
  at(D / 2 - a, &p.a_out_s, &p.a_out_n, &p.a_out_kg);
  at(-D / 2 + b, &p.b_in_s, &p.b_in_n, &p.b_in_kg);
  at(-D / 2 - b, &p.b_out_s, &p.b_out_n, &p.b_out_kg);
  return p;
}

// The barn's drain: 8 kg/s at 0.25 m/s is 32 kg per metre; a tag every
// 2.5 m; R0 and k_m of the mink feeder's rear tyres (R_e(0) = 0.20076 m,
// 4.77 mm less at 600 kg).
constexpr double kR0 = 0.200756, kKm = -7.95e-6, kRho = 32.0, kTagM = 2.5;

WheelRadiusOptions LoadOptions(const DualReaderGeometry& g, double v, double sigma_t) {
  WheelRadiusOptions o;
  o.window_passes = 5;
  o.cauchy_scale = 0.0;
  const double q = 2 * kPi * kR0 / g.counts_per_revolution;
  o.edge_sigma_m = std::sqrt(q * q / 12.0 + v * v * sigma_t * sigma_t);
  o.load_model = RadiusLoadModel::kLinear;
  return o;
}

// Passes k = 0..4 at payloads 600 - 80 k kg: the fit's R0 = R_ref - k_m
// m_ref and k_m lie within 3 of their reported sigmas of the truth, and
// over 1000 seeded trials within 2 sigma in 94 % to 99.9 % of them (R0's
// variance from the 2x2 covariance: var R_ref - 2 m_ref cov + m_ref^2
// var k_m). A right sigma gives 95.45 %, and 1000 trials scatter by 0.66 %
// about it, hence 94 % (2.2 standard errors) as the lower bound.
TEST(WheelRadiusEstimatorTest, LoadModelRecoversUnloadedRadiusAndSensitivity) {
  const DualReaderGeometry g = Geometry();
  const double v = 0.25, sigma_t = 0.002;
  const WheelRadiusOptions o = LoadOptions(g, v, sigma_t);
  int r0_inside = 0, k_inside = 0;
  const int trials = 1000;
  for (int trial = 0; trial < trials; ++trial) {
    Random rng(DeriveSeed(1234, static_cast<std::uint64_t>(trial)));
    WheelRadiusEstimator est(g, o);
    RadiusEstimate e;
    for (int pass = 0; pass < 5; ++pass) {
      const double m0 = 600.0 - kRho * kTagM * pass;
      e = est.AddPass(SyntheticLoaded(kR0, kKm, m0, kRho, v, g, &rng, sigma_t,
                                      -3.0 - rng.Uniform()));
    }
    ASSERT_TRUE(e.valid);
    const double mr = e.reference_payload_kg;
    const double r0 = e.reference_radius_m - e.load_sensitivity_m_per_kg * mr;
    const double s_r0 =
        std::sqrt(e.var_reference_m2 - 2 * mr * e.cov_reference_sensitivity_m2_per_kg +
                  mr * mr * e.var_sensitivity_m2_per_kg2);
    const double s_k = std::sqrt(e.var_sensitivity_m2_per_kg2);
    if (trial == 0) {
      std::printf("R0 %.6f (sigma %.2e), k_m %.3e (sigma %.2e)\n", r0, s_r0,
                  e.load_sensitivity_m_per_kg, s_k);
      EXPECT_NEAR(r0, kR0, 3 * s_r0);
      EXPECT_NEAR(e.load_sensitivity_m_per_kg, kKm, 3 * s_k);
      EXPECT_LT(s_k, 0.1 * std::fabs(kKm));  // the data, not the prior, decide
    }
    if (std::fabs(r0 - kR0) <= 2 * s_r0) ++r0_inside;
    if (std::fabs(e.load_sensitivity_m_per_kg - kKm) <= 2 * s_k) ++k_inside;
  }
  std::printf("within 2 sigma: R0 %d, k_m %d of %d trials\n", r0_inside, k_inside, trials);
  for (int inside : {r0_inside, k_inside}) {
    EXPECT_GE(inside, static_cast<int>(0.94 * trials));
    EXPECT_LT(inside, static_cast<int>(0.999 * trials));
  }
}

// The prediction the odometry uses: after each of 5 passes, the radius at
// the payload the controller books half-way to the next tag (40 kg below
// the last pass: an extrapolation). Over 2000 seeded trials (passes 3 to
// 5, 6000 predictions) the truth lies within 2 sigma in 95 % to 99.9 % of
// them (the test prints 95.38 %): the interval is honest, not absurdly
// wide; and the RMS error is about the reported sigma (1.4e-4 m).
TEST(WheelRadiusEstimatorTest, LoadModelPredictionCoverage) {
  const DualReaderGeometry g = Geometry();
  const double v = 0.25, sigma_t = 0.002;
  const WheelRadiusOptions o = LoadOptions(g, v, sigma_t);
  long inside = 0, n = 0;
  double sum2 = 0.0;
  for (int trial = 0; trial < 2000; ++trial) {
    Random rng(DeriveSeed(77, static_cast<std::uint64_t>(trial)));
    WheelRadiusEstimator est(g, o);
    for (int pass = 0; pass < 5; ++pass) {
      const double m0 = 600.0 - kRho * kTagM * pass;
      const double s0 = -3.0 - rng.Uniform();
      est.AddPass(SyntheticLoaded(kR0, kKm, m0, kRho, v, g, &rng, sigma_t, s0));
      if (pass < 2) continue;
      // The pass's centre is 3 m + (s0 + 3) from s0; half a tag on.
      const double m_now = m0 - kRho * (-s0 + 0.5 * kTagM);
      const RadiusEstimate p = est.Predict(m_now);
      ASSERT_TRUE(p.valid);
      const double err = p.radius_m - (kR0 + kKm * m_now);
      sum2 += err * err;
      ++n;
      if (std::fabs(err) <= 2 * p.sigma_m) ++inside;
    }
  }
  const double coverage = static_cast<double>(inside) / static_cast<double>(n);
  std::printf("prediction within 2 sigma: %ld of %ld (%.2f %%), RMS %.3e m\n", inside,
              n, 100 * coverage, std::sqrt(sum2 / static_cast<double>(n)));
  EXPECT_GE(coverage, 0.95);
  EXPECT_LT(coverage, 0.999);
  EXPECT_LT(std::sqrt(sum2 / static_cast<double>(n)), 2e-4);
}

// The same drain with the one-parameter window (kConstant): it lags the
// growing radius by about half the window's payload span times k_m, so
// its 2-sigma interval misses the truth far more often than 5 %; the load
// model's RMS error is several times smaller.
TEST(WheelRadiusEstimatorTest, LoadModelFollowsADrainTheWindowLags) {
  const DualReaderGeometry g = Geometry();
  const double v = 0.25, sigma_t = 0.002;
  WheelRadiusOptions lin = LoadOptions(g, v, sigma_t), con = lin;
  con.load_model = RadiusLoadModel::kConstant;
  Random rng(3);
  WheelRadiusEstimator el(g, lin), ec(g, con);
  double s2l = 0.0, s2c = 0.0;
  int n = 0, inside_c = 0;
  for (int pass = 0; pass < 7; ++pass) {
    const double m0 = 600.0 - kRho * kTagM * pass;
    const TagPass p = SyntheticLoaded(kR0, kKm, m0, kRho, v, g, &rng, sigma_t, -3.0);
    el.AddPass(p);
    ec.AddPass(p);
    if (pass < 2) continue;
    const double m_now = m0 - kRho * (3.0 + 0.5 * kTagM);
    const double truth = kR0 + kKm * m_now;
    const RadiusEstimate a = el.Predict(m_now), b = ec.Predict(m_now);
    s2l += (a.radius_m - truth) * (a.radius_m - truth);
    s2c += (b.radius_m - truth) * (b.radius_m - truth);
    if (std::fabs(b.radius_m - truth) <= 2 * b.sigma_m) ++inside_c;
    ++n;
  }
  const double rms_l = std::sqrt(s2l / n), rms_c = std::sqrt(s2c / n);
  std::printf("RMS load model %.3e m, window %.3e m; window within 2 sigma %d of %d\n",
              rms_l, rms_c, inside_c, n);
  EXPECT_LT(rms_l, 3e-4);
  EXPECT_GT(rms_c, 5 * rms_l);
  EXPECT_LT(inside_c, n / 2);
}

// A constant load (every edge at 300 kg): the data say nothing about k_m,
// which stays at its prior; at the window's payload the load model is the
// one-parameter window (same radius and sigma), and away from it the
// sigma grows by the prior's: sqrt(sigma^2 + (dm sigma_k)^2).
TEST(WheelRadiusEstimatorTest, ConstantLoadFallsBackToTheOneParameterFit) {
  const DualReaderGeometry g = Geometry();
  WheelRadiusOptions lin;
  lin.window_passes = 5;
  lin.edge_sigma_m = 0.001;
  lin.load_model = RadiusLoadModel::kLinear;
  lin.load_sensitivity_prior_m_per_kg = -5e-6;
  lin.load_sensitivity_sigma_m_per_kg = 2e-5;
  WheelRadiusOptions con = lin;
  con.load_model = RadiusLoadModel::kConstant;
  WheelRadiusEstimator el(g, lin), ec(g, con);
  Random rng(11);
  RadiusEstimate a, b;
  for (int pass = 0; pass < 5; ++pass) {
    TagPass p = Synthetic(0.198, 0.25, g, &rng, true, 0.002, -3.0 - 2.0 * pass);
    p.a_in_kg = p.a_out_kg = p.b_in_kg = p.b_out_kg = 300.0;
    a = el.AddPass(p);
    b = ec.AddPass(p);
  }
  ASSERT_TRUE(a.valid && b.valid);
  EXPECT_NEAR(a.reference_payload_kg, 300.0, 1e-9);
  EXPECT_NEAR(a.radius_m, b.radius_m, 1e-9);
  EXPECT_NEAR(a.sigma_m, b.sigma_m, 1e-3 * b.sigma_m);
  EXPECT_NEAR(a.load_sensitivity_m_per_kg, -5e-6, 1e-9);
  EXPECT_NEAR(std::sqrt(a.var_sensitivity_m2_per_kg2), 2e-5, 1e-3 * 2e-5);
  const RadiusEstimate far = el.Predict(400.0);
  EXPECT_NEAR(far.radius_m, a.radius_m - 5e-6 * 100.0, 1e-9);
  EXPECT_NEAR(far.sigma_m, std::hypot(b.sigma_m, 100.0 * 2e-5), 1e-3 * far.sigma_m);
  // The constant model predicts its one value at any payload.
  EXPECT_EQ(ec.Predict(400.0).radius_m, b.radius_m);
}

TEST(WheelRadiusEstimatorTest, InvalidLoadOptionsAreRejected) {
  WheelRadiusOptions o;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why));
  o.load_sensitivity_sigma_m_per_kg = 0.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "load_sensitivity_sigma_m_per_kg must be > 0");
  o = WheelRadiusOptions{};
  o.load_sensitivity_prior_m_per_kg = std::nan("");
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "load_sensitivity_prior_m_per_kg must be finite");
  EXPECT_THROW(WheelRadiusEstimator(Geometry(), o), ArgumentError);
}

}  // namespace
}  // namespace furrow
