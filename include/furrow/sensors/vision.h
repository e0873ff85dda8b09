#pragma once
/// @file
/// Vision (the thesis' two measurement models): range and bearing to the
/// landmarks (door poles) in the camera's field of view, and inside the
/// feeding area the signed distance and relative angle of the side wall.
/// Camera at body offset c from the chassis point p (PlantOutputs::chassis_x_m,
/// fixed in the body): p_c = p + R(yaw) c, for landmark l with
/// d = l - p_c: range |d|, bearing atan2(d_y, d_x) - yaw, each with a
/// constant bias and white Gaussian noise; in view when range <= max range and |bearing| <= half
/// the field of view. Wall (a line through a with direction angle a_w):
/// distance n . (p_c - a), n = (-sin a_w, cos a_w), angle a_w - yaw.

#include <cstdint>

#include "furrow/core/contract.h"
#include "furrow/core/random.h"
#include "furrow/plant/plant.h"
#include "furrow/sensors/sensor_common.h"
#include "furrow/world/world.h"

namespace furrow {

struct VisionParams {
  SensorTiming timing{100 * kNsPerMs, 0, 0.0};
  Vec2 mount_offset_m{0.3, 0.0};
  double max_range_m = 8.0;
  double half_fov_rad = 0.6;
  double range_noise_m = 0.02;
  double range_bias_m = 0.0;       ///< Constant range offset (calibration).
  double bearing_bias_rad = 0.0;   ///< Constant bearing offset (mounting).
  double bearing_noise_rad = 0.01;
  double wall_distance_noise_m = 0.01;
  double wall_angle_noise_rad = 0.01;
};

/// The vision-based rolling-radius estimator: before the feeding area (the
/// camera outside it) it reports the rear wheels' mean effective radius
/// plus a constant bias (the thesis: -0.005 m) and Gaussian noise; inside it
/// reports nothing, so the controller keeps the last value.
struct RadiusEstimatorParams {
  SensorTiming timing{kNsPerSec, 0, 0.0};
  double bias_m = -0.005;
  double noise_m = 0.0;
};

class VisionRadiusEstimator {
 public:
  VisionRadiusEstimator(const RadiusEstimatorParams& p, const World& world,
                        const Vec2& camera_offset, std::uint64_t seed);
  void Poll(TimeNs t, const PlantOutputs& truth, RadiusMeasurement* out);

 private:
  RadiusEstimatorParams p_;
  const World& world_;
  Vec2 camera_;
  Random rng_;
  DelayLine<double> delay_;
};

class VisionSensor {
 public:
  VisionSensor(const VisionParams& p, const World& world, std::uint64_t seed);
  void Poll(TimeNs t, const PlantOutputs& truth, VisionMeasurement* out);

 private:
  VisionParams p_;
  const World& world_;
  Random rng_;
  DelayLine<VisionMeasurement> delay_;
};

}  // namespace furrow
