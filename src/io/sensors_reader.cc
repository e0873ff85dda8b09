// The sensors: the `sensors` section and the `pose_sensor`, and the facts a
// controller knows of them.
#include <cmath>
#include <string>

#include "furrow/core/angles.h"
#include "furrow/core/error.h"
#include "io/scenario_sections.h"

namespace furrow::io {
namespace {

SensorTiming ReadTiming(MapReader& m, SensorTiming t) {
  const double period_s =
      m.Double("period_s", kPeriodRange, DurationSeconds(t.period_ns));
  const double latency_s =
      m.Double("latency_s", Range::Closed(0.0, 10.0), DurationSeconds(t.latency_ns));
  t.period_ns = FromSeconds(period_s);
  t.latency_ns = FromSeconds(latency_s);
  t.dropout_probability = m.Double("dropout_probability",
                                   Range{0.0, 1.0, false, true},
                                   t.dropout_probability);
  if (latency_s / period_s > 1e5) {
    m.value().Fail("latency_s / period_s = " + Fmt(latency_s / period_s) +
                   "; expected at most 1e5 samples in flight");
  }
  return t;
}

}  // namespace

void ReadSensors(const Value& v, SensorSuite* ss) {
  MapReader m(v, {"gnss", "imu", "encoders", "tag_readers", "vision",
                  "radius_estimator"});
  if (auto re = m.Optional("radius_estimator")) {
    MapReader rm(*re, {"period_s", "latency_s", "dropout_probability", "bias_m",
                       "noise_m"});
    ss->has_radius_estimator = true;
    ss->radius_estimator.timing = ReadTiming(rm, ss->radius_estimator.timing);
    ss->radius_estimator.bias_m = rm.Double("bias_m", Range::Any(), ss->radius_estimator.bias_m);
    ss->radius_estimator.noise_m =
        rm.Double("noise_m", Range::NonNegative(), ss->radius_estimator.noise_m);
  }
  if (auto g = m.Optional("gnss")) {
    MapReader gm(*g, {"period_s", "latency_s", "dropout_probability",
                      "antenna_offset", "noise_m", "bias_m", "outages_s"});
    ss->has_gnss = true;
    ss->gnss.timing = ReadTiming(gm, ss->gnss.timing);
    if (auto a = gm.Optional("antenna_offset")) ss->gnss.antenna_offset_m = ReadVec2(*a);
    ss->gnss.noise_m = gm.Double("noise_m", Range::NonNegative(), ss->gnss.noise_m);
    if (auto b = gm.Optional("bias_m")) ss->gnss.bias_m = ReadVec2(*b);
    if (auto o = gm.Optional("outages_s")) {
      for (const Value& w : o->AsSequence()) {
        const Vec2 ab = ReadVec2(w);
        if (!(ab.y() > ab.x())) w.Fail("outage end must be after its start");
        if (!(std::fabs(ab.x()) <= 9.2e9 && std::fabs(ab.y()) <= 9.2e9)) {
          w.Fail("outage [" + Fmt(ab.x()) + ", " + Fmt(ab.y()) +
                 "] s; expected times within +/- 9.2e9 s");
        }
        ss->gnss.outages_ns.emplace_back(FromSeconds(ab.x()), FromSeconds(ab.y()));
      }
    }
  }
  if (auto i = m.Optional("imu")) {
    MapReader im(*i, {"period_s", "latency_s", "dropout_probability",
                      "rate_noise_radps", "bias_random_walk_radps_per_sqrt_s",
                      "initial_bias_radps"});
    ss->has_imu = true;
    ss->imu.timing = ReadTiming(im, ss->imu.timing);
    ss->imu.rate_noise_radps =
        im.Double("rate_noise_radps", Range::NonNegative(), ss->imu.rate_noise_radps);
    ss->imu.bias_random_walk_radps_per_sqrt_s =
        im.Double("bias_random_walk_radps_per_sqrt_s", Range::NonNegative(),
                  ss->imu.bias_random_walk_radps_per_sqrt_s);
    ss->imu.initial_bias_radps =
        im.Double("initial_bias_radps", Range::Any(), ss->imu.initial_bias_radps);
  }
  if (auto e = m.Optional("encoders")) {
    MapReader em(*e, {"period_s", "latency_s", "dropout_probability",
                      "counts_per_revolution", "steer_resolution_rad"});
    ss->has_encoders = true;
    ss->encoders.timing = ReadTiming(em, ss->encoders.timing);
    if (auto c = em.Optional("counts_per_revolution")) {
      ss->encoders.counts_per_revolution = static_cast<int>(c->AsInt(1, 1 << 24));
    }
    ss->encoders.steer_resolution_rad = em.Double(
        "steer_resolution_rad", Range::Positive(), ss->encoders.steer_resolution_rad);
  }
  if (auto tr = m.Optional("tag_readers")) {
    for (const Value& r : tr->AsSequence(1, 8)) {
      MapReader rm(r, {"mount_offset", "zone", "half_length_m", "half_width_m",
                       "poll_period_s", "miss_probability"});
      TagReaderParams p;
      if (auto o = rm.Optional("mount_offset")) p.mount_offset_m = ReadVec2(*o);
      if (auto z = rm.Optional("zone")) {
        p.shape = z->AsEnum({"ellipse", "rectangle"}) == "ellipse"
                      ? ZoneShape::kEllipse
                      : ZoneShape::kRectangle;
      }
      p.half_length_m = rm.Double("half_length_m", Range::Positive(), p.half_length_m);
      p.half_width_m = rm.Double("half_width_m", Range::Positive(), p.half_width_m);
      p.poll_period_ns = FromSeconds(
          rm.Double("poll_period_s", kPeriodRange, DurationSeconds(p.poll_period_ns)));
      p.miss_probability = rm.Double("miss_probability", Range{0.0, 1.0, false, true},
                                     p.miss_probability);
      ss->tag_readers.push_back(p);
    }
  }
  if (auto vv = m.Optional("vision")) {
    MapReader vm(*vv, {"period_s", "latency_s", "dropout_probability",
                       "mount_offset", "max_range_m", "half_fov_deg",
                       "range_noise_m", "bearing_noise_deg", "range_bias_m",
                       "bearing_bias_deg", "wall_distance_noise_m",
                       "wall_angle_noise_deg"});
    VisionParams& p = ss->vision;
    ss->has_vision = true;
    p.timing = ReadTiming(vm, p.timing);
    if (auto o = vm.Optional("mount_offset")) p.mount_offset_m = ReadVec2(*o);
    p.max_range_m = vm.Double("max_range_m", Range::Positive(), p.max_range_m);
    p.half_fov_rad = DegToRad(vm.Double("half_fov_deg", Range::OpenClosed(0, 180),
                                        RadToDeg(p.half_fov_rad)));
    p.range_noise_m = vm.Double("range_noise_m", Range::NonNegative(), p.range_noise_m);
    p.range_bias_m = vm.Double("range_bias_m", Range::Any(), p.range_bias_m);
    p.bearing_bias_rad = DegToRad(vm.Double("bearing_bias_deg", Range::Closed(-90, 90),
                                            RadToDeg(p.bearing_bias_rad)));
    p.bearing_noise_rad = DegToRad(vm.Double("bearing_noise_deg", Range::NonNegative(),
                                             RadToDeg(p.bearing_noise_rad)));
    p.wall_distance_noise_m = vm.Double("wall_distance_noise_m", Range::NonNegative(),
                                        p.wall_distance_noise_m);
    p.wall_angle_noise_rad = DegToRad(vm.Double(
        "wall_angle_noise_deg", Range::NonNegative(), RadToDeg(p.wall_angle_noise_rad)));
  }
}

void ReadPoseSensor(const Value& v, PoseSensorParams* p) {
  {
    MapReader sm(v,
                 {"period_s", "position_noise_m", "yaw_noise_deg"});
    p->period_ns = FromSeconds(sm.Double("period_s", kPeriodRange));
    p->position_noise_m =
        sm.Double("position_noise_m", Range::NonNegative(), 0.0);
    p->yaw_noise_rad =
        DegToRad(sm.Double("yaw_noise_deg", Range::NonNegative(), 0.0));
  }
}

SensorFacts SimSensorFacts(const SensorSuite& ss) {
  SensorFacts f;
  f.has_gnss = ss.has_gnss;
  f.has_imu = ss.has_imu;
  f.has_encoders = ss.has_encoders;
  f.has_vision = ss.has_vision;
  f.has_radius_estimator = ss.has_radius_estimator;
  f.counts_per_revolution = ss.encoders.counts_per_revolution;
  f.vision_mount_offset_m = ss.vision.mount_offset_m;
  f.range_noise_m = ss.vision.range_noise_m;
  f.bearing_noise_rad = ss.vision.bearing_noise_rad;
  f.wall_distance_noise_m = ss.vision.wall_distance_noise_m;
  f.wall_angle_noise_rad = ss.vision.wall_angle_noise_rad;
  f.gnss_antenna_offset_m = ss.gnss.antenna_offset_m;
  f.gnss_noise_m = ss.gnss.noise_m;
  f.imu_rate_noise_radps = ss.imu.rate_noise_radps;
  for (const TagReaderParams& r : ss.tag_readers) {
    f.tag_readers.push_back({r.mount_offset_m, r.half_length_m, r.half_width_m});
  }
  return f;
}

}  // namespace furrow::io
