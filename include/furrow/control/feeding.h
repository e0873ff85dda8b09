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
///
/// With feeding arms (FeedingParams::arms, from the vehicle's URDF) the
/// outlet is the forward kinematics of the arm's joint positions as the
/// joint encoders report them (Monitored::arm), and deploying and
/// retracting are motions of the joints, not fixed times:
///   - at the deploy stop, each arm that serves a row with portions solves
///     its inverse kinematics (SolveArmIk, closed form) for the outlet over
///     the row's placement line (row-frame d) at the row's outlet height,
///     from the estimated pose. An arm serves the row on the side where its
///     outlet is at q = 0 (y < 0: the right-hand row 0; y > 0: row 1).
///     A target out of reach is not clamped: that arm stays folded, its
///     row's portions are skipped, and a kArmUnreachable warning gives the
///     reach needed and the reach available;
///   - an arm deploys in two stages and retracts in the reverse order: a
///     prismatic arm first moves the joint whose axis is the more vertical
///     (lift, clearing the cage fronts), then the other (reach); a revolute
///     arm first unfolds the elbow (joint 2) with the upper arm upright,
///     then leans the shoulder (joint 1) out, or, with revolute_staged
///     false, moves both joints together. A stage ends when every
///     commanded joint is within joint_tolerance of its target by the
///     encoders;
///   - while feeding, the joints hold their targets; the outlet's row
///     coordinate, for each portion, is that of the arm serving the
///     portion's row, so that one pump feeds both rows in turn, one portion
///     at a time, in the order the outlets reach the placement areas
///     (FeedingParams::targets is in that order).

#include <array>
#include <string>
#include <vector>

#include "furrow/control/arm_ik.h"
#include "furrow/core/arm_chain.h"
#include "furrow/core/contract.h"
#include "furrow/core/geometry.h"
#include "furrow/core/health_warning.h"
#include "furrow/core/mission_report.h"

namespace furrow {

/// A cage's placement area and portion, in row coordinates.
struct FeedingTarget {
  double centre_s_m = 0.0;   ///< Centre of the placement area along the row.
  double portion_kg = 0.15;  ///< 0.08 to 0.3 kg.
  int row = 0;               ///< 0: the row right of the lane; 1: left.

  friend bool operator==(const FeedingTarget&, const FeedingTarget&) = default;
};

/// Where the outlet goes over a row's cages (with arms).
struct FeedingRowPlacement {
  double placement_d_m = -0.15;  ///< Row-frame d of the placement line.
  double outlet_z_m = 1.0;       ///< Outlet height above the ground.
  friend bool operator==(const FeedingRowPlacement&, const FeedingRowPlacement&) = default;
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
  /// Feeding arms (none: the fixed outlet_offset_m and the arm times
  /// above), at most two, where they are mounted, each row's placement,
  /// the revolute arms' elbow, and when a joint counts as arrived (m or
  /// rad, > 0).
  std::vector<ArmChain> arms;
  ArmMount arm_mount;
  std::array<FeedingRowPlacement, 2> rows{};
  ArmElbow elbow = ArmElbow::kUp;
  double joint_tolerance = 1e-3;
  bool revolute_staged = true;  ///< Revolute arms: elbow, then shoulder.

  friend bool operator==(const FeedingParams&, const FeedingParams&) = default;
};

/// The row (0 right, 1 left) an arm serves: the side of its outlet at
/// q = 0 (y < 0 right).
int ArmRow(const ArmChain& arm);

/// Where the outlet of `arm` at joint positions q is on the ground plane,
/// for the vehicle at `pose` (reference point, heading).
Vec2 ArmOutletXY(const ArmChain& arm, const ArmMount& mount, const ArmPositions& q,
                 const Pose2& pose);

/// The inverse kinematics of the deploy: the joint positions that put the
/// outlet of `arm` over row-frame d = `row.placement_d_m` at height
/// row.outlet_z_m, for the vehicle at `pose` on a row of direction
/// row_angle_rad through row_origin.
ArmIkSolution ArmDeployIk(const ArmChain& arm, const ArmMount& mount,
                          const FeedingRowPlacement& row, const Vec2& row_origin,
                          double row_angle_rad, const Pose2& pose, ArmElbow elbow);

/// The sequencer: it shapes the route tracker's command. While the vehicle
/// stands to deploy or retract, the steer demand is held at its value at
/// the stop.
class FeedingSequencer {
 public:
  explicit FeedingSequencer(const FeedingParams& params);

  /// One control step at t with the pose estimate and the tracker's
  /// command; writes the command to the plant (speed, steer, outflow).
  void Step(TimeNs t_ns, const Pose2& estimate, const Controlled& tracked,
            Controlled* out);
  /// As above, with the arms' joint encoders (needed with arms).
  void Step(TimeNs t_ns, const Pose2& estimate, const ArmMeasurement& arm,
            const Controlled& tracked, Controlled* out);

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
  /// Warnings raised (kArmUnreachable), in time order.
  const std::vector<HealthWarning>& warnings() const { return warnings_; }
  /// The joint targets of arm a while feeding (0 if it stays folded).
  const ArmPositions& arm_target(int a) const { return target_[static_cast<std::size_t>(a)]; }

 private:
  void StepPhases(TimeNs t, double dt, const Pose2& est, const Controlled& tracked,
                  Controlled* out);
  double TargetS(const Pose2& est, std::size_t k) const;
  void PlanDeploy(TimeNs t, const Pose2& est);
  bool Arrived() const;
  void WriteArms(Controlled* out) const;

  std::array<ArmPositions, 2> target_{ArmPositions::Zero(), ArmPositions::Zero()};
  std::array<ArmPositions, 2> command_{ArmPositions::Zero(), ArmPositions::Zero()};
  std::array<bool, 2> active_{false, false};
  std::array<int, 2> row_arm_{-1, -1};
  std::array<int, 2> first_joint_{0, 0};  // moves first on deploy; -1: both
  std::vector<bool> skip_;               // portions of an unreachable row
  int stage_ = 0;
  bool was_standing_ = false;
  double held_steer_rad_ = 0.0;
  bool arm_valid_ = false;
  ArmPositions q_meas_[2] = {ArmPositions::Zero(), ArmPositions::Zero()};
  std::vector<HealthWarning> warnings_;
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
