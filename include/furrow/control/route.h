#pragma once
/// @file
/// Continuous routes (thesis, after Bevly): a sequence of elements, each a
/// line segment or a circular arc of constant radius with a start and a
/// stop waypoint, joined end to start. A route answers the questions the
/// path trackers ask: the nearest point (by projection onto the elements,
/// following progress), the signed lateral error, the path's heading there,
/// and the point a given arc length further on.

#include <cstddef>
#include <string>
#include <vector>

#include "furrow/core/geometry.h"

namespace furrow {

/// One route element.
struct RouteElement {
  enum class Kind { kLine, kArc };
  Kind kind = Kind::kLine;
  Vec2 start{0.0, 0.0}, stop{0.0, 0.0};  ///< Waypoints.
  Vec2 centre{0.0, 0.0};      ///< Arcs: the circle's centre.
  double radius_m = 0.0;      ///< Arcs: > 0.
  bool counter_clockwise = true;  ///< Arcs: turning left.
  double sweep_rad = 0.0;     ///< Arcs: angle from start to stop, > 0.

  /// A line from a to b (distinct points).
  static RouteElement Line(const Vec2& a, const Vec2& b);
  /// An arc from a, with the given centre, turning left (ccw) or right by
  /// sweep (0, 2 pi]; the stop point follows from them.
  static RouteElement Arc(const Vec2& a, const Vec2& centre, double sweep_rad,
                          bool counter_clockwise);
  double length_m() const;
  /// Point and heading at arc length s in [0, length].
  Vec2 PointAt(double s) const;
  double HeadingAt(double s) const;

  friend bool operator==(const RouteElement&, const RouteElement&) = default;
};

/// Projection of a point onto a route.
struct RouteProjection {
  std::size_t element = 0;   ///< Element matched.
  double s_m = 0.0;          ///< Arc length from the route's start.
  double lateral_m = 0.0;    ///< Signed error, + when the point is left.
  double heading_rad = 0.0;  ///< Path heading at the projection.
  double curvature_1pm = 0.0;  ///< Signed curvature there (+ left).
};

/// A route of elements joined end to start (each stop = the next start,
/// within 1e-6 m).
class Route {
 public:
  Route() = default;
  /// Throws ArgumentError if empty, an element is degenerate, or elements
  /// do not join.
  explicit Route(std::vector<RouteElement> elements);
  /// A polyline route of line elements through the waypoints.
  static Route FromWaypoints(const std::vector<Vec2>& waypoints);

  const std::vector<RouteElement>& elements() const { return elements_; }
  double length_m() const { return length_m_; }
  /// Arc length at the start of element i.
  double start_s(std::size_t i) const { return starts_[i]; }

  /// Projects p onto the elements from `from` to `from + window` (and one
  /// behind), taking the nearest; see CrossTrackTracker for why.
  RouteProjection Project(const Vec2& p, std::size_t from = 0,
                          std::size_t window = 3) const;
  /// Point and heading at route arc length s (clamped to [0, length]).
  Vec2 PointAt(double s) const;
  double HeadingAt(double s) const;
  /// Element index at arc length s.
  std::size_t ElementAt(double s) const;

 private:
  std::vector<RouteElement> elements_;
  std::vector<double> starts_;
  double length_m_ = 0.0;
};

/// Progress along a route for a moving vehicle: keeps the matched element
/// so successive projections never jump to a neighbouring pass.
class RouteFollower {
 public:
  explicit RouteFollower(const Route& route) : route_(&route) {}
  /// Projects p from the element matched last.
  RouteProjection Update(const Vec2& p);
  const Route& route() const { return *route_; }
  std::size_t element() const { return element_; }

 private:
  const Route* route_;
  std::size_t element_ = 0;
};

}  // namespace furrow
