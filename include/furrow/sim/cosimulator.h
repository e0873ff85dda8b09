#pragma once
/// @file
/// The co-simulator: a continuous-time plant integrated by an Integrator
/// (furrow/sim/integrator.h: DOPRI5, ROS34PW2, or SUNDIALS methods), and
/// discrete-event tasks scheduled at fixed periods, sharing only the
/// contract (Controlled, Monitored).
///
/// Step semantics at one instant t (pinned by test/sim/cosimulator_test.cc):
///   1. The plant is integrated up to t. The integrator never steps past
///      the next instant where the plant may change: a firing of a
///      controller or estimator (the tasks that write Controlled), a
///      dead-time delivery, the end of the run (its stop time). At an
///      instant where only sensors and observers run, the state at t comes
///      from the integrator's dense output (within the integration
///      tolerance of a stopped integrator) and the integrator is not
///      stopped (CoSimOptions::interpolate_samples; false stops it at every
///      instant).
///   2. Its outputs y(t) are sampled once.
///   3. The tasks due at t run in scheduler order: sensors (read y, write
///      Monitored), estimators and controllers (read Monitored, write
///      Controlled), publishers/observers (read everything, write nothing).
///      Ties break by priority (higher first), then declaration order. A task
///      sees what earlier tasks wrote at the same instant.
///   4. If Controlled changed, the plant takes the new values (held until
///      written again) and the integrator is restarted at t.
/// State events: when a plant root function changes sign, the integrator
/// locates the crossing; the state-event handlers run at that instant (time
/// rounded to the nanosecond) with the outputs there, the plant updates its
/// discrete modes (Plant::UpdateModes, e.g. the friction under a wheel), the
/// integrator is restarted if anything changed, and integration resumes.
/// Actuator dead time: a steer command written at t reaches the plant at
/// t + steer_dead_time, a drive command (speed and wheel speeds) at
/// t + drive_dead_time; each delivery is an instant of its own (with a
/// re-initialisation), so the delay is exact. The payload outflow command
/// is never delayed.
/// Real-time pacing (CoSimOptions::realtime_factor > 0): before step 2 of
/// each instant t at which tasks run, the loop sleeps until the absolute
/// wall-clock deadline wall_start + t / realtime_factor (RealtimePacer,
/// furrow/sim/realtime_pacer.h; wall_start is taken after the set-up, just
/// before the loop). A late instant runs late and later instants keep their
/// own deadlines. Instants of state events and of dead-time deliveries
/// alone are not paced. Pacing changes wall-clock timing only, never the
/// results: a paced run is bit-identical to an unpaced one.
/// After its set-up at the start of Run() the loop allocates no heap memory,
/// paced or not (pinned by CoSimulatorTest.StepLoopDoesNotAllocate and
/// PacedStepLoopAllocationTest.PacedStepLoopDoesNotAllocate).

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "furrow/core/contract.h"
#include "furrow/core/time.h"
#include "furrow/plant/plant.h"
#include "furrow/sim/integrator.h"
#include "furrow/sim/realtime_pacer.h"
#include "furrow/sim/scheduler.h"

namespace furrow {

/// Samples plant outputs into monitored variables.
class SensorTask {
 public:
  virtual ~SensorTask() = default;
  virtual void Sample(TimeNs t_ns, const PlantOutputs& truth, Monitored* m) = 0;
};

/// Estimators and controllers: read monitored values, write commands.
class ControllerTask {
 public:
  virtual ~ControllerTask() = default;
  virtual void Step(TimeNs t_ns, const Monitored& m, Controlled* c) = 0;
  /// True when the task's mission is over (for example, route complete).
  virtual bool done() const { return false; }
};

/// What an observer sees at one instant.
struct Snapshot {
  TimeNs t_ns = 0;
  const PlantOutputs* truth = nullptr;
  const Monitored* monitored = nullptr;
  const Controlled* controlled = nullptr;
};

/// Publishers, loggers and metrics: read everything, write nothing shared.
class ObserverTask {
 public:
  virtual ~ObserverTask() = default;
  virtual void Observe(const Snapshot& s) = 0;
};

/// Handles a located state event (a root of the plant's root functions).
class StateEventHandler {
 public:
  virtual ~StateEventHandler() = default;
  /// root: index of the root function; direction: +1 rising, -1 falling.
  virtual void OnStateEvent(TimeNs t_ns, int root, int direction,
                            const PlantOutputs& truth, Monitored* m) = 0;
};

/// State events that belong to a sensor (a tag reader's zone edge crossing a
/// tag): root functions of the plant's reference pose, located by the integrator like
/// the plant's own, and handed back to the source at the located instant.
class RootSource {
 public:
  virtual ~RootSource() = default;
  virtual int num_roots() const = 0;
  /// Writes the root functions for the reference pose.
  virtual void Roots(const Pose2& pose, double* g) const = 0;
  /// Root `index` (of this source) crossed at t, direction +1 rising or -1
  /// falling, with the plant's outputs at the crossing.
  virtual void OnRoot(TimeNs t_ns, int index, int direction,
                      const PlantOutputs& y) = 0;
};

/// Options of a co-simulation run.
struct CoSimOptions {
  TimeNs duration_ns = 60 * kNsPerSec;  ///< Run length, > 0.
  IntegratorOptions integrator;         ///< Method and tolerances.
  /// Sample the state at sensor and observer instants from the
  /// integrator's dense output, stopping it only at instants where the
  /// plant may change (controller and estimator firings, dead-time
  /// deliveries, state events, the end). False stops it at every instant
  /// where a task runs (the reference behaviour, for comparisons).
  bool interpolate_samples = true;
  /// Stop early, at the end of the instant, once every controller is done().
  bool stop_when_controllers_done = true;
  /// Dead time of the steering actuator, >= 0.
  TimeNs steer_dead_time_ns = 0;
  /// Dead time of the drive actuator(s), >= 0.
  TimeNs drive_dead_time_ns = 0;
  /// Real-time pacing: simulated seconds per wall-clock second (1 real
  /// time, 2 twice as fast); 0 runs as fast as possible. Finite, >= 0.
  double realtime_factor = 0.0;
  /// With pacing, an instant later than its deadline by more than this is a
  /// missed deadline, seconds. Finite, in (0, 1e6].
  double deadline_tolerance_s = 1e-3;

