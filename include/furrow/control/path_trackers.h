#pragma once
/// @file
/// Path trackers on a continuous route, each with a look-ahead distance l_d
/// (optionally speed dependent: l_d = max(l_0, t_la |u|)). All return a
/// road-wheel steer command clamped to +-steer_max; + steers left.
///
/// - Method 1, heading error on one waypoint (heading_error_tracker.h on a
///   waypoint list; here on the route, whose waypoints are the line ends and
///   points every 10 degrees along arcs): the target is the first waypoint
///   ahead of the projection farther than l_d;
///     delta = K_head wrap(atan2(target - p) - yaw).
///   Aiming at a far waypoint, it converges slowly on long lines, as the
///   thesis' method does.
/// - Method 2, lateral error on two waypoints: the look-ahead point
///   q = p + l_d (cos yaw, sin yaw) has lateral error e_q against the route
///   (its current element and the next ones; + when left of it);
///     delta = -K_lat e_q.
/// - Method 3, line-segment following on two waypoints: the target is the
///   path point l_d beyond the vehicle's projection onto the element;
///     delta = K_head wrap(atan2(target - p) - yaw).
/// - Pure pursuit (Coulter): the same target t, at angle alpha from the
///   heading and distance D from the rear axle;
///     delta = atan(2 L sin(alpha) / D).
/// - Stanley (Hoffmann et al.): from the front axle p_f = p + L (cos, sin)
///   with lateral error e_f and heading error th_e = path heading - yaw;
///     delta = th_e - atan(k e_f / (k_s + |u|)).
/// The pose is the plant's reference point (the rear axle of the kinematic
/// bicycle; the CG of the dynamic models, where pure pursuit's geometry is
/// then approximate); Stanley takes the front axle a wheelbase ahead of it.
/// The speed is the one the caller passes (the commanded ramp in the
/// scenario runner).

#include <string>

#include "furrow/control/route.h"
#include "furrow/core/geometry.h"

namespace furrow {

/// The trackers.
enum class TrackerMethod {
  kLateralError,  ///< Method 2.
  kLineSegment,   ///< Method 3.
  kPurePursuit,
  kStanley,
  kHeadingError,  ///< Method 1 on the route's element ends.
};

/// "lateral_error", "line_segment", "pure_pursuit", "stanley",
/// "heading_error".
const char* TrackerMethodName(TrackerMethod m);

/// Gains and geometry of the trackers (each uses the fields it names).
struct TrackerParams {
  double lookahead_m = 0.5;          ///< l_0, > 0.
  double lookahead_time_s = 0.0;     ///< t_la, >= 0 (0: fixed l_d).
  double lateral_gain_radpm = 1.0;   ///< K_lat (method 2), > 0.
  double heading_gain = 1.5;         ///< K_head (method 3), > 0.
  double stanley_gain = 1.0;         ///< k (Stanley), > 0.
  double stanley_softening_mps = 0.5;  ///< k_s (Stanley), > 0.
  double wheelbase_m = 1.0;          ///< L (pure pursuit, Stanley), > 0.
  double steer_max_rad = 0.5;        ///< Command limit, in (0, pi/2).

  bool IsValid(std::string* error) const;
  /// l_d at speed u.
  double Lookahead(double speed_mps) const;

  friend bool operator==(const TrackerParams&, const TrackerParams&) = default;
};

/// A tracker following a route; keeps its progress along it.
class PathTracker {
 public:
  /// Throws ArgumentError for invalid params. The route is kept by
  /// reference and must outlive the tracker.
  PathTracker(TrackerMethod method, const TrackerParams& params,
              const Route& route);

  /// Steer command for the pose and speed.
  double Steer(const Pose2& pose, double speed_mps);
  /// Last projection of the reference point onto the route.
  const RouteProjection& projection() const { return last_; }
  TrackerMethod method() const { return method_; }

 private:
  TrackerMethod method_;
  TrackerParams p_;
  RouteFollower follower_;
  RouteFollower front_follower_;
  RouteProjection last_;
};

}  // namespace furrow
