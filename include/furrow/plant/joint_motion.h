#pragma once
/// @file
/// The motion of one arm joint following its command: the time-optimal
/// trapezoidal profile from the joint's position and velocity to the
/// commanded position at rest, with |velocity| <= v_max and
/// |acceleration| <= a_max.
///
/// With the target ahead (distance D > 0 after flipping signs so that it
/// is), starting velocity v0 and limits v_max, a_max:
///   - if v0 > 0 and the stopping distance v0^2 / (2 a_max) exceeds D, the
///     joint brakes to rest at a_max first, past the target, then moves
///     back as from rest;
///   - else it accelerates (or, above v_max, brakes) to the peak velocity
///     v_p = min(v_max, sqrt(a_max D + v0^2 / 2)), cruises at v_max if the
///     peak is v_max, and brakes at a_max to rest at the target.
/// Each phase has constant acceleration, so the state at any time is in
/// closed form (q = q_i + v_i t + a t^2 / 2 within a phase): the plant reads
/// it at any instant, exactly, without integrating it.

#include <array>
#include <cmath>
#include <cstddef>

namespace furrow {

/// One joint's state: position, velocity and acceleration (m or rad).
struct JointState {
  double q = 0.0;  ///< Position.
  double v = 0.0;  ///< Velocity, per second.
  double a = 0.0;  ///< Acceleration, per s^2.
};

/// A joint following its last command with a trapezoidal profile.
class TrapezoidalMotion {
 public:
  /// A joint at rest at `q0` with the given limits (both > 0).
  TrapezoidalMotion(double q0, double v_max, double a_max)
      : v_max_(v_max), a_max_(a_max), start_q_(q0), target_(q0) {}

  /// A new command at time t_s: the joint goes from its state at t_s to
  /// `target` at rest.
  void Command(double t_s, double target) {
    const JointState s = At(t_s);
    Plan(t_s, s.q, s.v, target);
  }

  /// The state at time t_s (>= the last command's time; before it, the
  /// state at the command).
  JointState At(double t_s) const {
    double t = t_s - start_t_;
    double q = start_q_, v = start_v_;
    for (int i = 0; i < phases_; ++i) {
      const Phase& p = phase_[static_cast<std::size_t>(i)];
      if (t <= p.duration_s) {
        return {q + v * t + 0.5 * p.accel * t * t, v + p.accel * t, p.accel};
      }
      q += v * p.duration_s + 0.5 * p.accel * p.duration_s * p.duration_s;
      v += p.accel * p.duration_s;
      t -= p.duration_s;
    }
    return {target_, 0.0, 0.0};
  }

  /// The time at which the joint is at rest at its target.
  double ArrivalTime() const {
    double t = start_t_;
    for (int i = 0; i < phases_; ++i) t += phase_[static_cast<std::size_t>(i)].duration_s;
    return t;
  }
  /// The commanded position.
  double target() const { return target_; }

 private:
  struct Phase {
    double accel = 0.0;
    double duration_s = 0.0;
  };

  void Add(double accel, double duration_s) {
    if (duration_s > 0.0) phase_[static_cast<std::size_t>(phases_++)] = {accel, duration_s};
  }

  void Plan(double t_s, double q0, double v0, double target) {
    start_t_ = t_s;
    start_q_ = q0;
    start_v_ = v0;
    target_ = target;
    phases_ = 0;
    const double a = a_max_, vm = v_max_;
    // Signs flipped so that the target is ahead (or here).
    const double s = target >= q0 ? 1.0 : -1.0;
    double d = s * (target - q0);
    double v = s * v0;
    if (v > 0.0 && v * v / (2.0 * a) > d) {
      // Brake to rest past the target, then come back from rest.
      Add(-s * a, v / a);
      const double over = v * v / (2.0 * a) - d;
      PlanFromRest(-s, over);
      return;
    }
    const double vp = std::fmin(vm, std::sqrt(a * d + 0.5 * v * v));
    if (v > vm) {
      Add(-s * a, (v - vm) / a);
    } else {
      Add(s * a, (vp - v) / a);
    }
    // Displacement while reaching the peak: speeding up to it, or braking
    // down to it from above v_max.
    const double accel_d = v > vm ? (v * v - vm * vm) / (2.0 * a) : (vp * vp - v * v) / (2.0 * a);
    const double brake_d = vp * vp / (2.0 * a);
    const double cruise_d = d - accel_d - brake_d;
    if (cruise_d > 0.0 && vp > 0.0) Add(0.0, cruise_d / vp);
    Add(-s * a, vp / a);
  }

  // From rest, a distance d >= 0 in direction s.
  void PlanFromRest(double s, double d) {
    const double a = a_max_, vm = v_max_;
    const double vp = std::fmin(vm, std::sqrt(a * d));
    Add(s * a, vp / a);
    const double cruise_d = d - vp * vp / a;
    if (cruise_d > 0.0 && vp > 0.0) Add(0.0, cruise_d / vp);
    Add(-s * a, vp / a);
  }

  double v_max_, a_max_;
  double start_t_ = 0.0, start_q_ = 0.0, start_v_ = 0.0, target_ = 0.0;
  std::array<Phase, 4> phase_{};
  int phases_ = 0;
};

}  // namespace furrow
