#include "furrow/world/world.h"

#include <cmath>

#include "furrow/core/error.h"

namespace furrow {

double Wall::angle_rad() const { return std::atan2(b.y() - a.y(), b.x() - a.x()); }

int World::FindTag(int id) const {
  for (std::size_t i = 0; i < tags.size(); ++i) {
    if (tags[i].id == id) return static_cast<int>(i);
  }
  return -1;
}

int World::FindLandmark(int id) const {
  for (std::size_t i = 0; i < landmarks.size(); ++i) {
    if (landmarks[i].id == id) return static_cast<int>(i);
  }
  return -1;
}

Vec2 RowPoint(const World& w, double s, double d) {
  const double c = std::cos(w.row_angle_rad), sn = std::sin(w.row_angle_rad);
  return w.row_origin + Vec2(c * s - sn * d, sn * s + c * d);
}

Vec2 ToRowFrame(const World& w, const Vec2& p) {
  const double c = std::cos(w.row_angle_rad), sn = std::sin(w.row_angle_rad);
  const Vec2 q = p - w.row_origin;
  return Vec2(c * q.x() + sn * q.y(), -sn * q.x() + c * q.y());
}

double CageRowTagCount(const CageRowSpec& s) {
  const double row_len = s.num_cages * s.cage_length_m;
  return std::floor(row_len / s.tag_spacing_m + 1e-9) + 1.0;
}

World GenerateCageRow(const CageRowSpec& s) {
  auto need = [](bool ok, const std::string& what) {
    if (!ok) throw ArgumentError("cage row: " + what);
  };
  need(s.num_cages >= 1, "num_cages must be >= 1");
  need(s.cage_length_m > 0, "cage_length_m must be > 0");
  need(s.placement_length_m > 0 && s.placement_length_m <= s.cage_length_m,
       "placement_length_m must be in (0, cage_length_m]");
  need(s.tag_spacing_m > 0, "tag_spacing_m must be > 0");
  need(s.tag_offset_m > 0, "tag_offset_m must be > 0");
  need(s.lane_entry_m >= 0, "lane_entry_m must be >= 0");
  need(s.door_pole_gap_m > 0, "door_pole_gap_m must be > 0");
  need(s.portion_kg > 0, "portion_kg must be > 0");
  need(s.cage_height_m > 0 && s.cage_depth_m > 0, "cage_height_m and cage_depth_m must be > 0");
  need(s.wall_height_m > 0, "wall_height_m must be > 0");
  need(s.pole_radius_m > 0 && s.pole_height_m > 0, "pole_radius_m and pole_height_m must be > 0");
  need(s.lane_exit_m >= 0, "lane_exit_m must be >= 0");
  if (s.double_sided) {
    need(s.lane_width_m > 0, "lane_width_m must be > 0");
    need(std::isfinite(s.second_row_shift_m) && std::fabs(s.second_row_shift_m) <= 1e4,
         "second_row_shift_m must be finite, within 10 km");
    need(s.second_row_cage_height_m > 0, "second_row_cage_height_m must be > 0");
    need(s.second_row_wall_height_m > 0, "second_row_wall_height_m must be > 0");
  }
  need(CageRowTagCount(s) <= kMaxCageRowTags,
       "more than " + std::to_string(kMaxCageRowTags) + " tags");
  World w;
  w.row_origin = s.origin;
  w.row_angle_rad = s.angle_rad;
  w.tag_spacing_m = s.tag_spacing_m;
  const double row_len = s.num_cages * s.cage_length_m;
  w.walls.push_back({RowPoint(w, -s.lane_entry_m - s.wall_extension_m, 0.0),
                     RowPoint(w, row_len + s.wall_extension_m, 0.0)});
  w.walls.back().height_m = s.wall_height_m;
  w.feeding_wall = 0;
  for (int i = 0; i < s.num_cages; ++i) {
    Cage c;
    c.id = i + 1;
    c.start_m = i * s.cage_length_m;
    c.end_m = c.start_m + s.cage_length_m;
    const double mid = 0.5 * (c.start_m + c.end_m);
    c.placement_start_m = mid - 0.5 * s.placement_length_m;
    c.placement_end_m = mid + 0.5 * s.placement_length_m;
    c.portion_kg = s.portion_kg;
    c.height_m = s.cage_height_m;
    c.depth_m = s.cage_depth_m;
    w.cages.push_back(c);
  }
  if (s.double_sided) {
    const double shift = s.second_row_shift_m;
    w.walls.push_back({RowPoint(w, -s.lane_entry_m - s.wall_extension_m + shift, s.lane_width_m),
                       RowPoint(w, row_len + s.wall_extension_m + shift, s.lane_width_m)});
    w.walls.back().height_m = s.second_row_wall_height_m;
    for (int i = 0; i < s.num_cages; ++i) {
      Cage c = w.cages[static_cast<std::size_t>(i)];
      c.id = 1001 + i;
      c.start_m += shift;
      c.end_m += shift;
      c.placement_start_m += shift;
      c.placement_end_m += shift;
      c.height_m = s.second_row_cage_height_m;
      c.row = 1;
      c.front_d_m = s.lane_width_m;
      w.cages.push_back(c);
    }
  }
  // Tags along the lane centre line, from the first cage to the last.
  const int n_tags = static_cast<int>(std::floor(row_len / s.tag_spacing_m + 1e-9)) + 1;
  for (int k = 0; k < n_tags; ++k) {
    w.tags.push_back({100 + k, RowPoint(w, k * s.tag_spacing_m, s.tag_offset_m)});
  }
  // Door poles either side of the lane at the entrance and the exit.
  const double half = 0.5 * s.door_pole_gap_m;
  const double entry = -s.lane_entry_m;
  w.landmarks.push_back({1, RowPoint(w, entry, s.tag_offset_m - half)});
  w.landmarks.push_back({2, RowPoint(w, entry, s.tag_offset_m + half)});
  w.landmarks.push_back({3, RowPoint(w, row_len + s.lane_exit_m, s.tag_offset_m - half)});
  w.landmarks.push_back({4, RowPoint(w, row_len + s.lane_exit_m, s.tag_offset_m + half)});
  for (Landmark& l : w.landmarks) {
    l.radius_m = s.pole_radius_m;
    l.height_m = s.pole_height_m;
  }
  // Feeding area: the row's length, from the wall to twice the lane offset.
  w.feeding_area = {RowPoint(w, entry, 0.0), RowPoint(w, row_len, 0.0),
                    RowPoint(w, row_len, 2 * s.tag_offset_m),
                    RowPoint(w, entry, 2 * s.tag_offset_m)};
  return w;
}

}  // namespace furrow
