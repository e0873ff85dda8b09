// Pins furrow/plant/terrain.h and the friction-zone state events:
// - PointInPolygon and SignedDistance against exact geometry of a square
//   and an L-shaped (concave) polygon, in both windings; the signed
//   distance is negative inside, positive outside, 1-Lipschitz (so
//   continuous across the boundary) and exact (hand-computed values);
// - RegionAt with overlapping regions (the later one wins) and AddRegion's
//   errors (messages name the region and the problem);
// - a DynamicBicycle driving straight at constant speed u0 into a low-grip
//   zone x >= 10 m inside a CoSimulator: the front axle (a ahead of the CG)
//   must cross at t = (10 - a) / u0 and the rear axle (b behind) at
//   (10 + b) / u0 (exact kinematics of uniform motion), and the observed
//   wheel friction switches front first, then rear.
#include "furrow/plant/terrain.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "furrow/core/error.h"
#include "furrow/plant/dynamic_bicycle.h"
#include "furrow/sim/cosimulator.h"

namespace furrow {
namespace {

constexpr TimeNs kMs = 1'000'000;

// The square [0, 2] x [0, 2], counter-clockwise.
std::vector<Vec2> Square() {
  return {Vec2(0, 0), Vec2(2, 0), Vec2(2, 2), Vec2(0, 2)};
}

// An L: [0, 2] x [0, 2] without the quadrant [1, 2] x [1, 2] (clockwise).
std::vector<Vec2> LShape() {
  return {Vec2(0, 0), Vec2(0, 2), Vec2(1, 2), Vec2(1, 1), Vec2(2, 1),
          Vec2(2, 0)};
}

FrictionMap MapWith(const std::vector<Vec2>& polygon, double mu = 0.3) {
  FrictionMap map(0.7);
  map.AddRegion({"zone", polygon, mu});
  return map;
}

// Inside and outside, both windings, and the notch of a concave polygon.
TEST(TerrainTest, PointInPolygon) {
  std::vector<Vec2> sq = Square();
  std::vector<Vec2> rev(sq.rbegin(), sq.rend());
  for (const auto& poly : {sq, rev}) {
    EXPECT_TRUE(PointInPolygon(poly, Vec2(1, 1)));
    EXPECT_TRUE(PointInPolygon(poly, Vec2(0.01, 1.99)));
    EXPECT_FALSE(PointInPolygon(poly, Vec2(3, 1)));
    EXPECT_FALSE(PointInPolygon(poly, Vec2(-1, 1)));
    EXPECT_FALSE(PointInPolygon(poly, Vec2(1, 3)));
    EXPECT_FALSE(PointInPolygon(poly, Vec2(1, -0.01)));
  }
  const std::vector<Vec2> l = LShape();
  EXPECT_TRUE(PointInPolygon(l, Vec2(0.5, 1.5)));
  EXPECT_TRUE(PointInPolygon(l, Vec2(1.5, 0.5)));
  EXPECT_FALSE(PointInPolygon(l, Vec2(1.5, 1.5)));  // the notch
}

// Exact signed distances to the square's boundary: the nearest edge inside,
// the nearest edge or corner outside.
TEST(TerrainTest, SignedDistanceOfASquare) {
  const FrictionMap map = MapWith(Square());
  EXPECT_DOUBLE_EQ(map.SignedDistance(0, Vec2(1, 1)), -1.0);   // centre
  EXPECT_DOUBLE_EQ(map.SignedDistance(0, Vec2(0.5, 1)), -0.5);
  EXPECT_DOUBLE_EQ(map.SignedDistance(0, Vec2(1.5, 1.8)), -0.2);
  EXPECT_DOUBLE_EQ(map.SignedDistance(0, Vec2(3, 1)), 1.0);    // beside an edge
  EXPECT_DOUBLE_EQ(map.SignedDistance(0, Vec2(1, -0.25)), 0.25);
  EXPECT_DOUBLE_EQ(map.SignedDistance(0, Vec2(3, 3)), std::sqrt(2.0));  // corner
  EXPECT_DOUBLE_EQ(map.SignedDistance(0, Vec2(-3, -4)), 5.0);  // 3-4-5
  EXPECT_DOUBLE_EQ(std::fabs(map.SignedDistance(0, Vec2(2, 1))), 0.0);
  // The same in the other winding.
  std::vector<Vec2> sq = Square();
  const FrictionMap rev = MapWith({sq.rbegin(), sq.rend()});
  EXPECT_DOUBLE_EQ(rev.SignedDistance(0, Vec2(0.5, 1)), -0.5);
  EXPECT_DOUBLE_EQ(rev.SignedDistance(0, Vec2(3, 3)), std::sqrt(2.0));
  // The L's notch: (1.5, 1.5) is outside, 0.5 from the inner edges.
  const FrictionMap l = MapWith(LShape());
  EXPECT_DOUBLE_EQ(l.SignedDistance(0, Vec2(1.5, 1.5)), 0.5);
  EXPECT_DOUBLE_EQ(l.SignedDistance(0, Vec2(0.5, 1.5)), -0.5);
}

// Along lines crossing the boundary the signed distance changes by no more
// than the distance moved (a signed distance is 1-Lipschitz, which rules out
// a jump at the boundary), and its sign agrees with the exact inside test
// of the shape (written out here, independently of PointInPolygon).
TEST(TerrainTest, SignedDistanceIsContinuous) {
  auto in_square = [](const Vec2& p) {
    return p.x() > 0 && p.x() < 2 && p.y() > 0 && p.y() < 2;
  };
  auto in_l = [&](const Vec2& p) {
    return in_square(p) && !(p.x() > 1 && p.y() > 1);
  };
  struct Case {
    std::vector<Vec2> poly;
    std::function<bool(const Vec2&)> inside;
  };
  for (const Case& c : {Case{Square(), in_square}, Case{LShape(), in_l}}) {
    const FrictionMap map = MapWith(c.poly);
    for (const Vec2& dir : {Vec2(1, 0), Vec2(0.6, 0.8), Vec2(-0.28, 0.96)}) {
      const Vec2 start = Vec2(0.5, 0.5) - 3.0 * dir;  // outside
      const int n = 6000;
      const double step = 6.0 / n;
      double prev = map.SignedDistance(0, start);
      int sign_changes = 0;
      for (int i = 1; i <= n; ++i) {
        const Vec2 p = start + (step * i) * dir;
        const double d = map.SignedDistance(0, p);
        EXPECT_LE(std::fabs(d - prev), step * (1.0 + 1e-12));
        if ((d < 0) != (prev < 0)) ++sign_changes;
        if (std::fabs(d) > 1e-12) {
          EXPECT_EQ(d < 0, c.inside(p)) << p.transpose();
        }
        prev = d;
      }
      EXPECT_EQ(sign_changes, 2);  // in once, out once
    }
  }
}

// Overlapping regions: where both contain the point the later one wins.
TEST(TerrainTest, RegionAtLaterRegionWins) {
  FrictionMap map(0.7);
  map.AddRegion({"west", {Vec2(0, 0), Vec2(4, 0), Vec2(4, 4), Vec2(0, 4)}, 0.3});
  map.AddRegion({"east", {Vec2(2, 0), Vec2(6, 0), Vec2(6, 4), Vec2(2, 4)}, 0.5});
  EXPECT_EQ(map.num_regions(), 2);
  EXPECT_EQ(map.RegionAt(Vec2(1, 1)), 0);
  EXPECT_EQ(map.RegionAt(Vec2(3, 1)), 1);  // both: the later
  EXPECT_EQ(map.RegionAt(Vec2(5, 1)), 1);
  EXPECT_EQ(map.RegionAt(Vec2(10, 10)), -1);
  EXPECT_DOUBLE_EQ(map.MuAt(Vec2(1, 1)), 0.3);
  EXPECT_DOUBLE_EQ(map.MuAt(Vec2(3, 1)), 0.5);
  EXPECT_DOUBLE_EQ(map.MuAt(Vec2(10, 10)), 0.7);
  EXPECT_DOUBLE_EQ(map.Mu(-1), 0.7);

  // Declared the other way round, the overlap takes the other coefficient.
  FrictionMap swapped(0.7);
  swapped.AddRegion(map.regions()[1]);
  swapped.AddRegion(map.regions()[0]);
  EXPECT_EQ(swapped.RegionAt(Vec2(3, 1)), 1);
  EXPECT_DOUBLE_EQ(swapped.MuAt(Vec2(3, 1)), 0.3);
}

void ExpectAddRegionError(const FrictionRegion& region,
                          const std::string& fragment) {
  FrictionMap map(0.7);
  try {
    map.AddRegion(region);
    FAIL() << "expected ArgumentError containing '" << fragment << "'";
  } catch (const ArgumentError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(fragment), std::string::npos) << what;
    EXPECT_NE(what.find("'" + region.name + "'"), std::string::npos) << what;
  }
  EXPECT_EQ(map.num_regions(), 0);  // nothing was added
}

TEST(TerrainTest, AddRegionRejectsBadRegions) {
  ExpectAddRegionError({"two", {Vec2(0, 0), Vec2(1, 0)}, 0.5}, "2 vertices");
  ExpectAddRegionError({"empty", {}, 0.5}, "0 vertices");
  ExpectAddRegionError({"line", {Vec2(0, 0), Vec2(1, 1), Vec2(2, 2)}, 0.5},
                       "zero area");
  ExpectAddRegionError({"ice", Square(), 0.0}, "mu");
  ExpectAddRegionError({"neg", Square(), -0.2}, "mu");
  ExpectAddRegionError({"nan", Square(), std::nan("")}, "mu");
}

// ---- friction-zone state events in a co-simulation -------------------------

class ConstantCommand final : public ControllerTask {
 public:
  explicit ConstantCommand(double speed) : speed_(speed) {}
  void Step(TimeNs, const Monitored&, Controlled* c) override {
    c->speed_cmd_mps = speed_;
    c->steer_cmd_rad = 0.0;
  }

