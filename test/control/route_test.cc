// Continuous routes: lengths, points and headings of lines and arcs, and
// the projection (arc length, signed lateral error) against hand-computed
// geometry.
#include "furrow/control/route.h"

#include <gtest/gtest.h>

#include <cmath>

#include "furrow/core/angles.h"
#include "furrow/core/error.h"

namespace furrow {
namespace {

// A 10 m line east, a left (ccw) quarter circle of radius 2 about (10, 2),
// then 5 m north.
Route LineArcLine() {
  const RouteElement a = RouteElement::Line(Vec2(0, 0), Vec2(10, 0));
  const RouteElement b = RouteElement::Arc(Vec2(10, 0), Vec2(10, 2), kPi / 2, true);
  const RouteElement c = RouteElement::Line(b.stop, b.stop + Vec2(0, 5));
  return Route({a, b, c});
}

TEST(RouteTest, LinesAndArcs) {
  const Route r = LineArcLine();
  EXPECT_NEAR(r.elements()[1].stop.x(), 12.0, 1e-12);
  EXPECT_NEAR(r.elements()[1].stop.y(), 2.0, 1e-12);
  EXPECT_NEAR(r.length_m(), 10 + kPi + 5, 1e-12);
  // Halfway round the arc: 45 degrees from its start.
  const Vec2 m = r.PointAt(10 + kPi / 2);
  EXPECT_NEAR(m.x(), 10 + 2 * std::sin(kPi / 4), 1e-12);
  EXPECT_NEAR(m.y(), 2 - 2 * std::cos(kPi / 4), 1e-12);
  EXPECT_NEAR(r.HeadingAt(10 + kPi / 2), kPi / 4, 1e-12);
  EXPECT_NEAR(r.HeadingAt(10 + kPi + 1), kPi / 2, 1e-12);
}

TEST(RouteTest, ProjectionAgainstHandGeometry) {
  const Route r = LineArcLine();
  // 0.3 m right of the line at x = 4.
  RouteProjection p = r.Project(Vec2(4, -0.3));
  EXPECT_EQ(p.element, 0u);
  EXPECT_NEAR(p.s_m, 4.0, 1e-12);
  EXPECT_NEAR(p.lateral_m, -0.3, 1e-12);
  // Inside the arc (left of a left turn) at 45 degrees, 0.5 m from it:
  // radius 1.5 from the centre.
  const Vec2 q = Vec2(10, 2) + 1.5 * Vec2(std::sin(kPi / 4), -std::cos(kPi / 4));
  p = r.Project(q);
  EXPECT_EQ(p.element, 1u);
  EXPECT_NEAR(p.s_m, 10 + kPi / 2, 1e-9);
  EXPECT_NEAR(p.lateral_m, 0.5, 1e-12);
  EXPECT_NEAR(p.curvature_1pm, 0.5, 1e-12);
  // Outside it: radius 2.4, 0.4 m to the right.
  const Vec2 o = Vec2(10, 2) + 2.4 * Vec2(std::sin(kPi / 4), -std::cos(kPi / 4));
  EXPECT_NEAR(r.Project(o).lateral_m, -0.4, 1e-12);
  // A clockwise arc: left of it is outside.
  const Route cw({RouteElement::Arc(Vec2(0, 0), Vec2(0, -3), kPi / 2, false)});
  EXPECT_NEAR(cw.elements()[0].stop.x(), 3.0, 1e-12);
  EXPECT_NEAR(cw.Project(Vec2(0, 0.2)).lateral_m, 0.2, 1e-12);
  EXPECT_NEAR(cw.HeadingAt(0.0), 0.0, 1e-12);
}

TEST(RouteTest, ElementsMustJoin) {
  EXPECT_THROW(Route({RouteElement::Line(Vec2(0, 0), Vec2(1, 0)),
                      RouteElement::Line(Vec2(2, 0), Vec2(3, 0))}),
               ArgumentError);
  EXPECT_THROW(Route(std::vector<RouteElement>{}), ArgumentError);
  EXPECT_THROW(RouteElement::Arc(Vec2(0, 0), Vec2(0, 0), 1.0, true), ArgumentError);
}

}  // namespace
}  // namespace furrow