  /// False, with the field, its value and what was expected in `error`,
  /// when an option is out of range.
  bool IsValid(std::string* error) const;
};

/// How a run ended.
enum class RunStatus {
  kCompleted,        ///< Reached the duration.
  kControllersDone,  ///< Every controller reported done().
  kFailed,           ///< The integrator failed; see RunSummary::message.
};

/// "completed", "controllers_done" or "failed".
const char* RunStatusName(RunStatus s);

/// Counters and outcome of a run.
struct RunSummary {
  RunStatus status = RunStatus::kCompleted;
  std::string message;           ///< Failure message (time and the integrator's text).
  TimeNs end_time_ns = 0;        ///< Simulated time reached.
  double wall_time_s = 0.0;      ///< Wall-clock time of Run().
  IntegratorStats integrator;    ///< Integrator counters.
  long instants = 0;             ///< Instants at which tasks ran.
  long firings = 0;              ///< Task firings.
  long control_firings = 0;      ///< Firings of controllers and estimators.
  long input_changes = 0;        ///< Instants where Controlled changed.
  long state_events = 0;         ///< State events handled.
  /// Real-time pacing measures; present only when the run was paced
  /// (CoSimOptions::realtime_factor > 0).
  std::optional<PacingStats> pacing;

  bool ok() const { return status != RunStatus::kFailed; }
  /// Realtime factor: simulated seconds per wall-clock second.
  double realtime_factor() const {
    return wall_time_s > 0.0 ? ToSeconds(end_time_ns) / wall_time_s : 0.0;
  }
  /// One line: status, times, counters (and pacing, when paced).
  std::string BriefReport() const;
};

/// Runs one co-simulation. Add the tasks, then Run() once.
class CoSimulator {
 public:
  /// Takes ownership of the plant. Throws ArgumentError for invalid options.
  CoSimulator(std::unique_ptr<Plant> plant, const CoSimOptions& options);
  ~CoSimulator();
  CoSimulator(const CoSimulator&) = delete;
  CoSimulator& operator=(const CoSimulator&) = delete;

  /// Adds a sensor task (stage kSensor). Returns the task; this keeps it.
  SensorTask* AddSensor(std::string name, std::unique_ptr<SensorTask> task,
                        TimeNs period_ns, TimeNs offset_ns = 0,
                        int priority = 0);
  /// Adds an estimator (stage kEstimator) or controller (kController).
  ControllerTask* AddController(std::string name,
                                std::unique_ptr<ControllerTask> task,
                                TimeNs period_ns, TimeNs offset_ns = 0,
                                int priority = 0,
                                Stage stage = Stage::kController);
  /// Adds a controller firing at the given instants (strictly increasing),
  /// e.g. a playback of recorded commands.
  ControllerTask* AddTimedController(std::string name,
                                     std::unique_ptr<ControllerTask> task,
                                     std::vector<TimeNs> times,
                                     int priority = 0);
  /// Adds a publisher, logger or metric (stage kPublisher).
  ObserverTask* AddObserver(std::string name,
                            std::unique_ptr<ObserverTask> task,
                            TimeNs period_ns, TimeNs offset_ns = 0,
                            int priority = 0);
  /// Adds a handler of the plant's state events.
  StateEventHandler* AddStateEventHandler(
      std::unique_ptr<StateEventHandler> handler);

  /// Adds a source of sensor root functions (kept by pointer: it must
  /// outlive Run()).
  void AddRootSource(RootSource* source);

  /// The clock of real-time pacing (kept by pointer: it must outlive Run());
  /// nullptr, the default, is std::chrono::steady_clock. For tests and for
  /// hosts with a clock of their own. Used only when realtime_factor > 0.
  void set_pacer_clock(PacerClock* clock) { pacer_clock_ = clock; }

  /// Runs from t = 0 to the duration (or until controllers are done, or the
  /// integrator fails). Never throws for a solver failure: the summary says.
  RunSummary Run();

  const Plant& plant() const { return *plant_; }
  const Scheduler& scheduler() const { return scheduler_; }
  const Controlled& controlled() const { return controlled_; }
  /// What the plant holds (controlled values after the actuator dead times).
  const Controlled& applied() const { return applied_; }
  const Monitored& monitored() const { return monitored_; }

 private:
  struct TaskRef {
    Stage stage;
    int index;  // into sensors_, controllers_ or observers_
  };
  class PlantOde;
  std::unique_ptr<Plant> plant_;
  CoSimOptions options_;
  Scheduler scheduler_;
  std::vector<TaskRef> tasks_;  // by scheduler id
  std::vector<std::unique_ptr<SensorTask>> sensors_;
  std::vector<std::unique_ptr<ControllerTask>> controllers_;
  std::vector<std::unique_ptr<ObserverTask>> observers_;
  std::vector<std::unique_ptr<StateEventHandler>> event_handlers_;
  std::vector<RootSource*> root_sources_;
  Controlled controlled_;
  Controlled applied_;
  Monitored monitored_;
  PacerClock* pacer_clock_ = nullptr;
  bool ran_ = false;
};

}  // namespace furrow
