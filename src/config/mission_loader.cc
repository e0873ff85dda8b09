// The controller process's reading of a scenario file: the facts of the
// vehicle (its YAML and URDF) and the sensors, read for what a controller
// knows; then the world, controller and route sections with the readers the
// simulator uses.
#include "furrow/config/mission_loader.h"

#include <algorithm>
#include <optional>
#include <string>
#include <utility>

#include "config/section_readers.h"
#include "furrow/config/urdf_description.h"
#include "furrow/control/mission_controller.h"
#include "furrow/core/angles.h"
#include "furrow/core/error.h"

namespace furrow {
namespace {

using io::MapReader;
using io::Range;
using io::Value;

constexpr MapReader::AnyKeys kAnyKeys{};

// The optional mapping at `key` of m, read for some of its keys only.
std::optional<MapReader> Section(MapReader& m, const std::string& key) {
  if (auto v = m.Optional(key)) return MapReader(*v, kAnyKeys);
  return std::nullopt;
}

// The vehicle's facts from its mapping `v` (the vehicle file or the inline
// section) and the scenario's settings of it in `root`. The arithmetic is
// the simulator's (vehicle_reader.cc, plant/vehicle.h): the same values
// from the same text.
VehicleFacts ReadVehicleFacts(const Value& v, MapReader& root) {
  MapReader m(v, kAnyKeys);
  VehicleFacts f;
  f.model = m.Required("model").AsEnum(
      {"kinematic_bicycle", "dynamic_bicycle", "four_wheel",
       "differential_drive"});
  const bool kin = f.model == "kinematic_bicycle";
  const bool dyn = f.model == "dynamic_bicycle";
  const bool four = f.model == "four_wheel";
  const bool diff = f.model == "differential_drive";
  const Value urdf = m.Required("urdf");
  UrdfVehicle u;
  try {
    u = ReadUrdfVehicle(io::Resolve(v.file(), urdf.AsString()));
  } catch (const InputError& e) {
    urdf.Fail(std::string("the URDF it names is not usable: ") + e.what());
  }
  const double cg_ahead_of_rear = u.cg_x_m - u.rear_axle_x_m;
  f.has_wheel_rotation = !kin;
  f.four_wheel = four;

  double steer_max_rad = u.steer_max_rad;
  double steer_rate_max_radps = u.steer_rate_max_radps;
  if (auto s = Section(m, "steering")) {
    if (auto a = s->Optional("max_angle_deg")) {
      steer_max_rad = DegToRad(a->AsDouble(Range::Open(0.0, 90.0)));
    }
    if (auto r = s->Optional("max_rate_deg_s")) {
      steer_rate_max_radps = DegToRad(r->AsDouble(Range::Positive()));
    }
  }
  f.max_speed_mps = 1.0;
  if (auto d = Section(m, "drive")) {
    if (auto mode = d->Optional("mode")) {
      f.speed_drive = mode->AsEnum({"speed", "torque"}) == "speed";
    }
    f.max_speed_mps = d->Double("max_speed_mps", Range::Positive(), 1.0);
  }
  double mu = 0.7;
  if (auto t = Section(m, "tyres")) mu = t->Double("friction", Range::OpenClosed(0.0, 2.0), mu);
  double cg_shift_back_m = 0.0;
  if (auto d = Section(m, "dynamics")) {
    cg_shift_back_m = d->Double("cg_shift_back_m", Range::Any(), 0.0);
  }
  double payload_cg_x_m = 0.0;
  if (four) {
    MapReader p(m.Required("payload"), kAnyKeys);
    f.payload_max_kg = p.Double("max_mass_kg", Range::NonNegative());
    payload_cg_x_m = p.Double("cg_x_m", Range::Any()) - u.rear_axle_x_m;
    f.payload_initial_kg =
        p.Double("initial_mass_kg", Range::Closed(0.0, f.payload_max_kg));
  }
  // The scenario's settings of its vehicle.
  if (auto p = Section(root, "payload"); p && four) {
    f.payload_initial_kg =
        p->Double("initial_mass_kg", Range::Closed(0.0, f.payload_max_kg));
  }
  if (auto cg = root.Optional("cg_shift_back_m"); cg && dyn) {
    cg_shift_back_m = cg->AsDouble(Range::Any());
  }
  if (auto t = Section(root, "terrain"); t && !kin) {
    mu = t->Double("default_friction", Range::OpenClosed(0.0, 2.0), mu);
  }

  const double virtual_wheelbase_m = std::max(0.5 * u.track_m, 0.1);
  f.tracker_wheelbase_m = diff ? virtual_wheelbase_m : u.wheelbase_m;
  f.tracker_steer_max_rad = diff ? DegToRad(60.0) : steer_max_rad;
  f.rear_wheel_radius_m = u.rear_wheel_radius_m;
  const double cg_to_front_m = u.wheelbase_m - cg_ahead_of_rear;
  if (dyn) {
    const double a = cg_to_front_m + cg_shift_back_m;
    f.reference_ahead_m = u.wheelbase_m - a;
  } else if (four) {
    // FourWheelVehicle::Mass at the initial payload: the CG ahead of the
    // rear axle.
    const double mp = std::max(f.payload_initial_kg, 0.0);
    const double m0 = u.mass_kg;
    const double total = m0 + mp;
    f.reference_ahead_m = (m0 * cg_ahead_of_rear + mp * payload_cg_x_m) / total;
  }

  DesignParameters& d = f.design_parameters;
  d.Set("max_speed_mps", f.max_speed_mps);
  d.Set("steer_max_rad", diff ? 0.0 : steer_max_rad);
  if (kin) {
    d.Set("wheelbase_m", u.wheelbase_m);
    d.Set("steer_rate_max_radps", steer_rate_max_radps);
  }
  if (dyn) {
    d.Set("wheelbase_m", u.wheelbase_m);
    d.Set("mass_kg", u.mass_kg);
    d.Set("cg_to_front_m", cg_to_front_m);
    d.Set("cg_shift_back_m", cg_shift_back_m);
    d.Set("friction", mu);
  }
  if (four) {
    d.Set("wheelbase_m", u.wheelbase_m);
    d.Set("mass_kg", u.mass_kg);
    d.Set("payload_initial_kg", f.payload_initial_kg);
    d.Set("friction", mu);
    d.Set("rear_wheel_radius_m", u.rear_wheel_radius_m);
  }
  if (diff) {
    d.Set("track_m", u.track_m);
    d.Set("mass_kg", u.mass_kg);
  }
  f.arms = u.arms;
  io::ReadArmLimits(m.Optional("arms"), v, urdf, &f.arms);
  f.arm_mount = ArmMount{-u.rear_axle_x_m - f.reference_ahead_m, -UrdfGroundZ(u)};
  return f;
}

// The sensors' facts from the `sensors` section. The defaults are those of
// the sensor models' parameters (furrow/sensors/*.h); a test keeps them
// equal.
SensorFacts ReadSensorFacts(const std::optional<Value>& v) {
  SensorFacts f;
  f.counts_per_revolution = 1024;
  f.vision_mount_offset_m = Vec2(0.3, 0.0);
  f.range_noise_m = 0.02;
  f.bearing_noise_rad = 0.01;
  f.wall_distance_noise_m = 0.01;
  f.wall_angle_noise_rad = 0.01;
  f.gnss_noise_m = 0.02;
  f.imu_rate_noise_radps = 0.002;
  if (!v) return f;
  MapReader m(*v, kAnyKeys);
  if (auto g = Section(m, "gnss")) {
    f.has_gnss = true;
    if (auto a = g->Optional("antenna_offset")) f.gnss_antenna_offset_m = io::ReadVec2(*a);
    f.gnss_noise_m = g->Double("noise_m", Range::NonNegative(), f.gnss_noise_m);
  }
  if (auto i = Section(m, "imu")) {
    f.has_imu = true;
    f.imu_rate_noise_radps =
        i->Double("rate_noise_radps", Range::NonNegative(), f.imu_rate_noise_radps);
  }
  if (auto e = Section(m, "encoders")) {
    f.has_encoders = true;
    if (auto c = e->Optional("counts_per_revolution")) {
      f.counts_per_revolution = static_cast<int>(c->AsInt(1, 1 << 24));
    }
  }
  if (auto tr = m.Optional("tag_readers")) {
    for (const Value& r : tr->AsSequence(1, 8)) {
      MapReader rm(r, kAnyKeys);
      ReaderFacts reader;
      if (auto o = rm.Optional("mount_offset")) reader.mount_offset_m = io::ReadVec2(*o);
      reader.half_length_m =
          rm.Double("half_length_m", Range::Positive(), reader.half_length_m);
      reader.half_width_m = rm.Double("half_width_m", Range::Positive(), reader.half_width_m);
      f.tag_readers.push_back(reader);
    }
  }
  if (auto vv = Section(m, "vision")) {
    f.has_vision = true;
    if (auto o = vv->Optional("mount_offset")) f.vision_mount_offset_m = io::ReadVec2(*o);
    f.range_noise_m = vv->Double("range_noise_m", Range::NonNegative(), f.range_noise_m);
    f.bearing_noise_rad = DegToRad(vv->Double("bearing_noise_deg", Range::NonNegative(),
                                              RadToDeg(f.bearing_noise_rad)));
    f.wall_distance_noise_m = vv->Double("wall_distance_noise_m", Range::NonNegative(),
                                         f.wall_distance_noise_m);
    f.wall_angle_noise_rad = DegToRad(vv->Double(
        "wall_angle_noise_deg", Range::NonNegative(), RadToDeg(f.wall_angle_noise_rad)));
  }
  f.has_radius_estimator = m.Optional("radius_estimator").has_value();
  return f;
}

}  // namespace

LoadedMission LoadMissionConfig(const std::string& path) {
  LoadedMission out;
  out.scenario_path = path;
  const Value root = io::LoadYamlFile(path);
  MapReader m(root, kAnyKeys);
  out.name = m.String("name");

  const Value veh = m.Required("vehicle");
  if (veh.IsScalar()) {
    const std::string file = io::Resolve(path, veh.AsString());
    std::optional<Value> vehicle_file;
    try {
      vehicle_file = io::LoadYamlFile(file);
    } catch (const InputError& e) {
      if (e.where().line == 0) veh.Fail(e.what());  // missing file
      throw;
    }
    out.vehicle = ReadVehicleFacts(*vehicle_file, m);
  } else {
    out.vehicle = ReadVehicleFacts(veh, m);
  }
  const Pose2 pose = io::ReadInitialPose(m.Optional("initial_pose"));
  if (auto wv = m.Optional("world")) out.world = io::ReadWorld(*wv);
  out.sensors = ReadSensorFacts(m.Optional("sensors"));
  {
    MapReader pm(m.Required("pose_sensor"), kAnyKeys);
    out.vehicle.design_parameters.Set(
        "pose_period_s",
        DurationSeconds(FromSeconds(pm.Double("period_s", io::kPeriodRange))));
  }
  io::ControllerSection cs = io::ReadController(
      m.Required("controller"),
      io::ControllerContext{out.vehicle, out.sensors, out.world, pose, path});
  out.mission = std::move(cs.mission);
  io::RouteCoverage coverage;
  io::ReadRoute(m.Optional("route"), root, &out.mission, &coverage);
  // The controller the process will run, built once so that every check
  // of its parts (route manager, feeding sequence, wheel-radius estimator)
  // is reported here, at the controller key, not when it starts.
  if (out.mission.kind != ControllerKind::kPlayback) {
    try {
      const MissionController check(out.mission);
    } catch (const ArgumentError& e) {
      m.Required("controller").Fail(e.what());
    }
  }
  return out;
}

}  // namespace furrow
