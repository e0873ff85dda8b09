#include "furrow/io/scenario_loader.h"

#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>

#include "furrow/core/angles.h"
#include "furrow/core/error.h"
#include "yaml_reader.h"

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

// The vehicle section: a mapping, from the scenario or its own file.
void ReadVehicle(const Value& v, LoadedScenario* out) {
  MapReader m(v, {"name", "model", "urdf", "steering", "drive"});
  m.String("name", "");
  const Value model = m.Required("model");
  model.AsEnum({"kinematic_bicycle"});
  const Value urdf = m.Required("urdf");
  out->urdf_path = Resolve(v.file(), urdf.AsString());
  try {
    out->urdf = LoadUrdfVehicle(out->urdf_path);
  } catch (const InputError& e) {
    // Say which file named the URDF, then what is wrong with it.
    urdf.Fail(std::string("the URDF it names is not usable: ") + e.what());
  }
  KinematicBicycleParams& p = out->scenario.vehicle;
  p.wheelbase_m = out->urdf.wheelbase_m;
  p.steer_max_rad = out->urdf.steer_max_rad;
  if (!(p.steer_max_rad < kPi / 2)) {
    urdf.Fail("steer limit from the URDF is " + Fmt(p.steer_max_rad) +
              " rad; expected < pi/2");
  }
  out->scenario.wheel_radius_m = out->urdf.rear_wheel_radius_m;
  out->scenario.mass_kg = out->urdf.mass_kg;

  if (auto s = m.Optional("steering")) {
    MapReader sm(*s, {"time_constant_s", "max_angle_deg", "max_rate_deg_s"});
    p.steer_time_constant_s =
        sm.Double("time_constant_s", Range::Positive(), p.steer_time_constant_s);
    if (auto a = sm.Optional("max_angle_deg")) {
      p.steer_max_rad = DegToRad(a->AsDouble(Range::Open(0.0, 90.0)));
    }
    if (auto r = sm.Optional("max_rate_deg_s")) {
      p.steer_rate_max_radps = DegToRad(r->AsDouble(Range::Positive()));
    } else if (out->urdf.steer_rate_max_radps > 0.0) {
      p.steer_rate_max_radps = out->urdf.steer_rate_max_radps;
    } else {
      s->Fail("no steering rate limit: give max_rate_deg_s here or a "
              "velocity limit on the URDF steering joint");
    }
  } else if (out->urdf.steer_rate_max_radps > 0.0) {
    p.steer_rate_max_radps = out->urdf.steer_rate_max_radps;
  } else {
    v.Fail("missing key 'steering' with max_rate_deg_s (the URDF steering "
           "joint gives no velocity limit)");
  }
  if (auto d = m.Optional("drive")) {
    MapReader dm(*d, {"time_constant_s", "max_speed_mps"});
    p.drive_time_constant_s =
        dm.Double("time_constant_s", Range::Positive(), p.drive_time_constant_s);
    p.speed_max_mps = dm.Double("max_speed_mps", Range::Positive(), p.speed_max_mps);
  }
}

void ReadIntegrator(const Value& v, IntegratorOptions* o) {
  MapReader m(v, {"method", "rel_tol", "abs_tol", "max_step_s",
                  "max_num_steps"});
  if (auto meth = m.Optional("method")) {
    o->method = meth->AsEnum({"bdf", "adams"}) == "bdf"
                    ? IntegratorOptions::Method::kBdf
                    : IntegratorOptions::Method::kAdams;
  }
  o->rel_tol = m.Double("rel_tol", Range::Open(0.0, 1.0), o->rel_tol);
  o->abs_tol = m.Double("abs_tol", Range::Open(0.0, 1.0), o->abs_tol);
  o->max_step_s = m.Double("max_step_s", Range::NonNegative(), o->max_step_s);
  if (auto n = m.Optional("max_num_steps")) {
    o->max_num_steps = static_cast<long>(n->AsInt(1, 1000000000));
  }
}

}  // namespace

