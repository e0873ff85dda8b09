#pragma once
/// @file
/// Wheel encoders on the rear wheels and angle encoders on the front
/// kingpins. A rear encoder counts floor(theta G_o / (2 pi)) for the wheel's
/// true rotation theta (PlantOutputs::wheel_angle_rad), so the counts follow
/// the wheel's effective rolling radius: a heavier load, a smaller radius,
/// more counts per metre. Kingpin angles are quantised to a resolution.

#include <cstdint>

#include "furrow/core/contract.h"
#include "furrow/core/random.h"
#include "furrow/plant/plant.h"
#include "furrow/sensors/sensor_common.h"

namespace furrow {

struct WheelEncoderParams {
  SensorTiming timing{20 * kNsPerMs, 0, 0.0};
  int counts_per_revolution = 1024;      ///< G_o, >= 1.
  double steer_resolution_rad = 0.001;   ///< Kingpin encoder step, > 0.
};

class WheelEncoders {
 public:
  explicit WheelEncoders(const WheelEncoderParams& p, std::uint64_t seed = 1);
  void Poll(TimeNs t, const PlantOutputs& truth, EncoderMeasurement* out);
  /// The count for a rotation angle (exposed for tests).
  static std::int64_t Count(double angle_rad, int counts_per_rev);

 private:
  WheelEncoderParams p_;
  Random dropout_rng_;
  DelayLine<EncoderMeasurement> delay_;
};

}  // namespace furrow
