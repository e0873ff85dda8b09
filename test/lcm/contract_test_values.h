#pragma once
// Test helpers shared by the LCM tests: random contract values that stress
// exactness, and message encoding.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <iterator>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "furrow/core/contract.h"
#include "furrow/core/health_warning.h"
#include "furrow/core/mission_report.h"

namespace furrow::lcm_test {

template <class Msg>
std::vector<std::uint8_t> Encode(const Msg& m) {
  std::vector<std::uint8_t> b(static_cast<std::size_t>(m.getEncodedSize()));
  EXPECT_EQ(m.encode(b.data(), 0, static_cast<int>(b.size())),
            static_cast<int>(b.size()));
  return b;
}

// Random values that stress exactness: extremes, signed zeros, subnormals,
// infinities and random bit patterns (no NaN here: operator== needs x == x).
class Values {
 public:
  explicit Values(std::uint64_t seed) : rng_(seed) {}
  double D() {
    static const double kSpecial[] = {
        0.0,
        -0.0,
        1.0,
        -1.0,
        std::numeric_limits<double>::denorm_min(),
        -std::numeric_limits<double>::denorm_min(),
        std::numeric_limits<double>::min(),
        std::numeric_limits<double>::max(),
        std::numeric_limits<double>::lowest(),
        std::numeric_limits<double>::epsilon(),
        std::numeric_limits<double>::infinity(),
        -std::numeric_limits<double>::infinity(),
        0.1,
        1e-300,
        -3.141592653589793};
    if (rng_() % 3 == 0) return kSpecial[rng_() % std::size(kSpecial)];
    for (;;) {
      const std::uint64_t bits = rng_();
      double d;
      std::memcpy(&d, &bits, sizeof d);
      if (!std::isnan(d)) return d;
    }
  }
  std::int64_t I64() {
    static const std::int64_t kSpecial[] = {
        0,
        1,
        -1,
        std::numeric_limits<std::int64_t>::max(),
        std::numeric_limits<std::int64_t>::min(),
        4'000'000'000'000'000'000};
    if (rng_() % 3 == 0) return kSpecial[rng_() % std::size(kSpecial)];
    return static_cast<std::int64_t>(rng_());
  }
  int I32() {
    static const int kSpecial[] = {0, -1, std::numeric_limits<int>::max(),
                                   std::numeric_limits<int>::min()};
    if (rng_() % 3 == 0) return kSpecial[rng_() % std::size(kSpecial)];
    return static_cast<int>(static_cast<std::uint32_t>(rng_()));
  }
  bool B() { return (rng_() & 1) != 0; }
  std::mt19937_64& rng() { return rng_; }

 private:
  std::mt19937_64 rng_;
};

inline PoseMeasurement RandomPose(Values& v) {
  return PoseMeasurement{v.I64(), v.B(), v.D(), v.D(), v.D()};
}
inline GnssMeasurement RandomGnss(Values& v) {
  return GnssMeasurement{v.I64(), v.B(), v.I64(), v.D(), v.D()};
}
inline ImuMeasurement RandomImu(Values& v) {
  return ImuMeasurement{v.I64(), v.B(), v.I64(), v.D(), v.D()};
}
inline EncoderMeasurement RandomEncoders(Values& v) {
  return EncoderMeasurement{v.I64(), v.B(), v.I64(), v.I64(),
                            v.I64(), v.D(), v.D()};
}
inline TagEdge RandomEdge(Values& v) {
  return TagEdge{v.I64(), v.I64(), v.I32(), v.I32(), v.B(), v.I64(), v.I64()};
}
inline VisionMeasurement RandomVision(Values& v) {
  VisionMeasurement m;
  m.stamp_ns = v.I64();
  m.valid = v.B();
  m.seq = v.I64();
  m.count = static_cast<int>(v.rng()() % (VisionMeasurement::kCapacity + 1));
  for (int i = 0; i < m.count; ++i) {
    m.landmarks[static_cast<std::size_t>(i)] =
        LandmarkObservation{v.I32(), v.D(), v.D()};
  }
  m.wall_valid = v.B();
  m.wall_index = v.I32();
  m.wall_distance_m = v.D();
  m.wall_angle_rad = v.D();
  return m;
}
inline RadiusMeasurement RandomRadius(Values& v) {
  return RadiusMeasurement{v.I64(), v.B(), v.I64(), v.D()};
}
inline ArmMeasurement RandomArm(Values& v) {
  return ArmMeasurement{v.I64(), v.B(), v.I64(), v.D(), v.D(), v.D(), v.D()};
}
inline Controlled RandomControlled(Values& v) {
  return Controlled{v.D(), v.D(), v.D(), v.D(), v.D(),
                    v.D(), v.D(), v.D(), v.D(), v.D()};
}
// A report with an estimate (the only kind a controller sends), with or
// without a feeding sequence (without one, the feeding fields are default,
// as a controller reports them).
inline MissionReport RandomReport(Values& v) {
  MissionReport r;
  r.has_estimate = true;
  r.estimate = Pose2{v.D(), v.D(), v.D()};
  r.var_x_m2 = v.D();
  r.var_y_m2 = v.D();
  r.var_yaw_rad2 = v.D();
  r.cov_xy_m2 = v.D();
  r.wheel_radius_m = v.D();
  r.wheel_radius_sigma_m = v.D();
  r.radius_passes = v.I32();
  r.radius_mode = static_cast<RadiusMode>(v.rng()() % 4);
  r.stats = EkfTrackerStats{v.I64(), v.I64(), v.I64(),
                            v.I64(), v.I64(), v.I64()};
  r.has_feeding = v.B();
  if (r.has_feeding) {
    r.feeding_phase = static_cast<FeedingPhase>(v.rng()() % 5);
    r.next_target = static_cast<std::size_t>(
        v.rng()() % (static_cast<std::uint64_t>(
                         std::numeric_limits<std::int32_t>::max()) + 1));
  }
  return r;
}
inline HealthWarning RandomWarning(Values& v, const std::string& message) {
  HealthWarning w;
  w.kind = static_cast<HealthWarning::Kind>(v.rng()() % 3);
  w.t_ns = v.I64();
  w.reader = v.I32();
  w.tag_id = v.I32();
  w.value = v.D();
  w.message = message;
  return w;
}

}  // namespace furrow::lcm_test
