#pragma once
/// @file
/// The world around the vehicle: RFID tags, vision landmarks (the door poles
/// at the feeding area's entrance and exit), walls with the cage rows along
/// them, cages with their fodder placement areas, and the feeding area.
/// Worlds come from a scenario or are generated from a short description
/// (GenerateCageRow), so that a study can vary the tag spacing.

#include <string>
#include <vector>

#include "furrow/core/geometry.h"

namespace furrow {

/// An RFID (or bar-code, QR) tag on the floor.
struct Tag {
  int id = 0;
  Vec2 position;
};

/// A point landmark the vision system can see (a door pole).
struct Landmark {
  int id = 0;
  Vec2 position;
  double radius_m = 0.05;  ///< A pole's radius, for collision checks.
  double height_m = 2.0;   ///< A pole's height above the floor.
};

/// A wall, as a line segment from a to b.
struct Wall {
  Vec2 a, b;
  double height_m = 1.2;     ///< Height above the floor.
  double thickness_m = 0.05; ///< Centred on the line a-b.

  /// Direction angle of a -> b.
  double angle_rad() const;
};

/// A cage along a wall, with the stretch of the wall line (in metres from
/// the row's start) where its fodder portion must land.
struct Cage {
  int id = 0;
  double start_m = 0.0;            ///< Cage extent along the row.
  double end_m = 0.0;
  double placement_start_m = 0.0;  ///< Placement area along the row.
  double placement_end_m = 0.0;
  double portion_kg = 0.15;        ///< Portion for this cage (80-300 g).
  /// The cage as a box: from its front line (at row-frame d = front_d_m)
  /// `depth_m` away from the lane, from the floor up to `height_m`, where
  /// the fodder is placed on its top.
  double height_m = 0.9;
  double depth_m = 0.8;
  /// Which row: 0 the row on the lane's right (the row's wall line, d = 0,
  /// cages at d in [-depth, 0]); 1 the row on the lane's left of a
  /// double-sided barn (front at d = front_d_m > 0, cages at d in
  /// [front_d, front_d + depth]).
  int row = 0;
  double front_d_m = 0.0;  ///< Row-frame d of the cage's front (lane side).

  /// Row-frame d of the cage's far side: front_d_m - depth_m on the right
  /// row, front_d_m + depth_m on the left row.
  double back_d_m() const { return row == 0 ? front_d_m - depth_m : front_d_m + depth_m; }
};

/// Everything static around the vehicle.
struct World {
  std::vector<Tag> tags;
  std::vector<Landmark> landmarks;
  std::vector<Wall> walls;
  std::vector<Cage> cages;
  /// The feeding area (a polygon, may be empty): inside it the vision
  /// system measures the side wall walls[feeding_wall].
  std::vector<Vec2> feeding_area;
  int feeding_wall = -1;
  /// Start and direction of the cage row (the row's x axis), for cages.
  Vec2 row_origin;
  double row_angle_rad = 0.0;
  /// The cage row's tag spacing d_t (0 without a generated row).
  double tag_spacing_m = 0.0;

  /// Index of the tag with this id, or -1.
  int FindTag(int id) const;
  /// Index of the landmark with this id, or -1.
  int FindLandmark(int id) const;
};

/// A row of cages along a wall, with a tag every d_t metres.
struct CageRowSpec {
  Vec2 origin{0.0, 0.0};       ///< Start of the row, on the wall line.
  double angle_rad = 0.0;      ///< Direction of the row.
  int num_cages = 10;          ///< N, >= 1.
  double cage_length_m = 1.0;  ///< l, > 0.
  double placement_length_m = 0.3;  ///< Centred in each cage, in (0, l].
  double portion_kg = 0.15;    ///< Per cage.
  double tag_spacing_m = 2.0;  ///< d_t, > 0 (thesis: 0.3 to 20 m).
  double tag_offset_m = 0.8;   ///< Tags' distance from the wall (the
                               ///< driving lane's centre line), > 0.
  double lane_entry_m = 3.0;   ///< Length of lane before the first cage.
  double door_pole_gap_m = 1.2;  ///< Door poles: width of the doorway.
  double wall_extension_m = 2.0; ///< Wall beyond the row's ends.
  double cage_height_m = 0.9;    ///< Cage tops above the floor, > 0.
  double cage_depth_m = 0.8;     ///< Cages' extent beyond the wall line, > 0.
  double wall_height_m = 0.9;    ///< The row's wall (the cage fronts), > 0.
  double pole_radius_m = 0.05;   ///< Door poles, > 0.
  double pole_height_m = 2.0;    ///< Door poles, > 0.
  /// Distance of the exit door poles beyond the last cage, >= 0 (0: at
  /// the row's end).
  double lane_exit_m = 0.0;
  /// A double-sided barn: a second row of cages on the lane's left, its
  /// front at row-frame d = lane_width_m, shifted along the row by
  /// second_row_shift_m, with its own cage height. (With the rows aligned,
  /// a double-sided feeder whose arms sit half a cage apart reaches the
  /// two rows' placement areas in turn, so one pump feeds both.)
  bool double_sided = false;
  double lane_width_m = 1.6;           ///< Front to front, > 0.
  double second_row_shift_m = 0.0;     ///< Along the row, finite.
  double second_row_cage_height_m = 0.9;  ///< > 0.
  double second_row_wall_height_m = 0.9;  ///< The second row's wall, > 0.
};

/// The most tags a generated cage row may hold: every tag is a root
/// function of every tag reader, evaluated at each integrator step, so a
/// row beyond this is a mistake of units or spacing, not a barn.
inline constexpr int kMaxCageRowTags = 10000;

/// The number of tags a cage row spec generates (floor(row length /
/// tag spacing) + 1), as a double so that an absurd spec does not
/// overflow an int.
double CageRowTagCount(const CageRowSpec& spec);

/// The world of a cage row: the wall on the row's right-hand side (the
/// vehicle drives along +angle with the wall at y = 0 of the row frame and
/// the lane at y = +tag_offset), tags every d_t along the lane centre line
/// starting at the first cage, door poles either side of the lane at the
/// entrance (lane_entry before the first cage) and exit (lane_exit after
/// the last), and the feeding area spanning the row. Double-sided: a
/// second wall at d = lane_width and its cages (ids from 1001, row 1)
/// beyond it, shifted by second_row_shift along the row. Throws
/// ArgumentError for invalid values and for more than kMaxCageRowTags
/// tags.
World GenerateCageRow(const CageRowSpec& spec);

/// Position of a point given in the row frame (s along the row, d to the
/// left of the wall line).
Vec2 RowPoint(const World& w, double s_m, double d_m);
/// Row-frame coordinates (s along, d left) of a world point.
Vec2 ToRowFrame(const World& w, const Vec2& p);

}  // namespace furrow
