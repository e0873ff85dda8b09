// The vehicle: its section (a file or an inline mapping, with the URDF it
// names) and the scenario's settings of it (initial state, payload, CG
// shift, terrain), and the facts a controller knows of it.
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "furrow/core/angles.h"
#include "furrow/core/error.h"
#include "furrow/plant/vehicle.h"
#include "io/scenario_sections.h"

namespace furrow::io {
namespace {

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

// radius_change_full_load_m -> k_z, by the plant's calibration
// (FourWheelRadiusChangeCalibration), with the errors at the key.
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
  // Both axles from the placeholders, before either stiffness is set.
  const FourWheelParams placeholders = *p;
  auto resolve = [&](const Value& rc, bool rear, TyreParams* t, const char* axle) {
    const double change = rc.AsDouble(Range::Positive());
    const RadiusChangeCalibration c =
        FourWheelRadiusChangeCalibration(placeholders, rear, change);
    const double fz0 = c.fz_empty_n, fz1 = c.fz_full_n;
    if (!c.loaded) {
      rc.Fail(std::string("the payload does not load the ") + axle +
              " tyres (" + Fmt(fz0) + " N empty, " + Fmt(fz1) +
              " N full); give vertical_stiffness_n_per_m");
    }
    const double kz = c.vertical_stiffness_n_per_m;
    if (!(c.radius_full_m > 0.0)) {
      rc.Fail("value " + Fmt(change) + " gives the " + axle +
              " tyres k_z = " + Fmt(kz) + " N/m and an effective radius of " +
              Fmt(c.radius_full_m) + " m at full load (R0 " +
              Fmt(t->unloaded_radius_m) + " m, " + Fmt(fz0) + " N empty, " +
              Fmt(fz1) + " N full); expected a radius > 0");
    }
    t->vertical_stiffness_n_per_m = kz;
  };
  if (front_rc) resolve(*front_rc, false, &p->front_tyre, "front");
  if (rear_rc) resolve(*rear_rc, true, &p->rear_tyre, "rear");
}

// What the model needs from the URDF, with an error at the urdf key.
void NeedSteering(const Value& urdf, const UrdfVehicle& u, const char* model) {
  if (u.num_steer_joints == 0) {
    urdf.Fail(std::string("model ") + model +
              " needs a steering joint, but the URDF has none (a revolute "
              "joint with a vertical axis and a <limit>)");
  }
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

}  // namespace

// The vehicle section: a mapping, from the scenario or its own file.
void ReadVehicle(const Value& v, LoadedScenario* out) {
  MapReader m(v, {"name", "model", "urdf", "steering", "drive", "tyres",
                  "roll", "payload", "skid", "dynamics", "arms"});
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
  const double ground_z = UrdfGroundZ(u);
  spec.arms = u.arms;
  spec.body_shapes = u.body_shapes;
  spec.urdf_origin_ahead_of_rear_axle_m = -u.rear_axle_x_m;
  spec.urdf_origin_height_m = -ground_z;
  ReadArmLimits(m.Optional("arms"), v, urdf, &spec.arms);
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

void ReadVehicleSettings(MapReader& m, const Pose2& pose, VehicleSpec* vehicle) {
  VehicleSpec& vs = *vehicle;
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
}

VehicleFacts SimVehicleFacts(const VehicleSpec& vs, double rear_wheel_radius_m,
                             const PoseSensorParams& pose_sensor) {
  VehicleFacts f;
  f.model = VehicleModelName(vs.model);
  f.has_wheel_rotation = vs.model != VehicleModel::kKinematicBicycle;
  f.four_wheel = vs.model == VehicleModel::kFourWheel;
  const DriveMode drive_mode = vs.model == VehicleModel::kDynamicBicycle
                                   ? vs.dynamic.drive.mode
                                   : vs.model == VehicleModel::kFourWheel
                                         ? vs.four_wheel.drive.mode
                                         : DriveMode::kSpeed;
  f.speed_drive = drive_mode != DriveMode::kTorque;
  f.max_speed_mps = vs.max_speed_mps();
  switch (vs.model) {
    case VehicleModel::kKinematicBicycle: f.tracker_wheelbase_m = vs.kinematic.wheelbase_m; break;
    case VehicleModel::kDynamicBicycle: f.tracker_wheelbase_m = vs.dynamic.wheelbase_m; break;
    case VehicleModel::kFourWheel: f.tracker_wheelbase_m = vs.four_wheel.wheelbase_m; break;
    case VehicleModel::kDifferentialDrive:
      f.tracker_wheelbase_m = vs.differential.virtual_wheelbase_m;
      break;
  }
  f.tracker_steer_max_rad = vs.model == VehicleModel::kDifferentialDrive
                                ? DegToRad(60.0)
                                : vs.max_steer_rad();
  f.reference_ahead_m = ReferenceAheadOfRearAxle(vs);
  f.rear_wheel_radius_m = rear_wheel_radius_m;
  if (f.four_wheel) {
    const FourWheelParams& p = vs.four_wheel;
    f.payload_initial_kg = p.payload_initial_kg;
    f.payload_max_kg = p.payload_max_kg;
    if (p.payload_max_kg > 0.0) {
      // The thesis' pre-measured table: 0, 10, ..., 100 % of the capacity.
      for (int k = 0; k <= 10; ++k) {
        const double kg = k == 10 ? p.payload_max_kg : p.payload_max_kg * k / 10.0;
        f.rear_radius_by_payload.emplace_back(kg, FourWheelStaticRearRadius(p, kg));
      }
    }
  }
  AddVehicleDesignParameters(vs, &f.design_parameters);
  f.design_parameters.Set("pose_period_s", DurationSeconds(pose_sensor.period_ns));
  f.arms = vs.arms;
  f.arm_mount = ArmMountOf(vs);
  return f;
}

}  // namespace furrow::io
