#include "furrow/io/scenario_loader.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <utility>

#include "furrow/core/angles.h"
#include "furrow/core/error.h"
#include "furrow/control/speed_control.h"
#include "furrow/io/csv_table.h"
#include "furrow/plant/four_wheel_vehicle.h"
#include "furrow/plant/plant.h"
#include "furrow/world/world.h"
#include "config/yaml_reader.h"

namespace furrow {
namespace {

using io::MapReader;
using io::Range;
using io::Value;
namespace fs = std::filesystem;

// Periods from 1 microsecond to 1 hour: finer than any sensor or controller
// of a ground vehicle, and safely above the 1 ns time resolution.
const Range kPeriodRange = Range::Closed(1e-6, 3600.0);

std::string Fmt(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

std::string Resolve(const std::string& base_file, const std::string& rel) {
  fs::path p(rel);
  if (p.is_absolute()) return p.string();
  return (fs::path(base_file).parent_path() / p).lexically_normal().string();
}

// A tyre: the cornering stiffness, and either the vertical stiffness or
// (four_wheel only) the fall of the effective radius from the empty to the
// full payload, returned in *radius_change to be turned into k_z once the
// payload is known (ResolveRadiusChange).
void ReadTyre(const Value& v, const std::string& model, TyreParams* t,
              std::optional<Value>* radius_change) {
  MapReader m(v, {"cornering_stiffness_n_per_rad", "vertical_stiffness_n_per_m",
                  "radius_change_full_load_m"});
  t->cornering_stiffness_n_per_rad =
      m.Double("cornering_stiffness_n_per_rad", Range::Positive());
  const std::optional<Value> kz = m.Optional("vertical_stiffness_n_per_m");
  const std::optional<Value> rc = m.Optional("radius_change_full_load_m");
  if (kz && rc) {
    rc->Fail("give either vertical_stiffness_n_per_m or "
             "radius_change_full_load_m, not both");
  }
  if (!kz && !rc) {
    v.Fail("missing required key 'vertical_stiffness_n_per_m' (or, for "
           "model four_wheel, 'radius_change_full_load_m')");
  }
  if (kz) {
    t->vertical_stiffness_n_per_m = kz->AsDouble(Range::Positive());
    return;
  }
  if (model != "four_wheel") {
    rc->Fail("radius_change_full_load_m needs model four_wheel (the fall of "
             "the effective radius from the empty to the full payload); "
             "model " + model + " has no payload: give "
             "vertical_stiffness_n_per_m");
  }
  rc->AsDouble(Range::Positive());
  *radius_change = rc;
}

// The plant's static state (at rest, level, no drive force) of a four-wheel
// vehicle carrying payload_kg: its wheel loads and effective radii.
struct StaticWheels {
  std::array<double, 4> fz{};
  std::array<double, 4> radius_m{};
};
StaticWheels StaticWheelsAt(const FourWheelParams& params, double payload_kg) {
  FourWheelParams p = params;
  p.payload_initial_kg = payload_kg;
  p.initial_speed_mps = 0.0;
  p.initial_steer_rad = 0.0;
  const FourWheelVehicle v(p);
  std::array<double, FourWheelVehicle::kNumStates> x{};
  v.InitialState(x.data());
  StaticWheels s;
  s.fz = v.ComputeWheels(x.data()).fz;
  PlantOutputs y;
  v.Outputs(0.0, x.data(), &y);
  s.radius_m = y.wheel_radius_m;
  return s;
}

// The mean effective radius of the two rear tyres at rest with payload_kg.
double RearRadiusAt(const FourWheelParams& p, double payload_kg) {
  const StaticWheels s = StaticWheelsAt(p, payload_kg);
  return 0.5 * (s.radius_m[kRearLeft] + s.radius_m[kRearRight]);
}

// radius_change_full_load_m -> k_z: with R_e = R0 - Fz / (3 k_z) per tyre,
// R_e(empty) - R_e(full) = (Fz_full - Fz_empty) / (3 k_z) = change, so
// k_z = (Fz_full - Fz_empty) / (3 change), Fz the tyre's static load (half
// its axle's) at payload 0 and payload.max_mass_kg.
void ResolveRadiusChange(const Value& vehicle, const std::optional<Value>& front_rc,
                         const std::optional<Value>& rear_rc, FourWheelParams* p) {
  if (!front_rc && !rear_rc) return;
  for (const auto* rc : {&front_rc, &rear_rc}) {
    if (*rc && !(p->payload_max_kg > 0.0)) {
      (*rc)->Fail("radius_change_full_load_m needs a payload to change the "
                  "load: payload.max_mass_kg is " + Fmt(p->payload_max_kg) +
                  "; give vertical_stiffness_n_per_m");
    }
  }
  // Placeholders: the static loads do not depend on k_z.
  if (front_rc) p->front_tyre.vertical_stiffness_n_per_m = 1.0;
  if (rear_rc) p->rear_tyre.vertical_stiffness_n_per_m = 1.0;
  std::string why;
  if (!p->IsValid(&why)) vehicle.Fail("vehicle: " + why);
  const StaticWheels empty = StaticWheelsAt(*p, 0.0);
  const StaticWheels full = StaticWheelsAt(*p, p->payload_max_kg);
  auto resolve = [&](const Value& rc, int left, int right, TyreParams* t,
                     const char* axle) {
    const double change = rc.AsDouble(Range::Positive());
    const double fz0 = 0.5 * (empty.fz[left] + empty.fz[right]);
    const double fz1 = 0.5 * (full.fz[left] + full.fz[right]);
    if (!(fz1 > fz0)) {
      rc.Fail(std::string("the payload does not load the ") + axle +
              " tyres (" + Fmt(fz0) + " N empty, " + Fmt(fz1) +
              " N full); give vertical_stiffness_n_per_m");
    }
    const double kz = (fz1 - fz0) / (3.0 * change);
    const double r_full = t->unloaded_radius_m - fz1 / (3.0 * kz);
    if (!(r_full > 0.0)) {
      rc.Fail("value " + Fmt(change) + " gives the " + axle +
              " tyres k_z = " + Fmt(kz) + " N/m and an effective radius of " +
              Fmt(r_full) + " m at full load (R0 " + Fmt(t->unloaded_radius_m) +
              " m, " + Fmt(fz0) + " N empty, " + Fmt(fz1) +
              " N full); expected a radius > 0");
    }
    t->vertical_stiffness_n_per_m = kz;
  };
  if (front_rc) resolve(*front_rc, kFrontLeft, kFrontRight, &p->front_tyre, "front");
  if (rear_rc) resolve(*rear_rc, kRearLeft, kRearRight, &p->rear_tyre, "rear");
}

// What the model needs from the URDF, with an error at the urdf key.
void NeedSteering(const Value& urdf, const UrdfVehicle& u, const char* model) {
  if (u.num_steer_joints == 0) {
    urdf.Fail(std::string("model ") + model +
              " needs a steering joint, but the URDF has none (a revolute "
              "joint with a vertical axis and a <limit>)");
  }
}

// The vehicle section: a mapping, from the scenario or its own file.
void ReadVehicle(const Value& v, LoadedScenario* out) {
  MapReader m(v, {"name", "model", "urdf", "steering", "drive", "tyres",
                  "roll", "payload", "skid", "dynamics"});
  VehicleSpec& spec = out->scenario.vehicle;
  spec.name = m.String("name", "");
  const Value model_v = m.Required("model");
  const std::string model = model_v.AsEnum(
      {"kinematic_bicycle", "dynamic_bicycle", "four_wheel",
       "differential_drive"});
  const Value urdf = m.Required("urdf");
  out->urdf_path = Resolve(v.file(), urdf.AsString());
  try {
    out->urdf = LoadUrdfVehicle(out->urdf_path);
  } catch (const InputError& e) {
    // Say which file named the URDF, then what is wrong with it.
    urdf.Fail(std::string("the URDF it names is not usable: ") + e.what());
  }
  const UrdfVehicle& u = out->urdf;
  if (spec.name.empty()) spec.name = u.name;
  const double ground_z = [&] {
    double z = 0.0;
    int n = 0;
    for (const auto& w : u.wheels) {
      if (!w.steered) {
        z += w.z_m - w.radius_m;
        ++n;
      }
    }
    return n > 0 ? z / n : 0.0;
  }();
  const double cg_height = u.cg_z_m - ground_z;
  const double cg_ahead_of_rear = u.cg_x_m - u.rear_axle_x_m;

  // Sections per model: which are allowed and required.
  const bool kin = model == "kinematic_bicycle";
  const bool dyn = model == "dynamic_bicycle";
  const bool four = model == "four_wheel";
  const bool diff = model == "differential_drive";
  spec.model = kin    ? VehicleModel::kKinematicBicycle
               : dyn  ? VehicleModel::kDynamicBicycle
               : four ? VehicleModel::kFourWheel
                      : VehicleModel::kDifferentialDrive;
  auto forbid = [&](const char* key, const char* why) {
    if (auto x = m.Optional(key)) {
      x->Fail(std::string("section '") + key + "' does not apply to model " +
              model + "; " + why);
    }
  };

  // Steering.
  SteeringParams steering;
  SteerAxle axle = SteerAxle::kFront;
  bool ackermann = false;
  if (!diff) {
    NeedSteering(urdf, u, model.c_str());
    steering.max_angle_rad = u.steer_max_rad;
    steering.max_rate_radps = u.steer_rate_max_radps;
    std::optional<Value> sv_opt = m.Optional("steering");
    if (!sv_opt) {
      if (!(u.steer_rate_max_radps > 0.0)) {
        v.Fail("missing key 'steering' with max_rate_deg_s (the URDF "
               "steering joint gives no velocity limit)");
      }
    } else {
      const Value& sv = *sv_opt;
      MapReader sm(sv, {"axle", "time_constant_s", "max_angle_deg",
                        "max_rate_deg_s", "dead_time_s", "ackermann"});
      if (auto a = sm.Optional("axle")) {
        axle = a->AsEnum({"front", "rear"}) == "front" ? SteerAxle::kFront
                                                       : SteerAxle::kRear;
        if (four && axle == SteerAxle::kRear) {
          a->Fail("model four_wheel steers the front axle; expected 'front'");
        }
      }
      steering.time_constant_s = sm.Double("time_constant_s", Range::Positive(),
                                           steering.time_constant_s);
      if (auto a = sm.Optional("max_angle_deg")) {
        steering.max_angle_rad = DegToRad(a->AsDouble(Range::Open(0.0, 90.0)));
      }
      if (auto r = sm.Optional("max_rate_deg_s")) {
        steering.max_rate_radps = DegToRad(r->AsDouble(Range::Positive()));
      } else if (!(u.steer_rate_max_radps > 0.0)) {
        sv.Fail("no steering rate limit: give max_rate_deg_s here or a "
                "velocity limit on the URDF steering joint");
      }
      spec.steer_dead_time_ns =
          FromSeconds(sm.Double("dead_time_s", Range::Closed(0.0, 10.0), 0.0));
      if (auto a = sm.Optional("ackermann")) {
        if (!four) a->Fail("ackermann applies to model four_wheel only");
        ackermann = a->AsBool();
      }
    }
    if (!(steering.max_angle_rad < kPi / 2)) {
      urdf.Fail("steer limit from the URDF is " + Fmt(steering.max_angle_rad) +
                " rad; expected < pi/2 (or give steering.max_angle_deg)");
    }
  } else {
    forbid("steering", "a differential drive steers with its wheel speeds");
  }

  // Drive (optional: a 0.1 s lag and 1 m/s by default).
  DriveParams drive;
  drive.max_speed_mps = 1.0;
  drive.time_constant_s = 0.1;
  if (auto dv = m.Optional("drive")) {
    MapReader dm(*dv, {"mode", "time_constant_s", "max_speed_mps",
                       "max_accel_mps2", "dead_time_s"});
    if (auto mv = dm.Optional("mode")) {
      if (mv->AsEnum({"speed", "torque"}) == "torque") {
        if (!dyn && !four) {
          mv->Fail("torque mode needs a model with tyre forces "
                   "(dynamic_bicycle or four_wheel), not " + model);
        }
        drive.mode = DriveMode::kTorque;
      }
    }
    drive.time_constant_s =
        dm.Double("time_constant_s", Range::Positive(), drive.time_constant_s);
    drive.max_speed_mps =
        dm.Double("max_speed_mps", Range::Positive(), drive.max_speed_mps);
    drive.max_accel_mps2 =
        dm.Double("max_accel_mps2", Range::Positive(), drive.max_accel_mps2);
    spec.drive_dead_time_ns =
        FromSeconds(dm.Double("dead_time_s", Range::Closed(0.0, 10.0), 0.0));
  }

  // Tyres.
  TyreParams front, rear;
  std::optional<Value> front_change, rear_change;  // radius_change_full_load_m
  TyreModel tyre_model = TyreModel::kFiala;
  double mu = 0.7;
  if (!kin) {
    const Value tv = m.Required("tyres");
    MapReader tm(tv, {"friction", "model", "front", "rear"});
    mu = tm.Double("friction", Range::OpenClosed(0.0, 2.0), mu);
    if (auto tmod = tm.Optional("model")) {
      tyre_model = tmod->AsEnum({"fiala", "linear"}) == "fiala"
                       ? TyreModel::kFiala
                       : TyreModel::kLinear;
    }
    if (diff) {
      // The skid-steer model uses friction only; stiffnesses may be given
      // for documentation but are not needed.
      if (auto f = tm.Optional("front")) ReadTyre(*f, model, &front, &front_change);
      if (auto r = tm.Optional("rear")) ReadTyre(*r, model, &rear, &rear_change);
    } else {
      ReadTyre(tm.Required("front"), model, &front, &front_change);
      ReadTyre(tm.Required("rear"), model, &rear, &rear_change);
    }
    front.unloaded_radius_m =
        u.front_wheel_radius_m > 0 ? u.front_wheel_radius_m : u.rear_wheel_radius_m;
    rear.unloaded_radius_m = u.rear_wheel_radius_m;
  } else {
    forbid("tyres", "the kinematic bicycle has no tyre forces");
  }

  if (kin) {
    KinematicBicycleParams& p = spec.kinematic;
    p.steer_axle = axle;
    p.wheelbase_m = u.wheelbase_m;
    p.steer_max_rad = steering.max_angle_rad;
    p.steer_rate_max_radps = steering.max_rate_radps;
    p.steer_time_constant_s = steering.time_constant_s;
    p.speed_max_mps = drive.max_speed_mps;
    p.drive_time_constant_s = drive.time_constant_s;
    p.accel_max_mps2 = drive.max_accel_mps2;
    out->wheel_radius_m = u.rear_wheel_radius_m;
  }
  if (dyn) {
    DynamicBicycleParams& p = spec.dynamic;
    p.steer_axle = axle;
    p.mass_kg = u.mass_kg;
    p.yaw_inertia_kg_m2 = u.yaw_inertia_kg_m2;
    p.wheelbase_m = u.wheelbase_m;
    p.cg_to_front_m = u.wheelbase_m - cg_ahead_of_rear;
    p.cg_height_m = cg_height;
    p.front_tyre = front;
    p.rear_tyre = rear;
    p.tyres_per_axle = u.num_rear_wheels >= 2 ? 2 : 1;
    p.tyre_model = tyre_model;
    p.terrain = FrictionMap(mu);
    p.steering = steering;
    p.drive = drive;
    if (!(p.cg_to_front_m > 0.0 && p.cg_to_front_m < p.wheelbase_m)) {
      urdf.Fail("the URDF's CG is " + Fmt(cg_ahead_of_rear) +
                " m ahead of the rear axle; expected between the axles (0, " +
                Fmt(u.wheelbase_m) + ")");
    }
  }
  // Low-speed blend and the CG shift (dynamic models).
  if (auto dv = m.Optional("dynamics")) {
    if (!dyn && !four) {
      dv->Fail("section 'dynamics' applies to dynamic_bicycle and four_wheel");
    }
    MapReader dm(*dv, {"cg_shift_back_m", "blend_low_mps", "blend_high_mps",
                       "kinematic_relaxation_s"});
    if (auto c = dm.Optional("cg_shift_back_m")) {
      if (!dyn) c->Fail("cg_shift_back_m applies to dynamic_bicycle");
      spec.dynamic.cg_shift_back_m = c->AsDouble(Range::Any());
      const double a = spec.dynamic.a_m();
      if (!(a > 0.0 && a < spec.dynamic.wheelbase_m)) {
        c->Fail("value " + Fmt(spec.dynamic.cg_shift_back_m) +
                " puts the CG outside the axles (a = " + Fmt(a) +
                " m); expected a in (0, " + Fmt(spec.dynamic.wheelbase_m) + ")");
      }
    }
    const double lo = dm.Double("blend_low_mps", Range::NonNegative(),
                                dyn ? spec.dynamic.blend_low_mps
                                    : spec.four_wheel.blend_low_mps);
    const double hi = dm.Double("blend_high_mps", Range::NonNegative(),
                                dyn ? spec.dynamic.blend_high_mps
                                    : spec.four_wheel.blend_high_mps);
    const double tk = dm.Double("kinematic_relaxation_s", Range::Positive(),
                                spec.dynamic.kinematic_relaxation_s);
    if (hi < lo) dv->Fail("blend_high_mps must be >= blend_low_mps");
    spec.dynamic.blend_low_mps = spec.four_wheel.blend_low_mps = lo;
    spec.dynamic.blend_high_mps = spec.four_wheel.blend_high_mps = hi;
    spec.dynamic.kinematic_relaxation_s = spec.four_wheel.kinematic_relaxation_s = tk;
  }
  if (four) {
    FourWheelParams& p = spec.four_wheel;
    if (u.num_front_wheels != 2 || u.num_rear_wheels != 2) {
      urdf.Fail("model four_wheel needs 2 steered and 2 rear wheels; the URDF "
                "has " + std::to_string(u.num_front_wheels) + " and " +
                std::to_string(u.num_rear_wheels));
    }
    p.mass_kg = u.mass_kg;
    p.cg_x_m = cg_ahead_of_rear;
    p.cg_height_m = cg_height;
    p.yaw_inertia_kg_m2 = u.yaw_inertia_kg_m2;
    p.roll_inertia_kg_m2 = u.roll_inertia_kg_m2;
    p.wheelbase_m = u.wheelbase_m;
    p.front_track_m = u.front_track_m;
    p.rear_track_m = u.track_m;
    p.front_tyre = front;
    p.rear_tyre = rear;
    p.tyre_model = tyre_model;
    p.terrain = FrictionMap(mu);
    p.ackermann = ackermann;
    p.steering = steering;
    p.drive = drive;
    const Value rv = m.Required("roll");
    MapReader rm(rv, {"stiffness_nm_per_rad", "damping_nms_per_rad"});
    p.roll_stiffness_nm_per_rad =
        rm.Double("stiffness_nm_per_rad", Range::Positive());
    p.roll_damping_nms_per_rad =
        rm.Double("damping_nms_per_rad", Range::NonNegative());
    const Value pv = m.Required("payload");
    MapReader pm(pv, {"max_mass_kg", "cg_x_m", "cg_z_m", "initial_mass_kg"});
    p.payload_max_kg = pm.Double("max_mass_kg", Range::NonNegative());
    const Value px = pm.Required("cg_x_m");
    p.payload_cg_x_m = px.AsDouble(Range::Any()) - u.rear_axle_x_m;
    if (!(p.payload_cg_x_m > 0.0 && p.payload_cg_x_m < p.wheelbase_m)) {
      px.Fail("payload CG is " + Fmt(p.payload_cg_x_m) +
              " m ahead of the rear axle; expected between the axles");
    }
    p.payload_cg_z_m = pm.Double("cg_z_m", Range::NonNegative());
    const Value pi = pm.Required("initial_mass_kg");
    p.payload_initial_kg = pi.AsDouble(Range::Closed(0.0, p.payload_max_kg));
    if (!(cg_ahead_of_rear > 0.0 && cg_ahead_of_rear < u.wheelbase_m)) {
      urdf.Fail("the URDF's CG is " + Fmt(cg_ahead_of_rear) +
                " m ahead of the rear axle; expected between the axles");
    }
    ResolveRadiusChange(v, front_change, rear_change, &p);
  } else {
    forbid("roll", "only model four_wheel has roll");
    forbid("payload", "only model four_wheel carries a payload");
  }
  if (diff) {
    DifferentialDriveParams& p = spec.differential;
    p.mass_kg = u.mass_kg;
    p.yaw_inertia_kg_m2 = u.yaw_inertia_kg_m2;
    p.track_m = u.track_m;
    if (!(p.track_m > 0.0)) {
      urdf.Fail("model differential_drive needs wheels on both sides; the "
                "URDF's wheels give a track of " + Fmt(p.track_m) + " m");
    }
    p.wheel_x_m.clear();
    for (const auto& w : u.wheels) {
      if (w.y_m > 0.0) p.wheel_x_m.push_back(w.x_m - u.cg_x_m);
    }
    p.wheel_radius_m = u.rear_wheel_radius_m;
    p.terrain = FrictionMap(mu);
    p.drive = drive;
    const Value kv = m.Required("skid");
    MapReader km(kv, {"lateral_friction", "slip_speed_mps"});
    p.lateral_friction = km.Double("lateral_friction", Range::NonNegative());
    p.slip_speed_mps =
        km.Double("slip_speed_mps", Range::Positive(), p.slip_speed_mps);
    p.speed_steer_commands = true;  // until a controller commands the sides
    p.virtual_wheelbase_m = std::max(0.5 * p.track_m, 0.1);
  } else {
    forbid("skid", "only model differential_drive skids to turn");
  }
  out->wheel_radius_m = u.rear_wheel_radius_m;
  out->mass_kg = u.mass_kg;
  std::string why;
  if (!spec.IsValid(&why)) v.Fail("vehicle: " + why);
}

void ReadIntegrator(const Value& v, CoSimOptions* sim) {
  IntegratorOptions* o = &sim->integrator;
  MapReader m(v, {"method", "rel_tol", "abs_tol", "max_step_s",
                  "max_num_steps", "warm_restart", "interpolate_samples"});
  if (auto meth = m.Optional("method")) {
    const std::string name = meth->AsEnum(
        {"dopri5", "ros34pw2", "erk", "adams", "bdf"});
    o->method = name == "dopri5"     ? IntegratorOptions::Method::kDopri5
                : name == "ros34pw2" ? IntegratorOptions::Method::kRos34pw2
                : name == "erk"      ? IntegratorOptions::Method::kErk
                : name == "adams"    ? IntegratorOptions::Method::kAdams
                                     : IntegratorOptions::Method::kBdf;
  }
  o->rel_tol = m.Double("rel_tol", Range::Open(0.0, 1.0), o->rel_tol);
  o->abs_tol = m.Double("abs_tol", Range::Open(0.0, 1.0), o->abs_tol);
  o->max_step_s = m.Double("max_step_s", Range::NonNegative(), o->max_step_s);
  if (auto n = m.Optional("max_num_steps")) {
    o->max_num_steps = static_cast<long>(n->AsInt(1, 1000000000));
  }
  if (auto w = m.Optional("warm_restart")) o->warm_restart = w->AsBool();
  if (auto d = m.Optional("interpolate_samples")) {
    sim->interpolate_samples = d->AsBool();
  }
}

}  // namespace

namespace {

std::vector<Vec2> ReadPoints(const Value& v, std::size_t min_len,
                             bool distinct_consecutive) {
  std::vector<Vec2> pts;
  for (const Value& w : v.AsSequence(min_len)) {
    const auto xy = w.AsSequence(2, 2);
    pts.emplace_back(xy[0].AsDouble(), xy[1].AsDouble());
    if (distinct_consecutive && pts.size() >= 2 &&
        (pts.back() - pts[pts.size() - 2]).norm() <= 0.0) {
      w.Fail("waypoint repeats the previous one; consecutive waypoints "
             "must differ");
    }
  }
  return pts;
}

// Recorded commands: t plus any of the command columns.
CommandPlayback ReadPlayback(const Value& file_v, const std::string& path,
                             VehicleModel model, bool* has_sides) {
  const CsvTable t =
      LoadCsvTable(path, {}, {"speed", "steer", "left_speed", "right_speed",
                              "dispense_rate", "torque"});
  if (t.columns.size() < 2) {
    file_v.Fail("command file '" + path +
                "' has only a t column; expected at least one of speed, "
                "steer, left_speed, right_speed, dispense_rate, torque");
  }
  const bool sides = t.Column("left_speed") >= 0 || t.Column("right_speed") >= 0;
  *has_sides = sides;
  if (sides && model != VehicleModel::kDifferentialDrive) {
    file_v.Fail("command file '" + path +
                "' has left_speed/right_speed columns, which only a "
                "differential_drive vehicle takes");
  }
  CommandPlayback p;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    Controlled c;
    for (std::size_t k = 1; k < t.columns.size(); ++k) {
      const std::string& col = t.columns[k];
      const double val = t.rows[r][k];
      if (col == "speed") c.speed_cmd_mps = val;
      if (col == "steer") c.steer_cmd_rad = val;
      if (col == "left_speed") c.left_speed_cmd_mps = val;
      if (col == "right_speed") c.right_speed_cmd_mps = val;
      if (col == "torque") c.drive_torque_cmd_nm = val;
      if (col == "dispense_rate") {
        if (val < 0.0) {
          throw InputError(SourceLocation{path, t.lines[r], 0}, "dispense_rate",
                           "value " + Fmt(val) + " is out of range; expected >= 0");
        }
        c.dispense_rate_kgps = val;
      }
    }
    p.times_ns.push_back(FromSeconds(t.rows[r][0]));
    p.commands.push_back(c);
    if (p.times_ns.size() >= 2 &&
        p.times_ns.back() <= p.times_ns[p.times_ns.size() - 2]) {
      throw InputError(SourceLocation{path, t.lines[r], 1}, "t",
                       "value " + Fmt(t.rows[r][0]) +
                           " is within 1 ns of the previous row; expected "
                           "strictly increasing times");
    }
  }
  return p;
}

RecordedPath ReadRecordedPath(const std::string& path) {
  const CsvTable t = LoadCsvTable(path, {"x", "y"}, {"yaw"});
  RecordedPath r;
  const int cx = t.Column("x"), cy = t.Column("y"), cyaw = t.Column("yaw");
  for (const auto& row : t.rows) {
    r.t_s.push_back(row[0]);
    r.x_m.push_back(row[static_cast<std::size_t>(cx)]);
    r.y_m.push_back(row[static_cast<std::size_t>(cy)]);
    if (cyaw >= 0) r.yaw_rad.push_back(row[static_cast<std::size_t>(cyaw)]);
  }
  return r;
}

void SetTerrain(VehicleSpec* v, const FrictionMap& map) {
  v->dynamic.terrain = map;
  v->four_wheel.terrain = map;
  v->differential.terrain = map;
}

FrictionMap CurrentTerrain(const VehicleSpec& v) {
  switch (v.model) {
    case VehicleModel::kDynamicBicycle: return v.dynamic.terrain;
    case VehicleModel::kFourWheel: return v.four_wheel.terrain;
    case VehicleModel::kDifferentialDrive: return v.differential.terrain;
    default: return FrictionMap(0.7);
  }
}


Vec2 ReadVec2(const Value& v) {
  const auto xy = v.AsSequence(2, 2);
  return Vec2(xy[0].AsDouble(), xy[1].AsDouble());
}

SensorTiming ReadTiming(MapReader& m, SensorTiming t) {
  const double period_s =
      m.Double("period_s", kPeriodRange, DurationSeconds(t.period_ns));
  const double latency_s =
      m.Double("latency_s", Range::Closed(0.0, 10.0), DurationSeconds(t.latency_ns));
  t.period_ns = FromSeconds(period_s);
  t.latency_ns = FromSeconds(latency_s);
  t.dropout_probability = m.Double("dropout_probability",
                                   Range{0.0, 1.0, false, true},
                                   t.dropout_probability);
  if (latency_s / period_s > 1e5) {
    m.value().Fail("latency_s / period_s = " + Fmt(latency_s / period_s) +
                   "; expected at most 1e5 samples in flight");
  }
  return t;
}

void ReadWorld(const Value& v, World* w) {
  MapReader m(v, {"cage_row", "tags", "landmarks", "walls"});
  if (auto cr = m.Optional("cage_row")) {
    MapReader c(*cr, {"origin", "angle_deg", "num_cages", "cage_length_m",
                      "placement_length_m", "portion_kg", "tag_spacing_m",
                      "tag_offset_m", "lane_entry_m", "door_pole_gap_m"});
    CageRowSpec spec;
    if (auto o = c.Optional("origin")) spec.origin = ReadVec2(*o);
    spec.angle_rad = DegToRad(c.Double("angle_deg", Range::Closed(-360, 360), 0.0));
    if (auto n = c.Optional("num_cages")) {
      spec.num_cages = static_cast<int>(n->AsInt(1, 10000));
    }
    spec.cage_length_m = c.Double("cage_length_m", Range::Positive(), spec.cage_length_m);
    const std::optional<Value> plv = c.Optional("placement_length_m");
    spec.placement_length_m =
        plv ? plv->AsDouble(Range::OpenClosed(0.0, spec.cage_length_m))
            : std::min(spec.placement_length_m, spec.cage_length_m);
    spec.portion_kg = c.Double("portion_kg", Range::Closed(0.08, 0.3), spec.portion_kg);
    spec.tag_spacing_m = c.Double("tag_spacing_m", Range::Positive(), spec.tag_spacing_m);
    spec.tag_offset_m = c.Double("tag_offset_m", Range::Positive(), spec.tag_offset_m);
    spec.lane_entry_m = c.Double("lane_entry_m", Range::NonNegative(), spec.lane_entry_m);
    spec.door_pole_gap_m = c.Double("door_pole_gap_m", Range::Positive(), spec.door_pole_gap_m);
    *w = GenerateCageRow(spec);
  }
  if (auto tv = m.Optional("tags")) {
    for (const Value& t : tv->AsSequence()) {
      MapReader tm(t, {"id", "position"});
      const Value idv = tm.Required("id");
      const int id = static_cast<int>(idv.AsInt(0, 1000000000));
      if (w->FindTag(id) >= 0) {
        idv.Fail("tag id " + std::to_string(id) +
                 " is already used (cage-row tags are numbered from 100)");
      }
      w->tags.push_back({id, ReadVec2(tm.Required("position"))});
    }
  }
  if (auto lv = m.Optional("landmarks")) {
    for (const Value& l : lv->AsSequence()) {
      MapReader lm(l, {"id", "position"});
      const Value idv = lm.Required("id");
      const int id = static_cast<int>(idv.AsInt(0, 1000000000));
      if (w->FindLandmark(id) >= 0) {
        idv.Fail("landmark id " + std::to_string(id) +
                 " is already used (cage-row door poles are 1 to 4)");
      }
      w->landmarks.push_back({id, ReadVec2(lm.Required("position"))});
    }
  }
  if (auto wv = m.Optional("walls")) {
    for (const Value& x : wv->AsSequence()) {
      MapReader wm(x, {"from", "to"});
      const Wall wall{ReadVec2(wm.Required("from")), ReadVec2(wm.Required("to"))};
      if (!((wall.b - wall.a).norm() > 0.0)) {
        x.Fail("wall has zero length; expected distinct from and to");
      }
      w->walls.push_back(wall);
    }
  }
}

void ReadSensors(const Value& v, SensorSuite* ss) {
  MapReader m(v, {"gnss", "imu", "encoders", "tag_readers", "vision",
                  "radius_estimator"});
  if (auto re = m.Optional("radius_estimator")) {
    MapReader rm(*re, {"period_s", "latency_s", "dropout_probability", "bias_m",
                       "noise_m"});
    ss->has_radius_estimator = true;
    ss->radius_estimator.timing = ReadTiming(rm, ss->radius_estimator.timing);
    ss->radius_estimator.bias_m = rm.Double("bias_m", Range::Any(), ss->radius_estimator.bias_m);
    ss->radius_estimator.noise_m =
        rm.Double("noise_m", Range::NonNegative(), ss->radius_estimator.noise_m);
  }
  if (auto g = m.Optional("gnss")) {
    MapReader gm(*g, {"period_s", "latency_s", "dropout_probability",
                      "antenna_offset", "noise_m", "bias_m", "outages_s"});
    ss->has_gnss = true;
    ss->gnss.timing = ReadTiming(gm, ss->gnss.timing);
    if (auto a = gm.Optional("antenna_offset")) ss->gnss.antenna_offset_m = ReadVec2(*a);
    ss->gnss.noise_m = gm.Double("noise_m", Range::NonNegative(), ss->gnss.noise_m);
    if (auto b = gm.Optional("bias_m")) ss->gnss.bias_m = ReadVec2(*b);
    if (auto o = gm.Optional("outages_s")) {
      for (const Value& w : o->AsSequence()) {
        const Vec2 ab = ReadVec2(w);
        if (!(ab.y() > ab.x())) w.Fail("outage end must be after its start");
        ss->gnss.outages_s.emplace_back(ab.x(), ab.y());
      }
    }
  }
  if (auto i = m.Optional("imu")) {
    MapReader im(*i, {"period_s", "latency_s", "dropout_probability",
                      "rate_noise_radps", "bias_random_walk_radps_per_sqrt_s",
                      "initial_bias_radps"});
    ss->has_imu = true;
    ss->imu.timing = ReadTiming(im, ss->imu.timing);
    ss->imu.rate_noise_radps =
        im.Double("rate_noise_radps", Range::NonNegative(), ss->imu.rate_noise_radps);
    ss->imu.bias_random_walk_radps_per_sqrt_s =
        im.Double("bias_random_walk_radps_per_sqrt_s", Range::NonNegative(),
                  ss->imu.bias_random_walk_radps_per_sqrt_s);
    ss->imu.initial_bias_radps =
        im.Double("initial_bias_radps", Range::Any(), ss->imu.initial_bias_radps);
  }
  if (auto e = m.Optional("encoders")) {
    MapReader em(*e, {"period_s", "latency_s", "dropout_probability",
                      "counts_per_revolution", "steer_resolution_rad"});
    ss->has_encoders = true;
    ss->encoders.timing = ReadTiming(em, ss->encoders.timing);
    if (auto c = em.Optional("counts_per_revolution")) {
      ss->encoders.counts_per_revolution = static_cast<int>(c->AsInt(1, 1 << 24));
    }
    ss->encoders.steer_resolution_rad = em.Double(
        "steer_resolution_rad", Range::Positive(), ss->encoders.steer_resolution_rad);
  }
  if (auto tr = m.Optional("tag_readers")) {
    for (const Value& r : tr->AsSequence(1, 8)) {
      MapReader rm(r, {"mount_offset", "zone", "half_length_m", "half_width_m",
                       "poll_period_s", "miss_probability"});
      TagReaderParams p;
      if (auto o = rm.Optional("mount_offset")) p.mount_offset_m = ReadVec2(*o);
      if (auto z = rm.Optional("zone")) {
        p.shape = z->AsEnum({"ellipse", "rectangle"}) == "ellipse"
                      ? ZoneShape::kEllipse
                      : ZoneShape::kRectangle;
      }
      p.half_length_m = rm.Double("half_length_m", Range::Positive(), p.half_length_m);
      p.half_width_m = rm.Double("half_width_m", Range::Positive(), p.half_width_m);
      p.poll_period_ns = FromSeconds(
          rm.Double("poll_period_s", kPeriodRange, DurationSeconds(p.poll_period_ns)));
      p.miss_probability = rm.Double("miss_probability", Range{0.0, 1.0, false, true},
                                     p.miss_probability);
      ss->tag_readers.push_back(p);
    }
  }
  if (auto vv = m.Optional("vision")) {
    MapReader vm(*vv, {"period_s", "latency_s", "dropout_probability",
                       "mount_offset", "max_range_m", "half_fov_deg",
                       "range_noise_m", "bearing_noise_deg", "range_bias_m",
                       "bearing_bias_deg", "wall_distance_noise_m",
                       "wall_angle_noise_deg"});
    VisionParams& p = ss->vision;
    ss->has_vision = true;
    p.timing = ReadTiming(vm, p.timing);
    if (auto o = vm.Optional("mount_offset")) p.mount_offset_m = ReadVec2(*o);
    p.max_range_m = vm.Double("max_range_m", Range::Positive(), p.max_range_m);
    p.half_fov_rad = DegToRad(vm.Double("half_fov_deg", Range::OpenClosed(0, 180),
                                        RadToDeg(p.half_fov_rad)));
    p.range_noise_m = vm.Double("range_noise_m", Range::NonNegative(), p.range_noise_m);
    p.range_bias_m = vm.Double("range_bias_m", Range::Any(), p.range_bias_m);
    p.bearing_bias_rad = DegToRad(vm.Double("bearing_bias_deg", Range::Closed(-90, 90),
                                            RadToDeg(p.bearing_bias_rad)));
    p.bearing_noise_rad = DegToRad(vm.Double("bearing_noise_deg", Range::NonNegative(),
                                             RadToDeg(p.bearing_noise_rad)));
    p.wall_distance_noise_m = vm.Double("wall_distance_noise_m", Range::NonNegative(),
                                        p.wall_distance_noise_m);
    p.wall_angle_noise_rad = DegToRad(vm.Double(
        "wall_angle_noise_deg", Range::NonNegative(), RadToDeg(p.wall_angle_noise_rad)));
  }
}

// Waypoints for method 1 and the LCM monitor: element ends, and points
// every 10 degrees along arcs.
std::vector<Vec2> SampleWaypoints(const std::vector<RouteElement>& elements) {
  std::vector<Vec2> w{elements.front().start};
  for (const RouteElement& e : elements) {
    if (e.kind == RouteElement::Kind::kArc) {
      const int n = std::max(1, static_cast<int>(std::ceil(e.sweep_rad / DegToRad(10.0))));
      for (int k = 1; k < n; ++k) w.push_back(e.PointAt(e.length_m() * k / n));
    }
    w.push_back(e.stop);
  }
  return w;
}

std::optional<TrackerMethod> ParseMethod(const Value& v) {
  const std::string m = v.AsEnum(
      {"heading_error", "lateral_error", "line_segment", "pure_pursuit", "stanley"});
  if (m == "heading_error") return TrackerMethod::kHeadingError;
  if (m == "lateral_error") return TrackerMethod::kLateralError;
  if (m == "line_segment") return TrackerMethod::kLineSegment;
  if (m == "pure_pursuit") return TrackerMethod::kPurePursuit;
  return TrackerMethod::kStanley;
}

// A route of elements, each starting where (and heading the way) the
// previous one stops: {line_m: L} or {arc: {radius_m, sweep_deg, turn}},
// each with an optional tracker method.
void ReadRouteElements(const Value& start_v, double heading, const Value& list,
                       Scenario* sc, bool* any_method) {
  Vec2 p = ReadVec2(start_v);
  double h = heading;
  sc->mission.route_elements.clear();
  sc->mission.element_methods.clear();
  std::vector<std::optional<TrackerMethod>> methods;
  for (const Value& ev : list.AsSequence(1)) {
    MapReader em(ev, {"line_m", "arc", "tracker"});
    std::optional<Value> line = em.Optional("line_m");
    std::optional<Value> arc = em.Optional("arc");
    if (line.has_value() == arc.has_value()) {
      ev.Fail("an element is either {line_m: length} or {arc: {...}}");
    }
    if (line) {
      const double len = line->AsDouble(Range::Positive());
      const Vec2 q = p + len * Vec2(std::cos(h), std::sin(h));
      sc->mission.route_elements.push_back(RouteElement::Line(p, q));
      p = q;
    } else {
      MapReader am(*arc, {"radius_m", "sweep_deg", "turn"});
      const double r = am.Double("radius_m", Range::Positive());
      const double sweep = DegToRad(am.Double("sweep_deg", Range::OpenClosed(0.0, 360.0)));
      const bool left = am.Required("turn").AsEnum({"left", "right"}) == "left";
      const Vec2 n = left ? Vec2(-std::sin(h), std::cos(h)) : Vec2(std::sin(h), -std::cos(h));
      const RouteElement e = RouteElement::Arc(p, p + r * n, sweep, left);
      sc->mission.route_elements.push_back(e);
      p = e.stop;
      h = WrapToPi(h + (left ? sweep : -sweep));
    }
    if (auto t = em.Optional("tracker")) {
      methods.push_back(ParseMethod(*t));
      *any_method = true;
    } else {
      methods.push_back(std::nullopt);
    }
  }
  for (const auto& m : methods) {
    sc->mission.element_methods.push_back(m.value_or(sc->mission.tracker_method));
  }
  sc->mission.waypoints = SampleWaypoints(sc->mission.route_elements);
}

// The EKF controller's configuration: its map is the world, its sensor
// geometry and noise those fitted (a well-calibrated robot).
void ReadLocalization(const Value* v, const Scenario& sc, double wheel_radius,
                      const Pose2& initial_pose, EkfTrackerConfig* c) {
  const SensorSuite& ss = sc.sensors;
  c->initial_pose = initial_pose;
  c->wheel_radius_m = wheel_radius;
  c->initial_payload_kg = sc.vehicle.model == VehicleModel::kFourWheel
                              ? sc.vehicle.four_wheel.payload_initial_kg
                              : 0.0;
  // The odometry measures the rear axle's speed; the plant's reference
  // point (the CG of the dynamic models) lies b ahead of it.
  const VehicleSpec& vs = sc.vehicle;
  if (vs.model == VehicleModel::kDynamicBicycle) {
    c->ekf.reference_ahead_m = vs.dynamic.b_m();
  } else if (vs.model == VehicleModel::kFourWheel) {
    c->ekf.reference_ahead_m =
        FourWheelVehicle(vs.four_wheel).Mass(vs.four_wheel.payload_initial_kg).b_m;
  } else {
    c->ekf.reference_ahead_m = 0.0;
  }
  c->counts_per_revolution = ss.encoders.counts_per_revolution;
  c->camera_offset_m = ss.vision.mount_offset_m;
  c->range_sigma_m = std::max(ss.vision.range_noise_m, 1e-3);
  c->bearing_sigma_rad = std::max(ss.vision.bearing_noise_rad, 1e-3);
  c->wall_distance_sigma_m = std::max(ss.vision.wall_distance_noise_m, 1e-3);
  c->wall_angle_sigma_rad = std::max(ss.vision.wall_angle_noise_rad, 1e-3);
  c->gnss_antenna_offset_m = ss.gnss.antenna_offset_m;
  c->gnss_sigma_m = std::max(ss.gnss.noise_m, 1e-3);
  // The controller uses the latest gyro sample at each step, so its input
  // noise is the sample noise; twice it leaves room for the bias drift.
  c->ekf.yaw_rate_noise_radps = 2.0 * std::max(ss.imu.rate_noise_radps, 1e-4);
  c->readers.clear();
  for (const auto& r : ss.tag_readers) {
    c->readers.push_back({r.mount_offset_m, r.half_length_m, r.half_width_m});
  }
  c->tags.clear();
  for (const auto& t : sc.world.tags) c->tags.push_back({t.id, t.position});
  c->landmarks.clear();
  for (const auto& l : sc.world.landmarks) c->landmarks.push_back({l.id, l.position});
  c->walls.clear();
  for (const auto& w : sc.world.walls) c->walls.push_back({w.a, w.angle_rad()});
  if (v == nullptr) return;
  MapReader m(*v, {"wheel_radius_m", "initial_position_sigma_m",
                   "initial_yaw_sigma_deg", "speed_noise_mps",
                   "yaw_rate_noise_radps", "use_vision", "use_tags", "use_gnss",
                   "tag_along_sigma_m", "gate_chi2", "radius_mode", "precalibration",
                   "precalibration_error_m", "dual_tag", "initial_pose"});
  // `auto` radii come from the plant's own model of the rear tyres, which
  // needs a four-wheel vehicle with a payload to vary.
  auto need_payload = [&](const Value& at, const std::string& what,
                          const std::string& instead) {
    if (vs.model != VehicleModel::kFourWheel) {
      at.Fail(what + " needs a vehicle of model four_wheel (the rear "
              "effective radius by payload), not " +
              std::string(VehicleModelName(vs.model)) + "; give " + instead);
    }
    if (!(vs.four_wheel.payload_max_kg > 0.0)) {
      at.Fail(what + " needs a payload to vary: the vehicle's "
              "payload.max_mass_kg is " + Fmt(vs.four_wheel.payload_max_kg));
    }
  };
  auto is_auto = [](const Value& x) {
    return x.IsScalar() && x.node().Tag() != "!" && x.node().Scalar() == "auto";
  };
  // The believed start: the scenario's initial_pose unless given here, key
  // by key (the operator's nominal placement where the robot is misplaced).
  if (auto ip = m.Optional("initial_pose")) {
    MapReader pm(*ip, {"x_m", "y_m", "yaw_deg"});
    c->initial_pose.x_m = pm.Double("x_m", Range::Any(), initial_pose.x_m);
    c->initial_pose.y_m = pm.Double("y_m", Range::Any(), initial_pose.y_m);
    c->initial_pose.yaw_rad = DegToRad(pm.Double(
        "yaw_deg", Range::Closed(-360.0, 360.0), RadToDeg(initial_pose.yaw_rad)));
  }
  if (auto rm = m.Optional("radius_mode")) {
    const std::string mode =
        rm->AsEnum({"static", "precalibration", "estimator", "dual_tag"});
    c->radius_mode = mode == "static" ? RadiusMode::kStatic
                     : mode == "precalibration" ? RadiusMode::kPreCalibration
                     : mode == "estimator" ? RadiusMode::kEstimator
                                           : RadiusMode::kDualTag;
    if (c->radius_mode == RadiusMode::kEstimator && !sc.sensors.has_radius_estimator) {
      rm->Fail("radius mode estimator needs sensors.radius_estimator");
    }
    if (c->radius_mode == RadiusMode::kDualTag && c->readers.size() < 2) {
      rm->Fail("radius mode dual_tag needs two sensors.tag_readers (0 ahead of 1)");
    }
    if (c->radius_mode == RadiusMode::kDualTag &&
        !(c->readers[0].offset_m.x() - c->readers[1].offset_m.x() >
          c->readers[0].half_length_m + c->readers[1].half_length_m)) {
      rm->Fail("radius mode dual_tag needs tag reader 0 ahead of reader 1 by "
               "more than their zones' half lengths");
    }
  }
  if (auto pt = m.Optional("precalibration"); pt && is_auto(*pt)) {
    // The true rear effective radius at 0, 10, ..., 100 % of the payload
    // capacity (the thesis' pre-measured table).
    need_payload(*pt, "precalibration: auto", "a table of [kg, m] rows");
    const double max_kg = vs.four_wheel.payload_max_kg;
    for (int k = 0; k <= 10; ++k) {
      const double kg = k == 10 ? max_kg : max_kg * k / 10.0;
      c->precalibration.emplace_back(kg, RearRadiusAt(vs.four_wheel, kg));
    }
  } else if (pt) {
    for (const Value& row : pt->AsSequence(1)) {
      const auto xy = row.AsSequence(2, 2);
      const double kg = xy[0].AsDouble(Range::NonNegative());
      const double r = xy[1].AsDouble(Range::Positive());
      if (!c->precalibration.empty() && !(kg > c->precalibration.back().first)) {
        xy[0].Fail("payloads must increase down the table");
      }
      c->precalibration.emplace_back(kg, r);
    }
  }
  if (c->radius_mode == RadiusMode::kPreCalibration && c->precalibration.empty()) {
    m.value().Fail("radius mode precalibration needs a precalibration table");
  }
  c->precalibration_error_m =
      m.Double("precalibration_error_m", Range::Any(), c->precalibration_error_m);
  if (auto dv = m.Optional("dual_tag")) {
    MapReader dm(*dv, {"window_passes", "cauchy_scale", "edge_sigma_m"});
    if (auto w = dm.Optional("window_passes")) {
      c->dual_tag.window_passes = static_cast<int>(w->AsInt(1, 1000));
    }
    c->dual_tag.cauchy_scale =
        dm.Double("cauchy_scale", Range::NonNegative(), c->dual_tag.cauchy_scale);
    c->dual_tag.edge_sigma_m =
        dm.Double("edge_sigma_m", Range::Positive(), c->dual_tag.edge_sigma_m);
  }
  if (auto wr = m.Optional("wheel_radius_m"); wr && is_auto(*wr)) {
    // The thesis' Static estimate: the mean of the rear effective radius
    // with the empty and with the full payload.
    need_payload(*wr, "wheel_radius_m: auto", "a radius in m");
    c->wheel_radius_m = 0.5 * (RearRadiusAt(vs.four_wheel, 0.0) +
                               RearRadiusAt(vs.four_wheel, vs.four_wheel.payload_max_kg));
  } else if (wr) {
    c->wheel_radius_m = wr->AsDouble(Range::Positive());
  }
  c->initial_position_sigma_m = m.Double("initial_position_sigma_m", Range::Positive(),
                                         c->initial_position_sigma_m);
  c->initial_yaw_sigma_rad = DegToRad(m.Double(
      "initial_yaw_sigma_deg", Range::Positive(), RadToDeg(c->initial_yaw_sigma_rad)));
  c->ekf.speed_noise_mps =
      m.Double("speed_noise_mps", Range::NonNegative(), c->ekf.speed_noise_mps);
  c->ekf.yaw_rate_noise_radps = m.Double("yaw_rate_noise_radps", Range::NonNegative(),
                                         c->ekf.yaw_rate_noise_radps);
  c->tag_along_sigma_m =
      m.Double("tag_along_sigma_m", Range::Positive(), c->tag_along_sigma_m);
  c->ekf.gate_2d = m.Double("gate_chi2", Range::Positive(), c->ekf.gate_2d);
  c->use_vision = m.Bool("use_vision", c->use_vision);
  c->use_tags = m.Bool("use_tags", c->use_tags);
  c->use_gnss = m.Bool("use_gnss", c->use_gnss);
}

}  // namespace

namespace {

// The vehicle file a scenario names, parsed (with the load's override set),
// or an error at the `vehicle` key if it cannot be opened.
Value LoadVehicleFile(const Value& veh, const std::string& file) {
  try {
    const Value v = io::LoadYamlFile(file);
    return Value(v.node(), v.file(), "", veh.overrides());
  } catch (const InputError& e) {
    if (e.where().line == 0) veh.Fail(e.what());  // missing file
    throw;
  }
}

// The value of key `key` of a mapping node, or an undefined node.
YAML::Node MapChild(const YAML::Node& map, const std::string& key) {
  if (map.IsMap()) {
    for (const auto& kv : map) {
      if (kv.first.IsScalar() && kv.first.Scalar() == key) return kv.second;
    }
  }
  return YAML::Node(YAML::NodeType::Undefined);
}

LoadedScenario LoadScenarioTree(const std::string& path,
                                const std::vector<ScenarioOverride>& overrides,
                                const std::shared_ptr<io::OverrideSet>& set) {
  LoadedScenario out;
  out.scenario_path = path;
  const Value root = [&] {
    const Value r = io::LoadYamlFile(path);  // a fresh tree of our own
    return Value(r.node(), r.file(), "", set);
  }();
  // Overrides: those into the vehicle (`vehicle.` and more) after the rest,
  // so that a replaced `vehicle` decides where they go.
  std::optional<Value> vehicle_file;
  if (set) {
    std::vector<std::pair<std::vector<std::string>, const io::OverrideNote*>> into_vehicle;
    for (const ScenarioOverride& o : overrides) {
      const io::OverrideNote* note = set->Add({o.path, o.yaml, o.origin});
      std::vector<std::string> keys = io::SplitOverridePath(root, *note);
      if (keys.size() > 1 && keys[0] == "vehicle") {
        into_vehicle.emplace_back(std::move(keys), note);
      } else {
        io::ApplyOverride(root, keys, 0, note);
      }
    }
    if (!into_vehicle.empty()) {
      const YAML::Node vn = MapChild(root.node(), "vehicle");
      if (vn.IsDefined() && vn.IsScalar()) {
        const Value veh = root.Child(vn, "vehicle");
        out.vehicle_path = Resolve(path, veh.AsString());
        vehicle_file = LoadVehicleFile(veh, out.vehicle_path);
        for (const auto& [keys, note] : into_vehicle) {
          io::ApplyOverride(*vehicle_file, keys, 1, note);
        }
      } else {
        for (const auto& [keys, note] : into_vehicle) {
          io::ApplyOverride(root, keys, 0, note);
        }
      }
    }
  }
  MapReader m(root, {"name", "description", "vehicle", "initial_pose",
                     "initial_speed_mps", "payload", "cg_shift_back_m",
                     "terrain", "world",
                     "pose_sensor", "sensors", "controller", "route",
                     "simulation", "validation", "lcm"});
  Scenario& sc = out.scenario;

  sc.name = m.String("name");
  m.String("description", "");

  // Vehicle: a file name or an inline mapping.
  const Value veh = m.Required("vehicle");
  if (veh.IsScalar()) {
    out.vehicle_path = Resolve(path, veh.AsString());
    if (!vehicle_file) vehicle_file = LoadVehicleFile(veh, out.vehicle_path);
    ReadVehicle(*vehicle_file, &out);
  } else {
    ReadVehicle(veh, &out);
  }
  VehicleSpec& vs = sc.vehicle;

  Pose2 pose;
  if (auto ip = m.Optional("initial_pose")) {
    MapReader pm(*ip, {"x_m", "y_m", "yaw_deg"});
    pose.x_m = pm.Double("x_m", Range::Any(), 0.0);
    pose.y_m = pm.Double("y_m", Range::Any(), 0.0);
    pose.yaw_rad =
        DegToRad(pm.Double("yaw_deg", Range::Closed(-360.0, 360.0), 0.0));
  }
  const std::optional<Value> speed_opt = m.Optional("initial_speed_mps");
  const double speed = speed_opt ? speed_opt->AsDouble(Range::Any()) : 0.0;
  if (speed_opt && std::fabs(speed) > vs.max_speed_mps()) {
    speed_opt->Fail("value " + Fmt(speed) + " exceeds the vehicle's "
                    "drive.max_speed_mps " + Fmt(vs.max_speed_mps()));
  }
  vs.SetInitial(pose, speed);

  if (auto pv = m.Optional("payload")) {
    if (vs.model != VehicleModel::kFourWheel) {
      pv->Fail("a payload needs a vehicle of model four_wheel, not " +
               std::string(VehicleModelName(vs.model)));
    }
    MapReader pm(*pv, {"initial_mass_kg"});
    vs.four_wheel.payload_initial_kg = pm.Double(
        "initial_mass_kg", Range::Closed(0.0, vs.four_wheel.payload_max_kg));
  }

  if (auto cg = m.Optional("cg_shift_back_m")) {
    if (vs.model != VehicleModel::kDynamicBicycle) {
      cg->Fail("a CG shift needs a vehicle of model dynamic_bicycle, not " +
               std::string(VehicleModelName(vs.model)));
    }
    vs.dynamic.cg_shift_back_m = cg->AsDouble(Range::Any());
    const double a = vs.dynamic.a_m();
    if (!(a > 0.0 && a < vs.dynamic.wheelbase_m)) {
      cg->Fail("value " + Fmt(vs.dynamic.cg_shift_back_m) +
               " puts the CG outside the axles (a = " + Fmt(a) +
               " m); expected a in (0, " + Fmt(vs.dynamic.wheelbase_m) + ")");
    }
  }

  if (auto tv = m.Optional("terrain")) {
    if (vs.model == VehicleModel::kKinematicBicycle) {
      tv->Fail("terrain friction needs a model with tyre forces; the "
               "kinematic bicycle has none");
    }
    MapReader tm(*tv, {"default_friction", "regions"});
    FrictionMap map(tm.Double("default_friction", Range::OpenClosed(0.0, 2.0),
                              CurrentTerrain(vs).default_mu()));
    if (auto rv = tm.Optional("regions")) {
      for (const Value& r : rv->AsSequence()) {
        MapReader rm(r, {"name", "friction", "polygon"});
        FrictionRegion region;
        region.name = rm.String("name", "region");
        region.mu = rm.Double("friction", Range::OpenClosed(0.0, 2.0));
        const Value poly = rm.Required("polygon");
        region.polygon = ReadPoints(poly, 3, false);
        try {
          map.AddRegion(region);
        } catch (const ArgumentError& e) {
          poly.Fail(e.what());
        }
      }
    }
    SetTerrain(&vs, map);
  }

  if (auto wv = m.Optional("world")) ReadWorld(*wv, &sc.world);
  if (auto sv = m.Optional("sensors")) ReadSensors(*sv, &sc.sensors);

  {
    MapReader sm(m.Required("pose_sensor"),
                 {"period_s", "position_noise_m", "yaw_noise_deg"});
    sc.sensors.pose.period_ns = FromSeconds(sm.Double("period_s", kPeriodRange));
    sc.sensors.pose.position_noise_m =
        sm.Double("position_noise_m", Range::NonNegative(), 0.0);
    sc.sensors.pose.yaw_noise_rad =
        DegToRad(sm.Double("yaw_noise_deg", Range::NonNegative(), 0.0));
  }

  std::optional<Value> cv_speed_schedule;
  {
    const Value cv = m.Required("controller");
    MapReader cm(cv, {"type", "period_s", "lookahead_m", "heading_gain",
                      "cruise_speed_mps", "goal_tolerance_m", "commands",
                      "localization", "method", "lookahead_time_s",
                      "lateral_gain_radpm", "stanley_gain",
                      "stanley_softening_mps", "max_accel_mps2", "feeding",
                      "speed_schedule"});
    const std::string type = cm.Required("type").AsEnum(
        {"heading_error", "ekf_heading_error", "path_tracker", "playback"});
    {
      // Keys of another controller type are errors, not silently ignored.
      const std::vector<std::string> common = {"type", "period_s"};
      std::vector<std::string> own;
      if (type == "heading_error") {
        own = {"lookahead_m", "heading_gain", "cruise_speed_mps", "goal_tolerance_m",
               "speed_schedule"};
      } else if (type == "ekf_heading_error") {
        own = {"lookahead_m", "heading_gain", "cruise_speed_mps", "goal_tolerance_m",
               "localization", "feeding", "speed_schedule"};
      } else if (type == "path_tracker") {
        own = {"method", "lookahead_m", "lookahead_time_s", "lateral_gain_radpm",
               "heading_gain", "stanley_gain", "stanley_softening_mps",
               "cruise_speed_mps", "max_accel_mps2", "goal_tolerance_m",
               "speed_schedule"};
      } else {
        own = {"commands"};
      }
      for (const auto& kv : cv.node()) {
        const std::string k = kv.first.Scalar();
        if (std::find(common.begin(), common.end(), k) == common.end() &&
            std::find(own.begin(), own.end(), k) == own.end()) {
          cv.Child(kv.first, "controller." + k)
              .Fail("key '" + k + "' does not apply to controller type " + type);
        }
      }
    }
    const DriveMode drive_mode = vs.model == VehicleModel::kDynamicBicycle
                                     ? vs.dynamic.drive.mode
                                     : vs.model == VehicleModel::kFourWheel
                                           ? vs.four_wheel.drive.mode
                                           : DriveMode::kSpeed;
    if (type != "playback" && drive_mode == DriveMode::kTorque) {
      cv.Fail("controller type " + type + " commands a speed, but the "
              "vehicle's drive is in torque mode; use drive.mode: speed or "
              "a playback of torque commands");
    }
    cv_speed_schedule = cm.Optional("speed_schedule");
    if (type == "path_tracker") {
      sc.mission.kind = ControllerKind::kPathTracker;
      sc.mission.control_period_ns = FromSeconds(cm.Double("period_s", kPeriodRange));
      TrackerParams& tp = sc.mission.tracker_params;
      if (auto mv = cm.Optional("method")) sc.mission.tracker_method = *ParseMethod(*mv);
      tp.lookahead_m = cm.Double("lookahead_m", Range::Positive(), tp.lookahead_m);
      tp.lookahead_time_s =
          cm.Double("lookahead_time_s", Range::NonNegative(), tp.lookahead_time_s);
      tp.lateral_gain_radpm =
          cm.Double("lateral_gain_radpm", Range::Positive(), tp.lateral_gain_radpm);
      tp.heading_gain = cm.Double("heading_gain", Range::Positive(), tp.heading_gain);
      tp.stanley_gain = cm.Double("stanley_gain", Range::Positive(), tp.stanley_gain);
      tp.stanley_softening_mps = cm.Double("stanley_softening_mps", Range::Positive(),
                                           tp.stanley_softening_mps);
      sc.mission.tracker.cruise_speed_mps = cm.Double("cruise_speed_mps", Range::Positive());
      sc.mission.tracker.goal_tolerance_m =
          cm.Double("goal_tolerance_m", Range::Positive(), sc.mission.tracker.goal_tolerance_m);
      sc.mission.max_accel_mps2 = cm.Double("max_accel_mps2", Range::Positive(), sc.mission.max_accel_mps2);
      if (sc.mission.tracker.cruise_speed_mps > vs.max_speed_mps()) {
        cm.Required("cruise_speed_mps")
            .Fail("value " + Fmt(sc.mission.tracker.cruise_speed_mps) +
                  " exceeds the vehicle's drive.max_speed_mps " +
                  Fmt(vs.max_speed_mps()));
      }
      switch (vs.model) {
        case VehicleModel::kKinematicBicycle: tp.wheelbase_m = vs.kinematic.wheelbase_m; break;
        case VehicleModel::kDynamicBicycle: tp.wheelbase_m = vs.dynamic.wheelbase_m; break;
        case VehicleModel::kFourWheel: tp.wheelbase_m = vs.four_wheel.wheelbase_m; break;
        case VehicleModel::kDifferentialDrive:
          tp.wheelbase_m = vs.differential.virtual_wheelbase_m;
          break;
      }
      tp.steer_max_rad = vs.model == VehicleModel::kDifferentialDrive
                             ? DegToRad(60.0)
                             : vs.max_steer_rad();
    } else if (type == "heading_error" || type == "ekf_heading_error") {
      sc.mission.kind = type == "heading_error" ? ControllerKind::kHeadingError
                                              : ControllerKind::kEkfHeadingError;
      if (sc.mission.kind == ControllerKind::kEkfHeadingError) {
        if (!sc.sensors.has_encoders || !sc.sensors.has_imu) {
          cv.Fail("controller type ekf_heading_error needs sensors.encoders "
                  "and sensors.imu (its odometry)");
        }
        if (vs.model == VehicleModel::kKinematicBicycle) {
          cv.Fail("controller type ekf_heading_error needs wheel rotation for "
                  "its encoders; the kinematic bicycle has none (use a "
                  "dynamic model)");
        }
        std::optional<Value> lv = cm.Optional("localization");
        ReadLocalization(lv ? &*lv : nullptr, sc, out.wheel_radius_m, pose,
                         &sc.mission.localization);
        if (auto fv = cm.Optional("feeding")) {
          if (sc.world.cages.empty()) {
            fv->Fail("feeding needs cages: give world.cage_row");
          }
          MapReader fm(*fv, {"outlet_offset", "dispense_rate_kgps",
                             "arm_deploy_time_s", "arm_retract_time_s",
                             "feeding_speed_mps", "entry_margin_m",
                             "exit_margin_m", "tolerance_m", "bulk_rate_kgps"});
          FeedingParams& f = sc.mission.feeding;
          f.row_origin = sc.world.row_origin;
          f.row_angle_rad = sc.world.row_angle_rad;
          f.targets.clear();
          for (const Cage& c : sc.world.cages) {
            f.targets.push_back({0.5 * (c.placement_start_m + c.placement_end_m),
                                 c.portion_kg});
          }
          if (auto o = fm.Optional("outlet_offset")) f.outlet_offset_m = ReadVec2(*o);
          f.dispense_rate_kgps =
              fm.Double("dispense_rate_kgps", Range::Positive(), f.dispense_rate_kgps);
          f.arm_deploy_time_s =
              fm.Double("arm_deploy_time_s", Range::NonNegative(), f.arm_deploy_time_s);
          f.arm_retract_time_s =
              fm.Double("arm_retract_time_s", Range::NonNegative(), f.arm_retract_time_s);
          f.feeding_speed_mps = fm.Double("feeding_speed_mps", Range::OpenClosed(0.0, 0.25),
                                          f.feeding_speed_mps);
          f.entry_s_m = sc.world.cages.front().start_m -
                        fm.Double("entry_margin_m", Range::NonNegative(), 0.5);
          f.exit_s_m = sc.world.cages.back().end_m +
                       fm.Double("exit_margin_m", Range::NonNegative(), 0.5);
          sc.feeding_check.tolerance_m =
              fm.Double("tolerance_m", Range::Positive(), sc.feeding_check.tolerance_m);
          f.bulk_rate_kgps = fm.Double("bulk_rate_kgps", Range::NonNegative(), 0.0);
          sc.mission.has_feeding = true;
          // Footprint about the reference point (the CG for the four-wheel
          // model): the wheels' extent plus the tyre radius, the track plus
          // 0.1 m.
          if (vs.model == VehicleModel::kFourWheel) {
            const auto& fw = vs.four_wheel;
            const double b = FourWheelVehicle(fw).Mass(fw.payload_initial_kg).b_m;
            sc.feeding_check.footprint.rear_m = -b - fw.rear_tyre.unloaded_radius_m;
            sc.feeding_check.footprint.front_m = fw.wheelbase_m - b + fw.front_tyre.unloaded_radius_m;
            sc.feeding_check.footprint.half_width_m =
                0.5 * std::max(fw.front_track_m, fw.rear_track_m) + 0.1;
          }
        }
      }
      sc.mission.control_period_ns = FromSeconds(cm.Double("period_s", kPeriodRange));
      HeadingErrorTrackerParams& t = sc.mission.tracker;
      t.lookahead_m = cm.Double("lookahead_m", Range::Positive());
      t.heading_gain = cm.Double("heading_gain", Range::Positive());
      t.cruise_speed_mps = cm.Double("cruise_speed_mps", Range::Positive());
      t.goal_tolerance_m =
          cm.Double("goal_tolerance_m", Range::Positive(), t.goal_tolerance_m);
      if (vs.model == VehicleModel::kDifferentialDrive) {
        // The tracker's steer command becomes a yaw-rate demand through the
        // plant's virtual wheelbase; allow a generous virtual angle.
        t.steer_max_rad = DegToRad(60.0);
      } else {
        t.steer_max_rad = vs.max_steer_rad();
      }
      if (t.cruise_speed_mps > vs.max_speed_mps()) {
        cm.Required("cruise_speed_mps")
            .Fail("value " + Fmt(t.cruise_speed_mps) +
                  " exceeds the vehicle's drive.max_speed_mps " +
                  Fmt(vs.max_speed_mps()) + "; expected <= " +
                  Fmt(vs.max_speed_mps()));
      }
    } else {
      sc.mission.kind = ControllerKind::kPlayback;
      sc.mission.control_period_ns = FromSeconds(cm.Double("period_s", kPeriodRange, 0.05));
      const Value f = cm.Required("commands");
      const std::string cmd_path = Resolve(path, f.AsString());
      bool sides = false;
      sc.playback = ReadPlayback(f, cmd_path, vs.model, &sides);
      // A differential drive takes the side speeds when the file has them,
      // else speed and steer through its virtual wheelbase.
      if (vs.model == VehicleModel::kDifferentialDrive) {
        vs.differential.speed_steer_commands = !sides;
      }
      out.commands_path = cmd_path;
    }
  }

  // Adaptive speed: the cruise speed from a table over a design parameter
  // (the thesis' ASuBot result: the viable speed for each CG shift).
  if (auto ss_in = cv_speed_schedule) {
    // A mapping, or the name of a file holding one (as `furrow study`
    // writes its viable-speed tables).
    std::optional<Value> ss = ss_in;
    if (ss_in->IsScalar()) {
      const std::string file = Resolve(path, ss_in->AsString());
      try {
        ss = io::LoadYamlFile(file);
      } catch (const InputError& e) {
        if (e.where().line == 0) ss_in->Fail(e.what());
        throw;
      }
    }
    MapReader sm(*ss, {"parameter", "table"});
    const Value pv = sm.Required("parameter");
    const std::string param = pv.AsString();
    const DesignParameters dp = sc.design_parameters();
    if (!dp.Has(param)) {
      std::string names;
      for (const auto& [k, v] : dp.values()) names += (names.empty() ? "" : ", ") + k;
      pv.Fail("no design parameter '" + param + "'; this scenario has: " + names);
    }
    std::vector<std::pair<double, double>> table;
    const Value tv = sm.Required("table");
    for (const Value& row : tv.AsSequence(1)) {
      const auto xy = row.AsSequence(2, 2);
      table.emplace_back(xy[0].AsDouble(), xy[1].AsDouble(Range::Positive()));
    }
    try {
      const double v = SpeedSchedule(table).At(dp.Get(param));
      if (v > vs.max_speed_mps()) {
        tv.Fail("scheduled speed " + Fmt(v) + " m/s exceeds the vehicle's "
                "drive.max_speed_mps " + Fmt(vs.max_speed_mps()));
      }
      sc.mission.tracker.cruise_speed_mps = v;
    } catch (const ArgumentError& e) {
      tv.Fail(e.what());
    }
  }

  if (auto rv = m.Optional("route")) {
    MapReader rm(*rv, {"waypoints", "start", "heading_deg", "elements", "coverage"});
    std::optional<Value> wv = rm.Optional("waypoints");
    std::optional<Value> ev = rm.Optional("elements");
    std::optional<Value> cov = rm.Optional("coverage");
    if ((wv ? 1 : 0) + (ev ? 1 : 0) + (cov ? 1 : 0) != 1) {
      rv->Fail("a route has one of: waypoints, start + elements, coverage");
    }
    if (cov) {
      MapReader cm2(*cov, {"field", "working_width_m", "driving_angle_deg",
                           "headland_passes", "turn_radius_m"});
      CoverageParams cp;
      const Value fv = cm2.Required("field");
      cp.field = ReadPoints(fv, 3, true);
      cp.working_width_m = cm2.Double("working_width_m", Range::Positive());
      cp.driving_angle_rad =
          DegToRad(cm2.Double("driving_angle_deg", Range::Closed(-360, 360), 0.0));
      if (auto h = cm2.Optional("headland_passes")) {
        cp.headland_passes = static_cast<int>(h->AsInt(0, 100));
      }
      cp.turn_radius_m = cm2.Double("turn_radius_m", Range::Positive());
      CoveragePlan plan;
      try {
        plan = PlanCoverage(cp);
      } catch (const ArgumentError& e) {
        fv.Fail(e.what());
      }
      sc.mission.route_elements = plan.route.elements();
      sc.coverage.element_working = plan.working;
      sc.coverage.field = cp.field;
      sc.coverage.working_width_m = cp.working_width_m;
      sc.mission.element_methods.assign(sc.mission.route_elements.size(), sc.mission.tracker_method);
      sc.mission.waypoints = SampleWaypoints(sc.mission.route_elements);
    }
    if (wv || cov) {
      for (const char* k : {"start", "heading_deg"}) {
        if (auto x = rm.Optional(k)) {
          x->Fail(std::string(k) + " applies to a route of elements, not " +
                  (wv ? "waypoints" : "a coverage plan"));
        }
      }
    }
    if (cov) {
      // planned above
    } else if (wv) {
      sc.mission.waypoints = ReadPoints(*wv, 2, true);
    } else {
      bool any_method = false;
      const Value start = rm.Required("start");
      ReadRouteElements(start,
                        DegToRad(rm.Double("heading_deg", Range::Closed(-360, 360), 0.0)),
                        *ev, &sc, &any_method);
      if (any_method && sc.mission.kind != ControllerKind::kPathTracker) {
        ev->Fail("per-element trackers apply to controller type path_tracker");
      }
    }
  } else if (sc.mission.kind != ControllerKind::kPlayback) {
    root.Fail("missing required key 'route' (the heading_error controllers "
              "follow a route)");
  }

  {
    MapReader sm(m.Required("simulation"),
                 {"duration_s", "seed", "stop_at_route_end", "log_period_s",
                  "integrator"});
    sc.sim.duration_ns =
        FromSeconds(sm.Double("duration_s", Range::Closed(1e-6, 1e7)));
    if (auto s = sm.Optional("seed")) {
      sc.seed = static_cast<std::uint64_t>(
          s->AsInt(0, std::numeric_limits<long long>::max()));
    }
    sc.sim.stop_when_controllers_done =
        sm.Bool("stop_at_route_end", sc.sim.stop_when_controllers_done);
    const std::optional<Value> lp = sm.Optional("log_period_s");
    sc.log_period_ns =
        lp ? FromSeconds(lp->AsDouble(kPeriodRange)) : sc.mission.control_period_ns;
    const double rows = ToSeconds(sc.sim.duration_ns) / DurationSeconds(sc.log_period_ns);
    if (rows > 2e7) {
      (lp ? *lp : sm.value())
          .Fail("duration_s / log_period_s = " + Fmt(rows) +
                " trace rows; expected at most 2e7 (log less often)");
    }
    if (auto iv = sm.Optional("integrator")) ReadIntegrator(*iv, &sc.sim);
  }

  if (auto vv = m.Optional("validation")) {
    MapReader vm(*vv, {"recorded_path"});
    const Value f = vm.Required("recorded_path");
    out.recorded_path_file = Resolve(path, f.AsString());
    out.recorded_path = ReadRecordedPath(out.recorded_path_file);
  }

  if (auto lv = m.Optional("lcm")) {
    MapReader lm(*lv, {"channel", "rate_hz"});
    out.lcm.channel = lm.String("channel", out.lcm.channel);
    out.lcm.rate_hz = lm.Double("rate_hz", Range::OpenClosed(0.0, 10000.0),
                                out.lcm.rate_hz);
  }

  // Cross-field checks the model constructors would otherwise reject with
  // less context.
  std::string why;
  if (!vs.IsValid(&why)) veh.Fail("vehicle: " + why);
  return out;
}

}  // namespace

LoadedScenario LoadScenario(const std::string& path) {
  return LoadScenarioTree(path, {}, nullptr);
}

LoadedScenario LoadScenario(const std::string& path,
                            const std::vector<ScenarioOverride>& overrides) {
  if (overrides.empty()) return LoadScenario(path);
  // One set per load: the loads of several threads share nothing.
  const auto set = std::make_shared<io::OverrideSet>();
  try {
    return LoadScenarioTree(path, overrides, set);
  } catch (const InputError& e) {
    if (set->blamed()) throw;
    // Not on an overridden value, but perhaps because of one (a limit
    // another override changed): say what was overridden.
    throw InputError(e.where(), e.field(),
                     e.problem() + " (loaded with overrides: " + set->Summary() + ")");
  }
}

}  // namespace furrow
