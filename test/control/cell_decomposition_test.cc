// Boustrophedon decomposition against hand geometry: a U-shaped field and a
// square with a square hole, along and across their edges and rotated.
#include "furrow/control/cell_decomposition.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace furrow {
namespace {

// 30 x 20 m with a 10 x 10 m notch from the top in the middle.
Ring UField() {
  return {Vec2(0, 0),   Vec2(30, 0),  Vec2(30, 20), Vec2(20, 20),
          Vec2(20, 10), Vec2(10, 10), Vec2(10, 20), Vec2(0, 20)};
}

Ring Rotated(const Ring& r, double a) {
  Ring out;
  for (const Vec2& v : r) out.push_back(FromDrivingFrame(v, a));
  return out;
}

struct Extent {
  double across0, across1, along0, along1;
};

void ExpectCells(const std::vector<FieldCell>& cells, std::vector<Extent> want) {
  ASSERT_EQ(cells.size(), want.size());
  for (std::size_t i = 0; i < cells.size(); ++i) {
    SCOPED_TRACE("cell " + std::to_string(i));
    EXPECT_NEAR(cells[i].across_min_m, want[i].across0, 1e-9);
    EXPECT_NEAR(cells[i].across_max_m, want[i].across1, 1e-9);
    EXPECT_NEAR(cells[i].along_min_m, want[i].along0, 1e-9);
    EXPECT_NEAR(cells[i].along_max_m, want[i].along1, 1e-9);
  }
}

double CellArea(const std::vector<FieldCell>& cells) {
  double a = 0.0;
  for (const FieldCell& c : cells) {
    EXPECT_GT(SignedArea(c.polygon), 0.0);  // counter-clockwise
    a += SignedArea(c.polygon);
  }
  return a;
}

TEST(CellDecompositionTest, UFieldAlongItsBaseIsThreeCells) {
  const Field f{UField(), {}};
  const std::vector<FieldCell> cells = DecomposeField(f, 0.0);
  // The base, then the two arms.
  ExpectCells(cells, {{0, 10, 0, 30}, {10, 20, 0, 10}, {10, 20, 20, 30}});
  EXPECT_NEAR(CellArea(cells), FieldArea(f), 1e-9);
}

TEST(CellDecompositionTest, UFieldAtARotatedDrivingAngleGivesTheSameCells) {
  const double a = 0.5236;  // about 30 degrees
  const Field f{Rotated(UField(), a), {}};
  const std::vector<FieldCell> cells = DecomposeField(f, a);
  ExpectCells(cells, {{0, 10, 0, 30}, {10, 20, 0, 10}, {10, 20, 20, 30}});
  EXPECT_NEAR(CellArea(cells), FieldArea(f), 1e-9);
  // The polygons are in the field frame: the first is the rotated base.
  for (const Vec2& v : cells[0].polygon) {
    const Vec2 d = ToDrivingFrame(v, a);
    EXPECT_GE(d.y(), -1e-9);
    EXPECT_LE(d.y(), 10 + 1e-9);
  }
}

TEST(CellDecompositionTest, UFieldAcrossItsArmsIsOneCell) {
  // Passes along y: every such line crosses the U once.
  const Field f{UField(), {}};
  const std::vector<FieldCell> cells = DecomposeField(f, M_PI / 2);
  ASSERT_EQ(cells.size(), 1u);
  EXPECT_NEAR(cells[0].across_min_m, -30, 1e-9);  // driving frame y = -x
  EXPECT_NEAR(cells[0].across_max_m, 0, 1e-9);
  EXPECT_NEAR(CellArea(cells), FieldArea(f), 1e-9);
  double x0, x1;
  cells[0].ChordAt(-15, &x0, &x1);  // under the notch: y from 0 to 10
  EXPECT_NEAR(x0, 0, 1e-9);
  EXPECT_NEAR(x1, 10, 1e-9);
}

TEST(CellDecompositionTest, SquareWithASquareHoleIsFourCells) {
  const Field f{{Vec2(0, 0), Vec2(10, 0), Vec2(10, 10), Vec2(0, 10)},
                {{Vec2(4, 4), Vec2(6, 4), Vec2(6, 6), Vec2(4, 6)}}};
  const std::vector<FieldCell> cells = DecomposeField(f, 0.0);
  // Below the hole, its left and right, above it.
  ExpectCells(cells, {{0, 4, 0, 10}, {4, 6, 0, 4}, {4, 6, 6, 10}, {6, 10, 0, 10}});
  EXPECT_NEAR(CellArea(cells), 96.0, 1e-9);
}

TEST(CellDecompositionTest, CellsTileANonConvexFieldWithAHole) {
  const Field f{{Vec2(0, 0), Vec2(40, -5), Vec2(55, 20), Vec2(30, 18), Vec2(25, 35), Vec2(-5, 30)},
                {{Vec2(10, 10), Vec2(18, 8), Vec2(20, 16), Vec2(12, 19)}}};
  for (double a : {0.0, 0.3, 1.2, -2.0}) {
    const std::vector<FieldCell> cells = DecomposeField(f, a);
    EXPECT_GE(cells.size(), 4u) << a;
    EXPECT_NEAR(CellArea(cells), FieldArea(f), 1e-6) << a;
    // Every cell's line along the driving direction is one interval inside the field.
    for (const FieldCell& c : cells) {
      for (int k = 1; k < 10; ++k) {
        const double y = c.across_min_m + (c.across_max_m - c.across_min_m) * k / 10.0;
        double x0, x1;
        c.ChordAt(y, &x0, &x1);
        ASSERT_LT(x0, x1);
        for (int j = 1; j < 10; ++j) {
          const Vec2 p = FromDrivingFrame(Vec2(x0 + (x1 - x0) * j / 10.0, y), a);
          EXPECT_TRUE(InsideField(f, p)) << a;
        }
      }
    }
  }
}

}  // namespace
}  // namespace furrow
