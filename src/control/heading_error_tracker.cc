#include "furrow/control/heading_error_tracker.h"

#include <cmath>
#include <utility>

#include "furrow/core/angles.h"
#include "furrow/core/error.h"
#include "furrow/core/validity.h"

namespace furrow {

bool HeadingErrorTrackerParams::IsValid(std::string* error) const {
  if (!(lookahead_m > 0.0) || !std::isfinite(lookahead_m))
    return InvalidField(error, "lookahead_m", lookahead_m, "> 0");
  if (!(heading_gain > 0.0) || !std::isfinite(heading_gain))
    return InvalidField(error, "heading_gain", heading_gain, "> 0");
  if (!(steer_max_rad > 0.0 && steer_max_rad < kPi / 2))
    return InvalidField(error, "steer_max_rad", steer_max_rad, "in (0, pi/2)");
  if (!(cruise_speed_mps > 0.0) || !std::isfinite(cruise_speed_mps))
    return InvalidField(error, "cruise_speed_mps", cruise_speed_mps, "> 0");
  if (!(goal_tolerance_m > 0.0) || !std::isfinite(goal_tolerance_m))
    return InvalidField(error, "goal_tolerance_m", goal_tolerance_m, "> 0");
  return true;
}

HeadingErrorTracker::HeadingErrorTracker(
    const HeadingErrorTrackerParams& params, std::vector<Vec2> waypoints)
    : p_(params), route_(std::move(waypoints)) {
  std::string why;
  if (!p_.IsValid(&why)) throw ArgumentError("heading-error tracker: " + why);
}

bool HeadingErrorTracker::Passed(const Vec2& p) const {
  const auto& w = route_.waypoints();
  const std::size_t i = route_.index();
  if (i == 0) {
    // Already along the first segment: the start point is behind.
    return (p - w[0]).dot(w[1] - w[0]) > 0.0;
  }
  const Vec2 seg = w[i] - w[i - 1];
  return (p - w[i - 1]).dot(seg) >= seg.squaredNorm();
}

void HeadingErrorTracker::Step(const Monitored& m, Controlled* out) {
  if (done_ || !m.pose.valid) {
    out->speed_cmd_mps = 0.0;
    out->steer_cmd_rad = 0.0;
    return;
  }
  const Vec2 p(m.pose.x_m, m.pose.y_m);
  while (!route_.is_last() &&
         ((route_.target() - p).norm() < p_.lookahead_m || Passed(p))) {
    route_.Advance();
  }
  const Vec2 d = route_.target() - p;
  // Complete within the goal tolerance, or once the final waypoint has been
  // passed (projection beyond the end of the last segment), so that a near
  // miss does not make the vehicle circle back.
  const Vec2 seg = route_.target() - route_.previous();
  const bool passed_end = (p - route_.previous()).dot(seg) >= seg.squaredNorm();
  if (route_.is_last() && (d.norm() < p_.goal_tolerance_m || passed_end)) {
    done_ = true;
    out->speed_cmd_mps = 0.0;
    out->steer_cmd_rad = 0.0;
    return;
  }
  heading_error_rad_ = WrapToPi(std::atan2(d.y(), d.x()) - m.pose.yaw_rad);
  out->steer_cmd_rad =
      Clamp(p_.heading_gain * heading_error_rad_, -p_.steer_max_rad,
            p_.steer_max_rad);
  out->speed_cmd_mps = p_.cruise_speed_mps;
}

}  // namespace furrow
