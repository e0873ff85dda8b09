#pragma once
/// @file
/// GNSS/RTK receiver: the position of its antenna, mounted at a body offset
/// c from the vehicle's chassis point p (PlantOutputs::chassis_x_m: the
/// reference point at the initial payload, fixed in the body; the antenna is
/// bolted to the chassis, so it does not follow a CG that moves as the tank
/// drains), p + R(yaw) c, plus a constant bias
/// (a world-frame offset, e.g. a base-station error) and white Gaussian
/// noise; none during outages (time windows, e.g. indoors the whole run).

#include <cstdint>
#include <utility>
#include <vector>

#include "furrow/core/contract.h"
#include "furrow/core/geometry.h"
#include "furrow/core/random.h"
#include "furrow/plant/plant.h"
#include "furrow/sensors/sensor_common.h"

namespace furrow {

struct GnssParams {
  SensorTiming timing{100 * kNsPerMs, 0, 0.0};
  Vec2 antenna_offset_m{0.0, 0.0};
  double noise_m = 0.02;  ///< Std. dev. per axis.
  Vec2 bias_m{0.0, 0.0};  ///< Constant world-frame offset.
  std::vector<std::pair<TimeNs, TimeNs>> outages_ns;  ///< [start, end) windows.
};

class GnssSensor {
 public:
  GnssSensor(const GnssParams& p, std::uint64_t seed);
  /// At a poll: takes a sample (unless in an outage or dropped) and
  /// delivers the newest one whose latency has elapsed.
  void Poll(TimeNs t, const PlantOutputs& truth, GnssMeasurement* out);
  const GnssParams& params() const { return p_; }

 private:
  GnssParams p_;
  Random rng_;
  DelayLine<Vec2> delay_;
};

}  // namespace furrow
