#include "furrow/deploy/replay.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "furrow/core/error.h"
#include "furrow/deploy/controller_node.h"
#include "furrow/lcm/event_log.h"
#include "furrow/lcm/lcm_bridge.h"
#include "furrow/lcm/message_fields.h"

namespace furrow {
namespace {

bool Same(double a, double b, double tol) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
  if (tol == 0.0) return a == b;
  return std::fabs(a - b) <= tol;
}

using CommandField = std::pair<const char*, double furrow_lcm::command_t::*>;

// Collects the command fields that carry a Controlled member (all doubles)
// from command_t's one field list, so a command added to the contract is
// compared without a list of its own here.
struct CommandFieldCollector {
  using M = furrow_lcm::command_t;
  std::vector<CommandField>* out;
  template <class T>
  void Wire(const char*, T M::*, std::string_view) {}
  template <class PM, class T>
  void Field(const char* name, const PM&, T M::*mm, std::string_view) {
    static_assert(std::is_same_v<T, double>,
                  "replay compares command fields as doubles");
    out->emplace_back(name, mm);
  }
  template <class T, class E, class D>
  void Converted(const char*, T M::*, std::string_view, const E&, const D&) {
    static_assert(sizeof(T) == 0, "command_t has no converted fields");
  }
  template <class CP, class C, class AP, class A>
  void Sequence(const char*, const CP&, C M::*, const char*, const AP&,
                A M::*) {
    static_assert(sizeof(C) == 0, "command_t has no sequences");
  }
};

// The compared fields, in command_t's order (speed_cmd_mps, ...,
// drive_torque_cmd_nm, arm_a_q1_cmd, ..., arm_b_q2_cmd).
const std::vector<CommandField>& CommandFields() {
  static const std::vector<CommandField> fields = [] {
    std::vector<CommandField> f;
    CommandFieldCollector c{&f};
    MessageFields<furrow_lcm::command_t>::Visit(c);
    return f;
  }();
  return fields;
}

// Compares one logged and one replayed command; appends the differing
// fields (up to the report's limit). True if they agree.
bool Compare(const furrow_lcm::command_t& logged,
             const furrow_lcm::command_t& replayed, long tick, double tol,
             std::size_t max_kept, ReplayReport* r) {
  const std::vector<CommandField>& fields = CommandFields();
  bool same = true;
  auto keep = [&](const char* field, double a, double b) {
    same = false;
    if (r->differences.size() < max_kept) {
      r->differences.push_back({tick, logged.t_ns, field, a, b});
    }
  };
  for (const auto& [name, member] : fields) {
    if (!Same(logged.*member, replayed.*member, tol)) {
      keep(name, logged.*member, replayed.*member);
    }
  }
  if (logged.done != replayed.done) {
    keep("done", logged.done ? 1.0 : 0.0, replayed.done ? 1.0 : 0.0);
  }
  ++r->compared;
  if (!same) ++r->differing;
  return same;
}

bool IsMonitoredChannel(const ContractChannels& ch, const std::string& c) {
  bool found = false;
  ForEachMonitoredChannel(
      ch, [&](const std::string& channel, auto) { found |= channel == c; });
  return found;
}

// Applies a monitored record to the assembler; false if it did not decode
// as its channel's type (or is not on a monitored channel).
bool ApplyRecord(const ContractChannels& ch, const LogRecord& rec,
                 MonitoredAssembler* a) {
  bool applied = false;
  ForEachMonitoredChannel(ch, [&](const std::string& channel, auto msg) {
    if (applied || channel != rec.channel) return;
    if (Decode(rec, &msg)) {
      a->Apply(msg);
      applied = true;
    }
  });
  return applied;
}

// Records where the reader stopped if the log is damaged.
void NoteDamage(const LcmLogReader& reader, ReplayReport* r) {
  if (!reader.failed()) return;
  r->log_complete = false;
  r->log_error = reader.error();
  r->damage_offset_bytes = reader.byte_offset();
}

// Whether the log has control ticks (scans it once).
bool HasTicks(const std::string& path, const ContractChannels& ch) {
  LcmLogReader reader(path);
  LogRecord rec;
  furrow_lcm::control_tick_t tick{};
  while (reader.Next(&rec)) {
    if (rec.channel == ch.tick && Decode(rec, &tick)) return true;
  }
  return false;
}

void ReplayTicks(const std::string& path, const MissionConfig& mission,
                 const ReplayOptions& o, ReplayReport* r) {
  // The logged stream, in order, into a lockstep node on an in-process LCM.
  // The node answers on prefixed channels so that its commands are not
  // confused with the logged ones.
  LcmBridge bridge("memq://");
  ControllerNodeOptions node_options;
  node_options.channels = o.channels;
  node_options.channels.command = "FURROW_REPLAY_" + o.channels.command;
  node_options.channels.estimate = "FURROW_REPLAY_" + o.channels.estimate;
  node_options.channels.event = "FURROW_REPLAY_" + o.channels.event;
  node_options.lockstep = true;
  node_options.watchdog_max_age_s = o.watchdog_max_age_s;
  ControllerNode node(&bridge, nullptr, mission, node_options);
  std::map<long, furrow_lcm::command_t> replayed;
  bridge.Subscribe<furrow_lcm::command_t>(
      node_options.channels.command, [&](const furrow_lcm::command_t& m) {
        replayed.emplace(static_cast<long>(m.tick), m);
      });
  std::map<long, furrow_lcm::command_t> logged;
  std::map<long, TimeNs> tick_times;

  LcmLogReader reader(path);
  LogRecord rec;
  while (reader.Next(&rec)) {
    ++r->records;
    const ContractChannels& ch = o.channels;
    if (IsMonitoredChannel(ch, rec.channel) || rec.channel == ch.tick) {
      if (rec.channel == ch.tick) {
        furrow_lcm::control_tick_t t{};
        if (!Decode(rec, &t)) {
          ++r->undecodable;
          continue;
        }
        if (t.tick != kNewRunTick) {
          ++r->ticks;
          tick_times.emplace(static_cast<long>(t.tick), t.t_ns);
        }
      } else {
        ++r->monitored_messages;
      }
      bridge.PublishRaw(rec.channel, rec.data.data(),
                        static_cast<int>(rec.data.size()));
      bridge.HandlePending();
    } else if (rec.channel == ch.command) {
      furrow_lcm::command_t c{};
      if (!Decode(rec, &c)) {
        ++r->undecodable;
        continue;
      }
      ++r->logged_commands;
      logged.emplace(static_cast<long>(c.tick), c);
    }
  }
  bridge.HandlePending();
  r->undecodable += node.stats().decode_failures;
  NoteDamage(reader, r);
  for (const auto& [tick, t_ns] : tick_times) {
    const auto lg = logged.find(tick);
    const auto rp = replayed.find(tick);
    if (lg == logged.end()) {
      ++r->without_logged_command;
      continue;
    }
    if (rp == replayed.end()) {
      ++r->compared;
      ++r->differing;
      if (r->differences.size() < o.max_differences) {
        r->differences.push_back({tick, t_ns, "missing", 0.0, 0.0});
      }
      continue;
    }
    Compare(lg->second, rp->second, tick, o.tolerance, o.max_differences, r);
  }
}

void ReplayFreeRunning(const std::string& path, const MissionConfig& mission,
                       const ReplayOptions& o, ReplayReport* r) {
  MissionController ctl(mission);
  MonitoredAssembler assembler;
  Controlled command;
  bool held = false;  // the logged controller's watchdog holds the vehicle
  LcmLogReader reader(path);
  LogRecord rec;
  const ContractChannels& ch = o.channels;
  long n = 0;
  while (reader.Next(&rec)) {
    ++r->records;
    if (IsMonitoredChannel(ch, rec.channel)) {
      if (ApplyRecord(ch, rec, &assembler)) {
        ++r->monitored_messages;
      } else {
        ++r->undecodable;
      }
    } else if (rec.channel == ch.event) {
      furrow_lcm::event_t e{};
      if (!Decode(rec, &e)) {
        ++r->undecodable;
        continue;
      }
      if (e.kind == "watchdog_stop") held = true;
      if (e.kind == "watchdog_resume") held = false;
    } else if (rec.channel == ch.command) {
      furrow_lcm::command_t c{};
      if (!Decode(rec, &c)) {
        ++r->undecodable;
        continue;
      }
      ++r->logged_commands;
      const long k = n++;
      if (held) {
        // As the logged node did: hold the mission, zero what a safe stop
        // zeroes (the steer is held).
        ++r->skipped_watchdog;
        ApplySafeStop(&command);
        ctl.Hold(c.t_ns);
        continue;
      }
      ctl.Step(c.t_ns, assembler.monitored(), &command);
      Compare(c, ToMessage(command, c.tick, c.t_ns, ctl.done()), k,
              o.tolerance, o.max_differences, r);
    }
  }
  NoteDamage(reader, r);
}

}  // namespace

