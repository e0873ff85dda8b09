#pragma once
/// @file
/// Run metrics: cross-track error statistics of the true path against the
/// planned route, and the trace of one row per logging period.

#include <cstddef>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include "furrow/control/route.h"
#include "furrow/core/geometry.h"
#include "furrow/core/time.h"
#include "furrow/sim/cosimulator.h"

namespace furrow {

/// Running statistics of |xte|: mean, root mean square and maximum over the
/// samples given (one per logging period).
struct XteStats {
  long samples = 0;
  double sum_abs_m = 0.0;
  double sum_sq_m2 = 0.0;
  double max_abs_m = 0.0;

  void Add(double xte_m);
  double mean_m() const { return samples > 0 ? sum_abs_m / static_cast<double>(samples) : 0.0; }
  double rms_m() const;
};

/// One row of the trace (SI units).
struct TraceRow {
  double t_s;
  double x_m;
  double y_m;
  double yaw_rad;
  double speed_mps;
  double steer_rad;
  double xte_m;          ///< Signed, + left of the route.
  double speed_cmd_mps;
  double steer_cmd_rad;
  double distance_m;
  long segment;          ///< Route segment the xte is measured against.
  double lateral_speed_mps;  ///< v (0 for kinematic models).
  double yaw_rate_radps;
  double roll_rad;
  double mass_kg;
  double payload_kg;
  double rear_left_wheel_rad;   ///< Rear wheel rotation angles.
  double rear_right_wheel_rad;
  double rear_left_radius_m;    ///< Rear effective rolling radii.
  double rear_right_radius_m;
};

/// Observer computing the cross-track error of the true reference point
/// against the route (by projection onto its elements, lines and arcs,
/// following progress; see RouteFollower), overall and per route element,
/// and recording a TraceRow per firing. Without a route (null) the xte
/// column is NaN. The trace is preallocated for `expected_rows` so the loop
/// does not allocate.
class TrackingRecorder final : public ObserverTask {
 public:
  TrackingRecorder(const Route* route, std::size_t expected_rows);
  void Observe(const Snapshot& s) override;

  const XteStats& xte() const { return stats_; }
  /// Cross-track statistics per route element.
  const std::vector<XteStats>& xte_per_element() const { return per_element_; }
  /// Moves the trace out (the recorder's is empty afterwards).
  std::vector<TraceRow> TakeTrace() { return std::move(trace_); }
  /// Distance travelled at the last sample, m.
  double distance_m() const { return distance_m_; }

 private:
  std::optional<RouteFollower> xte_;
  XteStats stats_;
  std::vector<XteStats> per_element_;
  std::vector<TraceRow> trace_;
  double distance_m_ = 0.0;
};

}  // namespace furrow
