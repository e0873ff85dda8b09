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

#include <array>
#include <cstdint>
#include <map>
#include <string>

#include "furrow/core/error.h"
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
  /// Feeding arms (up to two, each a chain of two joints from the body to
  /// the outlet): joint position demands, m for a prismatic joint and rad
  /// for a revolute one; 0 is the folded (transport) position. armA is the
  /// vehicle's first arm, armB its second; q1 is the joint next to the
  /// body, q2 the outer one. Never delayed by an actuator dead time.
  double arm_a_q1_cmd = 0.0;
  double arm_a_q2_cmd = 0.0;
  double arm_b_q1_cmd = 0.0;
  double arm_b_q2_cmd = 0.0;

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

/// A GNSS/RTK position fix of the antenna.
struct GnssMeasurement {
  TimeNs stamp_ns = 0;  ///< Sampling instant (delivered after the latency).
  bool valid = false;
  long seq = 0;         ///< Increments with every delivered fix.
  double x_m = 0.0, y_m = 0.0;
  friend bool operator==(const GnssMeasurement&, const GnssMeasurement&) = default;
};

/// An IMU sample: rates about the body axes.
struct ImuMeasurement {
  TimeNs stamp_ns = 0;
  bool valid = false;
  long seq = 0;
  double yaw_rate_radps = 0.0;
  double roll_rate_radps = 0.0;
  friend bool operator==(const ImuMeasurement&, const ImuMeasurement&) = default;
};

/// Rear wheel encoder counts (G_o per revolution) and kingpin angles.
struct EncoderMeasurement {
  TimeNs stamp_ns = 0;
  bool valid = false;
  long seq = 0;
  std::int64_t rear_left_count = 0;
  std::int64_t rear_right_count = 0;
  double steer_left_rad = 0.0;   ///< Quantised kingpin angles.
  double steer_right_rad = 0.0;
  friend bool operator==(const EncoderMeasurement&, const EncoderMeasurement&) = default;
};

/// A tag reader's zone edge crossing a tag, as the reader reports it.
struct TagEdge {
  TimeNs edge_ns = 0;    ///< When the zone edge crossed the tag (located).
  TimeNs report_ns = 0;  ///< The poll that reported it.
  int reader = 0;        ///< Reader index.
  int tag_id = 0;
  bool entering = true;  ///< In edge (true) or out edge.
  /// Rear encoder counts latched at the edge (the reader and the encoders
  /// share a clock on the robot), for the dual-reader radius estimate.
  std::int64_t rear_left_count = 0;
  std::int64_t rear_right_count = 0;
  friend bool operator==(const TagEdge&, const TagEdge&) = default;
};

/// The most recent tag edges reported by the readers, in report order: edge
/// number k (from 0) is at ring[k % kCapacity] while k >= total - kCapacity.
/// A consumer remembers the total it has read up to and takes the rest.
struct TagEdges {
  static constexpr int kCapacity = 32;
  long total = 0;  ///< Edges reported so far.
  std::array<TagEdge, kCapacity> ring{};
  /// Edge number k (valid for total - kCapacity <= k < total).
  const TagEdge& at(long k) const {
    return ring[static_cast<std::size_t>(k % kCapacity)];
  }
  friend bool operator==(const TagEdges&, const TagEdges&) = default;
};

/// One landmark seen by the vision system.
struct LandmarkObservation {
  int id = 0;
  double range_m = 0.0;
  double bearing_rad = 0.0;  ///< From the camera's forward axis, + left.
  friend bool operator==(const LandmarkObservation&, const LandmarkObservation&) = default;
};

/// A vision frame: landmarks in view, and the side wall inside the feeding
/// area (signed distance from the camera, + when the camera is left of the
/// wall line; the wall's direction relative to the heading).
struct VisionMeasurement {
  static constexpr int kCapacity = 8;
  TimeNs stamp_ns = 0;
  bool valid = false;
  long seq = 0;
  int count = 0;
  std::array<LandmarkObservation, kCapacity> landmarks{};
  bool wall_valid = false;
  int wall_index = -1;
  double wall_distance_m = 0.0;
  double wall_angle_rad = 0.0;
  friend bool operator==(const VisionMeasurement&, const VisionMeasurement&) = default;
};

/// A rolling-radius estimate from a vision-based estimator (the thesis'
/// "Estimator" mode): delivered while the vehicle is outside the feeding
/// area, with its stated bias.
struct RadiusMeasurement {
  TimeNs stamp_ns = 0;
  bool valid = false;
  long seq = 0;
  double radius_m = 0.0;
  friend bool operator==(const RadiusMeasurement&, const RadiusMeasurement&) = default;
};

/// The feeding arms' joint encoders: true joint positions (m or rad, as in
/// Controlled's arm commands), sampled at the controller's period.
struct ArmMeasurement {
  TimeNs stamp_ns = 0;
  bool valid = false;
  long seq = 0;
  double arm_a_q1 = 0.0;
  double arm_a_q2 = 0.0;
  double arm_b_q1 = 0.0;
  double arm_b_q2 = 0.0;
  friend bool operator==(const ArmMeasurement&, const ArmMeasurement&) = default;
};

/// Joint k (0 or 1) of arm `arm` (0 or 1) of an arm command or measurement:
/// a reference to its member (arm_a_q1 ... arm_b_q2).
inline double& ArmJointCommand(Controlled& c, int arm, int joint) {
  return arm == 0 ? (joint == 0 ? c.arm_a_q1_cmd : c.arm_a_q2_cmd)
                  : (joint == 0 ? c.arm_b_q1_cmd : c.arm_b_q2_cmd);
}
/// As above, read only.
inline double ArmJointCommand(const Controlled& c, int arm, int joint) {
  return ArmJointCommand(const_cast<Controlled&>(c), arm, joint);
}
/// Joint `joint` of arm `arm` of a measurement.
inline double& ArmJointPosition(ArmMeasurement& m, int arm, int joint) {
  return arm == 0 ? (joint == 0 ? m.arm_a_q1 : m.arm_a_q2)
                  : (joint == 0 ? m.arm_b_q1 : m.arm_b_q2);
}
/// As above, read only.
inline double ArmJointPosition(const ArmMeasurement& m, int arm, int joint) {
  return ArmJointPosition(const_cast<ArmMeasurement&>(m), arm, joint);
}

/// CT -> DE: everything the controllers may know about the world.
struct Monitored {
  PoseMeasurement pose;  ///< Latest pose-sensor sample.
  GnssMeasurement gnss;
  ImuMeasurement imu;
  EncoderMeasurement encoders;
  TagEdges tags;
  VisionMeasurement vision;
  RadiusMeasurement radius;
  ArmMeasurement arm;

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
  /// The value; throws ArgumentError naming the parameter if absent.
  double Get(const std::string& name) const {
    auto it = values_.find(name);
    if (it == values_.end()) {
      throw ArgumentError("no design parameter '" + name + "'");
    }
    return it->second;
  }
  /// All parameters in name order.
  const std::map<std::string, double>& values() const { return values_; }
  friend bool operator==(const DesignParameters&,
                         const DesignParameters&) = default;

 private:
  std::map<std::string, double> values_;
};

}  // namespace furrow
