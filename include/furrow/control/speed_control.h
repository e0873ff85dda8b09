#pragma once
/// @file
/// Speed control: a ramp towards a target speed within acceleration and
/// deceleration limits, and an adaptive speed schedule, a table from a
/// design parameter (the CG shift, say) to a speed, linearly interpolated
/// and held constant beyond its ends: what the ASuBot study produces.

#include <utility>
#include <vector>

namespace furrow {

/// Ramp: v_{k+1} = v_k + clamp(target - v_k, -a_dec T, a_acc T).
class SpeedRamp {
 public:
  /// Throws ArgumentError unless both limits are > 0.
  SpeedRamp(double max_accel_mps2, double max_decel_mps2);
  /// One step of dt_s towards target; returns the new command.
  double Step(double target_mps, double dt_s);
  double speed() const { return v_; }
  void Reset(double v) { v_ = v; }

 private:
  double acc_, dec_, v_ = 0.0;
};

/// Speed as a piecewise-linear function of a design parameter.
class SpeedSchedule {
 public:
  /// Points (parameter, speed > 0) with strictly increasing parameters, >= 1;
  /// throws ArgumentError otherwise.
  explicit SpeedSchedule(std::vector<std::pair<double, double>> table);
  /// The interpolated speed at x.
  double At(double x) const;
  const std::vector<std::pair<double, double>>& table() const { return t_; }

 private:
  std::vector<std::pair<double, double>> t_;
};

}  // namespace furrow