 private:
  double speed_;
};

class EventLog final : public StateEventHandler {
 public:
  void OnStateEvent(TimeNs t, int root, int dir, const PlantOutputs& y,
                    Monitored*) override {
    times.push_back(t);
    roots.push_back(root);
    dirs.push_back(dir);
    cg_x.push_back(y.x_m);
  }
  std::vector<TimeNs> times;
  std::vector<int> roots, dirs;
  std::vector<double> cg_x;
};

class MuRecorder final : public ObserverTask {
 public:
  void Observe(const Snapshot& s) override {
    t.push_back(ToSeconds(s.t_ns));
    front.push_back(s.truth->wheel_mu[kFrontLeft]);
    rear.push_back(s.truth->wheel_mu[kRearLeft]);
    y.push_back(s.truth->y_m);
    yaw.push_back(s.truth->yaw_rad);
  }
  std::vector<double> t, front, rear, y, yaw;
};

// Uniform straight motion x_cg(t) = u0 t: the front axle centre (x_cg + a)
// reaches the zone edge x = 10 m at (10 - a) / u0, the rear one (x_cg - b)
// at (10 + b) / u0. Each entry is a falling root (outside + to inside -).
TEST(TerrainTest, FrictionZoneEdgesAreStateEvents) {
  DynamicBicycleParams p;
  p.terrain = FrictionMap(0.8);
  p.terrain.AddRegion({"wet", {Vec2(10, -1000), Vec2(2000, -1000),
                               Vec2(2000, 1000), Vec2(10, 1000)}, 0.2});
  const double u0 = 1.5;
  p.initial_speed_mps = u0;
  const double a = p.a_m(), b = p.b_m();  // 0.6 m each by default
  CoSimOptions o;
  o.duration_ns = 10 * kNsPerSec;
  o.stop_when_controllers_done = false;
  o.integrator.rel_tol = 1e-10;
  o.integrator.abs_tol = 1e-12;
  CoSimulator sim(std::make_unique<DynamicBicycle>(p), o);
  sim.AddController("speed", std::make_unique<ConstantCommand>(u0), 100 * kMs);
  auto* mu = static_cast<MuRecorder*>(
      sim.AddObserver("mu", std::make_unique<MuRecorder>(), 10 * kMs));
  auto* ev = static_cast<EventLog*>(
      sim.AddStateEventHandler(std::make_unique<EventLog>()));
  const RunSummary s = sim.Run();
  ASSERT_TRUE(s.ok()) << s.message;

  const double t_front = (10.0 - a) / u0;  // 6.2667 s
  const double t_rear = (10.0 + b) / u0;   // 7.0667 s
  ASSERT_EQ(ev->times.size(), 2u);
  EXPECT_EQ(s.state_events, 2);
  EXPECT_NEAR(ToSeconds(ev->times[0]), t_front, 1e-6);
  EXPECT_NEAR(ToSeconds(ev->times[1]), t_rear, 1e-6);
  EXPECT_EQ(ev->roots[0], 0);  // point 0 (front axle) x region 0
  EXPECT_EQ(ev->roots[1], 1);  // point 1 (rear axle)
  EXPECT_EQ(ev->dirs[0], -1);
  EXPECT_EQ(ev->dirs[1], -1);
  EXPECT_NEAR(ev->cg_x[0] + a, 10.0, 1e-6);
  EXPECT_NEAR(ev->cg_x[1] - b, 10.0, 1e-6);

  // The observed friction: 0.8/0.8 before, 0.2/0.8 between, 0.2/0.2 after.
  ASSERT_EQ(mu->t.size(), 1001u);
  int before = 0, between = 0, after = 0;
  for (std::size_t i = 0; i < mu->t.size(); ++i) {
    const double t = mu->t[i];
    if (t < t_front) {
      EXPECT_DOUBLE_EQ(mu->front[i], 0.8) << "t = " << t;
      EXPECT_DOUBLE_EQ(mu->rear[i], 0.8) << "t = " << t;
      ++before;
    } else if (t > t_front && t < t_rear) {
      EXPECT_DOUBLE_EQ(mu->front[i], 0.2) << "t = " << t;
      EXPECT_DOUBLE_EQ(mu->rear[i], 0.8) << "t = " << t;
      ++between;
    } else if (t > t_rear) {
      EXPECT_DOUBLE_EQ(mu->front[i], 0.2) << "t = " << t;
      EXPECT_DOUBLE_EQ(mu->rear[i], 0.2) << "t = " << t;
      ++after;
    }
    // Straight ahead throughout: no force across the friction step.
    EXPECT_NEAR(mu->y[i], 0.0, 1e-9);
    EXPECT_NEAR(mu->yaw[i], 0.0, 1e-9);
  }
  EXPECT_GT(before, 0);
  EXPECT_GT(between, 0);
  EXPECT_GT(after, 0);
}

}  // namespace
}  // namespace furrow
