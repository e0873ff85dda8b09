// Loading a scenario: the orchestration of the section readers (vehicle:
// vehicle_reader.cc; sensors: sensors_reader.cc; world, controller and
// route: the control side's src/config/controller_reader.cc), the
// overrides, and the simulation, validation and lcm sections.
#include "furrow/io/scenario_loader.h"

#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <utility>

#include "furrow/core/error.h"
#include "furrow/io/csv_table.h"
#include "furrow/plant/vehicle.h"
#include "io/scenario_sections.h"

namespace furrow {
namespace {

using io::ControllerContext;
using io::ControllerSection;
using io::Fmt;
using io::kPeriodRange;
using io::MapReader;
using io::Range;
using io::Resolve;
using io::RouteCoverage;
using io::Value;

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
  if (auto ms = m.Optional("max_step_s")) {
    o->max_step_s = ms->AsDouble(Range::NonNegative());
    if (o->max_step_s != 0.0 && o->max_step_s < IntegratorOptions::kMinMaxStepS) {
      ms->Fail("value " + Fmt(o->max_step_s) + " s is below " +
               Fmt(IntegratorOptions::kMinMaxStepS) +
               " s; expected 0 (no limit) or a step of at least a microsecond");
    }
  }
  if (auto n = m.Optional("max_num_steps")) {
    o->max_num_steps = static_cast<long>(n->AsInt(1, 1000000000));
  }
  if (auto w = m.Optional("warm_restart")) o->warm_restart = w->AsBool();
  if (auto d = m.Optional("interpolate_samples")) {
    sim->interpolate_samples = d->AsBool();
  }
}

// A CSV file a scenario key names; a file that cannot be opened (or is a
// directory) is an error at that key, as a missing vehicle file is.
CsvTable LoadNamedCsv(const Value& key, const std::string& path,
                      const std::vector<std::string>& required,
                      const std::vector<std::string>& optional) {
  try {
    return LoadCsvTable(path, required, optional);
  } catch (const InputError& e) {
    if (e.where().line == 0) key.Fail(e.what());
    throw;
  }
}

// Recorded commands: t plus any of the command columns.
CommandPlayback ReadPlayback(const Value& file_v, const std::string& path,
                             VehicleModel model, bool* has_sides) {
  const CsvTable t =
      LoadNamedCsv(file_v, path, {}, {"speed", "steer", "left_speed", "right_speed",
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
          throw InputError(t.CellLocation(r, k), "dispense_rate",
                           "value " + Fmt(val) + " is out of range; expected >= 0");
        }
        c.dispense_rate_kgps = val;
      }
    }
    if (!(std::fabs(t.rows[r][0]) <= 9.2e9)) {
      throw InputError(t.CellLocation(r, 0), "t",
                       "value " + Fmt(t.rows[r][0]) +
                           " s is out of range; expected a time within "
                           "+/- 9.2e9 s (the nanosecond clock's range)");
    }
    p.times_ns.push_back(FromSeconds(t.rows[r][0]));
    p.commands.push_back(c);
    if (p.times_ns.size() >= 2 &&
        p.times_ns.back() <= p.times_ns[p.times_ns.size() - 2]) {
      throw InputError(t.CellLocation(r, 0), "t",
                       "value " + Fmt(t.rows[r][0]) +
                           " is within 1 ns of the previous row; expected "
                           "strictly increasing times");
    }
  }
  return p;
}

