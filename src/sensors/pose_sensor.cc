#include "furrow/sensors/pose_sensor.h"

#include <cmath>

#include "furrow/core/angles.h"
#include "furrow/core/error.h"
#include "furrow/core/validity.h"

namespace furrow {

bool PoseSensorParams::IsValid(std::string* error) const {
  if (!(period_ns > 0))
    return InvalidField(error, "period_s", DurationSeconds(period_ns), "> 0");
  if (!(position_noise_m >= 0.0) || !std::isfinite(position_noise_m))
    return InvalidField(error, "position_noise_m", position_noise_m, ">= 0");
  if (!(yaw_noise_rad >= 0.0) || !std::isfinite(yaw_noise_rad))
    return InvalidField(error, "yaw_noise_rad", yaw_noise_rad, ">= 0");
  return true;
}

PoseSensor::PoseSensor(const PoseSensorParams& params, std::uint64_t seed)
    : p_(params), rng_(seed) {
  std::string why;
  if (!p_.IsValid(&why)) throw ArgumentError("pose sensor: " + why);
}

void PoseSensor::Sample(TimeNs t_ns, const PlantOutputs& truth,
                        PoseMeasurement* out) {
  out->stamp_ns = t_ns;
  out->valid = true;
  out->x_m = rng_.Normal(truth.x_m, p_.position_noise_m);
  out->y_m = rng_.Normal(truth.y_m, p_.position_noise_m);
  out->yaw_rad = WrapToPi(rng_.Normal(truth.yaw_rad, p_.yaw_noise_rad));
}

}  // namespace furrow
