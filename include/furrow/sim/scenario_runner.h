#pragma once
/// @file
/// One co-simulation from a scenario: a vehicle plant (any VehicleModel),
/// a pose sensor at its own period, a controller (the method-1
/// heading-error tracker at the control period, or a playback of recorded
/// commands at their own instants), a tracking recorder at the logging
/// period, and optional extra observers (an LCM publisher). A scenario file
/// fills Scenario (io/scenario_loader.h).

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "furrow/control/ekf_tracker_controller.h"
#include "furrow/control/coverage.h"
#include "furrow/control/feeding.h"
#include "furrow/control/heading_error_tracker.h"
#include "furrow/control/mission_controller.h"
#include "furrow/control/path_trackers.h"
#include "furrow/control/route.h"
#include "furrow/sensors/gnss.h"
#include "furrow/sensors/imu.h"
#include "furrow/sensors/tag_reader.h"
#include "furrow/sensors/vision.h"
#include "furrow/sensors/wheel_encoders.h"
#include "furrow/world/world.h"
#include "furrow/core/contract.h"
#include "furrow/core/error.h"
#include "furrow/plant/vehicle.h"
#include "furrow/sensors/pose_sensor.h"
#include "furrow/plant/collision.h"
#include "furrow/sim/cosimulator.h"
#include "furrow/sim/metrics.h"

namespace furrow {

/// Recorded commands for open-loop playback: held (zero-order hold) from
/// each row's time until the next row's.
struct CommandPlayback {
  std::vector<TimeNs> times_ns;      ///< Strictly increasing, >= 0.
  std::vector<Controlled> commands;  ///< Same length as times_ns.
};

/// The sensors fitted: the pose sensor, and any of the others. Each has its
/// own period and seeded random stream (derived from the run seed and the
/// sensor).
struct SensorSuite {
  PoseSensorParams pose;
  bool has_gnss = false;
  GnssParams gnss;
  bool has_imu = false;
  ImuParams imu;
  bool has_encoders = false;
  WheelEncoderParams encoders;
  std::vector<TagReaderParams> tag_readers;
  bool has_vision = false;
  VisionParams vision;
  bool has_radius_estimator = false;
  RadiusEstimatorParams radius_estimator;
};

/// Localisation error of the EKF estimate against the true pose of the
/// reference point, sampled at the logging period.
struct LocalizationStats {
  long samples = 0;
  double mean_m = 0.0, rms_m = 0.0, max_m = 0.0;
  double yaw_max_rad = 0.0;
  EkfTrackerStats ekf;
};

/// A coverage task: the field and the working width the coverage metrics
/// are taken over, and per route element whether it is a working pass.
/// Empty field: no coverage metrics.
struct CoverageTask {
  std::vector<Vec2> field;
  std::vector<std::vector<Vec2>> holes;  ///< Inside the field, not to be worked.
  double working_width_m = 0.0;
  std::vector<bool> element_working;
};

/// How the feeding is judged: a portion succeeds when its landing centre
/// is within tolerance_m of its placement centre; no collision is allowed
/// (CollisionMetrics).
struct FeedingCheck {
  double tolerance_m = 0.08;
};

/// Everything one run needs (plain data): the configs of its parts. Every
/// period and duration is in integer nanoseconds.
struct Scenario {
  std::string name = "scenario";
  /// The controller: its kind, trackers, route, control period,
  /// localisation and feeding (what furrow-controller runs too).
  MissionConfig mission;
  CommandPlayback playback;        ///< mission.kind == kPlayback.
  VehicleSpec vehicle;
  SensorSuite sensors;
  World world;                     ///< Tags, landmarks, walls, cages.
  CoverageTask coverage;
  FeedingCheck feeding_check;      ///< With mission.has_feeding.
  /// Duration, integrator, stop rule, real-time pacing (realtime_factor,
  /// deadline_tolerance_s; the actuator dead times come from the vehicle).
  CoSimOptions sim;
  TimeNs log_period_ns = 50 * kNsPerMs;  ///< Trace/metrics period, > 0.
  std::uint64_t seed = 1;          ///< Seed of every random stream.

