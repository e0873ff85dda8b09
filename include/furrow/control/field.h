#pragma once
/// @file
/// A field as agronomists have it: an outer boundary and holes (ponds, tree
/// clumps, buildings: areas inside the boundary not to be worked), in metres
/// of a local frame. The polygon tests, areas, checks and offsets the
/// coverage planner and the coverage meter share.

#include <optional>
#include <string>
#include <vector>

#include "furrow/core/geometry.h"

namespace furrow {

/// A closed ring of vertices: a simple polygon given without repeating its
/// first vertex, either winding.
using Ring = std::vector<Vec2>;

/// A field: the outer ring and the holes inside it. Every ring is simple,
/// the holes lie strictly inside the outer ring and apart from each other
/// (CheckField says which of these a field breaks).
struct Field {
  Ring outer;               ///< >= 3 vertices.
  std::vector<Ring> holes;  ///< Each >= 3 vertices; may be empty.
};

/// Signed area of a ring by the shoelace formula: + when counter-clockwise.
double SignedArea(const Ring& ring);

/// The field's workable area: |area(outer)| - sum of |area(hole)|.
double FieldArea(const Field& field);

/// Whether p is inside the ring (crossing-number test; a point on the ring
/// may count as either).
bool InsideRing(const Ring& ring, const Vec2& p);

/// Whether p is inside the field: inside the outer ring and in no hole.
bool InsideField(const Field& field, const Vec2& p);

/// Distance from p to the nearest edge of any of the field's rings.
double DistanceToBoundary(const Field& field, const Vec2& p);

/// Whether the closed segments [a, b] and [c, d] share a point.
bool SegmentsIntersect(const Vec2& a, const Vec2& b, const Vec2& c,
                       const Vec2& d);

/// Whether the closed segment [a, b] lies in the closed field (inside the
/// outer ring, outside every hole; touching a ring is allowed): it is cut
/// at every point where it meets a ring, and each piece's midpoint is
/// inside the field or within 1e-7 m of a ring.
bool SegmentInField(const Field& field, const Vec2& a, const Vec2& b);

/// A field's first broken rule: the ring (0: the outer ring, k >= 1: hole
/// k - 1) and vertex (-1: the ring as a whole) it is at, and what is wrong.
struct FieldProblem {
  int ring = 0;
  int vertex = -1;
  std::string message;  ///< "edge 3-4 crosses edge 7-8", "hole 1 is not inside the field", ...
};

/// Checks, in this order, ring by ring: at least 3 vertices, finite
/// coordinates, no vertex repeating the one before it, no two edges
/// meeting other than neighbours at their shared vertex (a simple ring),
/// non-zero area; then each hole strictly inside the outer ring (every
/// vertex inside, no edge meeting it) and apart from the other holes.
/// Returns the first problem, or nothing for a valid field.
std::optional<FieldProblem> CheckField(const Field& field);

/// The ring counter-clockwise (reversed if it was clockwise).
Ring CounterClockwise(Ring ring);

/// The ring with each edge moved by d to its left after making it
/// counter-clockwise (d > 0: inwards, shrinking it; d < 0: outwards), as
/// the intersections of consecutive moved edge lines (mitre joins;
/// collinear neighbours keep the moved vertex). The result is
/// counter-clockwise and may self-intersect when d is large against the
/// ring's edges: check it with CheckField.
Ring OffsetRing(const Ring& ring, double d);

}  // namespace furrow
