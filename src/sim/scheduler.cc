#include "furrow/sim/scheduler.h"

#include <cstddef>
#include <utility>

#include "furrow/core/error.h"

namespace furrow {

const char* StageName(Stage s) {
  switch (s) {
    case Stage::kSensor: return "sensor";
    case Stage::kEstimator: return "estimator";
    case Stage::kController: return "controller";
    case Stage::kPublisher: return "publisher";
  }
  return "unknown";
}

TimeNs Scheduler::TimeOf(const Entry& e, std::int64_t k) {
  if (!e.times.empty()) {
    return k < static_cast<std::int64_t>(e.times.size())
               ? e.times[static_cast<std::size_t>(k)]
               : kNever;
  }
  if (e.period_ns == 0) return e.offset_ns;
  // offset + k * period, saturating at kNever instead of overflowing.
  if (k > (kNever - e.offset_ns) / e.period_ns) return kNever;
  return e.offset_ns + k * e.period_ns;
}

int Scheduler::AddPeriodic(std::string name, TimeNs period_ns,
                           TimeNs offset_ns, Stage stage, int priority) {
  if (period_ns <= 0) {
    throw ArgumentError("task '" + name + "': period " +
                        std::to_string(period_ns) + " ns must be > 0");
  }
  if (offset_ns < 0) {
    throw ArgumentError("task '" + name + "': offset " +
                        std::to_string(offset_ns) + " ns must be >= 0");
  }
  Entry e;
  e.name = std::move(name);
  e.period_ns = period_ns;
  e.offset_ns = offset_ns;
  e.stage = stage;
  e.priority = priority;
  // Start at the first firing not before the current time.
  if (offset_ns < now_ns_) {
    e.next_k = (now_ns_ - offset_ns + period_ns - 1) / period_ns;
  }
  e.next_time_ns = TimeOf(e, e.next_k);
  entries_.push_back(std::move(e));
  return static_cast<int>(entries_.size()) - 1;
}

int Scheduler::AddOneShot(std::string name, TimeNs time_ns, Stage stage,
                          int priority) {
  if (time_ns < now_ns_) {
    throw ArgumentError("event '" + name + "': time " +
                        std::to_string(time_ns) +
                        " ns is before the current time " +
                        std::to_string(now_ns_) + " ns");
  }
  Entry e;
  e.name = std::move(name);
  e.period_ns = 0;
  e.offset_ns = time_ns;
  e.stage = stage;
  e.priority = priority;
  e.next_time_ns = time_ns;
  entries_.push_back(std::move(e));
  return static_cast<int>(entries_.size()) - 1;
}

int Scheduler::AddTimeList(std::string name, std::vector<TimeNs> times,
                           Stage stage, int priority) {
  if (times.empty()) {
    throw ArgumentError("task '" + name + "': empty time list");
  }
  for (std::size_t i = 0; i < times.size(); ++i) {
    if ((i == 0 && times[0] < now_ns_) || (i > 0 && times[i] <= times[i - 1])) {
      throw ArgumentError("task '" + name + "': time " + std::to_string(i) +
                          " (" + std::to_string(times[i]) +
                          " ns) is not after the previous one or now");
    }
  }
  Entry e;
  e.name = std::move(name);
  e.stage = stage;
  e.priority = priority;
  e.times = std::move(times);
  e.next_time_ns = e.times.front();
  entries_.push_back(std::move(e));
  return static_cast<int>(entries_.size()) - 1;
}

TimeNs Scheduler::NextTime() const {
  TimeNs t = kNever;
  for (const Entry& e : entries_) {
    if (!e.done && e.next_time_ns < t) t = e.next_time_ns;
  }
  return t;
}

TimeNs Scheduler::NextTimeOfStages(Stage first, Stage last) const {
  TimeNs t = kNever;
  for (const Entry& e : entries_) {
    if (!e.done && e.stage >= first && e.stage <= last && e.next_time_ns < t) {
      t = e.next_time_ns;
    }
  }
  return t;
}

TimeNs Scheduler::PopDue(std::vector<Firing>* out) {
  out->clear();
  const TimeNs t = NextTime();
  if (t == kNever) return kNever;
  for (int id = 0; id < static_cast<int>(entries_.size()); ++id) {
    Entry& e = entries_[id];
    if (e.done || e.next_time_ns != t) continue;
    out->push_back(Firing{id, t, e.next_k});
    if (e.period_ns == 0 && e.times.empty()) {
      e.done = true;
    } else {
      ++e.next_k;
      e.next_time_ns = TimeOf(e, e.next_k);
      if (e.next_time_ns == kNever) e.done = true;
    }
  }
  // Insertion sort: stable (ids ascend, so declaration order is kept within
  // equal keys) and allocation-free; an instant has few firings.
  auto before = [this](const Firing& a, const Firing& b) {
    const Entry& ea = entries_[a.id];
    const Entry& eb = entries_[b.id];
    if (ea.stage != eb.stage) return ea.stage < eb.stage;
    return ea.priority > eb.priority;
  };
  for (std::size_t i = 1; i < out->size(); ++i) {
    Firing f = (*out)[i];
    std::size_t j = i;
    while (j > 0 && before(f, (*out)[j - 1])) {
      (*out)[j] = (*out)[j - 1];
      --j;
    }
    (*out)[j] = f;
  }
  now_ns_ = t;
  return t;
}

}  // namespace furrow
