#include "furrow/sim/metrics.h"

#include <cmath>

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

TrackingRecorder::TrackingRecorder(const Polyline& route,
                                   std::size_t expected_rows)
    : xte_(route) {
  trace_.reserve(expected_rows);
}

void TrackingRecorder::Observe(const Snapshot& s) {
  const PlantOutputs& y = *s.truth;
  std::size_t seg = 0;
  const double e = xte_.Update(Vec2(y.x_m, y.y_m), &seg);
  stats_.Add(e);
  distance_m_ = y.distance_m;
  trace_.push_back(TraceRow{ToSeconds(s.t_ns), y.x_m, y.y_m, y.yaw_rad,
                            y.speed_mps, y.steer_rad, e,
                            s.controlled->speed_cmd_mps,
                            s.controlled->steer_cmd_rad, y.distance_m,
                            static_cast<long>(seg)});
}

}  // namespace furrow
