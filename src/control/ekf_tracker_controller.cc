#include "furrow/control/ekf_tracker_controller.h"

#include <cmath>
#include <utility>

#include "furrow/core/angles.h"
#include "furrow/core/error.h"

namespace furrow {

namespace {
DualReaderGeometry PairGeometry(const EkfTrackerConfig& c) {
  DualReaderGeometry g;
  g.counts_per_revolution = c.counts_per_revolution;
  if (c.readers.size() >= 2) {
    g.spacing_m = c.readers[0].offset_m.x() - c.readers[1].offset_m.x();
    g.a_half_length_m = c.readers[0].half_length_m;
    g.b_half_length_m = c.readers[1].half_length_m;
  }
  return g;
}
std::vector<HealthReader> HealthReaders(const EkfTrackerConfig& c) {
  std::vector<HealthReader> r;
  for (const ReaderConfig& rc : c.readers) {
    r.push_back({rc.offset_m, rc.half_length_m, rc.half_width_m});
  }
  return r;
}
std::vector<std::pair<int, Vec2>> HealthTags(const EkfTrackerConfig& c) {
  std::vector<std::pair<int, Vec2>> t;
  for (const MapPoint& m : c.tags) t.emplace_back(m.id, m.position);
  return t;
}
}  // namespace

EkfTrackerController::EkfTrackerController(const EkfTrackerConfig& config,
                                           const HeadingErrorTrackerParams& tp,
                                           std::vector<Vec2> waypoints)
    : c_(config), ekf_(config.ekf),
      dual_(PairGeometry(config), config.dual_tag),
      health_(config.health, HealthReaders(config), HealthTags(config)),
      tracker_(tp, std::move(waypoints)) {
  radius_m_ = c_.wheel_radius_m;
  payload_kg_ = c_.initial_payload_kg;
  passes_.resize(8);
  if (c_.radius_mode == RadiusMode::kPreCalibration && c_.precalibration.empty()) {
    throw ArgumentError("EKF controller: pre-calibration mode needs a table");
  }
  if (c_.radius_mode == RadiusMode::kDualTag && c_.readers.size() < 2) {
    throw ArgumentError("EKF controller: dual-tag mode needs two tag readers");
  }
}

void EkfTrackerController::UpdateRadius(const Monitored& m) {
  switch (c_.radius_mode) {
    case RadiusMode::kStatic:
      radius_m_ = c_.wheel_radius_m;
      break;
    case RadiusMode::kEstimator:
      if (m.radius.valid) radius_m_ = m.radius.radius_m;
      break;
    case RadiusMode::kPreCalibration: {
      const auto& t = c_.precalibration;
      double r = t.front().second;
      if (payload_kg_ >= t.back().first) {
        r = t.back().second;
      } else if (payload_kg_ > t.front().first) {
        std::size_t i = 1;
        while (t[i].first < payload_kg_) ++i;
        r = t[i - 1].second + (t[i].second - t[i - 1].second) *
                                  (payload_kg_ - t[i - 1].first) /
                                  (t[i].first - t[i - 1].first);
      }
      radius_m_ = r + c_.precalibration_error_m;
      break;
    }
    case RadiusMode::kDualTag: {
      // Collect each tag's four edges from readers 0 (A) and 1 (B).
      long from = radius_tags_read_;
      if (m.tags.total - from > TagEdges::kCapacity) from = m.tags.total - TagEdges::kCapacity;
      radius_tags_read_ = m.tags.total;
      for (long k = from; k < m.tags.total; ++k) {
        const TagEdge& e = m.tags.at(k);
        if (e.reader > 1) continue;
        PassEdges* slot = nullptr;
        for (auto& p : passes_) {
          if (p.tag_id == e.tag_id) slot = &p;
        }
        if (slot == nullptr) {
          // Reuse the slot of the oldest tag (a pass never completed).
          slot = &passes_[static_cast<std::size_t>(e.tag_id) % passes_.size()];
          *slot = PassEdges{};
          slot->tag_id = e.tag_id;
        }
        const double t = ToSeconds(e.edge_ns);
        const double n = 0.5 * static_cast<double>(e.rear_left_count + e.rear_right_count);
        const int bit = (e.reader == 0 ? 0 : 2) + (e.entering ? 0 : 1);
        TagPass& p = slot->pass;
        p.tag_id = e.tag_id;
        // The payload booked at this step (the edge is at most a control
        // period old: at 20 kg/s and 50 ms, 1 kg, 8 um of radius).
        const double kg = payload_kg_;
        switch (bit) {
          case 0: p.a_in_s = t; p.a_in_n = n; p.a_in_kg = kg; break;
          case 1: p.a_out_s = t; p.a_out_n = n; p.a_out_kg = kg; break;
          case 2: p.b_in_s = t; p.b_in_n = n; p.b_in_kg = kg; break;
          case 3: p.b_out_s = t; p.b_out_n = n; p.b_out_kg = kg; break;
        }
        slot->have |= 1 << bit;
        if (slot->have == 15) {
          dual_.AddPass(p);
          *slot = PassEdges{};
        }
      }
      // The window's fit at the payload booked now (follows the load
      // between tags; the latest estimate itself for the constant model).
      if (dual_.estimate().valid) {
        prediction_ = dual_.Predict(payload_kg_);
        radius_m_ = prediction_.radius_m;
      }
      break;
    }
  }
}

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
  // 0. The wheel radius the odometry uses.
  UpdateRadius(m);
  // 1. Prediction from odometry and the gyro.
  const double dt = ToSeconds(t - t_prev_);
  if (dt > 0.0) {
    const double per_count =
        2.0 * kPi * radius_m_ / c_.counts_per_revolution;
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
  // Reader health on the corrected estimate.
  if (!c_.readers.empty()) {
    long from = health_tags_read_;
    if (m.tags.total - from > TagEdges::kCapacity) from = m.tags.total - TagEdges::kCapacity;
    for (long k = from; k < m.tags.total; ++k) {
      health_.OnEdge(m.tags.at(k), t, ekf_.pose(), speed_mps_);
    }
    health_tags_read_ = m.tags.total;
    health_.Update(t, ekf_.pose());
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
