#pragma once
/// @file
/// A pose sensor (the LEGO platform's indoor GPS, or an ideal one): samples
/// the plant's reference-point pose at its own period and writes
/// Monitored::pose. Optional white Gaussian noise on position and heading,
/// from a seeded stream; with zero noise it is ideal. It reports the
/// reference point (PlantOutputs x_m, y_m: the CG for the four-wheel
/// vehicle) by definition, not the chassis point: it is the idealised
/// "where is the vehicle" sensor, without a mount of its own.

#include <cstdint>
#include <string>

#include "furrow/core/contract.h"
#include "furrow/core/random.h"
#include "furrow/plant/plant.h"

namespace furrow {

/// Parameters of PoseSensor.
struct PoseSensorParams {
  TimeNs period_ns = 50 * kNsPerMs; ///< Sampling period, > 0.
  double position_noise_m = 0.0;    ///< Std. dev. of x and y noise, >= 0.
  double yaw_noise_rad = 0.0;       ///< Std. dev. of heading noise, >= 0.

  /// False with a message naming the field, value and range if invalid.
  bool IsValid(std::string* error) const;
};

/// The pose sensor model: z = (x + n_x, y + n_y, wrap(yaw + n_yaw)).
class PoseSensor {
 public:
  /// Throws ArgumentError if params are invalid.
  PoseSensor(const PoseSensorParams& params, std::uint64_t seed);

  /// Samples the plant outputs at time t and writes *out.
  void Sample(TimeNs t_ns, const PlantOutputs& truth, PoseMeasurement* out);

  const PoseSensorParams& params() const { return p_; }

 private:
  PoseSensorParams p_;
  Random rng_;
};

}  // namespace furrow
