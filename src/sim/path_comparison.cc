#include "furrow/sim/path_comparison.h"

#include <cmath>
#include <cstddef>
#include <sstream>
#include <string>

#include "furrow/core/angles.h"
#include "furrow/core/error.h"

namespace furrow {
namespace {

std::string Num(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

/// Throws unless times[i] is finite and times[i] > times[i-1] for all i.
template <typename TimeAt>
void CheckIncreasing(const char* what, std::size_t n, TimeAt time_at) {
  for (std::size_t i = 0; i < n; ++i) {
    const double t = time_at(i);
    if (!std::isfinite(t)) {
      throw ArgumentError(std::string("ComparePaths: ") + what + " time [" +
                          std::to_string(i) + "] = " + Num(t) +
                          " is not finite");
    }
    if (i > 0 && !(t > time_at(i - 1))) {
      throw ArgumentError(std::string("ComparePaths: ") + what +
                          " times are not strictly increasing: [" +
                          std::to_string(i) + "] = " + Num(t) + " after [" +
                          std::to_string(i - 1) + "] = " +
                          Num(time_at(i - 1)));
    }
  }
}

}  // namespace

PathComparison ComparePaths(const std::vector<TraceRow>& trace,
                            const RecordedPath& recorded) {
  if (trace.empty()) throw ArgumentError("ComparePaths: the trace is empty");
  const std::size_t n = recorded.t_s.size();
  if (recorded.x_m.size() != n || recorded.y_m.size() != n ||
      (!recorded.yaw_rad.empty() && recorded.yaw_rad.size() != n)) {
    throw ArgumentError(
        "ComparePaths: recorded arrays differ in length: t_s " +
        std::to_string(n) + ", x_m " + std::to_string(recorded.x_m.size()) +
        ", y_m " + std::to_string(recorded.y_m.size()) + ", yaw_rad " +
        std::to_string(recorded.yaw_rad.size()) + " (expected " +
        std::to_string(n) + " or 0)");
  }
  CheckIncreasing("trace", trace.size(),
                  [&](std::size_t i) { return trace[i].t_s; });
  CheckIncreasing("recorded", n,
                  [&](std::size_t i) { return recorded.t_s[i]; });

  PathComparison out;
  const bool heading = !recorded.yaw_rad.empty();
  const double t_begin = trace.front().t_s;
  const double t_end = trace.back().t_s;
  double sum = 0.0;
  double sum_sq = 0.0;
  std::size_t j = 0;  // first trace row with t_s >= the current recorded t
  for (std::size_t k = 0; k < n; ++k) {
    const double t = recorded.t_s[k];
    if (t < t_begin || t > t_end) {
      ++out.skipped;
      continue;
    }
    while (trace[j].t_s < t) ++j;  // stops at the last row since t <= t_end
    double x = trace[j].x_m;
    double y = trace[j].y_m;
    double yaw = trace[j].yaw_rad;
    if (trace[j].t_s > t) {  // then j > 0 and trace[j-1].t_s < t
      const TraceRow& a = trace[j - 1];
      const TraceRow& b = trace[j];
      const double s = (t - a.t_s) / (b.t_s - a.t_s);
      x = a.x_m + s * (b.x_m - a.x_m);
      y = a.y_m + s * (b.y_m - a.y_m);
      yaw = a.yaw_rad + s * WrapToPi(b.yaw_rad - a.yaw_rad);
    }
    const double e = std::hypot(x - recorded.x_m[k], y - recorded.y_m[k]);
    sum += e;
    sum_sq += e * e;
    if (out.samples == 0 || e > out.max_position_error_m) {
      out.max_position_error_m = e;
      out.max_error_time_s = t;
    }
    ++out.samples;
    if (heading) {
      out.has_heading = true;
      out.final_heading_error_rad = WrapToPi(yaw - recorded.yaw_rad[k]);
    }
  }
  if (out.samples > 0) {
    const double count = static_cast<double>(out.samples);
    out.mean_position_error_m = sum / count;
    out.rms_position_error_m = std::sqrt(sum_sq / count);
  }
  return out;
}

}  // namespace furrow
