#include "furrow/lcm/lcm_bridge.h"

#include <chrono>
#include <exception>
#include <lcm/lcm-cpp.hpp>
#include <stdexcept>
#include <utility>
#include <vector>

namespace furrow {

struct LcmBridge::Impl {
  explicit Impl(const std::string& url) : lcm(url) {}

  struct Subscription {
    LcmBridge* bridge = nullptr;
    RawHandler handler;
    long id = 0;
    ::lcm::Subscription* lcm_subscription = nullptr;
  };

  // Called by LCM (through its C core) for each message on a subscribed
  // channel. Nothing may throw across it: a handler's exception is kept
  // and rethrown by Handle() once LCM has returned.
  static void Dispatch(const ::lcm::ReceiveBuffer* rbuf,
                       const std::string& channel, Subscription* sub) {
    LcmBridge& b = *sub->bridge;
    ++b.received_;
    if (b.impl_->pending) return;  // drop until the error is rethrown
    try {
      const bool ok = rbuf != nullptr && rbuf->data_size <= 0x7fffffffu &&
                      sub->handler(static_cast<const std::uint8_t*>(rbuf->data),
                                   static_cast<int>(rbuf->data_size));
      if (!ok) {
        ++b.decode_failures_;
        ++b.decode_failures_by_channel_[channel];
      }
    } catch (...) {
      b.impl_->pending = std::current_exception();
    }
  }

  void RethrowPending() {
    if (pending) {
      std::exception_ptr e = std::move(pending);
      pending = nullptr;
      std::rethrow_exception(e);
    }
  }

  ::lcm::LCM lcm;
  // unique_ptr keeps each subscription's address stable for LCM's context.
  std::vector<std::unique_ptr<Subscription>> subscriptions;
  long next_id = 1;
  std::exception_ptr pending;
};

LcmBridge::LcmBridge(const std::string& url)
    : impl_(std::make_unique<Impl>(url)), url_(url) {
  if (!impl_->lcm.good()) {
    throw std::runtime_error("LCM could not start on '" + url +
                             "' (for udpm:// a multicast route is needed, e.g. "
                             "'ip route add 224.0.0.0/4 dev lo')");
  }
}

LcmBridge::~LcmBridge() = default;

bool LcmBridge::PublishRaw(const std::string& channel, const void* data,
                           int size) {
  if (size < 0 || (data == nullptr && size > 0)) {
    ++send_failures_;
    return false;
  }
  const int rc = impl_->lcm.publish(channel, data, static_cast<unsigned>(size));
  if (rc != 0) {
    ++send_failures_;
    return false;
  }
  ++published_;
  return true;
}

long LcmBridge::Subscribe(
    const std::string& channel,
    std::function<void(const furrow_lcm::vehicle_state_t&)> handler) {
  return Subscribe<furrow_lcm::vehicle_state_t>(channel, std::move(handler));
}

long LcmBridge::SubscribeRaw(const std::string& channel, RawHandler handler) {
  auto sub = std::make_unique<Impl::Subscription>();
  sub->bridge = this;
  sub->handler = std::move(handler);
  sub->id = impl_->next_id++;
  sub->lcm_subscription = impl_->lcm.subscribeFunction<Impl::Subscription*>(
      channel, &Impl::Dispatch, sub.get());
  impl_->subscriptions.push_back(std::move(sub));
  return impl_->subscriptions.back()->id;
}

bool LcmBridge::Unsubscribe(long id) {
  auto& subs = impl_->subscriptions;
  for (auto it = subs.begin(); it != subs.end(); ++it) {
    if ((*it)->id != id) continue;
    if ((*it)->lcm_subscription != nullptr) {
      impl_->lcm.unsubscribe((*it)->lcm_subscription);
    }
    subs.erase(it);
    return true;
  }
  return false;
}

int LcmBridge::Handle(int timeout_ms) {
  const int rc = impl_->lcm.handleTimeout(timeout_ms < 0 ? 0 : timeout_ms);
  impl_->RethrowPending();
  return rc;
}

int LcmBridge::HandleFor(int duration_ms) {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point end =
      Clock::now() +
      std::chrono::milliseconds(duration_ms < 0 ? 0 : duration_ms);
  int n = 0;
  for (;;) {
    const auto left =
        std::chrono::ceil<std::chrono::milliseconds>(end - Clock::now());
    if (left.count() <= 0) break;
    const int rc = impl_->lcm.handleTimeout(static_cast<int>(left.count()));
    impl_->RethrowPending();
    if (rc < 0) return rc;
    if (rc > 0) ++n;
  }
  return n;
}

int LcmBridge::HandlePending() {
  int n = 0;
  for (;;) {
    const int rc = impl_->lcm.handleTimeout(0);
    impl_->RethrowPending();
    if (rc < 0) return rc;
    if (rc == 0) return n;
    ++n;
  }
}

long LcmBridge::decode_failures(const std::string& channel) const {
  const auto it = decode_failures_by_channel_.find(channel);
  return it == decode_failures_by_channel_.end() ? 0 : it->second;
}

// ---- the contract over the bridge
// ----------------------------------------------

void SubscribeMonitored(LcmBridge* bridge, MonitoredAssembler* assembler,
                        const ContractChannels& channels) {
  ForEachMonitoredChannel(channels, [&](const std::string& channel, auto tag) {
    using Msg = decltype(tag);
    bridge->Subscribe<Msg>(channel,
                           [assembler](const Msg& m) { assembler->Apply(m); });
  });
}

int PublishMonitored(LcmBridge* bridge, MonitoredPublisher* publisher,
                     const Monitored& cur, TimeNs now_ns) {
  int ok = 0;
  publisher->Publish(
      cur, now_ns, [bridge, &ok](const std::string& channel, const auto& msg) {
        if (bridge->Publish(channel, msg)) ++ok;
      });
  return ok;
}

}  // namespace furrow
