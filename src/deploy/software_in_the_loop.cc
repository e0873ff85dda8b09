#include "furrow/deploy/software_in_the_loop.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <utility>

#include "furrow/core/error.h"
#include "furrow/core/validity.h"

namespace furrow {
bool RemoteMissionOptions::IsValid(std::string* error) const {
  for (auto [name, v] : {std::pair{"timeout_s", timeout_s},
                         std::pair{"first_timeout_s", first_timeout_s},
                         std::pair{"resend_s", resend_s}}) {
    if (!(v > 0.0) || !std::isfinite(v) || v > 1e6) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "%s = %g, expected seconds in (0, 1e6]",
                    name, v);
      return Invalid(error, buf);
    }
  }
  return true;
}

RemoteMission::RemoteMission(LcmBridge* bridge, LcmLogWriter* log,
                             const RemoteMissionOptions& options)
    : bridge_(bridge), outlet_(bridge, log), options_(options),
      publisher_(options.channels) {
  if (bridge_ == nullptr) throw ArgumentError("remote controller: null bridge");
  std::string why;
  if (!options_.IsValid(&why)) throw ArgumentError("remote controller: " + why);
  const ContractChannels& ch = options_.channels;
  subscriptions_.push_back(bridge_->Subscribe<furrow_lcm::command_t>(
      ch.command, [this, c = ch.command](const furrow_lcm::command_t& m) {
        outlet_.Record(c, m);
        ++stats_.commands;
        if (have_command_ && m.tick < command_.tick) {
          ++stats_.stale_commands;
          return;
        }
        command_ = m;
        have_command_ = true;
        command_wall_ = std::chrono::steady_clock::now();
      }));
  subscriptions_.push_back(bridge_->Subscribe<furrow_lcm::estimator_state_t>(
      ch.estimate,
      [this, c = ch.estimate](const furrow_lcm::estimator_state_t& m) {
        outlet_.Record(c, m);
        ++stats_.estimates;
        FromMessage(m, &report_, &estimate_t_ns_);
        have_estimate_ = true;
      }));
  subscriptions_.push_back(bridge_->Subscribe<furrow_lcm::event_t>(
      ch.event, [this, c = ch.event](const furrow_lcm::event_t& m) {
        outlet_.Record(c, m);
        ++stats_.events;
        HealthWarning w;
        if (FromMessage(m, &w)) {
          warnings_.push_back(std::move(w));
        } else {
          events_.push_back(m);
        }
      }));
}

RemoteMission::~RemoteMission() {
  for (long id : subscriptions_) bridge_->Unsubscribe(id);
}

bool RemoteMission::Answered(long tick, TimeNs t_ns) const {
  if (!have_command_ || command_.tick != tick) return false;
  return !options_.expect_estimate || (have_estimate_ && estimate_t_ns_ == t_ns);
}

// Every monitored part and the edges still in the ring, whether changed or
// not: a resend that lets a controller which missed messages catch up (it
// ignores edges it has, and scalar parts are overwritten by equal values).
void RemoteMission::SendAll(const Monitored& m, TimeNs t) {
  const ContractChannels& ch = options_.channels;
  outlet_.Send(ch.pose, ToMessage(m.pose, t));
  outlet_.Send(ch.gnss, ToMessage(m.gnss, t));
  outlet_.Send(ch.imu, ToMessage(m.imu, t));
  outlet_.Send(ch.encoders, ToMessage(m.encoders, t));
  const long first =
      m.tags.total > TagEdges::kCapacity ? m.tags.total - TagEdges::kCapacity : 0;
  for (long k = first; k < m.tags.total; ++k) {
    outlet_.Send(ch.tag_edge, ToMessage(m.tags.at(k), k, t));
  }
  outlet_.Send(ch.vision, ToMessage(m.vision, t));
  outlet_.Send(ch.radius, ToMessage(m.radius, t));
  outlet_.Send(ch.arm, ToMessage(m.arm, t));
  stats_.monitored_messages += 7 + (m.tags.total - first);
}

