#include "furrow/control/speed_control.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "furrow/core/error.h"

namespace furrow {

SpeedRamp::SpeedRamp(double a, double d) : acc_(a), dec_(d) {
  if (!(a > 0.0) || !(d > 0.0)) {
    throw ArgumentError("speed ramp: acceleration limits must be > 0");
  }
}

double SpeedRamp::Step(double target, double dt) {
  const double dv = std::clamp(target - v_, -dec_ * dt, acc_ * dt);
  v_ += dv;
  return v_;
}

SpeedSchedule::SpeedSchedule(std::vector<std::pair<double, double>> t)
    : t_(std::move(t)) {
  if (t_.empty()) throw ArgumentError("speed schedule: the table is empty");
  for (std::size_t i = 0; i < t_.size(); ++i) {
    if (!std::isfinite(t_[i].first) || !(t_[i].second > 0.0)) {
      throw ArgumentError("speed schedule: entry " + std::to_string(i) +
                          " needs a finite parameter and a speed > 0");
    }
    if (i > 0 && !(t_[i].first > t_[i - 1].first)) {
      throw ArgumentError("speed schedule: parameters must increase (entry " +
                          std::to_string(i) + ")");
    }
  }
}

double SpeedSchedule::At(double x) const {
  if (x <= t_.front().first) return t_.front().second;
  if (x >= t_.back().first) return t_.back().second;
  std::size_t i = 1;
  while (t_[i].first < x) ++i;
  const auto& a = t_[i - 1];
  const auto& b = t_[i];
  return a.second + (b.second - a.second) * (x - a.first) / (b.first - a.first);
}

}  // namespace furrow
