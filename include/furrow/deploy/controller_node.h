#pragma once
/// @file
/// The deployable controller over LCM: a MissionController (the same
/// furrow::control code the simulator runs) fed by the monitored channels
/// and answering on the command channel. The furrow-controller executable
/// is this node with a scenario's controller configuration.
///
/// What one controller step sends, in this order (ControllerOutputs):
///   1. event_t for each reader-health warning raised since the last step
///      (and the watchdog's stop and resume events);
///   2. estimator_state_t, when the controller has an estimate (EKF kinds);
///   3. command_t with the step's tick and instant and the mission's done
///      flag.
/// A lockstep simulator waits for (3); by then (1) and (2) have been sent.
///
/// Clocks and stepping:
/// - Lockstep (ControllerNodeOptions::lockstep): the node steps on each
///   control_tick_t at the tick's instant t_ns, after the monitored messages
///   sent before it. A tick it has stepped already (a resend) is answered
///   again with the same command and not stepped; older ticks are ignored.
///   Tick number -1 (kNewRunTick, sent by a simulator before its first
///   monitored messages) starts a new run: a fresh mission and monitored
///   state, so one node serves run after run. Its decisions are then a
///   function of the message stream only: the same stream gives the same
///   commands, bit for bit (with the watchdog off, or its limit above every
///   gap in the stream).
/// - Free running: the node steps every control period of its own
///   (steady) clock. The instant handed to the controller is on the
///   sender's time base: the utime of the newest monitored message plus the
///   wall time elapsed since it arrived (the robot's sensors and controller
///   share a clock; in simulation, the simulated clock), never earlier than
///   the previous step's. A utime more than 1 s older than the newest (a
///   restarted sender) becomes the new time base.
///
/// Watchdog (watchdog_max_age_s > 0): the input's age at a step is the
/// step's instant less the newest monitored message's utime (lockstep), or
/// the wall time since the newest monitored message arrived (free running).
/// While the age exceeds the limit, or before any input, the node does not
/// step the mission; it commands a safe stop (speed, wheel speeds, drive
/// torque and outflow 0; the steer and the arm joint demands held), tells
/// the mission it is held (MissionController::Hold: its speed ramp restarts
/// from 0, no outflow is counted), still sends the estimate, and sends an
/// event_t "watchdog_stop" once. When input is fresh again it sends
/// "watchdog_resume" and steps the mission again. With the watchdog off
/// the node steps on whatever it has, like an in-process controller.

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "furrow/control/mission_controller.h"
#include "furrow/core/contract.h"
#include "furrow/lcm/contract_messages.h"
#include "furrow/lcm/event_log.h"
#include "furrow/lcm/lcm_bridge.h"

namespace furrow {

/// The watchdog's safe stop: speed, side speeds, drive torque and outflow
/// 0; the steer and the arm joint demands kept (a held position demand
/// keeps an arm where it was sent, rather than folding it on the move).
void ApplySafeStop(Controlled* c);

/// Where a controller's (or a simulator's) messages go: an LCM bridge, an
/// event log, or both (either may be null). A message is logged with its
/// utime as the log's timestamp, so a simulated run's log is the same from
/// run to run.
class ContractOutlet {
 public:
  ContractOutlet(LcmBridge* bridge, LcmLogWriter* log)
      : bridge_(bridge), log_(log) {}
  /// Publishes and logs one message (a publish failure is counted by the
  /// bridge; a log write failure throws std::runtime_error).
  template <class Msg>
  void Send(const std::string& channel, const Msg& msg) {
    if (bridge_ != nullptr) bridge_->Publish(channel, msg);
    if (log_ != nullptr) log_->Write(channel, msg.utime, msg);
  }
  /// Logs a message received from elsewhere (not published again).
  template <class Msg>
  void Record(const std::string& channel, const Msg& msg) {
    if (log_ != nullptr) log_->Write(channel, msg.utime, msg);
  }
  LcmBridge* bridge() const { return bridge_; }
  LcmLogWriter* log() const { return log_; }

