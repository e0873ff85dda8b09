#pragma once
/// @file
/// What a mission controller reports of itself after a step (its estimate,
/// wheel radius and feeding progress), with the small enums and counters it
/// holds. Plain data in core, so that the controller (control/) fills it and
/// the LCM layer (lcm/contract_messages.h) carries it as estimator_state_t
/// without a mirror struct.

#include <cstddef>

#include "furrow/core/geometry.h"

namespace furrow {

/// Where the odometry's wheel radius comes from (the thesis' study). The
/// order is estimator_state_t::RADIUS_*'s.
enum class RadiusMode {
  kStatic,          ///< A fixed radius (e.g. the mean of empty and full).
  kPreCalibration,  ///< A table of radius by payload, plus its stated error.
  kDualTag,         ///< The dual-tag-reader estimate, once there is one.
  kEstimator,       ///< The vision-based estimate (Monitored::radius), the
                    ///< last one received (before the feeding area).
};

/// Phase of the feeding sequence (control/feeding.h). The order is
/// estimator_state_t::FEEDING_*'s.
enum class FeedingPhase { kApproach, kDeploying, kFeeding, kRetracting, kDone };

/// Counters of the corrections applied and rejected.
struct EkfTrackerStats {
  long predictions = 0;       ///< Prediction steps.
  long landmark_updates = 0,  ///< Vision landmark corrections,
      wall_updates = 0,       ///< side wall corrections,
      tag_updates = 0,        ///< tag edge corrections,
      gnss_updates = 0;       ///< GNSS fix corrections.
  long rejected = 0;          ///< Measurements rejected by the gate.
  friend bool operator==(const EkfTrackerStats&,
                         const EkfTrackerStats&) = default;
};

/// What a mission controller reports of itself after a step, for metrics
/// and monitoring (plain data, no allocation to copy).
struct MissionReport {
  bool has_estimate = false;  ///< kEkfHeadingError: the fields below hold.
  Pose2 estimate;             ///< EKF pose of the reference point.
  double var_x_m2 = 0.0, var_y_m2 = 0.0, var_yaw_rad2 = 0.0, cov_xy_m2 = 0.0;
  double wheel_radius_m = 0.0;        ///< Radius the odometry uses now.
  double wheel_radius_sigma_m = 0.0;  ///< Dual-tag estimate's sigma.
  int radius_passes = 0;              ///< Dual-tag passes used.
  RadiusMode radius_mode = RadiusMode::kStatic;  ///< The radius' source.
  EkfTrackerStats stats;              ///< Corrections applied, rejected.
  bool has_feeding = false;           ///< The feeding fields below hold.
  FeedingPhase feeding_phase = FeedingPhase::kApproach;  ///< Its phase.
  std::size_t next_target = 0;        ///< Next cage to feed.
  friend bool operator==(const MissionReport&, const MissionReport&) = default;
};

}  // namespace furrow