RecordedPath ReadRecordedPath(const Value& key, const std::string& path) {
  const CsvTable t = LoadNamedCsv(key, path, {"x", "y"}, {"yaw"});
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
    io::ReadVehicle(*vehicle_file, &out);
  } else {
    io::ReadVehicle(veh, &out);
  }
  VehicleSpec& vs = sc.vehicle;
  const Pose2 pose = io::ReadInitialPose(m.Optional("initial_pose"));
  io::ReadVehicleSettings(m, pose, &vs);

  if (auto wv = m.Optional("world")) sc.world = io::ReadWorld(*wv);
  if (auto sv = m.Optional("sensors")) io::ReadSensors(*sv, &sc.sensors);

  io::ReadPoseSensor(m.Required("pose_sensor"), &sc.sensors.pose);

  // The controller, read as the controller process reads it, against the
  // facts the plant's models give.
  const Value cv = m.Required("controller");
  std::optional<Value> commands_v;
  {
    const VehicleFacts vehicle_facts =
        io::SimVehicleFacts(vs, out.wheel_radius_m, sc.sensors.pose);
    const SensorFacts sensor_facts = io::SimSensorFacts(sc.sensors);
    ControllerSection cs = io::ReadController(
        cv, ControllerContext{vehicle_facts, sensor_facts, sc.world, pose, path});
    sc.mission = std::move(cs.mission);
    sc.feeding_check.tolerance_m = cs.feeding_tolerance_m;
    if (sc.mission.has_feeding && vs.model == VehicleModel::kFourWheel) {
    }
    commands_v = cs.commands;
    if (cs.commands) {
      const Value& f = *cs.commands;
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

  {
    RouteCoverage coverage;
    io::ReadRoute(m.Optional("route"), root, &sc.mission, &coverage);
    sc.coverage.field = std::move(coverage.field);
    sc.coverage.holes = std::move(coverage.holes);
    out.coverage_field = std::move(coverage.source);
    sc.coverage.working_width_m = coverage.working_width_m;
    sc.coverage.element_working = std::move(coverage.element_working);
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
    out.recorded_path = ReadRecordedPath(f, out.recorded_path_file);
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

  // Every other check RunScenario makes before its first step (it builds
  // every model, sensor and the controller), at the key of the part it is
  // about: what `run` would refuse, `validate` refuses at the same place.
  try {
    CheckScenario(sc);
  } catch (const ScenarioCheckError& e) {
    const auto key = [&](const char* section, const char* name) {
      if (const auto sv = MapReader(root, MapReader::AnyKeys{}).Optional(section)) {
        if (name == nullptr) return *sv;
        if (const auto nv = MapReader(*sv, MapReader::AnyKeys{}).Optional(name)) return *nv;
        return *sv;
      }
      return cv;
    };
    switch (e.part()) {
      case ScenarioPart::kVehicle: veh.Fail(e.what());
      case ScenarioPart::kController: cv.Fail(e.what());
      case ScenarioPart::kRoute: key("route", nullptr).Fail(e.what());
      case ScenarioPart::kPlayback: (commands_v ? *commands_v : cv).Fail(e.what());
      case ScenarioPart::kSimulation: key("simulation", nullptr).Fail(e.what());
      case ScenarioPart::kPoseSensor: key("pose_sensor", nullptr).Fail(e.what());
      case ScenarioPart::kGnss: key("sensors", "gnss").Fail(e.what());
      case ScenarioPart::kImu: key("sensors", "imu").Fail(e.what());
      case ScenarioPart::kEncoders: key("sensors", "encoders").Fail(e.what());
      case ScenarioPart::kTagReaders: key("sensors", "tag_readers").Fail(e.what());
      case ScenarioPart::kVision: key("sensors", "vision").Fail(e.what());
      case ScenarioPart::kRadiusEstimator:
        key("sensors", "radius_estimator").Fail(e.what());
    }
    cv.Fail(e.what());
  }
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
    LoadedScenario out = LoadScenarioTree(path, overrides, set);
    out.overrides = overrides;
    return out;
  } catch (const InputError& e) {
    if (set->blamed()) throw;
    // Not on an overridden value, but perhaps because of one (a limit
    // another override changed): say what was overridden.
    throw InputError(e.where(), e.field(),
                     e.problem() + " (loaded with overrides: " + set->Summary() + ")");
  }
}

VehicleFacts ControllerVehicleFacts(const LoadedScenario& loaded) {
  return io::SimVehicleFacts(loaded.scenario.vehicle, loaded.wheel_radius_m,
                             loaded.scenario.sensors.pose);
}

SensorFacts ControllerSensorFacts(const Scenario& scenario) {
  return io::SimSensorFacts(scenario.sensors);
}

}  // namespace furrow
