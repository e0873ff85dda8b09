#pragma once
/// @file
/// Discrete-event scheduler of fixed-period tasks and one-shot events.
///
/// Step semantics (pinned by test/sim/scheduler_test.cc):
/// - A periodic task with period P and offset O fires at exactly
///   t_k = O + k * P for k = 0, 1, 2, ... (integer nanoseconds; the k-th time
///   is computed by one multiplication, never by accumulating periods).
/// - A one-shot event fires once at its time; events in the past of the
///   scheduler's clock are rejected.
/// - Firings at the same instant are ordered by stage (sensors, estimators,
///   controllers, publishers), then by priority (higher first), then by
///   declaration order (earlier first). Periodic tasks and one-shot events
///   share one declaration counter.
/// The scheduler only keeps time; what a firing does belongs to its owner.

#include <cstdint>
#include <string>
#include <vector>

#include "furrow/core/time.h"

namespace furrow {

/// The phase of an instant a task belongs to, in execution order.
enum class Stage : int {
  kSensor = 0,     ///< Sample plant outputs into monitored variables.
  kEstimator = 1,  ///< Turn monitored variables into estimates.
  kController = 2, ///< Decide controlled variables.
  kPublisher = 3,  ///< Publish and log; writes nothing the others read.
};

/// Name of a stage ("sensor", ...).
const char* StageName(Stage s);

/// One firing of a task or event.
struct Firing {
  int id = -1;        ///< Task or event id returned when it was added.
  TimeNs time_ns = 0; ///< Instant of the firing.
  std::int64_t k = 0; ///< Index of the firing (0 for one-shot events).
};

/// Fixed-period tasks and one-shot events in integer nanoseconds.
class Scheduler {
 public:
  /// Adds a task firing at offset_ns + k * period_ns. Throws ArgumentError if
  /// period_ns <= 0 or offset_ns < 0. Returns its id (dense, from 0).
  int AddPeriodic(std::string name, TimeNs period_ns, TimeNs offset_ns,
                  Stage stage, int priority = 0);

  /// Adds an event firing once at time_ns. Throws ArgumentError if time_ns is
  /// before the current time (the last instant popped). Returns its id.
  int AddOneShot(std::string name, TimeNs time_ns, Stage stage,
                 int priority = 0);

  /// Adds a task firing at each of the given times (strictly increasing,
  /// >= the current time), e.g. the rows of a recorded command file. Throws
  /// ArgumentError otherwise. Returns its id; Firing::k is the row index.
  int AddTimeList(std::string name, std::vector<TimeNs> times, Stage stage,
                  int priority = 0);

  /// Time of the next firing, or kNever if none remains.
  TimeNs NextTime() const;
  /// Time of the next firing of a task or event whose stage is in
  /// [first, last], or kNever if none remains.
  TimeNs NextTimeOfStages(Stage first, Stage last) const;

  /// Removes all firings at NextTime() and appends them to *out in execution
  /// order (out is cleared first). Returns their time, or kNever if none.
  /// Allocates only if *out lacks capacity.
  TimeNs PopDue(std::vector<Firing>* out);

  /// Name, stage and priority of a task or event by id.
  const std::string& name(int id) const { return entries_.at(id).name; }
  Stage stage(int id) const { return entries_.at(id).stage; }
  int priority(int id) const { return entries_.at(id).priority; }
  /// Number of tasks and events ever added.
  int size() const { return static_cast<int>(entries_.size()); }
  /// Time of the last instant popped (0 before the first).
  TimeNs now() const { return now_ns_; }

 private:
  struct Entry {
    std::string name;
    TimeNs period_ns = 0;   // 0 for one-shot events and time lists
    std::vector<TimeNs> times;  // time lists only
    TimeNs offset_ns = 0;   // first firing time for both kinds
    Stage stage = Stage::kController;
    int priority = 0;
    std::int64_t next_k = 0;
    bool done = false;      // one-shot fired
    TimeNs next_time_ns = 0;
  };
  static TimeNs TimeOf(const Entry& e, std::int64_t k);
  std::vector<Entry> entries_;
  TimeNs now_ns_ = 0;
};

}  // namespace furrow
