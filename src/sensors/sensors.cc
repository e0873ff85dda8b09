#include <cmath>

#include "furrow/core/angles.h"
#include "furrow/plant/terrain.h"
#include "furrow/sensors/gnss.h"
#include "furrow/sensors/imu.h"
#include "furrow/sensors/tag_reader.h"
#include "furrow/sensors/vision.h"
#include "furrow/sensors/wheel_encoders.h"

namespace furrow {
namespace {
void CheckTiming(const SensorTiming& t, const char* who) {
  std::string why;
  if (!t.IsValid(&why)) throw ArgumentError(std::string(who) + ": " + why);
}
// A body-mounted point at offset c (body axes) from the chassis point, which
// is fixed in the body (PlantOutputs::chassis_x_m), not from the CG.
Vec2 MountPoint(const PlantOutputs& y, const Vec2& c) {
  const double cy = std::cos(y.yaw_rad), sy = std::sin(y.yaw_rad);
  return Vec2(y.chassis_x_m + cy * c.x() - sy * c.y(),
              y.chassis_y_m + sy * c.x() + cy * c.y());
}
}  // namespace

// ---- GNSS ------------------------------------------------------------------
GnssSensor::GnssSensor(const GnssParams& p, std::uint64_t seed)
    : p_(p), rng_(seed), delay_(p.timing.latency_ns, p.timing.period_ns) {
  CheckTiming(p.timing, "gnss");
  if (!(p.noise_m >= 0.0)) throw ArgumentError("gnss: noise_m must be >= 0");
}

void GnssSensor::Poll(TimeNs t, const PlantOutputs& y, GnssMeasurement* out) {
  bool outage = false;
  for (const auto& w : p_.outages_ns) outage = outage || (t >= w.first && t < w.second);
  // Draw the noise every poll so the stream does not depend on outages.
  const double nx = rng_.Normal(0.0, p_.noise_m), ny = rng_.Normal(0.0, p_.noise_m);
  const bool dropped = rng_.Uniform() < p_.timing.dropout_probability;
  if (!outage && !dropped) {
    const Vec2 a = MountPoint(y, p_.antenna_offset_m);
    delay_.Push(t, Vec2(a.x() + p_.bias_m.x() + nx, a.y() + p_.bias_m.y() + ny));
  }
  TimeNs stamp = 0;
  Vec2 fix;
  if (delay_.PopDue(t - p_.timing.latency_ns, &stamp, &fix)) {
    out->stamp_ns = stamp;
    out->valid = true;
    out->x_m = fix.x();
    out->y_m = fix.y();
    ++out->seq;
  }
}

// ---- IMU -------------------------------------------------------------------
ImuSensor::ImuSensor(const ImuParams& p, std::uint64_t seed)
    : p_(p), rng_(seed), bias_yaw_(p.initial_bias_radps),
      bias_roll_(p.initial_bias_radps),
      delay_(p.timing.latency_ns, p.timing.period_ns) {
  CheckTiming(p.timing, "imu");
}

void ImuSensor::Poll(TimeNs t, const PlantOutputs& y, ImuMeasurement* out) {
  const double sb = p_.bias_random_walk_radps_per_sqrt_s *
                    std::sqrt(DurationSeconds(p_.timing.period_ns));
  bias_yaw_ += rng_.Normal(0.0, sb);
  bias_roll_ += rng_.Normal(0.0, sb);
  const double wy = y.yaw_rate_radps + bias_yaw_ + rng_.Normal(0.0, p_.rate_noise_radps);
  const double wr = y.roll_rate_radps + bias_roll_ + rng_.Normal(0.0, p_.rate_noise_radps);
  if (!(rng_.Uniform() < p_.timing.dropout_probability)) delay_.Push(t, {wy, wr});
  TimeNs stamp = 0;
  Sample s{};
  if (delay_.PopDue(t - p_.timing.latency_ns, &stamp, &s)) {
    out->stamp_ns = stamp;
    out->valid = true;
    out->yaw_rate_radps = s.yaw;
    out->roll_rate_radps = s.roll;
    ++out->seq;
  }
}

// ---- wheel encoders --------------------------------------------------------
WheelEncoders::WheelEncoders(const WheelEncoderParams& p, std::uint64_t seed)
    : p_(p), dropout_rng_(seed), delay_(p.timing.latency_ns, p.timing.period_ns) {
  CheckTiming(p.timing, "encoders");
  if (p.counts_per_revolution < 1)
    throw ArgumentError("encoders: counts_per_revolution must be >= 1");
  if (!(p.steer_resolution_rad > 0.0))
    throw ArgumentError("encoders: steer_resolution_rad must be > 0");
}

std::int64_t WheelEncoders::Count(double angle, int cpr) {
  return static_cast<std::int64_t>(std::floor(angle * cpr / (2.0 * kPi)));
}

void WheelEncoders::Poll(TimeNs t, const PlantOutputs& y, EncoderMeasurement* out) {
  EncoderMeasurement m = *out;
  const double l = std::isfinite(y.wheel_angle_rad[kRearLeft]) ? y.wheel_angle_rad[kRearLeft] : 0.0;
  const double r = std::isfinite(y.wheel_angle_rad[kRearRight]) ? y.wheel_angle_rad[kRearRight] : 0.0;
  m.rear_left_count = Count(l, p_.counts_per_revolution);
  m.rear_right_count = Count(r, p_.counts_per_revolution);
  const double q = p_.steer_resolution_rad;
  m.steer_left_rad = q * std::round(y.steer_rad / q);
  m.steer_right_rad = m.steer_left_rad;
  // A dropped sample is lost; the counts keep accumulating in the encoder,
  // so the next delivered sample carries them.
  if (!(dropout_rng_.Uniform() < p_.timing.dropout_probability)) delay_.Push(t, m);
  TimeNs stamp = 0;
  EncoderMeasurement due;
  if (delay_.PopDue(t - p_.timing.latency_ns, &stamp, &due)) {
    const long seq = out->seq;
    *out = due;
    out->stamp_ns = stamp;
    out->valid = true;
    out->seq = seq + 1;
  }
}

// ---- tag readers -----------------------------------------------------------
TagReaders::TagReaders(std::vector<TagReaderParams> readers,
                       std::vector<Tag> tags, std::uint64_t seed)
    : readers_(std::move(readers)), tags_(std::move(tags)),
      missing_(readers_.size() * tags_.size(), 0),
      pending_(256), missed_(readers_.size(), 0) {
  for (std::size_t r = 0; r < readers_.size(); ++r) {
    const auto& p = readers_[r];
    if (!(p.half_length_m > 0.0 && p.half_width_m > 0.0))
      throw ArgumentError("tag reader " + std::to_string(r) +
                          ": zone half length and width must be > 0");
    if (!(p.poll_period_ns > 0))
      throw ArgumentError("tag reader " + std::to_string(r) + ": poll_period_s must be > 0");
    if (!(p.miss_probability >= 0.0 && p.miss_probability < 1.0))
      throw ArgumentError("tag reader " + std::to_string(r) +
                          ": miss_probability must be in [0, 1)");
    rng_.emplace_back(DeriveSeed(seed, r));
  }
}

namespace {

// The zone function of a tag at `tag` for a reader whose zone centre is
// `centre` and whose axes are (c, s) and (-s, c): < 0 inside, 0 on the edge.
double ZoneValue(const TagReaderParams& p, const Vec2& centre, double c, double s,
                 const Vec2& tag) {
  const Vec2 d = tag - centre;
  const double dx = (c * d.x() + s * d.y()) / p.half_length_m;
  const double dy = (-s * d.x() + c * d.y()) / p.half_width_m;
  if (p.shape == ZoneShape::kEllipse) return std::hypot(dx, dy) - 1.0;
  return std::max(std::fabs(dx), std::fabs(dy)) - 1.0;
}

Vec2 ZoneCentre(const TagReaderParams& p, const Pose2& pose, double c, double s) {
  return Vec2(pose.x_m + c * p.mount_offset_m.x() - s * p.mount_offset_m.y(),
              pose.y_m + s * p.mount_offset_m.x() + c * p.mount_offset_m.y());
}

}  // namespace

double TagReaders::Zone(int r, int j, const Pose2& pose) const {
  const TagReaderParams& p = readers_[static_cast<std::size_t>(r)];
  const double c = std::cos(pose.yaw_rad), s = std::sin(pose.yaw_rad);
  return ZoneValue(p, ZoneCentre(p, pose, c, s), c, s,
                   tags_[static_cast<std::size_t>(j)].position);
}

void TagReaders::Roots(const Pose2& pose, double* g) const {
  // The heading's cosine and sine and each zone's centre once per call, not
  // once per tag: the same values Zone() computes.
  const int nt = static_cast<int>(tags_.size());
  const double c = std::cos(pose.yaw_rad), s = std::sin(pose.yaw_rad);
  for (int r = 0; r < num_readers(); ++r) {
    const TagReaderParams& p = readers_[static_cast<std::size_t>(r)];
    const Vec2 centre = ZoneCentre(p, pose, c, s);
    for (int j = 0; j < nt; ++j) {
      g[r * nt + j] =
          ZoneValue(p, centre, c, s, tags_[static_cast<std::size_t>(j)].position);
    }
  }
}

void TagReaders::OnCrossing(TimeNs t, int index, int direction,
                            const PlantOutputs& y) {
  const int nt = static_cast<int>(tags_.size());
  const int r = index / nt, j = index % nt;
  const bool entering = direction < 0;
  char& miss = missing_[static_cast<std::size_t>(index)];
  if (entering) {
    miss = rng_[static_cast<std::size_t>(r)].Uniform() <
                   readers_[static_cast<std::size_t>(r)].miss_probability
               ? 1 : 0;
    if (miss) ++missed_[static_cast<std::size_t>(r)];
  }
  if (miss) return;
  if (pending_count_ < pending_.size()) {
    TagEdge e{t, 0, r, tags_[static_cast<std::size_t>(j)].id, entering, 0, 0};
    const double l = y.wheel_angle_rad[kRearLeft], rr = y.wheel_angle_rad[kRearRight];
    if (std::isfinite(l)) e.rear_left_count = WheelEncoders::Count(l, counts_per_rev_);
    if (std::isfinite(rr)) e.rear_right_count = WheelEncoders::Count(rr, counts_per_rev_);
    pending_[pending_count_++] = e;
  }
}

void TagReaders::Poll(int r, TimeNs t, TagEdges* out) {
  std::size_t keep = 0;
  for (std::size_t i = 0; i < pending_count_; ++i) {
    TagEdge e = pending_[i];
    if (e.reader == r && e.edge_ns <= t) {
      e.report_ns = t;
      out->ring[static_cast<std::size_t>(out->total % TagEdges::kCapacity)] = e;
      ++out->total;
    } else {
      pending_[keep++] = e;
    }
  }
  pending_count_ = keep;
}

// ---- vision radius estimator ----------------------------------------------
VisionRadiusEstimator::VisionRadiusEstimator(const RadiusEstimatorParams& p,
                                             const World& world,
                                             const Vec2& camera, std::uint64_t seed)
    : p_(p), world_(world), camera_(camera), rng_(seed),
      delay_(p.timing.latency_ns, p.timing.period_ns) {
  CheckTiming(p.timing, "radius estimator");
}

void VisionRadiusEstimator::Poll(TimeNs t, const PlantOutputs& y, RadiusMeasurement* out) {
  const double noise = rng_.Normal(0.0, p_.noise_m);
  const bool dropped = rng_.Uniform() < p_.timing.dropout_probability;
  const Vec2 pc = MountPoint(y, camera_);
  const bool outside =
      !(world_.feeding_area.size() >= 3 && PointInPolygon(world_.feeding_area, pc));
  const double r = 0.5 * (y.wheel_radius_m[kRearLeft] + y.wheel_radius_m[kRearRight]);
  if (outside && !dropped && std::isfinite(r)) delay_.Push(t, r + p_.bias_m + noise);
  TimeNs stamp = 0;
  double value = 0.0;
  if (delay_.PopDue(t - p_.timing.latency_ns, &stamp, &value)) {
    out->stamp_ns = stamp;
    out->valid = true;
    out->radius_m = value;
    ++out->seq;
  }
}

// ---- vision ----------------------------------------------------------------
VisionSensor::VisionSensor(const VisionParams& p, const World& world,
                           std::uint64_t seed)
    : p_(p), world_(world), rng_(seed),
      delay_(p.timing.latency_ns, p.timing.period_ns) {
  CheckTiming(p.timing, "vision");
}

void VisionSensor::Poll(TimeNs t, const PlantOutputs& y, VisionMeasurement* out) {
  VisionMeasurement m;
  const Vec2 pc = MountPoint(y, p_.mount_offset_m);
  for (const Landmark& l : world_.landmarks) {
    const Vec2 d = l.position - pc;
    const double range = d.norm();
    const double bearing = WrapToPi(std::atan2(d.y(), d.x()) - y.yaw_rad);
    const double nr = rng_.Normal(0.0, p_.range_noise_m);
    const double nb = rng_.Normal(0.0, p_.bearing_noise_rad);
    if (range <= p_.max_range_m && std::fabs(bearing) <= p_.half_fov_rad &&
        m.count < VisionMeasurement::kCapacity) {
      m.landmarks[static_cast<std::size_t>(m.count++)] = LandmarkObservation{
          l.id, range + p_.range_bias_m + nr,
          WrapToPi(bearing + p_.bearing_bias_rad + nb)};
    }
  }
  const double nd = rng_.Normal(0.0, p_.wall_distance_noise_m);
  const double na = rng_.Normal(0.0, p_.wall_angle_noise_rad);
  if (world_.feeding_wall >= 0 && world_.feeding_area.size() >= 3 &&
      PointInPolygon(world_.feeding_area, pc)) {
    const Wall& w = world_.walls[static_cast<std::size_t>(world_.feeding_wall)];
    const double aw = w.angle_rad();
    const Vec2 n(-std::sin(aw), std::cos(aw));
    m.wall_valid = true;
    m.wall_index = world_.feeding_wall;
    m.wall_distance_m = n.dot(pc - w.a) + nd;
    m.wall_angle_rad = WrapToPi(aw - y.yaw_rad + na);
  }
  if (!(rng_.Uniform() < p_.timing.dropout_probability)) delay_.Push(t, m);
  TimeNs stamp = 0;
  VisionMeasurement due;
  if (delay_.PopDue(t - p_.timing.latency_ns, &stamp, &due)) {
    const long seq = out->seq;
    *out = due;
    out->stamp_ns = stamp;
    out->valid = true;
    out->seq = seq + 1;
  }
}

}  // namespace furrow
