#include "furrow/deploy/controller_node.h"

#include <cmath>
#include <cstdio>
#include <algorithm>
#include <limits>
#include <optional>
#include <thread>
#include <utility>

#include "furrow/core/error.h"
#include "furrow/core/validity.h"

namespace furrow {

void ApplySafeStop(Controlled* c) {
  c->speed_cmd_mps = 0.0;
  c->left_speed_cmd_mps = 0.0;
  c->right_speed_cmd_mps = 0.0;
  c->drive_torque_cmd_nm = 0.0;
  c->dispense_rate_kgps = 0.0;
}

void SendControllerOutputs(ContractOutlet* outlet, const ContractChannels& ch,
                           long tick, TimeNs t_ns, const MissionReport& report,
                           const std::vector<HealthWarning>& warnings,
                           std::size_t* warnings_sent,
                           const Controlled& command, bool done) {
  for (; *warnings_sent < warnings.size(); ++*warnings_sent) {
    outlet->Send(ch.event, ToMessage(warnings[*warnings_sent], t_ns));
  }
  if (report.has_estimate) {
    outlet->Send(ch.estimate, ToMessage(report, t_ns, t_ns));
  }
  outlet->Send(ch.command, ToMessage(command, tick, t_ns, done));
}

bool ControllerNodeOptions::IsValid(std::string* error) const {
  char buf[200];
  if (!lockstep &&
      (!(control_period_s > 0.0) || !std::isfinite(control_period_s) ||
       control_period_s > 3600.0)) {
    std::snprintf(buf, sizeof buf,
                  "control_period_s = %g, expected a period in (0, 3600] s",
                  control_period_s);
    return Invalid(error, buf);
  }
  if (!(watchdog_max_age_s >= 0.0) || !std::isfinite(watchdog_max_age_s)) {
    std::snprintf(buf, sizeof buf,
                  "watchdog_max_age_s = %g, expected a finite age >= 0 s "
                  "(0 disables the watchdog)",
                  watchdog_max_age_s);
    return Invalid(error, buf);
  }
  return true;
}

ControllerNode::ControllerNode(LcmBridge* bridge, LcmLogWriter* log,
                               const MissionConfig& mission,
                               const ControllerNodeOptions& options)
    : bridge_(bridge), outlet_(bridge, log), options_(options),
      config_(mission) {
  if (bridge_ == nullptr) throw ArgumentError("controller node: null bridge");
  std::string why;
  if (!options_.IsValid(&why)) throw ArgumentError("controller node: " + why);
  mission_ = std::make_unique<MissionController>(config_);
  const ContractChannels& ch = options_.channels;
  ForEachMonitoredChannel(ch, [this](const std::string& channel, auto tag) {
    using Msg = decltype(tag);
    subscriptions_.push_back(
        bridge_->Subscribe<Msg>(channel, [this, channel](const Msg& m) {
          outlet_.Record(channel, m);
          if (assembler_.Apply(m)) OnMonitored(m.utime);
        }));
  });
  if (options_.lockstep) {
    subscriptions_.push_back(bridge_->Subscribe<furrow_lcm::control_tick_t>(
        ch.tick, [this, channel = ch.tick](const furrow_lcm::control_tick_t& t) {
          outlet_.Record(channel, t);
          ++stats_.ticks;
          if (t.tick == kNewRunTick) {
            NewRun();
            return;
          }
          if (t.tick <= last_tick_) {
            // A repeated tick (the simulator resends when an answer is
            // late): answer again without stepping, so the mission steps
            // exactly once per tick.
            if (t.tick == last_tick_) Resend(t.t_ns);
            ++stats_.repeated_ticks;
            return;
          }
          last_tick_ = t.tick;
          const double age =
              have_input_ ? ToSeconds(t.t_ns - newest_input_utime_ * 1000)
                          : std::numeric_limits<double>::infinity();
          StepAt(static_cast<long>(t.tick), t.t_ns, age);
        }));
  }
}

ControllerNode::~ControllerNode() {
  for (long id : subscriptions_) bridge_->Unsubscribe(id);
}

void ControllerNode::NewRun() {
  if (!stepped_ && !have_input_) return;  // nothing to forget
  mission_ = std::make_unique<MissionController>(config_);
  assembler_.Reset();
  command_ = Controlled{};
  stopped_ = true;
  stop_announced_ = false;
  have_input_ = false;
  newest_input_utime_ = 0;
  warnings_sent_ = 0;
  last_tick_ = -1;
  stepped_ = false;
  done_sent_ = false;
  ++stats_.runs;
}

void ControllerNode::OnMonitored(std::int64_t utime) {
  // Bounded so that utime * 1000 (ns) cannot overflow (about 285 years).
  constexpr std::int64_t kMaxUtime = 9'000'000'000'000'000;
  utime = std::clamp(utime, -kMaxUtime, kMaxUtime);
  ++stats_.monitored_messages;
  if (!have_input_ || utime >= newest_input_utime_ ||
      utime < newest_input_utime_ - 1'000'000) {
    newest_input_utime_ = utime;
    newest_input_wall_ = std::chrono::steady_clock::now();
  }
  have_input_ = true;
}

double ControllerNode::FreeRunningAge() const {
  if (!have_input_) return std::numeric_limits<double>::infinity();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() -
                                       newest_input_wall_)
      .count();
}

