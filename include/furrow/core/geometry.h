#pragma once
/// @file
/// Planar geometry on the ground plane (ISO 8855: x forward/east, y left/north,
/// yaw counter-clockwise from +x).

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <vector>

namespace furrow {

/// A point or vector on the ground plane, metres.
using Vec2 = Eigen::Vector2d;

/// A planar pose: position (m) and heading yaw (rad, counter-clockwise from x).
struct Pose2 {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
  friend bool operator==(const Pose2&, const Pose2&) = default;
};

/// Result of projecting a point onto a segment.
struct SegmentProjection {
  double distance_m = 0.0;  ///< Euclidean distance point to closest point.
  double signed_m = 0.0;    ///< Distance, positive when the point is left of
                            ///< the direction a->b.
  double fraction = 0.0;    ///< Closest point = a + fraction (b - a), in [0,1].
};

/// Projects p onto the segment [a, b] (clamped to its ends). For a degenerate
/// segment (a == b) the closest point is a and the sign is +.
inline SegmentProjection ProjectOntoSegment(const Vec2& p, const Vec2& a,
                                            const Vec2& b) {
  SegmentProjection out;
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  double f = 0.0;
  if (len2 > 0.0) f = std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
  const Vec2 closest = a + f * ab;
  const Vec2 d = p - closest;
  out.distance_m = d.norm();
  const double cross = ab.x() * (p - a).y() - ab.y() * (p - a).x();
  out.signed_m = cross < 0.0 ? -out.distance_m : out.distance_m;
  out.fraction = f;
  return out;
}

/// A route given as a polyline of waypoints (at least two, consecutive
/// points distinct). Later route kinds (arcs) refine this.
class Polyline {
 public:
  Polyline() = default;
  /// Throws ArgumentError if fewer than two points or two consecutive
  /// points coincide.
  explicit Polyline(std::vector<Vec2> points);

  const std::vector<Vec2>& points() const { return points_; }
  std::size_t num_segments() const {
    return points_.empty() ? 0 : points_.size() - 1;
  }
  /// Total length, m.
  double length_m() const { return length_m_; }

 private:
  std::vector<Vec2> points_;
  double length_m_ = 0.0;
};

/// Cross-track error of a moving point against a polyline, by projection onto
/// its segments. It follows progress along the route: each query searches the
/// segments from the one matched last up to `window` segments ahead (and one
/// behind) and takes the nearest, so that a vehicle on one coverage pass is
/// never measured against the neighbouring pass. Ties go to the earlier
/// segment. Allocates nothing after construction.
class CrossTrackTracker {
 public:
  /// @param route   the reference route (kept by reference; must outlive this)
  /// @param window  number of segments ahead of the last match to consider
  explicit CrossTrackTracker(const Polyline& route, std::size_t window = 3)
      : route_(&route), window_(window) {}

  /// Signed cross-track error (m, positive left of the route) of p, and the
  /// index of the matched segment through `segment` if non-null.
  double Update(const Vec2& p, std::size_t* segment = nullptr);

  /// Index of the segment matched by the last Update().
  std::size_t segment() const { return index_; }

 private:
  const Polyline* route_;
  std::size_t window_;
  std::size_t index_ = 0;
};

}  // namespace furrow