std::string ReplayReport::BriefReport() const {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "%s: %ld records, %ld monitored messages, %ld ticks, %ld "
                "logged commands; %ld compared, %ld differ",
                ticks_mode ? "lockstep log" : "free-running log", records,
                monitored_messages, ticks, logged_commands, compared,
                differing);
  std::string s = buf;
  if (skipped_watchdog > 0) {
    s += "; " + std::to_string(skipped_watchdog) +
         " not compared (watchdog stop)";
  }
  if (without_logged_command > 0) {
    s += "; " + std::to_string(without_logged_command) +
         " ticks without a logged command";
  }
  if (undecodable > 0) {
    s += "; " + std::to_string(undecodable) + " undecodable records ignored";
  }
  s += "\n";
  for (const CommandDifference& d : differences) {
    if (d.field == "missing") {
      std::snprintf(buf, sizeof buf,
                    "  tick %ld (t = %.6f s): the replayed controller sent no "
                    "command\n",
                    d.tick, ToSeconds(d.t_ns));
    } else {
      std::snprintf(buf, sizeof buf,
                    "  %s %ld (t = %.6f s): %s logged %.17g, replayed %.17g\n",
                    ticks_mode ? "tick" : "command", d.tick, ToSeconds(d.t_ns),
                    d.field.c_str(), d.logged, d.replayed);
    }
    s += buf;
  }
  if (static_cast<long>(differences.size()) < differing) {
    s += "  ... (" + std::to_string(differing) +
         " commands differ in all; the first are listed)\n";
  }
  if (!log_complete) {
    s += "  log damaged: " + log_error + "\n";
    std::snprintf(buf, sizeof buf,
                  "  compared only the part before the damage: %ld events "
                  "(%ld ticks, %ld commands compared) before byte %lld\n",
                  records, ticks, compared,
                  static_cast<long long>(damage_offset_bytes));
    s += buf;
  }
  return s;
}

ReplayReport ReplayLog(const std::string& path, const MissionConfig& mission,
                       const ReplayOptions& o) {
  if (!(o.tolerance >= 0.0) || !(o.watchdog_max_age_s >= 0.0)) {
    throw ArgumentError("replay: tolerance and watchdog age must be >= 0");
  }
  ReplayReport r;
  r.ticks_mode = HasTicks(path, o.channels);
  if (r.ticks_mode) {
    ReplayTicks(path, mission, o, &r);
  } else {
    ReplayFreeRunning(path, mission, o, &r);
  }
  return r;
}

}  // namespace furrow
