// Generated cage rows: counts and positions follow from the description.
#include "furrow/world/world.h"

#include <gtest/gtest.h>

#include <cmath>

#include "furrow/core/error.h"

namespace furrow {
namespace {

TEST(WorldTest, CageRowFromItsDescription) {
  CageRowSpec s;
  s.origin = Vec2(2.0, 1.0);
  s.angle_rad = 0.5;
  s.num_cages = 12;
  s.cage_length_m = 1.5;
  s.placement_length_m = 0.3;
  s.tag_spacing_m = 4.0;
  s.tag_offset_m = 0.8;
  const World w = GenerateCageRow(s);
  ASSERT_EQ(w.cages.size(), 12u);
  // Row of 18 m: tags at 0, 4, ..., 16 m = 5 tags.
  ASSERT_EQ(w.tags.size(), 5u);
  for (std::size_t k = 0; k < w.tags.size(); ++k) {
    const Vec2 rf = ToRowFrame(w, w.tags[k].position);
    EXPECT_NEAR(rf.x(), 4.0 * static_cast<double>(k), 1e-12);
    EXPECT_NEAR(rf.y(), 0.8, 1e-12);
  }
  // Placement areas centred in each cage.
  EXPECT_NEAR(w.cages[3].placement_start_m, 3 * 1.5 + 0.75 - 0.15, 1e-12);
  EXPECT_NEAR(w.cages[3].placement_end_m, 3 * 1.5 + 0.75 + 0.15, 1e-12);
  // Door poles either side of the lane at the entrance and the exit.
  ASSERT_EQ(w.landmarks.size(), 4u);
  const Vec2 p1 = ToRowFrame(w, w.landmarks[0].position);
  EXPECT_NEAR(p1.x(), -s.lane_entry_m, 1e-12);
  EXPECT_NEAR(p1.y(), 0.8 - 0.5 * s.door_pole_gap_m, 1e-12);
  // The wall runs along the row with its direction.
  EXPECT_NEAR(w.walls[0].angle_rad(), 0.5, 1e-12);
  EXPECT_NEAR(ToRowFrame(w, w.walls[0].a).y(), 0.0, 1e-12);
  EXPECT_EQ(w.FindTag(102), 2);
}

TEST(WorldTest, RejectsBadDescriptions) {
  CageRowSpec s;
  s.tag_spacing_m = 0.0;
  EXPECT_THROW(GenerateCageRow(s), ArgumentError);
  s = CageRowSpec{};
  s.placement_length_m = 2.0;  // longer than a cage
  EXPECT_THROW(GenerateCageRow(s), ArgumentError);
}

}  // namespace
}  // namespace furrow
