#include "furrow/lcm/lcm_bridge.h"

#include <lcm/lcm-cpp.hpp>

#include <stdexcept>
#include <utility>
#include <vector>

namespace furrow {

struct LcmBridge::Impl {
  explicit Impl(const std::string& url) : lcm(url) {}
  ::lcm::LCM lcm;
  // unique_ptr keeps each handler's address stable for LCM's context.
  std::vector<std::unique_ptr<
      std::function<void(const furrow_lcm::vehicle_state_t&)>>>
      handlers;
};

LcmBridge::LcmBridge(const std::string& url)
    : impl_(std::make_unique<Impl>(url)), url_(url) {
  if (!impl_->lcm.good()) {
    throw std::runtime_error(
        "LCM could not start on '" + url +
        "' (for udpm:// a multicast route is needed, e.g. "
        "'ip route add 224.0.0.0/4 dev lo')");
  }
}

LcmBridge::~LcmBridge() = default;

bool LcmBridge::Publish(const std::string& channel,
                        const furrow_lcm::vehicle_state_t& msg) {
  const int rc = impl_->lcm.publish(channel, &msg);
  if (rc != 0) {
    ++send_failures_;
    return false;
  }
  ++published_;
  return true;
}

namespace {
using StateHandler = std::function<void(const furrow_lcm::vehicle_state_t&)>;
void DispatchState(const ::lcm::ReceiveBuffer*, const std::string&,
                   const furrow_lcm::vehicle_state_t* msg,
                   StateHandler* handler) {
  (*handler)(*msg);
}
}  // namespace

void LcmBridge::Subscribe(const std::string& channel, StateHandler handler) {
  impl_->handlers.push_back(std::make_unique<StateHandler>(std::move(handler)));
  impl_->lcm.subscribeFunction<furrow_lcm::vehicle_state_t, StateHandler*>(
      channel, &DispatchState, impl_->handlers.back().get());
}

int LcmBridge::Handle(int timeout_ms) {
  return impl_->lcm.handleTimeout(timeout_ms);
}

}  // namespace furrow
