#pragma once
/// @file
/// Model validation: the simulated trace compared with a recorded path (for
/// example from RTK-GNSS) at the recorded times.

#include <vector>

#include "furrow/sim/metrics.h"

namespace furrow {

/// A recorded path, e.g. from RTK-GNSS, in the simulation's world frame (m,
/// rad). Contract: t_s, x_m and y_m have the same length; t_s is strictly
/// increasing; yaw_rad is empty (no heading recorded) or as long as t_s.
struct RecordedPath {
  std::vector<double> t_s;      ///< Time of each fix, s.
  std::vector<double> x_m;      ///< Position x of each fix, m.
  std::vector<double> y_m;      ///< Position y of each fix, m.
  std::vector<double> yaw_rad;  ///< Heading of each fix; empty if none.
};

/// Model-versus-recording error. For each recorded time t_k inside the
/// simulated span [trace.front().t_s, trace.back().t_s] (ends included), the
/// simulated position p_sim(t_k) is linearly interpolated between the two
/// trace rows around t_k and
///   e_k = |p_sim(t_k) - p_rec,k|   (Euclidean, m);
/// mean = sum(e_k)/n, rms = sqrt(sum(e_k^2)/n), max = max(e_k) over the n
/// compared points. All statistics are 0 when n == 0.
struct PathComparison {
  long samples = 0;                    ///< Recorded points compared (n).
  long skipped = 0;                    ///< Recorded points outside the span.
  double mean_position_error_m = 0.0;  ///< sum(e_k)/n, m.
  double rms_position_error_m = 0.0;   ///< sqrt(sum(e_k^2)/n), m.
  double max_position_error_m = 0.0;   ///< max(e_k), m.
  double max_error_time_s = 0.0;       ///< First recorded t_k with e_k = max.
  /// True if the recording has heading and at least one point was compared.
  bool has_heading = false;
  /// WrapToPi(yaw_sim(t_last) - yaw_rec,last) at the last compared point, in
  /// (-pi, pi]; 0 unless has_heading.
  double final_heading_error_rad = 0.0;
};

/// Compares a simulated trace with a recorded path (see PathComparison for
/// the equations). Simulated yaw is interpolated on the unwrapped angle:
/// between rows i and i+1, yaw = yaw_i + a * WrapToPi(yaw_{i+1} - yaw_i),
/// a = (t - t_i) / (t_{i+1} - t_i), so a heading crossing +-pi between two
/// rows is interpolated the short way round. An empty recording gives
/// samples = 0.
///
/// Throws ArgumentError (furrow/core/error.h), with the offending index and
/// values, if the trace is empty, trace or recorded times are not strictly
/// increasing (or not finite), or the recorded arrays differ in length.
PathComparison ComparePaths(const std::vector<TraceRow>& trace,
                            const RecordedPath& recorded);

}  // namespace furrow
