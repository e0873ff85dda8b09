#pragma once
/// @file
/// IMU rate gyros: yaw rate (and roll rate where the plant has roll), each
/// with white noise of std. dev. sigma_w and a bias that follows a random
/// walk, b_{k+1} = b_k + sigma_b sqrt(T) n_k (T the period).

#include <cstdint>

#include "furrow/core/contract.h"
#include "furrow/core/random.h"
#include "furrow/plant/plant.h"
#include "furrow/sensors/sensor_common.h"

namespace furrow {

struct ImuParams {
  SensorTiming timing{10 * kNsPerMs, 0, 0.0};
  double rate_noise_radps = 0.002;            ///< sigma_w.
  double bias_random_walk_radps_per_sqrt_s = 1e-4;  ///< sigma_b.
  double initial_bias_radps = 0.0;
};

class ImuSensor {
 public:
  ImuSensor(const ImuParams& p, std::uint64_t seed);
  void Poll(TimeNs t, const PlantOutputs& truth, ImuMeasurement* out);
  double yaw_bias_radps() const { return bias_yaw_; }

 private:
  struct Sample { double yaw, roll; };
  ImuParams p_;
  Random rng_;
  double bias_yaw_, bias_roll_;
  DelayLine<Sample> delay_;
};

}  // namespace furrow
