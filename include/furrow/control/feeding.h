#pragma once
/// @file
/// The mink-feeding sequence (thesis ch. 2, "Animal Feeding System"), on
/// the vehicle's own position estimate:
///   approach -> stop and deploy the feeding arm (deploy time) -> drive
///   along the cage row at no more than the feeding speed, dispensing each
///   cage's portion when the outlet is over the cage's placement area ->
///   stop and retract the arm at the row's exit -> done (the route goes on).
/// A portion of m kg flows at q kg/s for m / q seconds; it starts when the
/// estimated outlet position along the row reaches the placement centre
/// minus half the distance driven while it flows, so that it is centred on
/// the area. Positions along the row are s = (p - origin) . (cos a, sin a).

#include <vector>

#include "furrow/core/contract.h"
#include "furrow/core/geometry.h"
#include "furrow/core/mission_report.h"

namespace furrow {

/// A cage's placement area and portion, in row coordinates.
struct FeedingTarget {
  double centre_s_m = 0.0;   ///< Centre of the placement area along the row.
  double portion_kg = 0.15;  ///< 0.08 to 0.3 kg.

  friend bool operator==(const FeedingTarget&, const FeedingTarget&) = default;
};

/// Configuration of the feeding sequence.
struct FeedingParams {
  Vec2 row_origin{0.0, 0.0};
  double row_angle_rad = 0.0;
  std::vector<FeedingTarget> targets;  ///< In driving order.
  double entry_s_m = -1.0;             ///< Stop to deploy here (outlet s).
  double exit_s_m = 21.0;              ///< Stop to retract here.
  Vec2 outlet_offset_m{0.0, -0.8};     ///< Outlet in the body frame.
  double feeding_speed_mps = 0.25;     ///< Speed cap along the row.
  double dispense_rate_kgps = 1.0;     ///< q, > 0.
  TimeNs arm_deploy_time_ns = 3 * kNsPerSec;   ///< Deploying, >= 0.
  TimeNs arm_retract_time_ns = 3 * kNsPerSec;  ///< Retracting, >= 0.
  /// Bulk discharge along the row (kg/s, 0 for none): a continuous outflow
  /// while feeding, beside the portions (a feed wagon unloading along a
  /// feed fence; here it drains the tank so that the load, and with it the
  /// tyres' rolling radius, changes during the run).
  double bulk_rate_kgps = 0.0;

  friend bool operator==(const FeedingParams&, const FeedingParams&) = default;
};

/// The sequencer: it shapes the route tracker's command.
class FeedingSequencer {
 public:
  explicit FeedingSequencer(const FeedingParams& params);

  /// One control step at t with the pose estimate and the tracker's
  /// command; writes the command to the plant (speed, steer, outflow).
  void Step(TimeNs t_ns, const Pose2& estimate, const Controlled& tracked,
            Controlled* out);

  /// The vehicle is held at t with the outlet closed (a watchdog's safe
  /// stop, not this sequencer's command): the portion in flow counts what
  /// flowed up to t, and nothing flows until the next Step().
  void Hold(TimeNs t_ns);

  FeedingPhase phase() const { return phase_; }
  /// Index of the next cage to feed (== targets.size() when all are fed).
  std::size_t next_target() const { return next_; }
  /// Row coordinate of the outlet for a pose.
  double OutletS(const Pose2& pose) const;
  bool arm_deployed() const {
    return phase_ == FeedingPhase::kFeeding || phase_ == FeedingPhase::kRetracting;
  }

 private:
  FeedingParams p_;
  FeedingPhase phase_ = FeedingPhase::kApproach;
  TimeNs phase_start_ = 0;
  std::size_t next_ = 0;
  bool dispensing_ = false;
  double dispensed_kg_ = 0.0;
  double rate_prev_ = 0.0;
  TimeNs last_t_ = 0;
  bool started_ = false;
};

}  // namespace furrow