void RemoteMission::Step(TimeNs t, const Monitored& m, Controlled* c) {
  const ContractChannels& ch = options_.channels;
  const long tick = tick_++;
  if (tick == 0) outlet_.Send(ch.tick, MakeControlTick(kNewRunTick, t));
  stats_.monitored_messages += publisher_.Publish(
      m, t, [this](const std::string& channel, const auto& msg) {
        outlet_.Send(channel, msg);
      });
  outlet_.Send(ch.tick, MakeControlTick(tick, t));
  ++stats_.ticks;
  if (options_.lockstep) {
    using Clock = std::chrono::steady_clock;
    const Clock::time_point start = Clock::now();
    const double limit =
        tick == 0 ? std::max(options_.first_timeout_s, options_.timeout_s)
                  : options_.timeout_s;
    Clock::time_point next_resend =
        start + std::chrono::duration_cast<Clock::duration>(
                    std::chrono::duration<double>(options_.resend_s));
    while (!Answered(tick, t)) {
      const Clock::time_point now = Clock::now();
      const double waited = std::chrono::duration<double>(now - start).count();
      if (waited >= limit) {
        timed_out_ = true;
        if (waited > stats_.max_wait_s) stats_.max_wait_s = waited;
        char buf[320];
        const bool got_command = have_command_ && command_.tick == tick;
        std::snprintf(
            buf, sizeof buf,
            "the controller did not answer control tick %ld (t = %.3f s) "
            "within %.3f s: %s",
            tick, ToSeconds(t), limit,
            got_command
                ? ("no estimate on " + ch.estimate + " for that instant")
                      .c_str()
                : ("no command on " + ch.command +
                   (have_command_
                        ? " (the last answered tick " +
                              std::to_string(command_.tick) + ")"
                        : std::string(" (none received yet: is "
                                      "furrow-controller --lockstep "
                                      "running on the same URL?)")))
                      .c_str());
        message_ = buf;
        ApplySafeStop(c);
        return;
      }
      if (now >= next_resend) {
        SendAll(m, t);
        outlet_.Send(ch.tick, MakeControlTick(tick, t));
        ++stats_.resends;
        next_resend = now + std::chrono::duration_cast<Clock::duration>(
                                std::chrono::duration<double>(options_.resend_s));
      }
      const auto until = std::min(next_resend, start + std::chrono::duration_cast<Clock::duration>(
                                                           std::chrono::duration<double>(limit)));
      const auto ms = std::chrono::ceil<std::chrono::milliseconds>(until - now).count();
      bridge_->Handle(static_cast<int>(ms < 1 ? 1 : ms));
    }
    const double waited =
        std::chrono::duration<double>(Clock::now() - start).count();
    if (waited > stats_.max_wait_s) stats_.max_wait_s = waited;
  } else {
    bridge_->HandlePending();
    if (!have_command_) {
      ++stats_.instants_without_command;
      return;
    }
    const double age = std::chrono::duration<double>(
                           std::chrono::steady_clock::now() - command_wall_)
                           .count();
    if (age > options_.timeout_s) {
      ++stats_.instants_stale;
      ApplySafeStop(c);
      return;
    }
  }
  FromMessage(command_, c);
  done_ = command_.done;
}

ContractStreamObserver::ContractStreamObserver(LcmBridge* bridge,
                                               LcmLogWriter* log,
                                               const MissionTask* mission,
                                               ContractChannels channels)
    : outlet_(bridge, log), log_only_(nullptr, log), mission_(mission),
      channels_(std::move(channels)), publisher_(channels_) {
  if (mission_ == nullptr) throw ArgumentError("contract stream: null mission");
}

void ContractStreamObserver::Observe(const Snapshot& s) {
  const long tick = tick_++;
  if (tick == 0) {
    log_only_.Send(channels_.tick, MakeControlTick(kNewRunTick, s.t_ns));
  }
  publisher_.Publish(*s.monitored, s.t_ns,
                     [this](const std::string& channel, const auto& msg) {
                       outlet_.Send(channel, msg);
                     });
  log_only_.Send(channels_.tick, MakeControlTick(tick, s.t_ns));
  SendControllerOutputs(&outlet_, channels_, tick, s.t_ns, mission_->report(),
                        mission_->warnings(), &warnings_sent_, *s.controlled,
                        mission_->done());
}

}  // namespace furrow
