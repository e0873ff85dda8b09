#pragma once
/// @file
/// Boustrophedon (cellular) decomposition of a field with holes along a
/// driving direction (Choset and Pignon): in the driving frame, where the
/// passes run along +x, the field is cut by lines of constant y through
/// every vertex into slabs, each slab's crossing of the field into
/// trapezoids, and trapezoids one above the other are joined into one cell
/// while the lower has only that one above it and the upper only that one
/// below. A cell's line along the driving direction (constant y) crosses it
/// in one interval, so back-and-forth passes cover it; the cells split
/// where the number of intervals changes: at a hole, or at a notch of a
/// non-convex boundary.

#include <vector>

#include "furrow/control/field.h"
#include "furrow/core/geometry.h"

namespace furrow {

/// One trapezoid of a cell, in the driving frame: between y0_m and y1_m
/// (y0_m < y1_m), from the left edge, x = left0_m at y0_m to left1_m at
/// y1_m, to the right edge (right0_m to right1_m), both straight.
struct CellSlab {
  double y0_m = 0.0, y1_m = 0.0;
  double left0_m = 0.0, left1_m = 0.0;
  double right0_m = 0.0, right1_m = 0.0;
};

/// One cell of the decomposition.
struct FieldCell {
  /// The cell's boundary in the field frame, counter-clockwise.
  Ring polygon;
  /// Its trapezoids in the driving frame, bottom to top, each starting
  /// where the previous one stops.
  std::vector<CellSlab> slabs;
  /// Extent across the driving direction (the driving frame's y: along
  /// (-sin a, cos a) for driving angle a): slabs.front().y0_m to
  /// slabs.back().y1_m.
  double across_min_m = 0.0, across_max_m = 0.0;
  /// Extent along the driving direction (x of the driving frame).
  double along_min_m = 0.0, along_max_m = 0.0;

  /// The cell's interval [*x0, *x1] along the driving frame's line y
  /// (y within [across_min_m, across_max_m]; at a slab boundary, the
  /// lower slab's).
  void ChordAt(double y, double* x0, double* x1) const;
};

/// A point of the field frame in the driving frame for driving angle a
/// (rotated by -a), and back (rotated by +a).
Vec2 ToDrivingFrame(const Vec2& p, double driving_angle_rad);
Vec2 FromDrivingFrame(const Vec2& p, double driving_angle_rad);

/// Decomposes a valid field (CheckField) along the driving angle into
/// cells, ordered by their lowest slab (across the driving direction, then
/// along it). The cells' areas add up to the field's.
std::vector<FieldCell> DecomposeField(const Field& field, double driving_angle_rad);

}  // namespace furrow
