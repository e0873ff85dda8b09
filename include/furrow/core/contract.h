#pragma once
/// @file
/// The co-simulation contract: the only variables the continuous-time plant
/// and the discrete-event controllers share.
///
/// - Controlled (DE -> CT): actuator commands, held by the plant (zero-order
///   hold) until a controller writes them again.
/// - Monitored (CT -> DE): sensor readings, written by sensor tasks from
///   sampled plant outputs. Controllers read only these, never plant state,
///   which is what lets the same controller run on a robot fed over LCM.
/// Units are SI and part of every name.

#include <map>
#include <stdexcept>
#include <string>

#include "furrow/core/time.h"

namespace furrow {

/// DE -> CT: commands to the vehicle's actuators.
struct Controlled {
  double speed_cmd_mps = 0.0;  ///< Longitudinal speed demand at the rear axle.
  double steer_cmd_rad = 0.0;  ///< Road-wheel steer angle demand (+ = left).
  double left_speed_cmd_mps = 0.0;   ///< Differential drive: left wheel
                                     ///< surface speed demand.
  double right_speed_cmd_mps = 0.0;  ///< Differential drive: right side.
  double dispense_rate_kgps = 0.0;   ///< Payload outflow (fodder outlet), >= 0.
  double drive_torque_cmd_nm = 0.0;  ///< Torque-mode drives: total wheel
                                     ///< torque on the driven axle.

  friend bool operator==(const Controlled&, const Controlled&) = default;
};

/// A pose measurement as delivered by a positioning sensor.
struct PoseMeasurement {
  TimeNs stamp_ns = 0;   ///< Sampling instant.
  bool valid = false;    ///< False until the first sample.
  double x_m = 0.0;      ///< Position of the vehicle reference point.
  double y_m = 0.0;
  double yaw_rad = 0.0;  ///< Heading, (-pi, pi].

  friend bool operator==(const PoseMeasurement&,
                         const PoseMeasurement&) = default;
};

/// CT -> DE: everything the controllers may know about the world.
struct Monitored {
  PoseMeasurement pose;  ///< Latest pose-sensor sample.

  friend bool operator==(const Monitored&, const Monitored&) = default;
};

/// Design parameters: the named scalar knobs of one run (wheelbase_m,
/// lookahead_m, ...), fixed for its duration. A study varies them between
/// runs; a run records them in its summary. Names carry their unit.
class DesignParameters {
 public:
  /// Sets (or overwrites) a parameter.
  void Set(const std::string& name, double value) { values_[name] = value; }
  /// True if the parameter is present.
  bool Has(const std::string& name) const { return values_.count(name) > 0; }
  /// The value; throws std::out_of_range naming the parameter if absent.
  double Get(const std::string& name) const {
    auto it = values_.find(name);
    if (it == values_.end()) {
      throw std::out_of_range("no design parameter '" + name + "'");
    }
    return it->second;
  }
  /// All parameters in name order.
  const std::map<std::string, double>& values() const { return values_; }

 private:
  std::map<std::string, double> values_;
};

}  // namespace furrow
