// EkfTrackerController on hand-made monitored values: with perfect
// odometry its estimate follows the dead-reckoning pose computed here in
// closed form (line and circle), a landmark pulls a wrong initial pose
// towards the truth and shrinks the covariance, and the radius modes give
// the radius the header documents.
#include "furrow/control/ekf_tracker_controller.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "../argument_error_message.h"
#include "furrow/core/angles.h"
#include "furrow/core/time.h"

namespace furrow {
namespace {

using ::testing::HasSubstr;

constexpr TimeNs kPeriodNs = 50 * kNsPerMs;
constexpr double kRadiusM = 0.2;
constexpr int kCountsPerRev = 1024;
constexpr int kCountsPerStep = 20;  // both rear wheels, every period

// Distance one encoder count stands for at radius r: 2 pi r / G_o.
double MetresPerCount(double r) { return 2.0 * kPi * r / kCountsPerRev; }

EkfTrackerConfig BaseConfig(const Pose2& initial) {
  EkfTrackerConfig c;
  c.radius_mode = RadiusMode::kStatic;
  c.wheel_radius_m = kRadiusM;
  c.counts_per_revolution = kCountsPerRev;
  c.initial_pose = initial;
  return c;
}

const std::vector<Vec2> kRoute = {Vec2(0.0, 0.0), Vec2(100.0, 0.0)};

// Encoders at step k: both wheels k * kCountsPerStep; the IMU's yaw rate w.
Monitored OdometryAt(int k, TimeNs t, double w) {
  Monitored m;
  m.encoders.valid = true;
  m.encoders.stamp_ns = t;
  m.encoders.seq = k;
  m.encoders.rear_left_count = static_cast<std::int64_t>(k) * kCountsPerStep;
  m.encoders.rear_right_count = static_cast<std::int64_t>(k) * kCountsPerStep;
  m.imu.valid = true;
  m.imu.stamp_ns = t;
  m.imu.seq = k;
  m.imu.yaw_rate_radps = w;
  return m;
}

// Straight ahead at yaw0: after k steps the vehicle has driven
// d = k * 20 counts * 2 pi R / G_o, so it is at p0 + d (cos yaw0, sin yaw0).
TEST(EkfTrackerControllerTest, StraightLineWithPerfectOdometryFollowsDeadReckoning) {
  const Pose2 p0{1.0, -2.0, 0.3};
  EkfTrackerController ctl(BaseConfig(p0), {}, kRoute);
  Controlled c;
  for (int k = 0; k <= 100; ++k) {
    const TimeNs t = k * kPeriodNs;
    ctl.Step(t, OdometryAt(k, t, 0.0), &c);
    const double d = k * kCountsPerStep * MetresPerCount(kRadiusM);
    const Pose2 e = ctl.estimate();
    ASSERT_NEAR(e.x_m, p0.x_m + d * std::cos(p0.yaw_rad), 1e-9) << "step " << k;
    ASSERT_NEAR(e.y_m, p0.y_m + d * std::sin(p0.yaw_rad), 1e-9) << "step " << k;
    ASSERT_NEAR(e.yaw_rad, p0.yaw_rad, 1e-12) << "step " << k;
  }
  EXPECT_EQ(ctl.stats().predictions, 100);  // none at the first step (dt 0)
  EXPECT_EQ(ctl.stats().landmark_updates + ctl.stats().tag_updates +
                ctl.stats().gnss_updates + ctl.stats().wall_updates,
            0);
  EXPECT_DOUBLE_EQ(ctl.wheel_radius_m(), kRadiusM);
}

// A constant yaw rate w at speed v = 20 counts * 2 pi R / G_o / T: the
// no-slip point drives the circle of radius v / w,
//   x = x0 + (v/w)(sin(yaw0 + w t) - sin yaw0),
//   y = y0 - (v/w)(cos(yaw0 + w t) - cos yaw0).
TEST(EkfTrackerControllerTest, ConstantTurnWithPerfectOdometryFollowsTheCircle) {
  const Pose2 p0{0.0, 0.0, -0.4};
  const double w = 0.25;
  const double v =
      kCountsPerStep * MetresPerCount(kRadiusM) / DurationSeconds(kPeriodNs);
  EkfTrackerController ctl(BaseConfig(p0), {}, kRoute);
  Controlled c;
  for (int k = 0; k <= 200; ++k) {
    const TimeNs t = k * kPeriodNs;
    ctl.Step(t, OdometryAt(k, t, w), &c);
  }
  const double t = 200 * DurationSeconds(kPeriodNs);
  const Pose2 e = ctl.estimate();
  EXPECT_NEAR(e.x_m, p0.x_m + v / w * (std::sin(p0.yaw_rad + w * t) - std::sin(p0.yaw_rad)),
              1e-9);
  EXPECT_NEAR(e.y_m, p0.y_m - v / w * (std::cos(p0.yaw_rad + w * t) - std::cos(p0.yaw_rad)),
              1e-9);
  EXPECT_NEAR(WrapToPi(e.yaw_rad - (p0.yaw_rad + w * t)), 0.0, 1e-9);
}

// Standing at the true pose (0, 0, 0) and believing (0.2, -0.15, 0.04):
// range and bearing to two mapped landmarks, computed here from the true
// pose and the camera offset, pull the estimate to within a few cm of the
// truth and the position and yaw variances below their initial values.
TEST(EkfTrackerControllerTest, LandmarksPullAWrongInitialPoseTowardsTheTruth) {
  EkfTrackerConfig cfg = BaseConfig(Pose2{0.2, -0.15, 0.04});
  cfg.initial_position_sigma_m = 0.3;
  cfg.initial_yaw_sigma_rad = 0.1;
  cfg.camera_offset_m = Vec2(0.3, 0.0);
  cfg.landmarks = {MapPoint{7, Vec2(5.0, 1.0)}, MapPoint{9, Vec2(4.0, -2.0)}};
  EkfTrackerController ctl(cfg, {}, kRoute);
  Controlled c;
  Monitored m;
  m.encoders.valid = true;  // standing still: counts stay 0
  ctl.Step(0, m, &c);
  const auto p_before = ctl.ekf().covariance();
  const double err_before = std::hypot(ctl.estimate().x_m, ctl.estimate().y_m);
  ASSERT_NEAR(err_before, 0.25, 1e-12);

  const Vec2 camera(0.3, 0.0);  // true camera position (true yaw 0)
  m.vision.valid = true;
  m.vision.count = 2;
  int i = 0;
  for (const MapPoint& l : cfg.landmarks) {
    const Vec2 d = l.position - camera;
    m.vision.landmarks[static_cast<std::size_t>(i++)] =
        LandmarkObservation{l.id, d.norm(), std::atan2(d.y(), d.x())};
  }
  for (int k = 1; k <= 10; ++k) {
    m.vision.seq = k;  // a new frame each step
    m.vision.stamp_ns = k * kPeriodNs;
    ctl.Step(k * kPeriodNs, m, &c);
  }
  EXPECT_EQ(ctl.stats().landmark_updates, 20);
  EXPECT_EQ(ctl.stats().rejected, 0);
  const Pose2 e = ctl.estimate();
  const double err_after = std::hypot(e.x_m, e.y_m);
  EXPECT_LT(err_after, 0.05);
  EXPECT_LT(std::fabs(e.yaw_rad), 0.02);
  const auto& p_after = ctl.ekf().covariance();
  EXPECT_LT(p_after(0, 0), p_before(0, 0));
  EXPECT_LT(p_after(1, 1), p_before(1, 1));
  EXPECT_LT(p_after(2, 2), p_before(2, 2));
  EXPECT_LT(p_after.determinant(), 1e-3 * p_before.determinant());
}

// A vision frame already there at the first step is the starting point,
// not news: only frames with a new sequence number correct.
TEST(EkfTrackerControllerTest, OnlyNewVisionFramesCorrect) {
  EkfTrackerConfig cfg = BaseConfig(Pose2{0.1, 0.0, 0.0});
  cfg.landmarks = {MapPoint{7, Vec2(5.0, 1.0)}};
  EkfTrackerController ctl(cfg, {}, kRoute);
  Monitored m;
  m.vision.valid = true;
  m.vision.seq = 3;
  m.vision.count = 1;
  m.vision.landmarks[0] = LandmarkObservation{7, 5.0, 0.2};
  Controlled c;
  ctl.Step(0, m, &c);
  ctl.Step(kPeriodNs, m, &c);  // the same frame again
  EXPECT_EQ(ctl.stats().landmark_updates, 0);
  m.vision.seq = 4;
  ctl.Step(2 * kPeriodNs, m, &c);
  EXPECT_EQ(ctl.stats().landmark_updates + ctl.stats().rejected, 1);
}

// kStatic: the configured radius; the odometry uses it.
TEST(EkfTrackerControllerTest, StaticRadiusIsTheConfiguredOne) {
  EkfTrackerConfig cfg = BaseConfig(Pose2{});
  cfg.wheel_radius_m = 0.215;
  EkfTrackerController ctl(cfg, {}, kRoute);
  Controlled c;
  ctl.Step(0, OdometryAt(0, 0, 0.0), &c);
  ctl.Step(kPeriodNs, OdometryAt(1, kPeriodNs, 0.0), &c);
  EXPECT_EQ(ctl.wheel_radius_m(), 0.215);
  EXPECT_NEAR(ctl.estimate().x_m, kCountsPerStep * MetresPerCount(0.215), 1e-12);
}

// kPreCalibration: the table (payload kg, radius m) interpolated linearly
// at the payload the controller believes it carries, held at the end rows
// outside it, plus the table's stated error; the odometry uses it.
TEST(EkfTrackerControllerTest, PrecalibrationRadiusIsTheTableValuePlusItsError) {
  EkfTrackerConfig cfg = BaseConfig(Pose2{});
  cfg.radius_mode = RadiusMode::kPreCalibration;
  cfg.precalibration = {{0.0, 0.200}, {100.0, 0.190}, {200.0, 0.170}};
  cfg.precalibration_error_m = 0.002;
  cfg.initial_payload_kg = 150.0;
  EkfTrackerController ctl(cfg, {}, kRoute);
  Controlled c;
  ctl.Step(0, OdometryAt(0, 0, 0.0), &c);
  // Midway between 100 kg (0.190 m) and 200 kg (0.170 m): 0.180 m.
  EXPECT_NEAR(ctl.wheel_radius_m(), 0.180 + 0.002, 1e-12);
  ctl.Step(kPeriodNs, OdometryAt(1, kPeriodNs, 0.0), &c);
  EXPECT_NEAR(ctl.estimate().x_m, kCountsPerStep * MetresPerCount(0.182), 1e-12);

  const std::vector<std::pair<double, double>> payload_radius = {
      {25.0, 0.1975 + 0.002},  // a quarter of the first interval
      {100.0, 0.190 + 0.002},  // on a row
      {-10.0, 0.200 + 0.002},  // below the table: the first row
      {500.0, 0.170 + 0.002},  // above it: the last row
  };
  int k = 2;
  for (const auto& [kg, radius] : payload_radius) {
    ctl.set_payload_kg(kg);
    ctl.Step(k * kPeriodNs, OdometryAt(k, k * kPeriodNs, 0.0), &c);
    EXPECT_NEAR(ctl.wheel_radius_m(), radius, 1e-12) << kg << " kg";
    ++k;
  }
}

// kEstimator: the last valid vision-based estimate (Monitored::radius),
// the configured radius before there is one.
TEST(EkfTrackerControllerTest, EstimatorRadiusIsTheLastValidMeasurement) {
  EkfTrackerConfig cfg = BaseConfig(Pose2{});
  cfg.radius_mode = RadiusMode::kEstimator;
  EkfTrackerController ctl(cfg, {}, kRoute);
  Controlled c;
  Monitored m = OdometryAt(0, 0, 0.0);
  ctl.Step(0, m, &c);
  EXPECT_EQ(ctl.wheel_radius_m(), kRadiusM);
  m.radius = RadiusMeasurement{0, true, 1, 0.193};
  ctl.Step(kPeriodNs, m, &c);
  EXPECT_EQ(ctl.wheel_radius_m(), 0.193);
  m.radius.valid = false;
  m.radius.radius_m = 0.5;
  ctl.Step(2 * kPeriodNs, m, &c);
  EXPECT_EQ(ctl.wheel_radius_m(), 0.193);
}

// kDualTag with the load model: five passes of a vehicle whose radius is
// R(m) = R0 + k_m m, each read at the payload booked then (600, 520, ...,
// 280 kg; fine counts, 2^20 a revolution, so that rounding is below
// 1e-6 m). The controller books each edge at that payload, the fit finds
// k_m, and at a later step the odometry uses R at the payload booked at
// that step; with load_model constant it keeps the window's one radius,
// about R at the window's mean payload (440 kg): 1.9 mm off at 200 kg.
TEST(EkfTrackerControllerTest, DualTagRadiusFollowsTheBookedPayload) {
  const double r0 = 0.2008, km = -8e-6;
  auto run = [&](RadiusLoadModel model, double final_kg, RadiusEstimate* est) {
    EkfTrackerConfig cfg = BaseConfig(Pose2{});
    cfg.radius_mode = RadiusMode::kDualTag;
    cfg.counts_per_revolution = 1 << 20;
    cfg.readers = {ReaderConfig{Vec2(0.5, 0.0), 0.05, 0.1},
                   ReaderConfig{Vec2(-0.5, 0.0), 0.05, 0.1}};
    cfg.dual_tag.cauchy_scale = 0.0;
    cfg.dual_tag.load_model = model;
    EkfTrackerController ctl(cfg, {}, kRoute);
    Controlled c;
    ctl.set_payload_kg(600.0);
    ctl.Step(0, OdometryAt(0, 0, 0.0), &c);
    EXPECT_FALSE(ctl.radius_estimate().valid);
    EXPECT_EQ(ctl.wheel_radius_m(), kRadiusM);
    TagEdges tags;
    double count = 1000.0;
    int k = 1;
    for (int pass = 0; pass < 5; ++pass) {
      const double kg = 600.0 - 80.0 * pass;
      const double per_m = cfg.counts_per_revolution / (2 * kPi * (r0 + km * kg));
      // A-in at 0, A-out 0.1 m, B-in 1.0 m, B-out 1.1 m of travel.
      const struct { double s; int reader; bool entering; } edges[] = {
          {0.0, 0, true}, {0.1, 0, false}, {1.0, 1, true}, {1.1, 1, false}};
      for (const auto& ed : edges) {
        TagEdge e;
        e.edge_ns = k * kPeriodNs;
        e.report_ns = e.edge_ns;
        e.reader = ed.reader;
        e.tag_id = 100 + pass;
        e.entering = ed.entering;
        e.rear_left_count = e.rear_right_count = std::llround(count + ed.s * per_m);
        tags.ring[static_cast<std::size_t>(tags.total % TagEdges::kCapacity)] = e;
        ++tags.total;
      }
      count += 2.5 * per_m;
      ctl.set_payload_kg(kg);
      Monitored m = OdometryAt(k, k * kPeriodNs, 0.0);
      m.tags = tags;
      ctl.Step(k * kPeriodNs, m, &c);
      EXPECT_TRUE(ctl.radius_estimate().valid);
      ++k;
    }
    ctl.set_payload_kg(final_kg);
    Monitored m = OdometryAt(k, k * kPeriodNs, 0.0);
    m.tags = tags;
    ctl.Step(k * kPeriodNs, m, &c);
    *est = ctl.radius_estimate();
    EXPECT_EQ(est->radius_m, ctl.wheel_radius_m());
    return ctl.wheel_radius_m();
  };
  RadiusEstimate a, b, far;
  EXPECT_NEAR(run(RadiusLoadModel::kLinear, 200.0, &a), r0 + km * 200.0, 1e-6);
  EXPECT_NEAR(a.load_sensitivity_m_per_kg, km, 1e-8);
  EXPECT_NEAR(a.reference_payload_kg, 440.0, 1e-9);  // mean of 600..280 kg
  EXPECT_EQ(a.payload_kg, 200.0);
  run(RadiusLoadModel::kLinear, 0.0, &far);
  EXPECT_NEAR(far.radius_m, r0, 1e-6);
  EXPECT_GT(far.sigma_m, a.sigma_m);  // further from the window's payloads
  EXPECT_NEAR(run(RadiusLoadModel::kConstant, 200.0, &b), r0 + km * 440.0, 5e-5);
}

TEST(EkfTrackerControllerTest, RadiusModesWithoutTheirInputsAreRefused) {
  EkfTrackerConfig pre = BaseConfig(Pose2{});
  pre.radius_mode = RadiusMode::kPreCalibration;
  EXPECT_THAT(ArgumentErrorMessage([&] { EkfTrackerController c(pre, {}, kRoute); }),
              HasSubstr("pre-calibration mode needs a table"));
  EkfTrackerConfig dual = BaseConfig(Pose2{});
  dual.radius_mode = RadiusMode::kDualTag;
  dual.readers = {ReaderConfig{}};
  EXPECT_THAT(ArgumentErrorMessage([&] { EkfTrackerController c(dual, {}, kRoute); }),
              HasSubstr("dual-tag mode needs two tag readers"));
}

// The tracker steers on the estimate: believing (0.5, 1, 0) on the route
// (0, 0) -> (100, 0) (the start passed), method 1 steers K atan2(-1, 99.5).
TEST(EkfTrackerControllerTest, TrackerSteersOnTheEstimate) {
  HeadingErrorTrackerParams tp;
  tp.heading_gain = 2.0;
  EkfTrackerController ctl(BaseConfig(Pose2{0.5, 1.0, 0.0}), tp, kRoute);
  Controlled c;
  ctl.Step(0, OdometryAt(0, 0, 0.0), &c);
  EXPECT_NEAR(c.steer_cmd_rad, 2.0 * std::atan2(-1.0, 99.5), 1e-12);
  EXPECT_EQ(c.speed_cmd_mps, tp.cruise_speed_mps);
  EXPECT_FALSE(ctl.done());
}

}  // namespace
}  // namespace furrow
