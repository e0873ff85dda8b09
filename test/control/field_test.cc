// Fields with holes: the point tests, areas, checks and offsets against
// hand geometry.
#include "furrow/control/field.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace furrow {
namespace {

Ring Square(double x0, double y0, double side) {
  return {Vec2(x0, y0), Vec2(x0 + side, y0), Vec2(x0 + side, y0 + side), Vec2(x0, y0 + side)};
}

TEST(FieldTest, AreaIsTheOuterRingsLessTheHoles) {
  Field f{Square(0, 0, 10), {Square(2, 2, 3), Square(6, 6, 2)}};
  EXPECT_DOUBLE_EQ(FieldArea(f), 100.0 - 9.0 - 4.0);
  // Winding does not matter.
  std::reverse(f.outer.begin(), f.outer.end());
  EXPECT_DOUBLE_EQ(FieldArea(f), 87.0);
}

TEST(FieldTest, InsideFieldExcludesHoles) {
  const Field f{Square(0, 0, 10), {Square(4, 4, 2)}};
  EXPECT_TRUE(InsideField(f, Vec2(1, 1)));
  EXPECT_FALSE(InsideField(f, Vec2(5, 5)));   // in the hole
  EXPECT_FALSE(InsideField(f, Vec2(11, 5)));  // outside
  EXPECT_TRUE(InsideField(f, Vec2(3.9, 5)));
  // A non-convex ring: an L.
  const Field l{{Vec2(0, 0), Vec2(4, 0), Vec2(4, 1), Vec2(1, 1), Vec2(1, 4), Vec2(0, 4)}, {}};
  EXPECT_TRUE(InsideField(l, Vec2(0.5, 3)));
  EXPECT_FALSE(InsideField(l, Vec2(2, 2)));
}

TEST(FieldTest, SegmentInFieldKeepsOffHoles) {
  const Field f{Square(0, 0, 10), {Square(4, 4, 2)}};
  EXPECT_TRUE(SegmentInField(f, Vec2(1, 1), Vec2(9, 1)));
  EXPECT_FALSE(SegmentInField(f, Vec2(1, 5), Vec2(9, 5)));  // through the hole
  EXPECT_TRUE(SegmentInField(f, Vec2(1, 4), Vec2(9, 4)));   // along its edge
  EXPECT_FALSE(SegmentInField(f, Vec2(4, 4), Vec2(6, 6)));  // its diagonal
  EXPECT_FALSE(SegmentInField(f, Vec2(1, 1), Vec2(12, 1))); // out of the field
  EXPECT_TRUE(SegmentInField(f, Vec2(0, 0), Vec2(10, 0)));  // along the boundary
}

TEST(FieldTest, CheckFieldNamesTheFirstBrokenRule) {
  EXPECT_FALSE(CheckField(Field{Square(0, 0, 10), {Square(4, 4, 2)}}).has_value());
  {
    const auto p = CheckField(Field{{Vec2(0, 0), Vec2(1, 0)}, {}});
    ASSERT_TRUE(p);
    EXPECT_EQ(p->ring, 0);
    EXPECT_EQ(p->message, "has 2 distinct vertices; expected at least 3");
  }
  {  // a bow tie
    const auto p = CheckField(Field{{Vec2(0, 0), Vec2(2, 2), Vec2(2, 0), Vec2(0, 2)}, {}});
    ASSERT_TRUE(p);
    EXPECT_EQ(p->vertex, 0);
    EXPECT_EQ(p->message, "is self-intersecting: edge 0-1 meets edge 2-3");
  }
  {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const auto p = CheckField(Field{{Vec2(0, 0), Vec2(nan, 0), Vec2(0, 1)}, {}});
    ASSERT_TRUE(p);
    EXPECT_EQ(p->vertex, 1);
    EXPECT_EQ(p->message, "has a non-finite coordinate");
  }
  {
    const auto p = CheckField(Field{Square(0, 0, 10), {Square(20, 20, 2)}});
    ASSERT_TRUE(p);
    EXPECT_EQ(p->ring, 1);
    EXPECT_EQ(p->message, "lies outside the field's outer ring");
  }
  {
    const auto p = CheckField(Field{Square(0, 0, 10), {Square(9, 4, 2)}});
    ASSERT_TRUE(p);
    EXPECT_EQ(p->ring, 1);
    EXPECT_EQ(p->message, "crosses the field's boundary: its edge 0-1 meets the outer ring's edge 1-2");
  }
  {
    const auto p = CheckField(Field{Square(0, 0, 10), {Square(2, 2, 3), Square(4, 4, 2)}});
    ASSERT_TRUE(p);
    EXPECT_EQ(p->ring, 2);
    EXPECT_EQ(p->message, "overlaps hole 1");
  }
  {
    const auto p = CheckField(Field{{Vec2(0, 0), Vec2(1, 0), Vec2(1, 0), Vec2(0, 1)}, {}});
    ASSERT_TRUE(p);
    EXPECT_EQ(p->vertex, 2);
    EXPECT_EQ(p->message, "repeats the vertex before it");
  }
}

TEST(FieldTest, OffsetRingMovesEveryEdge) {
  const Ring in = OffsetRing(Square(0, 0, 10), 1.0);
  EXPECT_NEAR(SignedArea(in), 64.0, 1e-9);
  const Ring out = OffsetRing(Square(0, 0, 10), -1.0);
  EXPECT_NEAR(SignedArea(out), 144.0, 1e-9);
  // Clockwise input: the same ring, counter-clockwise.
  Ring cw = Square(0, 0, 10);
  std::reverse(cw.begin(), cw.end());
  EXPECT_NEAR(SignedArea(OffsetRing(cw, 1.0)), 64.0, 1e-9);
  // A non-convex L: 1 m in, the reflex corner moves out of the notch.
  const Ring l = OffsetRing({Vec2(0, 0), Vec2(4, 0), Vec2(4, 2), Vec2(2, 2), Vec2(2, 4), Vec2(0, 4)}, 0.5);
  EXPECT_NEAR(SignedArea(l), 3 * 1 + 1 * 2, 1e-9);  // 3x3 L of arm width 1
}

}  // namespace
}  // namespace furrow