  /// The scenario's design parameters, by name with units.
  DesignParameters design_parameters() const;
};

/// Feeding measures: portions expected (b_tot, over every row the vehicle
/// feeds) and landed within the tolerance (b_suc), the thesis' cost
/// -b_suc^2 / b_tot, the fodder landed, the collisions (CollisionMetrics::
/// contacts; none allowed), and the time from the deploy stop to the end
/// of the retraction, in all and per portion.
struct FeedingMetrics {
  int b_tot = 0;
  int b_suc = 0;
  double cost = 0.0;
  double landed_kg = 0.0;
  double max_placement_error_m = 0.0;
  int collisions = 0;
  std::vector<double> landing_error_m;  ///< Per portion (NaN if none).
  std::vector<int> landing_row;         ///< Per portion: its row.
  /// Per portion: the placement area's centre along its row, the landed
  /// fodder's mass-weighted row coordinate (NaN if none landed), the mass
  /// landed and the portion asked for.
  std::vector<double> target_s_m, landed_s_m, landed_portion_kg, portion_kg;
  double tolerance_m = 0.0;             ///< |error| that still succeeds.
  double feeding_time_s = std::numeric_limits<double>::quiet_NaN();
  double feeding_time_per_cage_s = std::numeric_limits<double>::quiet_NaN();
  double deploy_time_s = std::numeric_limits<double>::quiet_NaN();  ///< Stop to feeding.
};

/// Collision checks of the vehicle's body and arm links (RobotShapes,
/// furrow/plant/collision.h) against the world's cages, walls and door
/// poles: at every log instant, and as a continuous sweep over the
/// interval before it wherever a shape moved more than half the thinnest
/// object's thickness in it. A contact is a (shape, object) pair that
/// touches where it did not at the previous check, or a sweep that passes
/// through an object between two clear instants (depth not measured: 0).
struct CollisionMetrics {
  long checks = 0;   ///< Instants checked.
  long sweeps = 0;   ///< Intervals swept.
  int contacts = 0;  ///< Contacts begun (see above).
  double first_contact_t_s = std::numeric_limits<double>::quiet_NaN();
  std::string first_contact_link, first_contact_object;  ///< Empty if none.
  double max_penetration_m = 0.0;  ///< Deepest contact.
  /// Least clearance of any shape to any object it did not touch, and
  /// where and when.
  double min_clearance_m = std::numeric_limits<double>::infinity();
  double min_clearance_t_s = std::numeric_limits<double>::quiet_NaN();
  std::string min_clearance_link, min_clearance_object;
  /// Least clearance of an arm link (infinite without arms).
  double min_arm_clearance_m = std::numeric_limits<double>::infinity();
};

/// Per log instant, beside the trace: contacts begun so far, the clearance
/// at the instant, and the true arm joint positions.
struct CollisionTraceRow {
  int contacts = 0;
  double clearance_m = 0.0;
  double penetration_m = 0.0;  ///< Deepest contact at the instant (0: none).
  std::array<double, 4> arm_q{};
};

/// The odometry's wheel radius against the true rear rolling radius.
struct WheelRadiusStats {
  double rms_error_m = 0.0;               ///< Over the run.
  double rms_error_after_3_tags_m = 0.0;  ///< From the third dual-tag pass.
  /// Share of those samples with |R used - R true| <= 2 sigma_m (the
  /// sigma the controller reports with the radius it uses); NaN without
  /// samples.
  double coverage_2sigma = 0.0;
  long samples_after_3_tags = 0;          ///< Samples of the two above.
  double initial_true_m = 0.0, final_true_m = 0.0;
  double final_used_m = 0.0;              ///< Radius in use at the end.
  double final_sigma_m = 0.0;             ///< Dual-tag estimate's sigma.
  int passes = 0;                         ///< Dual-tag passes in the window.
};

/// Outcome of a run: the simulator's summary plus the tracking metrics.
struct ScenarioResult {
  RunSummary run;
  XteStats xte;                    ///< Empty (0 samples) without a route.
  std::vector<XteStats> xte_per_element;  ///< One per route element.
  bool has_route = false;
  double distance_m = 0.0;
  bool route_complete = false;
  double route_length_m = 0.0;
  std::vector<TraceRow> trace;
  bool has_localization = false;
  LocalizationStats localization;
  bool has_coverage = false;
  CoverageMetrics coverage;
  CoverageGrid coverage_grid;  ///< The cells at the end (has_coverage).
  bool has_feeding = false;
  FeedingMetrics feeding;
  bool has_wheel_radius = false;
  WheelRadiusStats wheel_radius;
  bool has_collision = false;
  CollisionMetrics collision;
  std::vector<CollisionTraceRow> collision_trace;  ///< Aligned with trace.
  /// The vehicle's shapes at the first instant it feeds (arms deployed),
  /// and the world's objects, for pictures; empty if it never feeds.
  std::vector<CollisionShape> feeding_pose_shapes;
  std::vector<CollisionShape> world_objects;
  double feeding_pose_t_s = std::numeric_limits<double>::quiet_NaN();
  /// Reader-health warnings raised by the EKF controller, in time order.
  std::vector<HealthWarning> warnings;
  /// The mission controller's report at every trace row (aligned with
  /// trace), when it reports an estimate or a feeding phase; else empty.
  std::vector<MissionReport> mission_trace;
};

/// An extra observer for a run.
struct ExtraObserver {
  std::string name;
  TimeNs period_ns = 0;
  std::unique_ptr<ObserverTask> task;
};

/// The scenario's mission controller as a co-simulation task at the control
/// period: in process (the scenario's MissionController) or a stand-in that
/// exchanges the contract with a controller elsewhere (software in the
/// loop). The recorders read its report after each of its steps.
class MissionTask : public ControllerTask {
 public:
  /// The report as of the last step.
  virtual const MissionReport& report() const = 0;
  /// Reader-health warnings raised so far, in time order.
  virtual const std::vector<HealthWarning>& warnings() const = 0;
  /// True when the controller failed (e.g. a remote one stopped
  /// answering). Such a task reports done() too, so the run ends at that
  /// instant; RunScenario then reports it as failed (RunStatus::kFailed,
  /// message failure_message(), route not complete).
  virtual bool failed() const { return false; }
  virtual std::string failure_message() const { return {}; }
};

/// The scenario's own MissionController as a task (what RunScenario uses
/// when given no `mission`); throws ArgumentError for a playback scenario.
std::unique_ptr<MissionTask> MakeInProcessMission(const Scenario& scenario);

/// The scenario's route (its elements, or lines through its waypoints);
/// throws ArgumentError if it has neither.
Route ScenarioRoute(const Scenario& scenario);

/// The part of a scenario a check of CheckScenario is about, so that a
/// loader can report the error at the part's key in the file.
enum class ScenarioPart {
  kVehicle,          ///< The vehicle's models.
  kController,       ///< The mission controller (tracker, feeding, EKF).
  kRoute,            ///< The route and the coverage field.
  kPlayback,         ///< Recorded commands.
  kSimulation,       ///< Duration, integrator, logging.
  kPoseSensor,       ///< The pose sensor.
  kGnss,             ///< sensors.gnss
  kImu,              ///< sensors.imu
  kEncoders,         ///< sensors.wheel_encoders
  kTagReaders,       ///< sensors.tag_readers
  kVision,           ///< sensors.vision
  kRadiusEstimator,  ///< sensors.radius_estimator
};

/// An ArgumentError of CheckScenario, with the part it is about.
class ScenarioCheckError : public ArgumentError {
 public:
  ScenarioCheckError(ScenarioPart part, const std::string& what)
      : ArgumentError(what), part_(part) {}
  /// The part whose check failed.
  ScenarioPart part() const { return part_; }

 private:
  ScenarioPart part_;
};

/// Builds every model, sensor, controller and recorder of the scenario
/// without running it, so that every check RunScenario makes before its
/// first step runs here too; throws ScenarioCheckError naming what is
/// invalid and the part it is in.
void CheckScenario(const Scenario& scenario);

/// Builds and runs the co-model. Throws ArgumentError for an invalid
/// scenario; a solver failure is reported in the result, with the trace up
/// to the failure kept. With sim.realtime_factor > 0 the run is paced to the
/// wall clock (steady_clock) and result.run.pacing holds the lateness and
/// achieved-factor measures; the results are otherwise the same.
///
/// `mission`, when given, stands in for the scenario's own controller (which
/// must not be a playback): it runs at the control period in the controller
/// stage, and the localisation, wheel-radius and feeding metrics come from
/// its report and warnings. It is kept by pointer (it must outlive the
/// call), so the caller can read it afterwards.
ScenarioResult RunScenario(const Scenario& scenario,
                           std::vector<ExtraObserver> extra = {},
                           MissionTask* mission = nullptr);

}  // namespace furrow