 private:
  LcmBridge* bridge_;
  LcmLogWriter* log_;
};

/// Sends the outputs of one controller step (see the file comment): the
/// warnings from number *warnings_sent on (then advanced), the estimate if
/// report.has_estimate, and the command.
void SendControllerOutputs(ContractOutlet* outlet,
                           const ContractChannels& channels, long tick,
                           TimeNs t_ns, const MissionReport& report,
                           const std::vector<HealthWarning>& warnings,
                           std::size_t* warnings_sent, const Controlled& command,
                           bool done);

/// The tick number that starts a new run (see the file comment).
inline constexpr long kNewRunTick = -1;

/// Options of a ControllerNode.
struct ControllerNodeOptions {
  ContractChannels channels;  ///< Channel names (WithPrefix for a fleet).
  /// Step on control_tick_t (software in the loop) rather than the own
  /// clock.
  bool lockstep = false;
  /// Free running: the control period, seconds, > 0.
  double control_period_s = 0.05;
  /// Input older than this stops the vehicle, seconds; 0 disables. >= 0.
  /// (furrow-controller: 0.5 s free running, off in lockstep.)
  double watchdog_max_age_s = 0.5;

  /// False, with the field, its value and what was expected in `error`.
  bool IsValid(std::string* error) const;
};

/// Counters of a node.
struct ControllerNodeStats {
  long steps = 0;            ///< Control steps (each sends a command).
  long mission_steps = 0;    ///< Steps that ran the mission (not stopped).
  long monitored_messages = 0;  ///< Monitored messages applied.
  long ticks = 0;            ///< control_tick_t received (lockstep).
  long repeated_ticks = 0;   ///< Ticks received again (answered again,
                             ///< not stepped).
  long watchdog_stops = 0, watchdog_resumes = 0;
  long runs = 0;             ///< New runs started (kNewRunTick) after the
                             ///< first.
  long decode_failures = 0;  ///< Undecodable messages on its channels.
};

/// The controller as an LCM node (see the file comment).
class ControllerNode {
 public:
  /// Subscribes to the monitored channels (and the tick channel in
  /// lockstep) on `bridge`; `log` (may be null) records what the node
  /// receives and sends. Throws ArgumentError for invalid options or an
  /// invalid mission (MissionController's checks).
  ControllerNode(LcmBridge* bridge, LcmLogWriter* log,
                 const MissionConfig& mission,
                 const ControllerNodeOptions& options);
  ~ControllerNode();
  ControllerNode(const ControllerNode&) = delete;
  ControllerNode& operator=(const ControllerNode&) = delete;

  /// One control step at t (what a tick or the own clock triggers):
  /// watchdog check with the input age given, the mission step, the
  /// outputs. Public for hosts with a scheduler of their own.
  void StepAt(long tick, TimeNs t_ns, double input_age_s);

  /// Handles messages and steps until `keep_going()` returns false (checked
  /// at least every 50 ms) or, when the mission is done and `exit_when_done`,
  /// 1 s after the step that reported it (answering a resent tick in that
  /// time). Lockstep steps on ticks; free running
  /// on the own clock at absolute deadlines start + k * period.
  void Spin(const std::function<bool()>& keep_going, bool exit_when_done);

  const ControllerNodeStats& stats() const { return stats_; }
  const MissionController& mission() const { return *mission_; }
  /// The last command sent.
  const Controlled& command() const { return command_; }
  /// True while the watchdog holds the vehicle stopped.
  bool stopped() const { return stopped_; }
  /// The monitored values as assembled from the messages.
  const Monitored& monitored() const { return assembler_.monitored(); }

 private:
  void OnMonitored(std::int64_t utime);
  void Resend(TimeNs t_ns);
  void NewRun();
  double FreeRunningAge() const;
  TimeNs FreeRunningNow() const;

  LcmBridge* bridge_;
  ContractOutlet outlet_;
  ControllerNodeOptions options_;
  MissionConfig config_;
  std::vector<long> subscriptions_;
  std::unique_ptr<MissionController> mission_;
  MonitoredAssembler assembler_;
  ControllerNodeStats stats_;
  Controlled command_;
  bool stopped_ = true;      // no input yet
  bool stop_announced_ = false;
  bool have_input_ = false;
  std::int64_t newest_input_utime_ = 0;
  std::chrono::steady_clock::time_point newest_input_wall_{};
  std::size_t warnings_sent_ = 0;
  long tick_ = 0;            // free running: own step number
  std::int64_t last_tick_ = -1;  // lockstep: the last tick stepped
  TimeNs last_t_ns_ = 0;     // free running: the last step's instant
  bool stepped_ = false;
  bool done_sent_ = false;
};

}  // namespace furrow
