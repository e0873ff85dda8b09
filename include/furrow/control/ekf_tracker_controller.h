#pragma once
/// @file
/// The deployable localisation-and-tracking controller: an EKF (estimation/
/// ekf_localizer.h) fed by the contract's monitored sensor values, and the
/// method-1 heading-error tracker steering on the EKF's estimate instead of
/// a pose sensor. Everything it knows of the world is its own map (the tag,
/// landmark and wall positions it was configured with).
///
/// At each control step t:
///  1. Prediction over t - t_prev with the speed from the rear encoders,
///     u = (2 pi R / G_o) (dn_L + dn_R) / 2 / dt (R the wheel radius it
///     assumes), and the latest IMU yaw rate.
///  2. Corrections from what arrived since the last step: vision landmarks
///     with known ids (range, bearing) and the side wall (distance, angle);
///     tag edges of known tags, each placing the tag at the zone's front
///     (entering while driving forward) or rear (leaving) edge on the
///     reader's axis, moved back by the distance driven since the edge
///     (u (t - t_edge)), with half_width / sqrt(3) (a uniform spread across
///     the zone) as the lateral uncertainty; GNSS fixes.
///  3. The tracker's step with the estimate as its pose.

#include <cstdint>
#include <vector>

#include "furrow/control/heading_error_tracker.h"
#include "furrow/core/contract.h"
#include "furrow/core/mission_report.h"
#include "furrow/estimation/ekf_localizer.h"
#include "furrow/estimation/reader_health.h"
#include "furrow/estimation/wheel_radius_estimator.h"

namespace furrow {

/// A tag reader as the controller knows it.
struct ReaderConfig {
  Vec2 offset_m{0.0, 0.0};     ///< Zone centre, body frame.
  double half_length_m = 0.05; ///< Zone half extent along the body x.
  double half_width_m = 0.10;  ///< Zone half extent across.

  friend bool operator==(const ReaderConfig&, const ReaderConfig&) = default;
};

/// A known point (tag or landmark) with its id.
struct MapPoint {
  int id = 0;
  Vec2 position{0.0, 0.0};

  friend bool operator==(const MapPoint&, const MapPoint&) = default;
};

/// A known wall line.
struct MapWall {
  Vec2 a{0.0, 0.0};
  double angle_rad = 0.0;

  friend bool operator==(const MapWall&, const MapWall&) = default;
};

/// Configuration of EkfTrackerController.
struct EkfTrackerConfig {
  RadiusMode radius_mode = RadiusMode::kStatic;
  /// Pre-calibration: (payload kg, radius m) rows, and the table's error
  /// (added to every value it gives).
  std::vector<std::pair<double, double>> precalibration;
  double precalibration_error_m = 0.0;
  double initial_payload_kg = 0.0;  ///< What the controller believes it carries.
  /// Dual tag: readers 0 (ahead) and 1 (behind) form the pair.
  WheelRadiusOptions dual_tag;
  /// Reader health monitoring (on when there are tag readers).
  HealthParams health;
  EkfOptions ekf;
  Pose2 initial_pose;                 ///< Where the robot believes it starts.
  double initial_position_sigma_m = 0.1;
  double initial_yaw_sigma_rad = 0.05;
  double wheel_radius_m = 0.2;        ///< Radius the odometry assumes.
  int counts_per_revolution = 1024;   ///< G_o.
  Vec2 camera_offset_m{0.3, 0.0};
  double range_sigma_m = 0.03, bearing_sigma_rad = 0.02;
  double wall_distance_sigma_m = 0.02, wall_angle_sigma_rad = 0.02;
  std::vector<ReaderConfig> readers;
  double tag_along_sigma_m = 0.02;
  Vec2 gnss_antenna_offset_m{0.0, 0.0};
  double gnss_sigma_m = 0.03;
  std::vector<MapPoint> tags, landmarks;
  std::vector<MapWall> walls;
  bool use_vision = true, use_tags = true, use_gnss = true;

  friend bool operator==(const EkfTrackerConfig&, const EkfTrackerConfig&) = default;
};

class EkfTrackerController {
 public:
  EkfTrackerController(const EkfTrackerConfig& config,
                       const HeadingErrorTrackerParams& tracker,
                       std::vector<Vec2> waypoints);

  /// One control step at t (see the file comment).
  void Step(TimeNs t_ns, const Monitored& m, Controlled* out);

  bool done() const { return tracker_.done(); }
  Pose2 estimate() const { return ekf_.pose(); }
  /// The radius the odometry uses now.
  double wheel_radius_m() const { return radius_m_; }
  /// The dual-tag estimate in use: the estimator's window fit predicted at
  /// the payload booked at the last step (WheelRadiusEstimator::Predict),
  /// with its sigma; not valid before the first pass or in other modes.
  const RadiusEstimate& radius_estimate() const { return prediction_; }
  /// The payload the controller believes it carries (for pre-calibration,
  /// and booked at each tag edge for the dual-tag load model).
  void set_payload_kg(double kg) { payload_kg_ = kg; }
  const EkfLocalizer& ekf() const { return ekf_; }
  const EkfTrackerStats& stats() const { return stats_; }
  const std::vector<HealthWarning>& warnings() const { return health_.warnings(); }

 private:
  void UpdateRadius(const Monitored& m);

  EkfTrackerConfig c_;
  EkfLocalizer ekf_;
  WheelRadiusEstimator dual_;
  RadiusEstimate prediction_;  // dual_'s fit at payload_kg_
  ReaderHealth health_;
  long health_tags_read_ = 0;
  double radius_m_ = 0.0;
  double payload_kg_ = 0.0;
  struct PassEdges {
    int tag_id = -1;
    int have = 0;  // bit mask: A_in 1, A_out 2, B_in 4, B_out 8
    TagPass pass;
  };
  std::vector<PassEdges> passes_;  // a few tags in flight
  HeadingErrorTracker tracker_;
  EkfTrackerStats stats_;
  bool started_ = false;
  TimeNs t_prev_ = 0;
  std::int64_t count_l_ = 0, count_r_ = 0;
  long vision_seq_ = 0, gnss_seq_ = 0, tags_read_ = 0, radius_tags_read_ = 0;
  double speed_mps_ = 0.0;
  Monitored est_;  // the tracker's view: the estimate as its pose
};

}  // namespace furrow
