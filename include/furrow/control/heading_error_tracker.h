#pragma once
/// @file
/// Path tracking, method 1 of the thesis: heading-error path following on a
/// single waypoint with look-ahead distance l_d.
///
/// Control law, at each control period with the measured pose (x, y, yaw):
///   1. While the target waypoint w is not the last one and is within l_d
///      of (x, y), or has been passed (the position projects beyond w along
///      the segment leading to it; for the first waypoint, onto the first
///      segment), advance to the next waypoint. l_d decides when the vehicle
///      moves on; the passing rule keeps a missed waypoint from turning the
///      vehicle back.
///   2. Heading error e = wrap(atan2(w_y - y, w_x - x) - yaw).
///   3. Steer command delta = clamp(K * e, -delta_max, delta_max).
///   4. Speed command = cruise speed; once the last waypoint is within the
///      goal tolerance, or has been passed (the position projects beyond the
///      end of the last segment), the command is 0 and done() is true.
/// The tracker reads only the contract's monitored pose.

#include <string>
#include <vector>

#include "furrow/control/route_manager.h"
#include "furrow/core/contract.h"

namespace furrow {

/// Gains and limits of HeadingErrorTracker.
struct HeadingErrorTrackerParams {
  double lookahead_m = 0.3;       ///< l_d, > 0.
  double heading_gain = 2.0;      ///< K, rad of steer per rad of error, > 0.
  double steer_max_rad = 0.52;    ///< Command limit, in (0, pi/2).
  double cruise_speed_mps = 0.2;  ///< Speed along the route, > 0.
  double goal_tolerance_m = 0.05; ///< Distance to the final waypoint at which
                                  ///< the route is complete, > 0.

  /// False with a message naming the field, value and range if invalid.
  bool IsValid(std::string* error) const;

  friend bool operator==(const HeadingErrorTrackerParams&, const HeadingErrorTrackerParams&) = default;
};

/// Method 1 path tracker; see the file comment for the law.
class HeadingErrorTracker {
 public:
  /// Throws ArgumentError if params are invalid or the route has fewer than
  /// two waypoints.
  HeadingErrorTracker(const HeadingErrorTrackerParams& params,
                      std::vector<Vec2> waypoints);

  /// One control step: reads m.pose and writes *out. Without a valid pose it
  /// commands a stop and straight wheels.
  void Step(const Monitored& m, Controlled* out);

  /// True once the final waypoint has been reached.
  bool done() const { return done_; }
  /// Last heading error, rad.
  double heading_error_rad() const { return heading_error_rad_; }
  const RouteManager& route() const { return route_; }
  const HeadingErrorTrackerParams& params() const { return p_; }

 private:
  bool Passed(const Vec2& p) const;

  HeadingErrorTrackerParams p_;
  RouteManager route_;
  bool done_ = false;
  double heading_error_rad_ = 0.0;
};

}  // namespace furrow
