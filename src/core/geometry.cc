#include "furrow/core/geometry.h"

#include <algorithm>
#include <string>
#include <utility>

#include "furrow/core/error.h"

namespace furrow {

Polyline::Polyline(std::vector<Vec2> points) : points_(std::move(points)) {
  if (points_.size() < 2) {
    throw ArgumentError("a route needs at least two waypoints, got " +
                        std::to_string(points_.size()));
  }
  length_m_ = 0.0;
  for (std::size_t i = 0; i + 1 < points_.size(); ++i) {
    const double len = (points_[i + 1] - points_[i]).norm();
    if (!(len > 0.0)) {
      throw ArgumentError("route waypoints " + std::to_string(i) + " and " +
                          std::to_string(i + 1) + " coincide");
    }
    length_m_ += len;
  }
}

double CrossTrackTracker::Update(const Vec2& p, std::size_t* segment) {
  const auto& pts = route_->points();
  const std::size_t n = route_->num_segments();
  const std::size_t lo = index_ > 0 ? index_ - 1 : 0;
  const std::size_t hi = std::min(n - 1, index_ + window_);
  double best = 0.0;
  double best_abs = -1.0;
  std::size_t best_i = index_;
  for (std::size_t i = lo; i <= hi; ++i) {
    const SegmentProjection s = ProjectOntoSegment(p, pts[i], pts[i + 1]);
    if (best_abs < 0.0 || s.distance_m < best_abs) {
      best_abs = s.distance_m;
      best = s.signed_m;
      best_i = i;
    }
  }
  index_ = best_i;
  if (segment != nullptr) *segment = index_;
  return best;
}

}  // namespace furrow