LoadedScenario LoadScenario(const std::string& path) {
  LoadedScenario out;
  out.scenario_path = path;
  const Value root = io::LoadYamlFile(path);
  MapReader m(root, {"name", "description", "vehicle", "initial_pose",
                     "initial_speed_mps", "pose_sensor", "controller",
                     "route", "simulation", "lcm"});
  LegoTractorScenario& sc = out.scenario;

  sc.name = m.String("name");
  m.String("description", "");

  // Vehicle: a file name or an inline mapping.
  const Value veh = m.Required("vehicle");
  if (veh.IsScalar()) {
    out.vehicle_path = Resolve(path, veh.AsString());
    Value vfile = [&]() {
      try {
        return io::LoadYamlFile(out.vehicle_path);
      } catch (const InputError& e) {
        if (e.where().line == 0) veh.Fail(e.what());  // missing file
        throw;
      }
    }();
    ReadVehicle(vfile, &out);
  } else {
    ReadVehicle(veh, &out);
  }

  if (auto ip = m.Optional("initial_pose")) {
    MapReader pm(*ip, {"x_m", "y_m", "yaw_deg"});
    sc.vehicle.initial_pose.x_m = pm.Double("x_m", Range::Any(), 0.0);
    sc.vehicle.initial_pose.y_m = pm.Double("y_m", Range::Any(), 0.0);
    sc.vehicle.initial_pose.yaw_rad =
        DegToRad(pm.Double("yaw_deg", Range::Closed(-360.0, 360.0), 0.0));
  }
  sc.vehicle.initial_speed_mps =
      m.Double("initial_speed_mps", Range::Any(), 0.0);

  {
    MapReader sm(m.Required("pose_sensor"),
                 {"period_s", "position_noise_m", "yaw_noise_deg"});
    sc.pose_sensor.period_s = sm.Double("period_s", kPeriodRange);
    sc.pose_sensor.position_noise_m =
        sm.Double("position_noise_m", Range::NonNegative(), 0.0);
    sc.pose_sensor.yaw_noise_rad =
        DegToRad(sm.Double("yaw_noise_deg", Range::NonNegative(), 0.0));
  }

  {
    const Value cv = m.Required("controller");
    MapReader cm(cv, {"type", "period_s", "lookahead_m", "heading_gain",
                      "cruise_speed_mps", "goal_tolerance_m"});
    cm.Required("type").AsEnum({"heading_error"});
    sc.control_period_s = cm.Double("period_s", kPeriodRange);
    HeadingErrorTrackerParams& t = sc.tracker;
    t.lookahead_m = cm.Double("lookahead_m", Range::Positive());
    t.heading_gain = cm.Double("heading_gain", Range::Positive());
    t.cruise_speed_mps = cm.Double("cruise_speed_mps", Range::Positive());
    t.goal_tolerance_m =
        cm.Double("goal_tolerance_m", Range::Positive(), t.goal_tolerance_m);
    t.steer_max_rad = sc.vehicle.steer_max_rad;
    if (t.cruise_speed_mps > sc.vehicle.speed_max_mps) {
      cm.Required("cruise_speed_mps")
          .Fail("value " + Fmt(t.cruise_speed_mps) +
                " exceeds the vehicle's drive.max_speed_mps " +
                Fmt(sc.vehicle.speed_max_mps) + "; expected <= " +
                Fmt(sc.vehicle.speed_max_mps));
    }
  }

  {
    const Value rv = m.Required("route");
    MapReader rm(rv, {"waypoints"});
    const Value wps = rm.Required("waypoints");
    const auto list = wps.AsSequence(2);
    sc.waypoints.clear();
    for (const Value& w : list) {
      const auto xy = w.AsSequence(2, 2);
      sc.waypoints.emplace_back(xy[0].AsDouble(), xy[1].AsDouble());
      if (sc.waypoints.size() >= 2 &&
          (sc.waypoints.back() - sc.waypoints[sc.waypoints.size() - 2])
                  .norm() <= 0.0) {
        w.Fail("waypoint repeats the previous one; consecutive waypoints "
               "must differ");
      }
    }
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
    sc.log_period_s = sm.Double("log_period_s", kPeriodRange,
                                sc.control_period_s);
    if (auto iv = sm.Optional("integrator")) ReadIntegrator(*iv, &sc.sim.integrator);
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
  if (!sc.vehicle.IsValid(&why)) veh.Fail("vehicle: " + why);
  return out;
}

}  // namespace furrow
