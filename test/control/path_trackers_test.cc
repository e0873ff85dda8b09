// Each tracker, closing the loop on a kinematic bicycle with a perfect pose,
// converges onto a straight line from a 1 m offset and follows a circle.
#include "furrow/control/path_trackers.h"

#include "furrow/control/heading_error_tracker.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "furrow/core/angles.h"
#include "furrow/plant/kinematic_bicycle.h"
#include "furrow/sim/cosimulator.h"

namespace furrow {
namespace {

constexpr TimeNs kMs = 1'000'000;

class TrackerTask final : public ControllerTask {
 public:
  TrackerTask(TrackerMethod m, const TrackerParams& p, const Route& r, double u)
      : tracker_(m, p, r), u_(u) {}
  void Step(TimeNs, const Monitored& m, Controlled* c) override {
    if (!m.pose.valid) return;
    c->speed_cmd_mps = u_;
    c->steer_cmd_rad = tracker_.Steer(
        Pose2{m.pose.x_m, m.pose.y_m, m.pose.yaw_rad}, u_);
  }
  PathTracker tracker_;

 private:
  double u_;
};

class PerfectPose final : public SensorTask {
 public:
  void Sample(TimeNs t, const PlantOutputs& y, Monitored* m) override {
    m->pose = PoseMeasurement{t, true, y.x_m, y.y_m, y.yaw_rad};
  }
};

// Runs the loop and returns |lateral error| at the end and its max after
// `settle_s`.
struct LoopResult {
  double final_abs = 0.0, max_after_settle = 0.0;
};

class LateralProbe final : public ObserverTask {
 public:
  LateralProbe(const Route& r, double settle) : f_(r), settle_(settle) {}
  void Observe(const Snapshot& s) override {
    const double e = std::fabs(f_.Update(Vec2(s.truth->x_m, s.truth->y_m)).lateral_m);
    run.final_abs = e;
    if (ToSeconds(s.t_ns) >= settle_) run.max_after_settle = std::max(run.max_after_settle, e);
  }
  LoopResult run;

 private:
  RouteFollower f_;
  double settle_;
};

LoopResult Close(TrackerMethod m, const Route& route, const Pose2& start, double u,
          double duration, double settle) {
  KinematicBicycleParams bp;
  bp.wheelbase_m = 1.2;
  bp.steer_max_rad = 0.6;
  bp.steer_rate_max_radps = 1.0;
  bp.steer_time_constant_s = 0.05;
  bp.speed_max_mps = 3.0;
  bp.initial_pose = start;
  bp.initial_speed_mps = u;
  TrackerParams tp;
  tp.wheelbase_m = 1.2;
  tp.steer_max_rad = 0.6;
  tp.lookahead_m = 1.5;
  tp.lateral_gain_radpm = 0.4;
  tp.heading_gain = 1.0;
  CoSimOptions o;
  o.duration_ns = FromSeconds(duration);
  o.stop_when_controllers_done = false;
  CoSimulator sim(std::make_unique<KinematicBicycle>(bp), o);
  sim.AddSensor("pose", std::make_unique<PerfectPose>(), 50 * kMs);
  sim.AddController("t", std::make_unique<TrackerTask>(m, tp, route, u), 50 * kMs);
  auto* probe = static_cast<LateralProbe*>(sim.AddObserver(
      "probe", std::make_unique<LateralProbe>(route, settle), 50 * kMs));
  EXPECT_TRUE(sim.Run().ok());
  return probe->run;
}

class TrackerTest : public testing::TestWithParam<TrackerMethod> {};

// From 1 m left of a straight line, heading along it: within 2 cm after
// 40 m, and no divergence.
TEST_P(TrackerTest, ConvergesOntoAStraightLine) {
  // Method 1 needs waypoints along the line: 5 m elements.
  std::vector<Vec2> wps;
  for (int k = 0; k <= 40; ++k) wps.emplace_back(5.0 * k, 0.0);
  const Route line = Route::FromWaypoints(wps);
  const LoopResult r = Close(GetParam(), line, Pose2{0.0, 1.0, 0.0}, 1.0, 60.0, 40.0);
  EXPECT_LT(r.max_after_settle, 0.02) << TrackerMethodName(GetParam());
}

// On a 6 m circle at 1 m/s after settling. The target-point trackers stay
// within the geometric offset of a look-ahead chord, l_d^2 / (2 R) =
// 0.19 m. Method 2 has no curvature feed-forward, so it settles where its
// proportional law yields the circle's steer L / R: the look-ahead point,
// l_d^2 / (2 R) outside the vehicle's own offset e, must have lateral error
// -L / (K R), so |e| = |l_d^2 / (2 R) - L / (K R)| = 0.3125 m.
TEST_P(TrackerTest, FollowsACircle) {
  const Route circle({RouteElement::Arc(Vec2(0, 0), Vec2(0, 6), 2 * kPi, true)});
  const LoopResult r = Close(GetParam(), circle, Pose2{0.0, 0.0, 0.0}, 1.0, 35.0, 15.0);
  if (GetParam() == TrackerMethod::kLateralError) {
    const double e_ss = std::fabs(1.5 * 1.5 / 12.0 - 1.2 / (0.4 * 6.0));
    EXPECT_NEAR(r.final_abs, e_ss, 0.1 * e_ss);
  } else {
    EXPECT_LT(r.max_after_settle, 1.5 * 1.5 / (2 * 6.0)) << TrackerMethodName(GetParam());
  }
}

INSTANTIATE_TEST_SUITE_P(
    All, TrackerTest,
    testing::Values(TrackerMethod::kLateralError, TrackerMethod::kLineSegment,
                    TrackerMethod::kPurePursuit, TrackerMethod::kStanley,
                    TrackerMethod::kHeadingError),
    [](const testing::TestParamInfo<TrackerMethod>& i) {
      return std::string(TrackerMethodName(i.param));
    });

// Pure pursuit's command is the arc through the target: for a target
// straight ahead, zero; for one at 90 degrees left at distance D, atan(2L/D).
TEST(PathTrackerTest, PurePursuitGeometry) {
  const Route line({RouteElement::Line(Vec2(0, 0), Vec2(100, 0))});
  TrackerParams tp;
  tp.wheelbase_m = 1.0;
  tp.lookahead_m = 2.0;
  tp.steer_max_rad = 1.5;
  PathTracker pp(TrackerMethod::kPurePursuit, tp, line);
  EXPECT_NEAR(pp.Steer(Pose2{5.0, 0.0, 0.0}, 1.0), 0.0, 1e-12);
  // At (5, -2) heading north: target (7, 0): alpha = -45 deg, D = 2 sqrt 2.
  const double d = pp.Steer(Pose2{5.0, -2.0, kPi / 2}, 1.0);
  EXPECT_NEAR(d, std::atan(2.0 * std::sin(-kPi / 4) / (2.0 * std::sqrt(2.0))), 1e-12);
}

// Method 1 (heading error on one waypoint) closes the loop too: onto a
// line from a 1 m offset, and round a circle given as waypoints every 10
// degrees, within the chord sag plus the look-ahead offset.
class Method1Task final : public ControllerTask {
 public:
  Method1Task(std::vector<Vec2> wps) : t_(Params(), std::move(wps)) {}
  static HeadingErrorTrackerParams Params() {
    HeadingErrorTrackerParams p;
    p.lookahead_m = 1.5;
    p.heading_gain = 1.0;
    p.steer_max_rad = 0.6;
    p.cruise_speed_mps = 1.0;
    return p;
  }
  void Step(TimeNs, const Monitored& m, Controlled* c) override { t_.Step(m, c); }

