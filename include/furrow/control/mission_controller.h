#pragma once
/// @file
/// The mission controller: the one controller a vehicle runs, chosen and
/// configured by a scenario, with the same code in the simulator
/// (sim/scenario_runner.h wraps it in a task) and on the robot
/// (furrow-controller feeds it monitored values over LCM). It reads only
/// the contract's Monitored values and writes Controlled, so the same inputs
/// give the same commands wherever it runs.
///
/// Kinds (ControllerKind):
/// - kHeadingError: thesis method 1 on the route's waypoints, steering on the
///   pose sensor (HeadingErrorTracker).
/// - kEkfHeadingError: method 1 steering on the EKF estimate
///   (EkfTrackerController), optionally shaped by the feeding sequence
///   (FeedingSequencer) with the controller's own payload bookkeeping: the
///   payload it believes it carries is initial_payload_kg less what it has
///   commanded out, integrated as rate x time between its steps, and never
///   below 0 (an empty tank delivers nothing).
/// - kPathTracker: methods 2, 3, pure pursuit, Stanley or method 1 on the
///   route's elements, chosen per element by the element the vehicle is on;
///   the speed ramps to the cruise speed at max_accel_mps2 (per control
///   period); every tracker sees every step so that each keeps its progress;
///   done within the goal tolerance of the route's end or past its length;
///   speed and steer 0 while the pose is invalid or once done.
/// - kPlayback (recorded commands) is open loop and not a mission
///   controller: the constructor refuses it.

#include <cstddef>
#include <memory>
#include <vector>

#include "furrow/control/ekf_tracker_controller.h"
#include "furrow/control/feeding.h"
#include "furrow/control/heading_error_tracker.h"
#include "furrow/control/path_trackers.h"
#include "furrow/control/route.h"
#include "furrow/core/contract.h"
#include "furrow/core/mission_report.h"
#include "furrow/core/time.h"

namespace furrow {

/// Which controller drives the vehicle.
enum class ControllerKind {
  kHeadingError,     ///< Thesis method 1 on the route, on the pose sensor.
  kPlayback,         ///< Recorded commands (open loop).
  kEkfHeadingError,  ///< Method 1 steering on the EKF's estimate.
  kPathTracker,      ///< Methods 2, 3, pure pursuit or Stanley on the
                     ///< route's elements (per element if given).
};

/// "heading_error", "playback", "ekf_heading_error" or "path_tracker".
const char* ControllerKindName(ControllerKind kind);

/// Everything a mission controller is configured with (plain data).
struct MissionConfig {
  ControllerKind kind = ControllerKind::kHeadingError;
  HeadingErrorTrackerParams tracker;  ///< Method 1 (and the cruise speed and
                                      ///< goal tolerance of every kind).
  std::vector<Vec2> waypoints;        ///< Method 1's route points.
  /// The route as lines and arcs (kPathTracker); when empty, lines through
  /// the waypoints.
  std::vector<RouteElement> route_elements;
  /// kPathTracker: the method per route element, or empty for
  /// tracker_method throughout.
  std::vector<TrackerMethod> element_methods;
  TrackerMethod tracker_method = TrackerMethod::kPurePursuit;
  TrackerParams tracker_params;
  TimeNs control_period_ns = 50 * kNsPerMs;  ///< The period it is stepped at, > 0.
  double max_accel_mps2 = 0.5;     ///< kPathTracker's speed ramp, > 0.
  EkfTrackerConfig localization;   ///< kEkfHeadingError.
  bool has_feeding = false;        ///< kEkfHeadingError with the feeding
  FeedingParams feeding;           ///< sequence on its estimate.

  friend bool operator==(const MissionConfig&, const MissionConfig&) = default;
};

/// Adds the controller's design parameters (the knobs a study may vary) to
/// *d: for a path tracker lookahead_m, lookahead_time_s, cruise_speed_mps
/// and control_period_s; for the heading-error controllers lookahead_m,
/// heading_gain, cruise_speed_mps and control_period_s; none for playback.
void AddDesignParameters(const MissionConfig& config, DesignParameters* d);

/// The scenario's controller (see the file comment). Not copyable: it
/// owns its trackers, estimator and sequencer.
class MissionController {
 public:
  /// Throws ArgumentError for kPlayback or an invalid configuration.
  explicit MissionController(const MissionConfig& config);
  ~MissionController();
  MissionController(const MissionController&) = delete;
  MissionController& operator=(const MissionController&) = delete;

  /// One control step at t with the monitored values; writes the commands
  /// into *c (fields it does not command keep their values).
  void Step(TimeNs t_ns, const Monitored& m, Controlled* c);
  /// The vehicle is held at t by someone else (a watchdog's safe stop:
  /// speed, drive and outflow 0) instead of this controller stepping:
  /// the speed ramp restarts from 0 and the outflow bookkeeping counts
  /// nothing after t, so that a later Step() resumes from the held state.
  void Hold(TimeNs t_ns);
  /// True when the mission is over (route complete; with feeding, also the
  /// sequence done or not begun).
  bool done() const;
  ControllerKind kind() const { return kind_; }
  /// The report as of the last step.
  MissionReport report() const;
  /// Reader-health warnings raised so far (kEkfHeadingError), in time order.
  const std::vector<HealthWarning>& warnings() const;
  /// The EKF controller (kEkfHeadingError), else nullptr.
  const EkfTrackerController* ekf() const;
  /// The feeding sequencer (with feeding), else nullptr.
  const FeedingSequencer* sequencer() const;

  class Impl;  ///< Implementation detail: one per kind.

 private:
  ControllerKind kind_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace furrow
