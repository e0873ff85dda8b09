// Coverage planning and metrics: passes parallel at the driving angle, one
// working width apart, joined by continuous turns (semicircles or bulbs of
// the turning radius), covering the field interior; the metrics of known
// swaths on a grid.
#include "furrow/control/coverage.h"

#include <gtest/gtest.h>

#include <cmath>

#include "furrow/core/angles.h"
#include "furrow/core/error.h"
#include "../argument_error_message.h"

namespace furrow {
namespace {

std::vector<Vec2> Rect(double w, double h) {
  return {Vec2(0, 0), Vec2(w, 0), Vec2(w, h), Vec2(0, h)};
}

TEST(CoverageTest, PassesAreParallelAndOneWidthApart) {
  for (double angle : {0.0, 0.4}) {
    CoverageParams p;
    // A rotated 8 x 3 m rectangle.
    for (const Vec2& v : Rect(8, 3)) {
      p.field.push_back(Vec2(std::cos(angle) * v.x() - std::sin(angle) * v.y(),
                             std::sin(angle) * v.x() + std::cos(angle) * v.y()));
    }
    p.working_width_m = 0.25;
    p.driving_angle_rad = angle;
    p.headland_passes = 2;
    p.turn_radius_m = 0.3;
    const CoveragePlan plan = PlanCoverage(p);
    // Interior: 3 - 2 * 2 * 0.25 = 2 m across: 8 passes.
    ASSERT_EQ(plan.passes.size(), 8u);
    const Vec2 dir(std::cos(angle), std::sin(angle)), n(-dir.y(), dir.x());
    for (std::size_t k = 0; k < plan.passes.size(); ++k) {
      const Vec2 d = plan.passes[k].second - plan.passes[k].first;
      EXPECT_NEAR(std::fabs(d.normalized().dot(dir)), 1.0, 1e-12);  // parallel
      if (k > 0) {
        EXPECT_NEAR((plan.passes[k].first - plan.passes[k - 1].first).dot(n), 0.25, 1e-9);
      }
    }
    // The route is continuous (Route checks the joins) and tangent through
    // the passes and turns (the headland loops after them have corners).
    const auto& el = plan.route.elements();
    std::size_t last = 0;
    for (std::size_t i = 0; i < el.size(); ++i) {
      if ((el[i].stop - plan.passes.back().second).norm() < 1e-9) last = i;
    }
    ASSERT_GT(last, 0u);
    for (std::size_t i = 1; i <= last; ++i) {
      EXPECT_NEAR(std::cos(el[i].HeadingAt(0) - el[i - 1].HeadingAt(el[i - 1].length_m())),
                  1.0, 1e-6) << "element " << i;
    }
  }
}

// w < 2 R: bulb turns of radius R that end on the next pass heading back.
TEST(CoverageTest, BulbTurnsWhenPassesAreCloserThanTheTurningDiameter) {
  CoverageParams p;
  p.field = Rect(6, 2);
  p.working_width_m = 0.25;
  p.headland_passes = 3;
  p.turn_radius_m = 0.4;
  const CoveragePlan plan = PlanCoverage(p);
  int arcs = 0;
  for (const RouteElement& e : plan.route.elements()) {
    if (e.kind == RouteElement::Kind::kArc) {
      EXPECT_NEAR(e.radius_m, 0.4, 1e-12);
      ++arcs;
    }
  }
  EXPECT_EQ(arcs, 3 * static_cast<int>(plan.passes.size() - 1));
  // With w >= 2R the turns are single semicircles of radius w/2.
  p.turn_radius_m = 0.1;
  const CoveragePlan semi = PlanCoverage(p);
  for (const RouteElement& e : semi.route.elements()) {
    if (e.kind == RouteElement::Kind::kArc) {
      EXPECT_NEAR(e.radius_m, 0.125, 1e-12);
    }
  }
}

// Driving the plan exactly (sampled every 1 cm) covers the whole field:
// interior passes plus headland loops, nothing missed beyond the grid's
// boundary cells.
TEST(CoverageTest, PlanCoversTheField) {
  CoverageParams p;
  p.field = {Vec2(0, 0), Vec2(7, 0), Vec2(8, 3), Vec2(1, 3.5)};  // convex
  p.working_width_m = 0.25;
  p.headland_passes = 1;
  p.turn_radius_m = 0.1;
  const CoveragePlan plan = PlanCoverage(p);
  CoverageMeter meter(p.field, p.working_width_m, 0.02);
  const Route& r = plan.route;
  for (double s = 0.0; s <= r.length_m(); s += 0.01) {
    const std::size_t e = r.ElementAt(s);
    meter.Add(s, r.PointAt(s), static_cast<int>(e), plan.working[e]);
  }
  const CoverageMetrics m = meter.metrics();
  EXPECT_NEAR(m.field_area_m2, 0.5 * 7 * 3 + 0.5 * 7 * 3.5 + 0.0, 0.5);
  EXPECT_LT(m.missed_area_m2, 0.01 * m.field_area_m2);
  EXPECT_GT(m.non_working_distance_m, 0.0);
}

// A single swath of width w along the middle of a w-wide strip covers it
// all; two swaths overlapping by half the width overlap on w/2 x length.
TEST(CoverageMeterTest, KnownSwaths) {
  CoverageMeter one(Rect(4, 0.5), 0.5, 0.01);
  one.Add(0.0, Vec2(0, 0.25), 0, true);
  one.Add(4.0, Vec2(4, 0.25), 0, true);
  EXPECT_NEAR(one.metrics().worked_area_m2, 2.0, 0.01);
  EXPECT_NEAR(one.metrics().missed_area_m2, 0.0, 0.01);
  EXPECT_NEAR(one.metrics().working_distance_m, 4.0, 1e-12);
  EXPECT_NEAR(one.metrics().operational_time_s, 4.0, 1e-12);

  CoverageMeter two(Rect(4, 1.0), 0.5, 0.01);
  two.Add(0.0, Vec2(0, 0.25), 0, true);
  two.Add(1.0, Vec2(4, 0.25), 0, true);
  two.Add(2.0, Vec2(4, 0.5), 1, false);
  two.Add(3.0, Vec2(0, 0.5), 1, true);
  const CoverageMetrics m = two.metrics();
  EXPECT_NEAR(m.overlapped_area_m2, 4.0 * 0.25, 0.02);
  EXPECT_NEAR(m.worked_area_m2, 4.0 * 0.75, 0.02);
  EXPECT_NEAR(m.missed_area_m2, 4.0 * 0.25, 0.02);
  EXPECT_NEAR(m.non_working_distance_m, 0.25, 1e-12);
}

// A field whose grid at the requested cell would need more than
// kMaxCells cells gets the smallest larger cell that fits: a 10 km square
// at 0.005 m would be 4e12 cells (tens of terabytes).
TEST(CoverageMeterTest, LargeFieldsGetACoarserGridWithinTheBound) {
  const double side = 10000.0;
  CoverageMeter big(Rect(side, side), 3.0, 0.005);
  const CoverageMetrics m0 = big.metrics();
  const double cells = std::ceil(side / m0.cell_m) * std::ceil(side / m0.cell_m);
  EXPECT_LE(cells, CoverageMeter::kMaxCells);
  EXPECT_GT(cells, 0.99 * CoverageMeter::kMaxCells);  // no coarser than needed
  EXPECT_NEAR(m0.field_area_m2, side * side, 1e-6 * side * side);
  // One 3 m pass along the whole field still measures 3 m x 10 km.
  big.Add(0.0, Vec2(0.0, 1.5), 0, true);
  big.Add(1.0, Vec2(side, 1.5), 0, true);
  EXPECT_NEAR(big.metrics().worked_area_m2, 3.0 * side, 2.0 * m0.cell_m * side);
  // A small field keeps the cell it was given.
  EXPECT_EQ(CoverageMeter(Rect(4, 0.5), 0.5, 0.01).metrics().cell_m, 0.01);
}

TEST(CoverageTest, RejectsBadFields) {
  CoverageParams p;
  p.field = {Vec2(0, 0), Vec2(4, 0), Vec2(2, 1), Vec2(4, 2), Vec2(0, 2)};  // notch
  EXPECT_THROW(PlanCoverage(p), ArgumentError);
  p.field = Rect(1, 1);
  p.headland_passes = 4;  // nothing left inside
  EXPECT_THROW(PlanCoverage(p), ArgumentError);
}

// ---- fields with holes and non-convex boundaries (PlanFieldCoverage) ----

Ring Square(double x0, double y0, double side) {
  return {Vec2(x0, y0), Vec2(x0 + side, y0), Vec2(x0 + side, y0 + side), Vec2(x0, y0 + side)};
}

// 30 x 20 m with a 10 x 10 m notch from the top in the middle.
Ring UField() {
  return {Vec2(0, 0),   Vec2(30, 0),  Vec2(30, 20), Vec2(20, 20),
          Vec2(20, 10), Vec2(10, 10), Vec2(10, 20), Vec2(0, 20)};
}

bool AngleOnArc(const RouteElement& e, const Vec2& q) {
  const double a0 = std::atan2(e.start.y() - e.centre.y(), e.start.x() - e.centre.x());
  const double aq = std::atan2(q.y() - e.centre.y(), q.x() - e.centre.x());
  double d = e.counter_clockwise ? aq - a0 : a0 - aq;
  while (d < 0) d += 2 * kPi;
  while (d >= 2 * kPi) d -= 2 * kPi;
  return d <= e.sweep_rad + 1e-12;
}

// Whether a route element (line or arc) meets the closed segment [c, d].
bool ElementMeetsSegment(const RouteElement& e, const Vec2& c, const Vec2& d) {
  if (e.kind == RouteElement::Kind::kLine) return SegmentsIntersect(e.start, e.stop, c, d);
  // Circle |c + t (d - c) - centre| = r, t in [0, 1], on the arc's sweep.
  const Vec2 u = d - c, f = c - e.centre;
  const double A = u.squaredNorm(), B = 2 * f.dot(u), C = f.squaredNorm() - e.radius_m * e.radius_m;
  const double disc = B * B - 4 * A * C;
  if (disc < 0) return false;
  for (double sg : {-1.0, 1.0}) {
    const double t = (-B + sg * std::sqrt(disc)) / (2 * A);
    if (t >= 0 && t <= 1 && AngleOnArc(e, c + t * u)) return true;
  }
  return false;
}

// Every element of the route against every edge of every ring of the
// field: none meets a hole or crosses the outer ring, and each element's
// midpoint is inside the field (so the element is).
void ExpectRouteInsideField(const CoveragePlan& plan, const Field& f) {
  const auto& el = plan.route.elements();
  for (std::size_t i = 0; i < el.size(); ++i) {
    SCOPED_TRACE("element " + std::to_string(i));
    EXPECT_TRUE(InsideField(f, el[i].PointAt(0.5 * el[i].length_m())));
    for (std::size_t k = 0; k < f.outer.size(); ++k) {
      EXPECT_FALSE(ElementMeetsSegment(el[i], f.outer[k], f.outer[(k + 1) % f.outer.size()]))
          << "crosses the boundary's edge " << k;
    }
    for (std::size_t h = 0; h < f.holes.size(); ++h) {
      const Ring& q = f.holes[h];
      for (std::size_t k = 0; k < q.size(); ++k) {
        EXPECT_FALSE(ElementMeetsSegment(el[i], q[k], q[(k + 1) % q.size()]))
            << "meets hole " << h << "'s edge " << k;
      }
    }
    // And densely: every point inside (catches an element inside a hole).
    for (double s = 0.0; s <= el[i].length_m(); s += 0.02) {
      ASSERT_TRUE(InsideField(f, el[i].PointAt(s))) << "at s = " << s;
    }
  }
}

CoverageMetrics DriveExactly(const CoveragePlan& plan, const Field& f, double w) {
  CoverageMeter meter(f, w, 0.05);
  const Route& r = plan.route;
  for (double s = 0.0; s <= r.length_m(); s += 0.02) {
    const std::size_t e = r.ElementAt(s);
    meter.Add(s, r.PointAt(s), static_cast<int>(e), plan.working[e]);
  }
  return meter.metrics();
}

TEST(FieldCoverageTest, SquareWithAHoleIsWorkedAroundTheHole) {
  FieldCoverageParams p;
  p.field = {Square(0, 0, 20), {Square(8, 8, 4)}};
  p.working_width_m = 1.0;
  p.headland_passes = 1;
  p.turn_radius_m = 0.5;  // semicircle turns
  const CoveragePlan plan = PlanFieldCoverage(p);
  // The inner area (1 m in, the hole 1 m out): 4 cells.
  ASSERT_EQ(plan.cells.size(), 4u);
  double cell_area = 0.0;
  for (const FieldCell& c : plan.cells) cell_area += SignedArea(c.polygon);
  EXPECT_NEAR(cell_area, 18.0 * 18.0 - 6.0 * 6.0, 1e-9);
  // Passes one w apart, along x, none through the hole's headland.
  for (const auto& [a, b] : plan.passes) {
    EXPECT_NEAR(a.y(), b.y(), 1e-12);
    const double y = a.y();
    if (y > 7.0 && y < 13.0) {
      EXPECT_TRUE(std::max(a.x(), b.x()) <= 7.0 + 1e-9 ||
                  std::min(a.x(), b.x()) >= 13.0 - 1e-9);
    }
  }
  ExpectRouteInsideField(plan, p.field);
  // Headland: one loop around the field and one around the hole.
  EXPECT_GE(plan.transfers.size(), 3u);
  const CoverageMetrics m = DriveExactly(plan, p.field, p.working_width_m);
  EXPECT_NEAR(m.field_area_m2, 400.0 - 16.0, 1e-6);
  EXPECT_LT(m.missed_area_m2, 0.01 * m.field_area_m2);
}

TEST(FieldCoverageTest, UFieldAtSeveralAnglesStaysInside) {
  for (double deg : {0.0, 90.0, 30.0, -60.0}) {
    SCOPED_TRACE("driving angle " + std::to_string(deg));
    FieldCoverageParams p;
    p.field = {UField(), {}};
    p.working_width_m = 1.0;
    p.driving_angle_rad = DegToRad(deg);
    p.headland_passes = 1;
    p.turn_radius_m = 0.4;
    const CoveragePlan plan = PlanFieldCoverage(p);
    if (deg == 0.0) {
      EXPECT_EQ(plan.cells.size(), 3u);
    }
    if (deg == 90.0) {
      EXPECT_EQ(plan.cells.size(), 1u);
    }
    ExpectRouteInsideField(plan, p.field);
    const CoverageMetrics m = DriveExactly(plan, p.field, p.working_width_m);
    EXPECT_NEAR(m.field_area_m2, 500.0, 1e-6);
    EXPECT_LT(m.missed_area_m2, 0.03 * m.field_area_m2);
  }
}

// The transfers between cells and loops keep the whole swath (w / 2 each
// side) off the holes: every transfer element at least w / 2 from every
// hole edge.
TEST(FieldCoverageTest, TransfersKeepTheSwathOffTheHoles) {
  FieldCoverageParams p;
  p.field = {{Vec2(0, 0), Vec2(40, -5), Vec2(55, 20), Vec2(30, 18), Vec2(25, 35), Vec2(-5, 30)},
             {{Vec2(10, 10), Vec2(18, 8), Vec2(20, 16), Vec2(12, 19)}, Square(29, 3, 4)}};
  p.working_width_m = 1.5;
  p.headland_passes = 2;
  p.turn_radius_m = 0.6;
  for (double deg : {0.0, 37.0, 100.0}) {
    SCOPED_TRACE("driving angle " + std::to_string(deg));
    p.driving_angle_rad = DegToRad(deg);
    const CoveragePlan plan = PlanFieldCoverage(p);
    ExpectRouteInsideField(plan, p.field);
    ASSERT_FALSE(plan.transfers.empty());
    const auto& el = plan.route.elements();
    for (const auto& [first, last] : plan.transfers) {
      for (std::size_t i = first; i < last; ++i) {
        ASSERT_EQ(el[i].kind, RouteElement::Kind::kLine);
        EXPECT_FALSE(plan.working[i]);
        for (const Ring& h : p.field.holes) {
          for (std::size_t k = 0; k < h.size(); ++k) {
            const Vec2 &c = h[k], &d = h[(k + 1) % h.size()];
            ASSERT_FALSE(SegmentsIntersect(el[i].start, el[i].stop, c, d));
            double dmin = 1e300;
            for (const Vec2& q : {el[i].start, el[i].stop}) dmin = std::min(dmin, ProjectOntoSegment(q, c, d).distance_m);
            for (const Vec2& q : {c, d}) dmin = std::min(dmin, ProjectOntoSegment(q, el[i].start, el[i].stop).distance_m);
            EXPECT_GE(dmin, 0.5 * p.working_width_m - 1e-6) << "transfer element " << i;
          }
        }
      }
    }
    const CoverageMetrics m = DriveExactly(plan, p.field, p.working_width_m);
    EXPECT_NEAR(m.field_area_m2, FieldArea(p.field), 0.05 * 200.0);  // perimeter x cell
    EXPECT_LT(m.missed_area_m2, 0.05 * m.field_area_m2);
  }
}

TEST(FieldCoverageTest, RejectsBadFieldsWithTheReason) {
  FieldCoverageParams p;
  p.field = {Square(0, 0, 10), {Square(8, 4, 4)}};
  EXPECT_EQ(ArgumentErrorMessage([&] { PlanFieldCoverage(p); }),
            "coverage: hole 1 at vertex 0 crosses the field's boundary: its edge 0-1 meets "
            "the outer ring's edge 1-2");
  p.field = {Square(0, 0, 10), {Square(4, 4, 2)}};
  p.working_width_m = 1.0;
  p.headland_passes = 2;  // the hole's headland reaches the field's
  EXPECT_EQ(ArgumentErrorMessage([&] { PlanFieldCoverage(p); }),
            "coverage: the field is too narrow for 2 headland passes of 1.000000 m (the "
            "headland's inner edge folds over itself or meets a hole's)");
}

// The meter over a field with a hole: the hole is neither field nor missed
// area. A diamond hole (not on the grid) in a square: the field area is
// the square's less the diamond's, to within the boundary's cells.
TEST(CoverageMeterTest, HolesAreNotFieldArea) {
  const Field f{Square(0, 0, 10), {{Vec2(5, 2), Vec2(8, 5), Vec2(5, 8), Vec2(2, 5)}}};
  const double cell = 0.02;
  CoverageMeter meter(f, 1.0, cell);
  const CoverageMetrics m = meter.metrics();
  const double hole = 18.0;  // diagonals 6 and 6
  const double perimeter = 4 * std::sqrt(18.0);
  EXPECT_NEAR(m.field_area_m2, 100.0 - hole, perimeter * cell);
  EXPECT_NEAR(m.missed_area_m2, m.field_area_m2, 1e-9);
  // A swath straight through the hole works only the field on either side.
  meter.Add(0.0, Vec2(0, 5), 0, true);
  meter.Add(1.0, Vec2(10, 5), 0, true);
  const double worked = 10.0 * 1.0 - (6.0 - 1.0 + 6.0) * 0.5;  // less the diamond's band |y-5| < 0.5
  EXPECT_NEAR(meter.metrics().worked_area_m2, worked, 2 * 1.0 * cell + 4 * cell);
  const CoverageGrid g = meter.grid();
  EXPECT_EQ(g.cells[static_cast<std::size_t>(250 * g.nx + 250)], CoverageGrid::kOutside);
}

}  // namespace
}  // namespace furrow