 private:
  HeadingErrorTracker t_;
};

TEST(PathTrackerTest, Method1ConvergesOntoLineAndCircle) {
  for (int shape = 0; shape < 2; ++shape) {
    std::vector<Vec2> wps;
    if (shape == 0) {
      for (int k = 0; k <= 40; ++k) wps.emplace_back(5.0 * k, 0.0);
    } else {
      for (int k = 0; k <= 72; ++k) {
        const double a = DegToRad(10.0 * k) - kPi / 2;
        wps.emplace_back(6.0 * std::cos(a), 6.0 + 6.0 * std::sin(a));
      }
    }
    const Route route = Route::FromWaypoints(wps);
    KinematicBicycleParams bp;
    bp.wheelbase_m = 1.2;
    bp.steer_max_rad = 0.6;
    bp.steer_rate_max_radps = 1.0;
    bp.speed_max_mps = 3.0;
    bp.initial_pose = shape == 0 ? Pose2{0.0, 1.0, 0.0} : Pose2{0.0, 0.0, 0.0};
    bp.initial_speed_mps = 1.0;
    CoSimOptions o;
    o.duration_ns = FromSeconds(shape == 0 ? 60.0 : 35.0);
    o.stop_when_controllers_done = false;
    CoSimulator sim(std::make_unique<KinematicBicycle>(bp), o);
    sim.AddSensor("pose", std::make_unique<PerfectPose>(), 50 * kMs);
    sim.AddController("m1", std::make_unique<Method1Task>(wps), 50 * kMs);
    auto* probe = static_cast<LateralProbe*>(sim.AddObserver(
        "probe", std::make_unique<LateralProbe>(route, shape == 0 ? 40.0 : 15.0),
        50 * kMs));
    ASSERT_TRUE(sim.Run().ok());
    // Line: onto it. Circle: within the look-ahead chord offset l_d^2/(2R)
    // plus the sag of a 10-degree chord, R (1 - cos 5 deg).
    const double bound = shape == 0 ? 0.02 : 1.5 * 1.5 / 12.0 + 6.0 * (1 - std::cos(DegToRad(5.0)));
    EXPECT_LT(probe->run.max_after_settle, bound) << shape;
  }
}

TEST(PathTrackerTest, SpeedDependentLookahead) {
  TrackerParams tp;
  tp.lookahead_m = 0.5;
  tp.lookahead_time_s = 1.2;
  EXPECT_DOUBLE_EQ(tp.Lookahead(0.2), 0.5);
  EXPECT_DOUBLE_EQ(tp.Lookahead(2.0), 2.4);
}

}  // namespace
}  // namespace furrow
