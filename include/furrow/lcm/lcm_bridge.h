#pragma once
/// @file
/// LCM bridge: publishes and receives Furrow's messages (lcmtypes/*.lcm,
/// generated into <furrow_lcm/*.hpp>) over an LCM provider URL:
/// `udpm://239.255.76.67:7667?ttl=0` between processes on a host,
/// `memq://` within one process (tests), `file:///path.lcmlog?mode=w` to
/// write a log. LCM itself stays in the .cc: this header sees only the
/// generated message types.
///
/// Robustness: a message that does not decode as the subscribed type (wrong
/// fingerprint, truncated, trailing bytes, an impossible array length) is
/// counted in decode_failures() and dropped; it never reaches a handler and
/// never throws out of Handle(). An exception thrown by a handler is caught
/// before it crosses LCM's C code and rethrown from Handle(), HandleFor() or
/// HandlePending() once LCM has returned (other subscriptions to that same
/// message are then skipped).
///
/// Not thread-safe: publish, subscribe and handle from one thread.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <furrow_lcm/vehicle_state_t.hpp>
#include <furrow_lcm/event_t.hpp>
#include <furrow_lcm/vision_t.hpp>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "furrow/lcm/contract_messages.h"

namespace furrow {

/// The default LCM URL: UDP multicast on this host only (ttl 0).
inline constexpr const char* kDefaultLcmUrl = "udpm://239.255.76.67:7667?ttl=0";
/// The channel of furrow_lcm::vehicle_state_t.
inline constexpr const char* kStateChannel = "FURROW_STATE";

namespace lcm_detail {
/// Checks that can be made on the raw bytes before decoding, so that a
/// corrupt length cannot make the decoder allocate gigabytes. By default
/// none.
template <class Msg>
bool PlausibleEncoding(const Msg*, const std::uint8_t*, int) {
  return true;
}
/// vision_t: byte offset of `count` (after the 8-byte fingerprint, utime,
/// stamp_ns, valid, seq; pinned by a test) and the encoded size of one
/// landmark_t (int32 + 2 doubles).
inline constexpr int kVisionCountOffset = 8 + 8 + 8 + 1 + 8;
inline constexpr int kLandmarkEncodedSize = 4 + 8 + 8;
inline bool PlausibleEncoding(const furrow_lcm::vision_t*,
                              const std::uint8_t* data, int size) {
  if (size < kVisionCountOffset + 4) return false;
  const std::uint8_t* p = data + kVisionCountOffset;
  const std::int32_t count = static_cast<std::int32_t>(
      (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) |
      (std::uint32_t{p[2]} << 8) | std::uint32_t{p[3]});
  return count >= 0 &&
         static_cast<std::int64_t>(count) * kLandmarkEncodedSize <=
             size - kVisionCountOffset - 4;
}
/// The `n` strings encoded back to back from byte `offset` each have a
/// length (int32, counting the terminating NUL) in [1, bytes left]. The
/// generated decoder checks only the upper bound and computes `length - 1`:
/// for a length of INT32_MIN that overflows and it would read 2 GiB past
/// the buffer.
inline bool StringsFit(const std::uint8_t* data, int size, int offset, int n) {
  long pos = offset;
  for (int k = 0; k < n; ++k) {
    if (pos + 4 > size) return false;
    const std::uint8_t* p = data + pos;
    const auto length = static_cast<std::int32_t>(
        (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) |
        (std::uint32_t{p[2]} << 8) | std::uint32_t{p[3]});
    pos += 4;
    if (length < 1 || length > size - pos) return false;
    pos += length;
  }
  return true;
}
/// event_t: kind and text follow the fingerprint, utime and t_ns (pinned by
/// a test).
inline constexpr int kEventKindOffset = 8 + 8 + 8;
inline bool PlausibleEncoding(const furrow_lcm::event_t*,
                              const std::uint8_t* data, int size) {
  return StringsFit(data, size, kEventKindOffset, 2);
}
/// Consistency a message must have to be encoded (the generated encoder
/// trusts array lengths).
template <class Msg>
bool Encodable(const Msg&) {
  return true;
}
inline bool Encodable(const furrow_lcm::vision_t& m) {
  return m.count >= 0 &&
         m.landmarks.size() == static_cast<std::size_t>(m.count);
}
/// Decodes exactly `size` bytes into *msg; false on any failure (the
/// generated decoder's errors and the exceptions a corrupt length throws).
template <class Msg>
bool Decode(const std::uint8_t* data, int size, Msg* msg) {
  if (data == nullptr || size < 8) return false;
  if (!PlausibleEncoding(msg, data, size)) return false;
  try {
    return msg->decode(data, 0, size) == size;
  } catch (...) {
    return false;
  }
}
}  // namespace lcm_detail

/// An LCM instance with typed publish and subscribe for Furrow messages.
class LcmBridge {
 public:
  /// Handler of raw message bytes; returns false if they did not decode
  /// (counted in decode_failures()).
  using RawHandler = std::function<bool(const std::uint8_t* data, int size)>;

