// Planar geometry: projection onto segments, angle wrapping and the
// progress-following cross-track error.
#include "furrow/core/geometry.h"

#include <gtest/gtest.h>

#include <cmath>

#include "furrow/core/angles.h"
#include "furrow/core/error.h"

namespace furrow {
namespace {

TEST(GeometryTest, ProjectOntoSegment) {
  const Vec2 a(0, 0), b(4, 0);
  auto s = ProjectOntoSegment(Vec2(1, 2), a, b);
  EXPECT_DOUBLE_EQ(s.distance_m, 2.0);
  EXPECT_DOUBLE_EQ(s.signed_m, 2.0);  // left of a->b
  EXPECT_DOUBLE_EQ(s.fraction, 0.25);
  s = ProjectOntoSegment(Vec2(3, -1.5), a, b);
  EXPECT_DOUBLE_EQ(s.signed_m, -1.5);
  // Beyond the end the distance is to the end point, not to the line.
  s = ProjectOntoSegment(Vec2(7, 4), a, b);
  EXPECT_DOUBLE_EQ(s.distance_m, 5.0);
  EXPECT_DOUBLE_EQ(s.fraction, 1.0);
}

TEST(GeometryTest, WrapToPi) {
  EXPECT_DOUBLE_EQ(WrapToPi(0.0), 0.0);
  EXPECT_NEAR(WrapToPi(3 * kPi), kPi, 1e-12);
  EXPECT_NEAR(WrapToPi(-kPi), kPi, 1e-12);  // (-pi, pi]
  EXPECT_NEAR(WrapToPi(2 * kPi + 0.25), 0.25, 1e-12);
  EXPECT_NEAR(WrapToPi(-2 * kPi - 0.25), -0.25, 1e-12);
}

TEST(GeometryTest, PolylineRejectsDegenerateRoutes) {
  EXPECT_THROW(Polyline(std::vector<Vec2>{}), ArgumentError);
  EXPECT_THROW(Polyline({Vec2(0, 0)}), ArgumentError);
  EXPECT_THROW(Polyline({Vec2(0, 0), Vec2(0, 0)}), ArgumentError);
  const Polyline p({Vec2(0, 0), Vec2(3, 0), Vec2(3, 4)});
  EXPECT_DOUBLE_EQ(p.length_m(), 7.0);
  EXPECT_EQ(p.num_segments(), 2u);
}

// The cross-track error is by projection onto the segments, not the distance
// to the nearest waypoint: midway along a long segment, 0.1 m off it, the
// error is 0.1 m although the nearest waypoint is 5 m away.
TEST(GeometryTest, CrossTrackIsByProjectionNotNearestWaypoint) {
  const Polyline p({Vec2(0, 0), Vec2(10, 0)});
  CrossTrackTracker t(p);
  EXPECT_NEAR(t.Update(Vec2(5, 0.1)), 0.1, 1e-15);
  EXPECT_NEAR(t.Update(Vec2(6, -0.2)), -0.2, 1e-15);
}

// On two adjacent coverage passes 0.25 m apart, a vehicle 0.2 m off the first
// pass is measured against the first pass (0.2 m), not the second (0.05 m).
TEST(GeometryTest, CrossTrackFollowsProgressOnAdjacentPasses) {
  // East along y = 0, a headland turn of 8 short segments, west along y = 0.25.
  std::vector<Vec2> pts{Vec2(0, 0), Vec2(10, 0)};
  for (int k = 1; k < 8; ++k) {
    const double a = kPi * k / 8;
    pts.emplace_back(10 + 0.125 * std::sin(a), 0.125 - 0.125 * std::cos(a));
  }
  pts.emplace_back(10, 0.25);
  pts.emplace_back(0, 0.25);
  const Polyline p(pts);
  CrossTrackTracker t(p);
  for (double x = 0.5; x < 9.0; x += 0.5) {
    EXPECT_NEAR(t.Update(Vec2(x, 0.2)), 0.2, 1e-12) << "x = " << x;
    EXPECT_EQ(t.segment(), 0u);
  }
}

}  // namespace
}  // namespace furrow
