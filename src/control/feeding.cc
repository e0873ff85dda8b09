#include "furrow/control/feeding.h"

#include <algorithm>
#include <cmath>

#include "furrow/core/error.h"

namespace furrow {

FeedingSequencer::FeedingSequencer(const FeedingParams& p) : p_(p) {
  if (!(p.dispense_rate_kgps > 0.0)) throw ArgumentError("feeding: dispense_rate_kgps must be > 0");
  if (!(p.feeding_speed_mps > 0.0)) throw ArgumentError("feeding: feeding_speed_mps must be > 0");
  if (!(p.arm_deploy_time_ns >= 0) || !(p.arm_retract_time_ns >= 0))
    throw ArgumentError("feeding: arm times must be >= 0");
  for (std::size_t i = 0; i < p.targets.size(); ++i) {
    const double m = p.targets[i].portion_kg;
    if (!(m >= 0.08 && m <= 0.3))
      throw ArgumentError("feeding: portion " + std::to_string(i) + " of " +
                          std::to_string(m) + " kg; expected 0.08 to 0.3 kg");
  }
}

double FeedingSequencer::OutletS(const Pose2& q) const {
  const double c = std::cos(q.yaw_rad), s = std::sin(q.yaw_rad);
  const Vec2 o(q.x_m + c * p_.outlet_offset_m.x() - s * p_.outlet_offset_m.y(),
               q.y_m + s * p_.outlet_offset_m.x() + c * p_.outlet_offset_m.y());
  return (o - p_.row_origin).dot(Vec2(std::cos(p_.row_angle_rad), std::sin(p_.row_angle_rad)));
}

void FeedingSequencer::Hold(TimeNs t) {
  if (!started_) return;
  if (phase_ == FeedingPhase::kFeeding && dispensing_) {
    dispensed_kg_ += rate_prev_ * ToSeconds(t - last_t_);
  }
  rate_prev_ = 0.0;
  last_t_ = t;
}

void FeedingSequencer::Step(TimeNs t, const Pose2& est, const Controlled& tracked,
                            Controlled* out) {
  if (!started_) {
    started_ = true;
    last_t_ = t;
  }
  const double dt = ToSeconds(t - last_t_);
  last_t_ = t;
  *out = tracked;
  out->dispense_rate_kgps = 0.0;
  double portion_rate = 0.0;
  const double s = OutletS(est);
  switch (phase_) {
    case FeedingPhase::kApproach:
      if (s >= p_.entry_s_m) {
        phase_ = FeedingPhase::kDeploying;
        phase_start_ = t;
        out->speed_cmd_mps = 0.0;
      }
      break;
    case FeedingPhase::kDeploying:
      out->speed_cmd_mps = 0.0;
      if (t - phase_start_ >= p_.arm_deploy_time_ns) phase_ = FeedingPhase::kFeeding;
      break;
    case FeedingPhase::kFeeding: {
      out->speed_cmd_mps = std::min(tracked.speed_cmd_mps, p_.feeding_speed_mps);
      if (dispensing_) dispensed_kg_ += rate_prev_ * dt;
      if (next_ < p_.targets.size()) {
        const FeedingTarget& tg = p_.targets[next_];
        if (dispensing_ && dispensed_kg_ >= tg.portion_kg - 1e-12) {
          dispensing_ = false;
          dispensed_kg_ = 0.0;
          ++next_;
        } else if (!dispensing_) {
          const double flow_s = tg.portion_kg / p_.dispense_rate_kgps;
          const double lead = 0.5 * out->speed_cmd_mps * flow_s;
          if (s >= tg.centre_s_m - lead) dispensing_ = true;
        }
        if (dispensing_) {
          // Flow at q; the last step of a portion (of the control period,
          // taken as the last step's length) flows only what remains.
          const double rest = p_.targets[next_].portion_kg - dispensed_kg_;
          const double step = dt > 0.0 ? dt : 0.05;
          out->dispense_rate_kgps = std::min(p_.dispense_rate_kgps, rest / step);
        }
      }
      portion_rate = out->dispense_rate_kgps;
      out->dispense_rate_kgps += p_.bulk_rate_kgps;
      if (next_ >= p_.targets.size() && s >= p_.exit_s_m) {
        phase_ = FeedingPhase::kRetracting;
        phase_start_ = t;
        out->speed_cmd_mps = 0.0;
        out->dispense_rate_kgps = 0.0;  // the outlet closes at the exit
        portion_rate = 0.0;
      }
      break;
    }
    case FeedingPhase::kRetracting:
      out->speed_cmd_mps = 0.0;
      if (t - phase_start_ >= p_.arm_retract_time_ns) phase_ = FeedingPhase::kDone;
      break;
    case FeedingPhase::kDone:
      break;
  }
  rate_prev_ = portion_rate;
}

}  // namespace furrow
