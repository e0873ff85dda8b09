#include "furrow/control/route_manager.h"

#include <string>
#include <utility>

#include "furrow/core/error.h"

namespace furrow {

RouteManager::RouteManager(std::vector<Vec2> waypoints)
    : waypoints_(std::move(waypoints)) {
  if (waypoints_.size() < 2) {
    throw ArgumentError("route manager: a route needs at least two waypoints, "
                        "got " + std::to_string(waypoints_.size()));
  }
}

void RouteManager::Advance() {
  if (is_last()) {
    throw ArgumentError(
        "route manager: Advance() called on the last waypoint (index " +
        std::to_string(index_) + " of " + std::to_string(waypoints_.size()) +
        "); the route is exhausted");
  }
  ++index_;
}

}  // namespace furrow
