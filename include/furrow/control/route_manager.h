#pragma once
/// @file
/// Route manager: hands out a route's waypoints in order (thesis: the VDM-RT
/// route manager with the precondition `len waypoints > 1` on NextWayPoint).
/// Advancing past the last waypoint is a precondition violation and throws;
/// callers ask is_last() first.

#include <cstddef>
#include <vector>

#include "furrow/core/geometry.h"

namespace furrow {

/// Keeps the current target waypoint of a route.
class RouteManager {
 public:
  /// The route's waypoints; throws ArgumentError if fewer than two.
  explicit RouteManager(std::vector<Vec2> waypoints);

  /// The current target waypoint.
  const Vec2& target() const { return waypoints_[index_]; }
  /// The waypoint before the target (the target itself at index 0).
  const Vec2& previous() const {
    return waypoints_[index_ > 0 ? index_ - 1 : 0];
  }
  /// Index of the target waypoint.
  std::size_t index() const { return index_; }
  /// True when the target is the final waypoint.
  bool is_last() const { return index_ + 1 == waypoints_.size(); }
  /// Makes the next waypoint the target. Precondition: !is_last(); throws
  /// ArgumentError otherwise.
  void Advance();
  /// Number of waypoints.
  std::size_t size() const { return waypoints_.size(); }
  const std::vector<Vec2>& waypoints() const { return waypoints_; }

 private:
  std::vector<Vec2> waypoints_;
  std::size_t index_ = 0;
};

}  // namespace furrow
