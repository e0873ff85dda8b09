// Dual-tag-reader rolling radius: synthetic passes of a vehicle with a known
// radius. Without noise the Ceres estimate equals it to 1e-9 m and agrees
// with the closed form; with encoder quantisation and edge-time noise the
// error lies inside the reported 95 % interval in at least 95 % of seeded
// trials; a misread edge is held off by the robust loss.
#include "furrow/estimation/wheel_radius_estimator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "furrow/core/angles.h"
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

}  // namespace
}  // namespace furrow
