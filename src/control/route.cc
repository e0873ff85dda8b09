#include "furrow/control/route.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "furrow/core/angles.h"
#include "furrow/core/error.h"

namespace furrow {

RouteElement RouteElement::Line(const Vec2& a, const Vec2& b) {
  if (!((b - a).norm() > 0.0)) throw ArgumentError("route line of zero length");
  RouteElement e;
  e.kind = Kind::kLine;
  e.start = a;
  e.stop = b;
  return e;
}

RouteElement RouteElement::Arc(const Vec2& a, const Vec2& c, double sweep,
                               bool ccw) {
  const double r = (a - c).norm();
  if (!(r > 0.0)) throw ArgumentError("route arc of zero radius");
  if (!(sweep > 0.0 && sweep <= 2 * kPi + 1e-12)) {
    throw ArgumentError("route arc sweep " + std::to_string(sweep) +
                        " rad; expected in (0, 2 pi]");
  }
  RouteElement e;
  e.kind = Kind::kArc;
  e.start = a;
  e.centre = c;
  e.radius_m = r;
  e.counter_clockwise = ccw;
  e.sweep_rad = sweep;
  e.stop = e.PointAt(e.length_m());
  return e;
}

double RouteElement::length_m() const {
  return kind == Kind::kLine ? (stop - start).norm() : radius_m * sweep_rad;
}

Vec2 RouteElement::PointAt(double s) const {
  if (kind == Kind::kLine) {
    const Vec2 d = (stop - start) / (stop - start).norm();
    return start + s * d;
  }
  const double a0 = std::atan2(start.y() - centre.y(), start.x() - centre.x());
  const double a = a0 + (counter_clockwise ? 1.0 : -1.0) * s / radius_m;
  return centre + radius_m * Vec2(std::cos(a), std::sin(a));
}

double RouteElement::HeadingAt(double s) const {
  if (kind == Kind::kLine) {
    return std::atan2(stop.y() - start.y(), stop.x() - start.x());
  }
  const double a0 = std::atan2(start.y() - centre.y(), start.x() - centre.x());
  const double sign = counter_clockwise ? 1.0 : -1.0;
  const double a = a0 + sign * s / radius_m;
  return WrapToPi(a + sign * kPi / 2);
}

Route::Route(std::vector<RouteElement> elements) : elements_(std::move(elements)) {
  if (elements_.empty()) throw ArgumentError("a route needs at least one element");
  double s = 0.0;
  for (std::size_t i = 0; i < elements_.size(); ++i) {
    if (!(elements_[i].length_m() > 0.0)) {
      throw ArgumentError("route element " + std::to_string(i) + " has zero length");
    }
    if (i > 0 && (elements_[i].start - elements_[i - 1].stop).norm() > 1e-6) {
      throw ArgumentError("route element " + std::to_string(i) +
                          " does not start where element " +
                          std::to_string(i - 1) + " stops");
    }
    starts_.push_back(s);
    s += elements_[i].length_m();
  }
  length_m_ = s;
}

Route Route::FromWaypoints(const std::vector<Vec2>& w) {
  if (w.size() < 2) {
    throw ArgumentError("a route needs at least two waypoints, got " +
                        std::to_string(w.size()));
  }
  std::vector<RouteElement> e;
  for (std::size_t i = 0; i + 1 < w.size(); ++i) e.push_back(RouteElement::Line(w[i], w[i + 1]));
  return Route(std::move(e));
}

namespace {
// Projection onto one element: local arc length, signed lateral, distance.
struct Local {
  double s, lateral, dist;
};
Local ProjectElement(const RouteElement& e, const Vec2& p) {
  if (e.kind == RouteElement::Kind::kLine) {
    const SegmentProjection sp = ProjectOntoSegment(p, e.start, e.stop);
    return {sp.fraction * e.length_m(), sp.signed_m, sp.distance_m};
  }
  const Vec2 d = p - e.centre;
  const double a0 = std::atan2(e.start.y() - e.centre.y(), e.start.x() - e.centre.x());
  const double sign = e.counter_clockwise ? 1.0 : -1.0;
  double ang = sign * WrapToPi(std::atan2(d.y(), d.x()) - a0);
  if (ang < 0.0) ang += 2 * kPi;  // [0, 2 pi)
  // Clamp to the arc: past the stop, or before the start (choose the nearer).
  double s;
  if (ang <= e.sweep_rad) {
    s = ang * e.radius_m;
  } else {
    const double past = ang - e.sweep_rad, before = 2 * kPi - ang;
    s = past < before ? e.length_m() : 0.0;
  }
  const Vec2 q = e.PointAt(s);
  const double dist = (p - q).norm();
  // Left of a ccw arc is inside (towards the centre).
  const double inside = e.radius_m - d.norm();
  double lateral = dist;
  if (ang <= e.sweep_rad) {
    lateral = e.counter_clockwise ? inside : -inside;
  } else {
    const double h = e.HeadingAt(s);
    const double cross = std::cos(h) * (p - q).y() - std::sin(h) * (p - q).x();
    lateral = cross < 0 ? -dist : dist;
  }
  return {s, lateral, dist};
}
}  // namespace

RouteProjection Route::Project(const Vec2& p, std::size_t from,
                               std::size_t window) const {
  const std::size_t n = elements_.size();
  const std::size_t lo = from > 0 ? from - 1 : 0;
  const std::size_t hi = std::min(n - 1, from + window);
  RouteProjection best;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t i = lo; i <= hi; ++i) {
    const Local l = ProjectElement(elements_[i], p);
    if (l.dist < best_d) {
      best_d = l.dist;
      best.element = i;
      best.s_m = starts_[i] + l.s;
      best.lateral_m = l.lateral;
      best.heading_rad = elements_[i].HeadingAt(l.s);
      const RouteElement& e = elements_[i];
      best.curvature_1pm = e.kind == RouteElement::Kind::kLine
                               ? 0.0
                               : (e.counter_clockwise ? 1.0 : -1.0) / e.radius_m;
    }
  }
  return best;
}

std::size_t Route::ElementAt(double s) const {
  std::size_t i = 0;
  while (i + 1 < elements_.size() && starts_[i + 1] <= s) ++i;
  return i;
}

Vec2 Route::PointAt(double s) const {
  s = std::clamp(s, 0.0, length_m_);
  const std::size_t i = ElementAt(s);
  return elements_[i].PointAt(std::min(s - starts_[i], elements_[i].length_m()));
}

double Route::HeadingAt(double s) const {
  s = std::clamp(s, 0.0, length_m_);
  const std::size_t i = ElementAt(s);
  return elements_[i].HeadingAt(std::min(s - starts_[i], elements_[i].length_m()));
}

RouteProjection RouteFollower::Update(const Vec2& p) {
  const RouteProjection r = route_->Project(p, element_);
  element_ = r.element;
  return r;
}

}  // namespace furrow
