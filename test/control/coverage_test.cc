// Coverage planning and metrics: passes parallel at the driving angle, one
// working width apart, joined by continuous turns (semicircles or bulbs of
// the turning radius), covering the field interior; the metrics of known
// swaths on a grid.
#include "furrow/control/coverage.h"

#include <gtest/gtest.h>

#include <cmath>

#include "furrow/core/angles.h"
#include "furrow/core/error.h"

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

}  // namespace
}  // namespace furrow
