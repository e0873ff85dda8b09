#include "furrow/sim/metrics.h"

#include <cmath>
#include <limits>

namespace furrow {

void XteStats::Add(double xte_m) {
  const double a = std::fabs(xte_m);
  ++samples;
  sum_abs_m += a;
  sum_sq_m2 += a * a;
  if (a > max_abs_m) max_abs_m = a;
}

double XteStats::rms_m() const {
  return samples > 0 ? std::sqrt(sum_sq_m2 / static_cast<double>(samples))
                     : 0.0;
}

TrackingRecorder::TrackingRecorder(const Route* route,
                                   std::size_t expected_rows) {
  if (route != nullptr) {
    xte_.emplace(*route);
    per_element_.resize(route->elements().size());
  }
  trace_.reserve(expected_rows);
}

void TrackingRecorder::Observe(const Snapshot& s) {
  const PlantOutputs& y = *s.truth;
  std::size_t seg = 0;
  double e = std::numeric_limits<double>::quiet_NaN();
  if (xte_) {
    const RouteProjection pr = xte_->Update(Vec2(y.x_m, y.y_m));
    e = pr.lateral_m;
    seg = pr.element;
    stats_.Add(e);
    per_element_[seg].Add(e);
  }
  distance_m_ = y.distance_m;
  trace_.push_back(TraceRow{
      ToSeconds(s.t_ns), y.x_m, y.y_m, y.yaw_rad, y.speed_mps, y.steer_rad, e,
      s.controlled->speed_cmd_mps, s.controlled->steer_cmd_rad, y.distance_m,
      xte_ ? static_cast<long>(seg) : -1L, y.lateral_speed_mps,
      y.yaw_rate_radps, y.roll_rad, y.mass_kg, y.payload_kg,
      y.wheel_angle_rad[kRearLeft], y.wheel_angle_rad[kRearRight],
      y.wheel_radius_m[kRearLeft], y.wheel_radius_m[kRearRight]});
}

}  // namespace furrow
