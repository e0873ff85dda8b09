#pragma once
/// @file
/// Software in the loop: the simulator's side of the controller contract
/// over LCM.
///
/// - RemoteMission stands in for the scenario's controller (RunScenario's
///   `mission`): at each control instant t (tick k) it sends the monitored
///   parts that changed since tick k-1 (MonitoredPublisher) and then
///   control_tick_t{k, t} (before tick 0, control_tick_t{kNewRunTick}: a
///   lockstep node starts afresh). In lockstep it then waits for the command_t
///   answering tick k (and, for an EKF controller, the estimator_state_t at
///   t), so the controller steps on exactly the values an in-process
///   controller would see and the run's trace is bit-identical to the
///   in-process run's. An answer late by resend_s makes it send the whole
///   monitored state and the tick again (the controller answers a repeated
///   tick without stepping twice); no answer within timeout_s ends the run
///   with timed_out() and a safe-stop command. In real-time mode it does
///   not wait: it applies the newest command received by then (typically
///   the previous tick's: one control period of latency, as on the robot);
///   when none has come for timeout_s of wall time it commands a safe stop
///   (speed, drive and outflow 0) until commands come again.
/// - ContractStreamObserver publishes and/or logs the same stream for an
///   in-process run (monitored parts, tick, the controller's events,
///   estimate and command, in the order a ControllerNode answers), so an
///   in-process run's log and a lockstep run's log are alike message for
///   message and both replay (deploy/replay.h). The ticks go to the log
///   only, never to the bridge: a lockstep controller on the network must
///   not step on an in-process run's instants.

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "furrow/deploy/controller_node.h"
#include "furrow/lcm/contract_messages.h"
#include "furrow/sim/scenario_runner.h"

namespace furrow {

/// Options of RemoteMission.
struct RemoteMissionOptions {
  ContractChannels channels;
  bool lockstep = true;    ///< Wait for each tick's answer.
  /// Lockstep: wait at most this long for an answer, seconds (> 0); the
  /// first tick waits first_timeout_s (a controller still starting).
  double timeout_s = 5.0;
  double first_timeout_s = 30.0;
  /// Lockstep: resend the tick when its answer is this late, seconds (> 0).
  double resend_s = 0.5;
  /// The controller publishes estimator_state_t (EKF kinds): lockstep also
  /// waits for the estimate of each tick.
  bool expect_estimate = false;

  /// False, with the field, its value and what was expected in `error`.
  bool IsValid(std::string* error) const;
};

/// Counters of a RemoteMission.
struct RemoteMissionStats {
  long ticks = 0;            ///< Ticks sent (first sends).
  long resends = 0;          ///< Ticks sent again.
  long commands = 0;         ///< command_t received.
  long stale_commands = 0;   ///< Answers to earlier ticks (ignored in
                             ///< lockstep).
  long estimates = 0, events = 0;
  long monitored_messages = 0;  ///< Monitored messages sent.
  /// Real time: control instants at which no command had arrived yet, and
  /// at which the newest was older than timeout_s (safe stop).
  long instants_without_command = 0;
  long instants_stale = 0;
  double max_wait_s = 0.0;   ///< Lockstep: longest wait for an answer.
};

/// The remote controller's stand-in task (see the file comment).
class RemoteMission final : public MissionTask {
 public:
  /// Subscribes to the command, estimate and event channels on `bridge`;
  /// `log` (may be null) records the stream. Throws ArgumentError for
  /// invalid options.
  RemoteMission(LcmBridge* bridge, LcmLogWriter* log,
                const RemoteMissionOptions& options);
  ~RemoteMission() override;
  RemoteMission(const RemoteMission&) = delete;
  RemoteMission& operator=(const RemoteMission&) = delete;

  void Step(TimeNs t_ns, const Monitored& m, Controlled* c) override;
  bool done() const override { return done_ || timed_out_; }
  const MissionReport& report() const override { return report_; }
  const std::vector<HealthWarning>& warnings() const override {
    return warnings_;
  }
  bool failed() const override { return timed_out_; }
  std::string failure_message() const override { return message_; }

  /// Lockstep: no answer came within the timeout; message() says which
  /// tick and how long.
  bool timed_out() const { return timed_out_; }
  const std::string& message() const { return message_; }
  const RemoteMissionStats& stats() const { return stats_; }
  /// Watchdog and other non-health events the controller sent.
  const std::vector<furrow_lcm::event_t>& events() const { return events_; }

 private:
  bool Answered(long tick, TimeNs t_ns) const;
  void SendAll(const Monitored& m, TimeNs t_ns);

  LcmBridge* bridge_;
  ContractOutlet outlet_;
  RemoteMissionOptions options_;
  std::vector<long> subscriptions_;
  MonitoredPublisher publisher_;
  long tick_ = 0;
  bool have_command_ = false;
  std::chrono::steady_clock::time_point command_wall_{};
  furrow_lcm::command_t command_{};
  bool have_estimate_ = false;
  TimeNs estimate_t_ns_ = 0;
  MissionReport report_;
  std::vector<HealthWarning> warnings_;
  std::vector<furrow_lcm::event_t> events_;
  bool done_ = false, timed_out_ = false;
  std::string message_;
  RemoteMissionStats stats_;
};

/// Publishes and/or logs an in-process run's contract stream at the
/// control period (an observer: add it at the controller's period and
/// offset, so it sees what the controller saw and wrote).
class ContractStreamObserver final : public ObserverTask {
 public:
  /// `mission` is the run's MissionTask (kept by pointer: it must outlive
  /// the run).
  ContractStreamObserver(LcmBridge* bridge, LcmLogWriter* log,
                         const MissionTask* mission,
                         ContractChannels channels = {});
  void Observe(const Snapshot& s) override;

 private:
  ContractOutlet outlet_;
  ContractOutlet log_only_;
  const MissionTask* mission_;
  ContractChannels channels_;
  MonitoredPublisher publisher_;
  long tick_ = 0;
  std::size_t warnings_sent_ = 0;
};

}  // namespace furrow
