#include "furrow/control/ekf_tracker_controller.h"

#include <cmath>
#include <utility>

#include "furrow/core/angles.h"

namespace furrow {

EkfTrackerController::EkfTrackerController(const EkfTrackerConfig& config,
                                           const HeadingErrorTrackerParams& tp,
                                           std::vector<Vec2> waypoints)
    : c_(config), ekf_(config.ekf), tracker_(tp, std::move(waypoints)) {}

void EkfTrackerController::Step(TimeNs t, const Monitored& m, Controlled* out) {
  if (!started_) {
    started_ = true;
    t_prev_ = t;
    const double sp = c_.initial_position_sigma_m, sy = c_.initial_yaw_sigma_rad;
    ekf_.Reset(EkfLocalizer::State(c_.initial_pose.x_m, c_.initial_pose.y_m,
                                   c_.initial_pose.yaw_rad),
               Eigen::Vector3d(sp * sp, sp * sp, sy * sy).asDiagonal());
    count_l_ = m.encoders.rear_left_count;
    count_r_ = m.encoders.rear_right_count;
    vision_seq_ = m.vision.seq;
    gnss_seq_ = m.gnss.seq;
    tags_read_ = m.tags.total;
  }
  // 1. Prediction from odometry and the gyro.
  const double dt = ToSeconds(t - t_prev_);
  if (dt > 0.0) {
    const double per_count =
        2.0 * kPi * c_.wheel_radius_m / c_.counts_per_revolution;
    const double dist =
        per_count * 0.5 *
        static_cast<double>((m.encoders.rear_left_count - count_l_) +
                            (m.encoders.rear_right_count - count_r_));
    count_l_ = m.encoders.rear_left_count;
    count_r_ = m.encoders.rear_right_count;
    speed_mps_ = dist / dt;
    const double w = m.imu.valid ? m.imu.yaw_rate_radps : 0.0;
    ekf_.Predict(speed_mps_, w, dt);
    ++stats_.predictions;
  }
  t_prev_ = t;
  auto count = [this](const EkfUpdate& u, long* n) {
    if (u.accepted) {
      ++*n;
    } else {
      ++stats_.rejected;
    }
  };
  // 2. Corrections.
  if (c_.use_vision && m.vision.valid && m.vision.seq != vision_seq_) {
    vision_seq_ = m.vision.seq;
    for (int i = 0; i < m.vision.count; ++i) {
      const LandmarkObservation& o = m.vision.landmarks[static_cast<std::size_t>(i)];
      for (const MapPoint& l : c_.landmarks) {
        if (l.id != o.id) continue;
        count(ekf_.UpdateLandmark(l.position, c_.camera_offset_m, o.range_m,
                                  o.bearing_rad, c_.range_sigma_m,
                                  c_.bearing_sigma_rad),
              &stats_.landmark_updates);
      }
    }
    if (m.vision.wall_valid && m.vision.wall_index >= 0 &&
        m.vision.wall_index < static_cast<int>(c_.walls.size())) {
      const MapWall& w = c_.walls[static_cast<std::size_t>(m.vision.wall_index)];
      count(ekf_.UpdateWall(w.a, w.angle_rad, c_.camera_offset_m,
                            m.vision.wall_distance_m, m.vision.wall_angle_rad,
                            c_.wall_distance_sigma_m, c_.wall_angle_sigma_rad),
            &stats_.wall_updates);
    }
  }
  if (c_.use_tags) {
    long from = tags_read_;
    if (m.tags.total - from > TagEdges::kCapacity) from = m.tags.total - TagEdges::kCapacity;
    for (long k = from; k < m.tags.total; ++k) {
      const TagEdge& e = m.tags.at(k);
      if (e.reader < 0 || e.reader >= static_cast<int>(c_.readers.size())) continue;
      const ReaderConfig& r = c_.readers[static_cast<std::size_t>(e.reader)];
      for (const MapPoint& tag : c_.tags) {
        if (tag.id != e.tag_id) continue;
        // Driving forward a tag enters at the zone's front edge; reversing,
        // at its rear edge.
        const bool front = e.entering == (speed_mps_ >= 0.0);
        const double edge_x = front ? r.half_length_m : -r.half_length_m;
        const double moved = speed_mps_ * ToSeconds(t - e.edge_ns);
        const Vec2 z(r.offset_m.x() + edge_x - moved, r.offset_m.y());
        count(ekf_.UpdateTag(tag.position, z, c_.tag_along_sigma_m,
                             r.half_width_m / std::sqrt(3.0)),
              &stats_.tag_updates);
      }
    }
    tags_read_ = m.tags.total;
  }
  if (c_.use_gnss && m.gnss.valid && m.gnss.seq != gnss_seq_) {
    gnss_seq_ = m.gnss.seq;
    count(ekf_.UpdateGnss(Vec2(m.gnss.x_m, m.gnss.y_m), c_.gnss_antenna_offset_m,
                          c_.gnss_sigma_m),
          &stats_.gnss_updates);
  }
  // 3. Track on the estimate.
  est_.pose.stamp_ns = t;
  est_.pose.valid = true;
  est_.pose.x_m = ekf_.state()(0);
  est_.pose.y_m = ekf_.state()(1);
  est_.pose.yaw_rad = ekf_.state()(2);
  tracker_.Step(est_, out);
}

}  // namespace furrow