  /// Opens the provider; throws std::runtime_error naming the URL if LCM
  /// cannot start (bad URL, no multicast route).
  explicit LcmBridge(const std::string& url);
  ~LcmBridge();
  LcmBridge(const LcmBridge&) = delete;
  LcmBridge& operator=(const LcmBridge&) = delete;

  /// Encodes and publishes any generated message type (furrow_lcm::*_t).
  /// Returns false if the message cannot be encoded or LCM reports a send
  /// error (the caller goes on; the count is in send_failures()). Reuses
  /// one buffer: no heap allocation once it has grown to the largest
  /// message.
  template <class Msg>
  bool Publish(const std::string& channel, const Msg& msg);

  /// Publishes raw bytes (already encoded, or deliberately not: tests).
  bool PublishRaw(const std::string& channel, const void* data, int size);

  /// Calls `handler` for each message on `channel` that decodes as Msg;
  /// others are counted and dropped. `channel` is an LCM channel pattern
  /// (a regular expression matched against the whole name). Example:
  /// `bridge.Subscribe<furrow_lcm::gnss_t>("FURROW_GNSS", on_gnss);`
  /// Returns the subscription's id, for Unsubscribe().
  template <class Msg>
  long Subscribe(const std::string& channel,
                 std::function<void(const Msg&)> handler);

  /// The state subscription of earlier versions (type deduced from a
  /// lambda taking const vehicle_state_t&).
  long Subscribe(
      const std::string& channel,
      std::function<void(const furrow_lcm::vehicle_state_t&)> handler);

  /// Calls `handler` with the bytes of each message on `channel`. Returns
  /// the subscription's id.
  long SubscribeRaw(const std::string& channel, RawHandler handler);

  /// Removes a subscription (its handler is never called again; an owner
  /// of handlers that capture it calls this before it goes). False if the
  /// id is unknown. Not from within that subscription's own handler.
  bool Unsubscribe(long id);

  /// Dispatches one waiting message, waiting at most timeout_ms (0: do not
  /// wait). Returns > 0 if a message was handled (decoded or not), 0 on
  /// timeout, < 0 on an LCM error. Rethrows a handler's exception.
  int Handle(int timeout_ms);

  /// Dispatches messages until duration_ms have passed (it returns after
  /// that time even if nothing arrives, and no later than one message's
  /// handling after it). Returns the number of messages dispatched, or < 0
  /// on an LCM error. Rethrows a handler's exception.
  int HandleFor(int duration_ms);

  /// Dispatches the messages already waiting, without waiting for more.
  /// Returns how many, or < 0 on an LCM error.
  int HandlePending();

  /// Messages published and send failures so far.
  long published() const { return published_; }
  long send_failures() const { return send_failures_; }
  /// Messages dispatched to subscriptions (one per subscription matched).
  long received() const { return received_; }
  /// Messages that failed to decode, over all channels and on one channel
  /// (the channel a message came on; one count per subscription it failed).
  long decode_failures() const { return decode_failures_; }
  long decode_failures(const std::string& channel) const;
  const std::string& url() const { return url_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string url_;
  std::vector<std::uint8_t> buffer_;
  long published_ = 0;
  long send_failures_ = 0;
  long received_ = 0;
  long decode_failures_ = 0;
  std::map<std::string, long> decode_failures_by_channel_;
};

/// Subscribes `assembler` to the monitored channels (pose, gnss, imu,
/// encoders, tag edges, vision, radius, arm) of `channels`. The assembler must
/// outlive the bridge's handling.
void SubscribeMonitored(LcmBridge* bridge, MonitoredAssembler* assembler,
                        const ContractChannels& channels = {});

/// Publishes what changed in `cur` since the publisher's last call
/// (MonitoredPublisher::Publish) on its channels. Returns the number of
/// messages sent successfully.
int PublishMonitored(LcmBridge* bridge, MonitoredPublisher* publisher,
                     const Monitored& cur, TimeNs now_ns);

// ---- implementation ---------------------------------------------------------

template <class Msg>
bool LcmBridge::Publish(const std::string& channel, const Msg& msg) {
  if (!lcm_detail::Encodable(msg)) {
    ++send_failures_;
    return false;
  }
  const int n = msg.getEncodedSize();
  if (n < 0) {
    ++send_failures_;
    return false;
  }
  if (buffer_.size() < static_cast<std::size_t>(n)) {
    buffer_.resize(static_cast<std::size_t>(n));
  }
  if (msg.encode(buffer_.data(), 0, n) != n) {
    ++send_failures_;
    return false;
  }
  return PublishRaw(channel, buffer_.data(), n);
}

template <class Msg>
long LcmBridge::Subscribe(const std::string& channel,
                          std::function<void(const Msg&)> handler) {
  return SubscribeRaw(channel,
               [h = std::move(handler)](const std::uint8_t* data, int size) {
                 Msg msg{};
                 if (!lcm_detail::Decode(data, size, &msg)) return false;
                 h(msg);
                 return true;
               });
}

}  // namespace furrow
