// The `world` section: the map of tags, landmarks, walls and cages.
#include <algorithm>
#include <optional>
#include <string>

#include "config/section_readers.h"
#include "furrow/core/angles.h"
#include "furrow/core/error.h"

namespace furrow::io {

World ReadWorld(const Value& v) {
  World world;
  World* w = &world;
  MapReader m(v, {"cage_row", "tags", "landmarks", "walls"});
  if (auto cr = m.Optional("cage_row")) {
    MapReader c(*cr, {"origin", "angle_deg", "num_cages", "cage_length_m",
                      "placement_length_m", "portion_kg", "tag_spacing_m",
                      "tag_offset_m", "lane_entry_m", "door_pole_gap_m",
                      "cage_height_m", "cage_depth_m", "wall_height_m",
                      "pole_radius_m", "pole_height_m", "lane_exit_m",
                      "double_sided", "lane_width_m", "second_row_shift_m",
                      "second_row_cage_height_m", "second_row_wall_height_m"});
    CageRowSpec spec;
    if (auto o = c.Optional("origin")) spec.origin = ReadVec2(*o);
    spec.angle_rad = DegToRad(c.Double("angle_deg", Range::Closed(-360, 360), 0.0));
    if (auto n = c.Optional("num_cages")) {
      spec.num_cages = static_cast<int>(n->AsInt(1, 10000));
    }
    spec.cage_length_m = c.Double("cage_length_m", Range::Positive(), spec.cage_length_m);
    const std::optional<Value> plv = c.Optional("placement_length_m");
    spec.placement_length_m =
        plv ? plv->AsDouble(Range::OpenClosed(0.0, spec.cage_length_m))
            : std::min(spec.placement_length_m, spec.cage_length_m);
    spec.portion_kg = c.Double("portion_kg", Range::Closed(0.08, 0.3), spec.portion_kg);
    spec.tag_spacing_m = c.Double("tag_spacing_m", Range::Positive(), spec.tag_spacing_m);
    spec.tag_offset_m = c.Double("tag_offset_m", Range::Positive(), spec.tag_offset_m);
    spec.lane_entry_m = c.Double("lane_entry_m", Range::NonNegative(), spec.lane_entry_m);
    spec.door_pole_gap_m = c.Double("door_pole_gap_m", Range::Positive(), spec.door_pole_gap_m);
    spec.cage_height_m = c.Double("cage_height_m", Range::OpenClosed(0.0, 10.0), spec.cage_height_m);
    spec.cage_depth_m = c.Double("cage_depth_m", Range::OpenClosed(0.0, 10.0), spec.cage_depth_m);
    // The wall is the cages' front: as high as they are unless given.
    spec.wall_height_m = c.Double("wall_height_m", Range::OpenClosed(0.0, 20.0), spec.cage_height_m);
    spec.lane_exit_m = c.Double("lane_exit_m", Range::Closed(0.0, 1e4), spec.lane_exit_m);
    if (auto ds = c.Optional("double_sided")) spec.double_sided = ds->AsBool();
    for (const char* key : {"lane_width_m", "second_row_shift_m", "second_row_cage_height_m",
                            "second_row_wall_height_m"}) {
      if (auto k = c.Optional(key); k && !spec.double_sided) {
        k->Fail(std::string(key) + " applies to a double-sided barn; set double_sided: true");
      }
    }
    spec.lane_width_m = c.Double("lane_width_m", Range::OpenClosed(0.0, 100.0), 2.0 * spec.tag_offset_m);
    spec.second_row_shift_m = c.Double("second_row_shift_m", Range::Closed(-1e4, 1e4), 0.0);
    spec.second_row_cage_height_m =
        c.Double("second_row_cage_height_m", Range::OpenClosed(0.0, 10.0), spec.cage_height_m);
    spec.second_row_wall_height_m = c.Double("second_row_wall_height_m", Range::OpenClosed(0.0, 20.0),
                                             spec.second_row_cage_height_m);
    if (spec.double_sided && !(spec.lane_width_m > spec.tag_offset_m)) {
      c.Required("lane_width_m")
          .Fail("value " + Fmt(spec.lane_width_m) + " puts the second row's front at or right of the lane centre (tag_offset_m " +
                Fmt(spec.tag_offset_m) + "); expected > tag_offset_m");
    }
    spec.pole_radius_m = c.Double("pole_radius_m", Range::OpenClosed(0.0, 1.0), spec.pole_radius_m);
    spec.pole_height_m = c.Double("pole_height_m", Range::OpenClosed(0.0, 20.0), spec.pole_height_m);
    const double tags = CageRowTagCount(spec);
    if (!(tags <= kMaxCageRowTags)) {
      const std::optional<Value> at = c.Optional("tag_spacing_m");
      (at ? *at : *cr)
          .Fail(std::to_string(spec.num_cages) + " cages of " + Fmt(spec.cage_length_m) +
                " m with a tag every " + Fmt(spec.tag_spacing_m) + " m give " + Fmt(tags) +
                " tags; expected at most " + std::to_string(kMaxCageRowTags) +
                " (space the tags wider or check the units)");
    }
    *w = GenerateCageRow(spec);
  }
  if (auto tv = m.Optional("tags")) {
    for (const Value& t : tv->AsSequence()) {
      MapReader tm(t, {"id", "position"});
      const Value idv = tm.Required("id");
      const int id = static_cast<int>(idv.AsInt(0, 1000000000));
      if (w->FindTag(id) >= 0) {
        idv.Fail("tag id " + std::to_string(id) +
                 " is already used (cage-row tags are numbered from 100)");
      }
      w->tags.push_back({id, ReadVec2(tm.Required("position"))});
    }
  }
  if (auto lv = m.Optional("landmarks")) {
    for (const Value& l : lv->AsSequence()) {
      MapReader lm(l, {"id", "position"});
      const Value idv = lm.Required("id");
      const int id = static_cast<int>(idv.AsInt(0, 1000000000));
      if (w->FindLandmark(id) >= 0) {
        idv.Fail("landmark id " + std::to_string(id) +
                 " is already used (cage-row door poles are 1 to 4)");
      }
      w->landmarks.push_back({id, ReadVec2(lm.Required("position"))});
    }
  }
  if (auto wv = m.Optional("walls")) {
    for (const Value& x : wv->AsSequence()) {
      MapReader wm(x, {"from", "to"});
      const Wall wall{ReadVec2(wm.Required("from")), ReadVec2(wm.Required("to"))};
      if (!((wall.b - wall.a).norm() > 0.0)) {
        x.Fail("wall has zero length; expected distinct from and to");
      }
      w->walls.push_back(wall);
    }
  }
  return world;
}

}  // namespace furrow::io
