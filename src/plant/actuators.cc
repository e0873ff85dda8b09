#include "furrow/plant/actuators.h"

#include "furrow/core/validity.h"
#include "furrow/plant/tyre.h"

namespace furrow {
namespace {
bool Positive(double v) { return v > 0.0 && std::isfinite(v); }
}  // namespace

bool SteeringParams::IsValid(std::string* error) const {
  if (!(max_angle_rad > 0.0 && max_angle_rad < kPi / 2))
    return InvalidField(error, "steering.max_angle_rad", max_angle_rad, "in (0, pi/2)");
  if (!Positive(max_rate_radps))
    return InvalidField(error, "steering.max_rate_radps", max_rate_radps, "> 0");
  if (!Positive(time_constant_s))
    return InvalidField(error, "steering.time_constant_s", time_constant_s, "> 0");
  return true;
}

bool DriveParams::IsValid(std::string* error) const {
  if (!Positive(max_speed_mps))
    return InvalidField(error, "drive.max_speed_mps", max_speed_mps, "> 0");
  if (!Positive(time_constant_s))
    return InvalidField(error, "drive.time_constant_s", time_constant_s, "> 0");
  if (!(max_accel_mps2 > 0.0))
    return InvalidField(error, "drive.max_accel_mps2", max_accel_mps2, "> 0");
  return true;
}

bool TyreParams::IsValid(std::string* error) const {
  if (!Positive(cornering_stiffness_n_per_rad))
    return InvalidField(error, "cornering_stiffness_n_per_rad",
                cornering_stiffness_n_per_rad, "> 0");
  if (!Positive(vertical_stiffness_n_per_m))
    return InvalidField(error, "vertical_stiffness_n_per_m", vertical_stiffness_n_per_m,
                "> 0");
  if (!Positive(unloaded_radius_m))
    return InvalidField(error, "unloaded_radius_m", unloaded_radius_m, "> 0");
  return true;
}

}  // namespace furrow
