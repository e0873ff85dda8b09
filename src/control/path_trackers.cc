#include "furrow/control/path_trackers.h"

#include <algorithm>
#include <cmath>

#include "furrow/core/angles.h"
#include "furrow/core/error.h"
#include "furrow/core/validity.h"

namespace furrow {

const char* TrackerMethodName(TrackerMethod m) {
  switch (m) {
    case TrackerMethod::kLateralError: return "lateral_error";
    case TrackerMethod::kLineSegment: return "line_segment";
    case TrackerMethod::kPurePursuit: return "pure_pursuit";
    case TrackerMethod::kStanley: return "stanley";
    case TrackerMethod::kHeadingError: return "heading_error";
  }
  return "unknown";
}

bool TrackerParams::IsValid(std::string* error) const {
  auto pos = [](double v) { return v > 0.0 && std::isfinite(v); };
  if (!pos(lookahead_m))
    return InvalidField(error, "lookahead_m", lookahead_m, "> 0");
  if (!(lookahead_time_s >= 0.0))
    return InvalidField(error, "lookahead_time_s", lookahead_time_s, ">= 0");
  if (!pos(lateral_gain_radpm))
    return InvalidField(error, "lateral_gain_radpm", lateral_gain_radpm, "> 0");
  if (!pos(heading_gain))
    return InvalidField(error, "heading_gain", heading_gain, "> 0");
  if (!pos(stanley_gain))
    return InvalidField(error, "stanley_gain", stanley_gain, "> 0");
  if (!pos(stanley_softening_mps))
    return InvalidField(error, "stanley_softening_mps", stanley_softening_mps,
                        "> 0");
  if (!pos(wheelbase_m))
    return InvalidField(error, "wheelbase_m", wheelbase_m, "> 0");
  if (!(steer_max_rad > 0.0 && steer_max_rad < kPi / 2))
    return InvalidField(error, "steer_max_rad", steer_max_rad, "in (0, pi/2)");
  return true;
}

double TrackerParams::Lookahead(double u) const {
  return std::max(lookahead_m, lookahead_time_s * std::fabs(u));
}

PathTracker::PathTracker(TrackerMethod method, const TrackerParams& params,
                         const Route& route)
    : method_(method), p_(params), follower_(route), front_follower_(route) {
  std::string why;
  if (!p_.IsValid(&why)) throw ArgumentError(std::string("tracker: ") + why);
}

double PathTracker::Steer(const Pose2& pose, double speed) {
  const Vec2 p(pose.x_m, pose.y_m);
  const Vec2 h(std::cos(pose.yaw_rad), std::sin(pose.yaw_rad));
  const Route& route = follower_.route();
  last_ = follower_.Update(p);
  const double ld = p_.Lookahead(speed);
  double delta = 0.0;
  switch (method_) {
    case TrackerMethod::kLateralError: {
      const RouteProjection q = route.Project(p + ld * h, last_.element);
      delta = -p_.lateral_gain_radpm * q.lateral_m;
      break;
    }
    case TrackerMethod::kLineSegment: {
      const Vec2 t = route.PointAt(last_.s_m + ld);
      const Vec2 d = t - p;
      delta = p_.heading_gain * WrapToPi(std::atan2(d.y(), d.x()) - pose.yaw_rad);
      break;
    }
    case TrackerMethod::kPurePursuit: {
      const Vec2 t = route.PointAt(last_.s_m + ld);
      const Vec2 d = t - p;
      const double dist = std::max(d.norm(), 1e-6);
      const double alpha = WrapToPi(std::atan2(d.y(), d.x()) - pose.yaw_rad);
      delta = std::atan(2.0 * p_.wheelbase_m * std::sin(alpha) / dist);
      break;
    }
    case TrackerMethod::kHeadingError: {
      // Waypoints: line ends, and points every 10 degrees along arcs; the
      // target is the first one ahead of the projection beyond l_d.
      const auto& el = route.elements();
      Vec2 target = el.back().stop;
      bool found = false;
      for (std::size_t i = last_.element; i < el.size() && !found; ++i) {
        const RouteElement& e = el[i];
        const int n = e.kind == RouteElement::Kind::kArc
                          ? std::max(1, static_cast<int>(std::ceil(e.sweep_rad / 0.1745)))
                          : 1;
        for (int k = 1; k <= n && !found; ++k) {
          const double s_local = e.length_m() * k / n;
          if (route.start_s(i) + s_local <= last_.s_m) continue;
          const Vec2 w = e.PointAt(s_local);
          if ((w - p).norm() >= ld) {
            target = w;
            found = true;
          }
        }
      }
      const Vec2 d = target - p;
      delta = p_.heading_gain * WrapToPi(std::atan2(d.y(), d.x()) - pose.yaw_rad);
      break;
    }
    case TrackerMethod::kStanley: {
      const Vec2 pf = p + p_.wheelbase_m * h;
      const RouteProjection f = front_follower_.Update(pf);
      const double th = WrapToPi(f.heading_rad - pose.yaw_rad);
      delta = th - std::atan(p_.stanley_gain * f.lateral_m /
                             (p_.stanley_softening_mps + std::fabs(speed)));
      break;
    }
  }
  return Clamp(delta, -p_.steer_max_rad, p_.steer_max_rad);
}

}  // namespace furrow
