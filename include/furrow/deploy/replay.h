#pragma once
/// @file
/// The deployment check: same inputs, same decisions. A logged monitored
/// stream is fed to a controller built from a configuration, and its
/// commands are compared with the logged ones, field by field.
///
/// Two kinds of log:
/// - With control ticks (an in-process run's --lcm-log, a software-in-the-
///   loop run, or furrow-controller --lockstep --lcm-log): the logged
///   messages are played, in log order, into a lockstep ControllerNode on an
///   in-process LCM (memq://), with the same watchdog setting; its command
///   for tick k is compared with the first logged command_t of tick k.
/// - Without ticks (a free-running controller, e.g. on the robot): the
///   controller is stepped at each logged command's instant t_ns on the
///   monitored values logged before that command. Commands logged while the
///   logged controller's watchdog held the vehicle (between its
///   "watchdog_stop" and "watchdog_resume" events) depend on wall-clock
///   arrival times and are not compared; the mission is not stepped there.
/// Doubles are compared by value with a tolerance (default 0: exact; NaN
/// equals NaN); the done flag must match.

#include <cstdint>
#include <string>
#include <vector>

#include "furrow/control/mission_controller.h"
#include "furrow/lcm/contract_messages.h"

namespace furrow {

/// Options of ReplayLog.
struct ReplayOptions {
  ContractChannels channels;
  /// Largest |logged - replayed| accepted for a command field, >= 0.
  double tolerance = 0.0;
  /// Ticks mode: the replayed node's watchdog, seconds (0: off; set it to
  /// the logged controller's --watchdog).
  double watchdog_max_age_s = 0.0;
  /// Differences kept in the report (the count covers all).
  std::size_t max_differences = 20;
};

/// One command field that differs.
struct CommandDifference {
  long tick = 0;        ///< The tick, or the command's number without ticks.
  TimeNs t_ns = 0;
  /// A command_t field that carries a Controlled member ("speed_cmd_mps",
  /// ..., "drive_torque_cmd_nm", "arm_a_q1_cmd", ..., "arm_b_q2_cmd"),
  /// "done", or "missing".
  std::string field;
  double logged = 0.0, replayed = 0.0;
};

/// Outcome of a replay.
struct ReplayReport {
  bool ticks_mode = false;      ///< The log has control ticks.
  long records = 0;             ///< Log events read.
  long monitored_messages = 0;  ///< Monitored messages fed.
  long ticks = 0;               ///< control_tick_t in the log.
  long logged_commands = 0;     ///< command_t in the log.
  long compared = 0;            ///< Commands compared.
  long skipped_watchdog = 0;    ///< Not compared: watchdog stop (no ticks).
  long without_logged_command = 0;  ///< Ticks with no logged answer.
  long differing = 0;           ///< Compared commands with a difference.
  long undecodable = 0;         ///< Contract-channel records that did not
                                ///< decode as their channel's type.
  std::vector<CommandDifference> differences;  ///< The first ones.
  bool log_complete = true;     ///< False when the log is damaged; the
  std::string log_error;        ///< records before the damage were used.
  /// Byte offset of the damaged event (where reading stopped), -1 when the
  /// log is complete. `records` counts the events read before it.
  std::int64_t damage_offset_bytes = -1;

  /// Every compared command agrees, at least one was compared, the log is
  /// complete and every contract record in it decoded.
  bool same() const {
    return compared > 0 && differing == 0 && log_complete && undecodable == 0;
  }
  /// The log is damaged (cut short, or with contract records that do not
  /// decode, e.g. flipped bytes) and what was compared shows no
  /// difference: the comparison is incomplete, not failed (the CLI exits
  /// 2, bad input, rather than 1, "commands differ").
  bool damaged_without_difference() const {
    return (!log_complete || undecodable > 0) && differing == 0;
  }
  /// A few lines: what was compared, and the first differences.
  std::string BriefReport() const;
};

/// Replays the log at `path` into a controller configured by `mission`
/// (see the file comment). Throws std::runtime_error when the log cannot be
/// opened, ArgumentError for an invalid mission or options.
ReplayReport ReplayLog(const std::string& path, const MissionConfig& mission,
                       const ReplayOptions& options = {});

}  // namespace furrow
