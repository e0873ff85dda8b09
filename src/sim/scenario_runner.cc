#include "furrow/sim/scenario_runner.h"

#include <cmath>
#include <utility>

#include "furrow/core/error.h"

namespace furrow {
namespace {

class PoseSensorTask final : public SensorTask {
 public:
  PoseSensorTask(const PoseSensorParams& p, std::uint64_t seed)
      : sensor_(p, seed) {}
  void Sample(TimeNs t_ns, const PlantOutputs& truth, Monitored* m) override {
    sensor_.Sample(t_ns, truth, &m->pose);
  }

 private:
  PoseSensor sensor_;
};

class TrackerTask final : public ControllerTask {
 public:
  TrackerTask(const HeadingErrorTrackerParams& p, std::vector<Vec2> wps)
      : tracker_(p, std::move(wps)) {}
  void Step(TimeNs, const Monitored& m, Controlled* c) override {
    tracker_.Step(m, c);
  }
  bool done() const override { return tracker_.done(); }

 private:
  HeadingErrorTracker tracker_;
};

// Writes the k-th recorded command at the k-th recorded instant.
class PlaybackTask final : public ControllerTask {
 public:
  explicit PlaybackTask(const CommandPlayback& p) : p_(p) {}
  void Step(TimeNs, const Monitored&, Controlled* c) override {
    if (k_ < p_.commands.size()) *c = p_.commands[k_++];
  }

 private:
  const CommandPlayback& p_;
  std::size_t k_ = 0;
};

TimeNs PeriodNs(double s, const char* what) {
  if (!(s > 0.0) || !std::isfinite(s)) {
    throw ArgumentError(std::string(what) + " = " + std::to_string(s) +
                        " s, expected > 0");
  }
  const TimeNs ns = FromSeconds(s);
  if (ns <= 0) {
    throw ArgumentError(std::string(what) + " = " + std::to_string(s) +
                        " s is shorter than 1 ns");
  }
  return ns;
}

void CheckPlayback(const CommandPlayback& p) {
  if (p.times_ns.empty() || p.times_ns.size() != p.commands.size()) {
    throw ArgumentError("playback: " + std::to_string(p.times_ns.size()) +
                        " times for " + std::to_string(p.commands.size()) +
                        " commands; expected the same number, at least one");
  }
}

CoSimOptions SimOptions(const Scenario& sc) {
  CoSimOptions o = sc.sim;
  o.steer_dead_time_ns = sc.vehicle.steer_dead_time_ns;
  o.drive_dead_time_ns = sc.vehicle.drive_dead_time_ns;
  return o;
}

}  // namespace

DesignParameters Scenario::design_parameters() const {
  DesignParameters d;
  d.Set("max_speed_mps", vehicle.max_speed_mps());
  d.Set("steer_max_rad", vehicle.max_steer_rad());
  if (vehicle.model == VehicleModel::kKinematicBicycle) {
    d.Set("wheelbase_m", vehicle.kinematic.wheelbase_m);
    d.Set("steer_rate_max_radps", vehicle.kinematic.steer_rate_max_radps);
  }
  if (vehicle.model == VehicleModel::kDynamicBicycle) {
    const auto& p = vehicle.dynamic;
    d.Set("wheelbase_m", p.wheelbase_m);
    d.Set("mass_kg", p.mass_kg);
    d.Set("cg_to_front_m", p.cg_to_front_m);
    d.Set("cg_shift_back_m", p.cg_shift_back_m);
    d.Set("friction", p.terrain.default_mu());
  }
  if (vehicle.model == VehicleModel::kFourWheel) {
    const auto& p = vehicle.four_wheel;
    d.Set("wheelbase_m", p.wheelbase_m);
    d.Set("mass_kg", p.mass_kg);
    d.Set("payload_initial_kg", p.payload_initial_kg);
    d.Set("friction", p.terrain.default_mu());
    d.Set("rear_wheel_radius_m", p.rear_tyre.unloaded_radius_m);
  }
  if (vehicle.model == VehicleModel::kDifferentialDrive) {
    d.Set("track_m", vehicle.differential.track_m);
    d.Set("mass_kg", vehicle.differential.mass_kg);
  }
  if (controller == ControllerKind::kHeadingError) {
    d.Set("lookahead_m", tracker.lookahead_m);
    d.Set("heading_gain", tracker.heading_gain);
    d.Set("cruise_speed_mps", tracker.cruise_speed_mps);
    d.Set("control_period_s", control_period_s);
  }
  d.Set("pose_period_s", pose_sensor.period_s);
  return d;
}

void CheckScenario(const Scenario& sc) {
  PeriodNs(sc.control_period_s, "control_period_s");
  PeriodNs(sc.log_period_s, "log_period_s");
  PeriodNs(sc.pose_sensor.period_s, "pose period_s");
  std::string why;
  if (!sc.vehicle.IsValid(&why)) throw ArgumentError("vehicle: " + why);
  MakePlant(sc.vehicle);
  const PoseSensor sensor(sc.pose_sensor, 0);
  if (sc.controller == ControllerKind::kHeadingError) {
    const Polyline route(sc.waypoints);
    const HeadingErrorTracker tracker(sc.tracker, sc.waypoints);
  } else {
    CheckPlayback(sc.playback);
    if (!sc.waypoints.empty()) const Polyline route(sc.waypoints);
  }
  if (!SimOptions(sc).IsValid(&why)) throw ArgumentError("simulation: " + why);
}

ScenarioResult RunScenario(const Scenario& sc,
                           std::vector<ExtraObserver> extra) {
  CheckScenario(sc);
  std::optional<Polyline> route;
  if (!sc.waypoints.empty()) route.emplace(sc.waypoints);
  const TimeNs control_ns = PeriodNs(sc.control_period_s, "control_period_s");
  const TimeNs log_ns = PeriodNs(sc.log_period_s, "log_period_s");
  const TimeNs pose_ns = PeriodNs(sc.pose_sensor.period_s, "pose period_s");

  CoSimulator sim(MakePlant(sc.vehicle), SimOptions(sc));
  sim.AddSensor("pose_sensor",
                std::make_unique<PoseSensorTask>(sc.pose_sensor,
                                                 DeriveSeed(sc.seed, 1)),
                pose_ns);
  if (sc.controller == ControllerKind::kHeadingError) {
    sim.AddController("heading_error_tracker",
                      std::make_unique<TrackerTask>(sc.tracker, sc.waypoints),
                      control_ns);
  } else {
    sim.AddTimedController("playback",
                           std::make_unique<PlaybackTask>(sc.playback),
                           sc.playback.times_ns);
  }
  const auto rows = static_cast<std::size_t>(sc.sim.duration_ns / log_ns + 2);
  auto* rec = static_cast<TrackingRecorder*>(sim.AddObserver(
      "tracking_recorder",
      std::make_unique<TrackingRecorder>(route ? &*route : nullptr, rows),
      log_ns));
  for (auto& e : extra) {
    sim.AddObserver(e.name, std::move(e.task), e.period_ns);
  }

  ScenarioResult r;
  r.run = sim.Run();
  r.xte = rec->xte();
  r.has_route = route.has_value();
  r.distance_m = rec->distance_m();
  r.route_complete = sc.controller == ControllerKind::kHeadingError &&
                     r.run.status == RunStatus::kControllersDone;
  r.route_length_m = route ? route->length_m() : 0.0;
  r.trace = rec->trace();
  return r;
}

}  // namespace furrow