TimeNs ControllerNode::FreeRunningNow() const {
  if (!have_input_) return last_t_ns_;
  const auto since = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::steady_clock::now() - newest_input_wall_);
  const TimeNs t = newest_input_utime_ * 1000 + since.count();
  return stepped_ ? std::max(t, last_t_ns_) : t;
}

void ControllerNode::StepAt(long tick, TimeNs t_ns, double input_age_s) {
  ++stats_.steps;
  const ContractChannels& ch = options_.channels;
  const bool watchdog = options_.watchdog_max_age_s > 0.0;
  const bool stale =
      watchdog && (!have_input_ || input_age_s > options_.watchdog_max_age_s);
  last_t_ns_ = t_ns;
  stepped_ = true;
  if (stale) {
    ApplySafeStop(&command_);
    mission_->Hold(t_ns);
    if (!stop_announced_) {
      char buf[200];
      double value = -1.0;
      if (have_input_) {
        std::snprintf(buf, sizeof buf,
                      "no monitored input for %.3f s (limit %.3f s): safe "
                      "stop",
                      input_age_s, options_.watchdog_max_age_s);
        value = input_age_s;
      } else {
        std::snprintf(buf, sizeof buf,
                      "no monitored input yet: holding the vehicle stopped");
      }
      outlet_.Send(ch.event,
                   MakeEvent(t_ns, "watchdog_stop", buf, value, t_ns));
      stop_announced_ = true;
      ++stats_.watchdog_stops;
    }
    stopped_ = true;
    done_sent_ = false;
    const MissionReport r = mission_->report();
    if (r.has_estimate) {
      outlet_.Send(ch.estimate, ToMessage(r, t_ns, t_ns));
    }
    outlet_.Send(ch.command, ToMessage(command_, tick, t_ns, false));
    return;
  }
  if (stopped_ && stop_announced_) {
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "monitored input is back (age %.3f s): control resumed",
                  input_age_s);
    outlet_.Send(ch.event, MakeEvent(t_ns, "watchdog_resume", buf,
                                     input_age_s, t_ns));
    ++stats_.watchdog_resumes;
  }
  stopped_ = false;
  stop_announced_ = false;
  mission_->Step(t_ns, assembler_.monitored(), &command_);
  ++stats_.mission_steps;
  const bool done = mission_->done();
  SendControllerOutputs(&outlet_, ch, tick, t_ns, mission_->report(),
                        mission_->warnings(), &warnings_sent_, command_, done);
  done_sent_ = done;
}

void ControllerNode::Resend(TimeNs t_ns) {
  const ContractChannels& ch = options_.channels;
  const MissionReport r = mission_->report();
  if (r.has_estimate) {
    outlet_.Send(ch.estimate, ToMessage(r, t_ns, t_ns));
  }
  outlet_.Send(ch.command, ToMessage(command_, static_cast<long>(last_tick_),
                                     t_ns, done_sent_));
}

void ControllerNode::Spin(const std::function<bool()>& keep_going,
                          bool exit_when_done) {
  using Clock = std::chrono::steady_clock;
  const auto period = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(options_.control_period_s));
  const Clock::time_point start = Clock::now();
  long k = 0;
  std::optional<Clock::time_point> done_at;
  while (keep_going()) {
    if (exit_when_done && done_sent_) {
      // Linger for a second, answering a resent last tick.
      if (!done_at) done_at = Clock::now();
      if (Clock::now() - *done_at >= std::chrono::seconds(1)) break;
    } else {
      done_at.reset();
    }
    if (options_.lockstep) {
      bridge_->Handle(50);
    } else {
      const Clock::time_point deadline = start + k * period;
      for (;;) {
        const auto left = std::chrono::ceil<std::chrono::milliseconds>(
            deadline - Clock::now());
        if (left.count() <= 0) break;
        bridge_->Handle(static_cast<int>(std::min<long>(left.count(), 50)));
        if (!keep_going()) break;
      }
      if (!keep_going()) break;
      bridge_->HandlePending();
      StepAt(tick_++, FreeRunningNow(), FreeRunningAge());
      ++k;
      // A step later than a whole period skips the missed deadlines rather
      // than bursting to catch up.
      const long behind = static_cast<long>((Clock::now() - start) / period);
      if (behind >= k) k = behind + 1;
    }
    stats_.decode_failures = bridge_->decode_failures();
  }
  stats_.decode_failures = bridge_->decode_failures();
}

}  // namespace furrow
