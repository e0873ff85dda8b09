#include "furrow/sim/lego_tractor.h"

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

}  // namespace

DesignParameters LegoTractorScenario::design_parameters() const {
  DesignParameters d;
  d.Set("wheelbase_m", vehicle.wheelbase_m);
  d.Set("wheel_radius_m", wheel_radius_m);
  d.Set("mass_kg", mass_kg);
  d.Set("steer_max_rad", vehicle.steer_max_rad);
  d.Set("steer_rate_max_radps", vehicle.steer_rate_max_radps);
  d.Set("lookahead_m", tracker.lookahead_m);
  d.Set("heading_gain", tracker.heading_gain);
  d.Set("cruise_speed_mps", tracker.cruise_speed_mps);
  d.Set("control_period_s", control_period_s);
  d.Set("pose_period_s", pose_sensor.period_s);
  return d;
}

void CheckLegoTractorScenario(const LegoTractorScenario& sc) {
  const Polyline route(sc.waypoints);
  PeriodNs(sc.control_period_s, "control_period_s");
  PeriodNs(sc.log_period_s, "log_period_s");
  PeriodNs(sc.pose_sensor.period_s, "pose period_s");
  const KinematicBicycle plant(sc.vehicle);
  const PoseSensor sensor(sc.pose_sensor, 0);
  const HeadingErrorTracker tracker(sc.tracker, sc.waypoints);
  std::string why;
  if (!sc.sim.IsValid(&why)) throw ArgumentError("simulation: " + why);
}

LegoTractorResult RunLegoTractor(const LegoTractorScenario& sc,
                                 std::vector<ExtraObserver> extra) {
  const Polyline route(sc.waypoints);
  const TimeNs control_ns = PeriodNs(sc.control_period_s, "control_period_s");
  const TimeNs log_ns = PeriodNs(sc.log_period_s, "log_period_s");
  const TimeNs pose_ns = PeriodNs(sc.pose_sensor.period_s, "pose period_s");

  CoSimulator sim(std::make_unique<KinematicBicycle>(sc.vehicle), sc.sim);
  sim.AddSensor("pose_sensor",
                std::make_unique<PoseSensorTask>(sc.pose_sensor,
                                                 DeriveSeed(sc.seed, 1)),
                pose_ns);
  sim.AddController("heading_error_tracker",
                    std::make_unique<TrackerTask>(sc.tracker, sc.waypoints),
                    control_ns);
  const auto rows =
      static_cast<std::size_t>(sc.sim.duration_ns / log_ns + 2);
  auto* rec = static_cast<TrackingRecorder*>(sim.AddObserver(
      "tracking_recorder", std::make_unique<TrackingRecorder>(route, rows),
      log_ns));
  for (auto& e : extra) {
    sim.AddObserver(e.name, std::move(e.task), e.period_ns);
  }

  LegoTractorResult r;
  r.run = sim.Run();
  r.xte = rec->xte();
  r.distance_m = rec->distance_m();
  r.route_complete = r.run.status == RunStatus::kControllersDone;
  r.route_length_m = route.length_m();
  r.trace = rec->trace();
  return r;
}

}  // namespace furrow
