#pragma once
// The simulator's scenario sections (private to furrow_io): one reader per
// section, each returning its part's config; the controller's sections are
// read by the control side's readers (src/config/section_readers.h) with
// the facts below. The orchestration, with overrides, is
// src/io/scenario_loader.cc.

#include <optional>
#include <string>

#include "config/section_readers.h"
#include "furrow/config/mission_loader.h"
#include "furrow/io/scenario_loader.h"

namespace furrow::io {

/// The vehicle section (a mapping, from the scenario or its own file):
/// out->scenario.vehicle, the URDF and where it came from.
void ReadVehicle(const Value& v, LoadedScenario* out);

/// The scenario's settings of its vehicle, read from the root mapping m:
/// the initial pose (given) and speed, the payload, the CG shift and the
/// terrain.
void ReadVehicleSettings(MapReader& m, const Pose2& pose, VehicleSpec* vehicle);

/// The facts a controller knows of the vehicle, from the plant's models
/// (the rear radius by payload from the four-wheel tyre model).
VehicleFacts SimVehicleFacts(const VehicleSpec& vehicle,
                             double rear_wheel_radius_m,
                             const PoseSensorParams& pose_sensor);

/// The `sensors` section (all but the pose sensor).
void ReadSensors(const Value& v, SensorSuite* ss);

/// The `pose_sensor` section.
void ReadPoseSensor(const Value& v, PoseSensorParams* p);

/// The facts a controller knows of the sensors fitted.
SensorFacts SimSensorFacts(const SensorSuite& sensors);

}  // namespace furrow::io
