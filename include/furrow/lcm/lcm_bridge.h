#pragma once
/// @file
/// LCM bridge: publishes and receives Furrow's messages (lcmtypes/*.lcm)
/// over an LCM provider URL: `udpm://239.255.76.67:7667?ttl=0` between
/// processes on a host, `memq://` within one process (tests),
/// `file:///path.lcmlog?mode=w` to write a log. LCM itself stays in the .cc.

#include <functional>
#include <memory>
#include <string>

#include <furrow_lcm/vehicle_state_t.hpp>

namespace furrow {

/// The default LCM URL: UDP multicast on this host only (ttl 0).
inline constexpr const char* kDefaultLcmUrl = "udpm://239.255.76.67:7667?ttl=0";
/// The channel of furrow_lcm::vehicle_state_t.
inline constexpr const char* kStateChannel = "FURROW_STATE";

/// An LCM instance with typed publish and subscribe for Furrow messages.
class LcmBridge {
 public:
  /// Opens the provider; throws std::runtime_error naming the URL if LCM
  /// cannot start (bad URL, no multicast route).
  explicit LcmBridge(const std::string& url);
  ~LcmBridge();
  LcmBridge(const LcmBridge&) = delete;
  LcmBridge& operator=(const LcmBridge&) = delete;

  /// Encodes and publishes a state message. Returns false if LCM reports a
  /// send error (the simulation goes on; the count is in send_failures()).
  bool Publish(const std::string& channel,
               const furrow_lcm::vehicle_state_t& msg);

  /// Calls `handler` for each decoded state message on `channel`.
  void Subscribe(const std::string& channel,
                 std::function<void(const furrow_lcm::vehicle_state_t&)> handler);

  /// Dispatches waiting messages, waiting at most timeout_ms. Returns > 0 if
  /// a message was handled, 0 on timeout, < 0 on error.
  int Handle(int timeout_ms);

  /// Messages published and send failures so far.
  long published() const { return published_; }
  long send_failures() const { return send_failures_; }
  const std::string& url() const { return url_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string url_;
  long published_ = 0;
  long send_failures_ = 0;
};

}  // namespace furrow
