// LCM bridge: state and every contract message round-trip over memq://
// exactly; undecodable messages are counted and dropped; handler errors,
// HandleFor timing, logs written through the bridge and the CLI's log.
#include "furrow/lcm/lcm_bridge.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <lcm/lcm-cpp.hpp>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "../temp_dir.h"
#include "contract_test_values.h"

namespace furrow {
namespace {

TEST(LcmBridgeTest, StateRoundTripsOverMemq) {
  LcmBridge bridge("memq://");
  std::vector<furrow_lcm::vehicle_state_t> got;
  bridge.Subscribe(kStateChannel, [&got](const furrow_lcm::vehicle_state_t& m) {
    got.push_back(m);
  });
  furrow_lcm::vehicle_state_t msg{};
  msg.utime = 123456789;
  msg.x_m = 1.25;
  msg.y_m = -0.5;
  msg.yaw_rad = 3.0;
  msg.speed_mps = 0.2;
  msg.steer_rad = -0.1;
  msg.xte_m = 0.0123456789;
  msg.speed_cmd_mps = 0.25;
  msg.steer_cmd_rad = 0.05;
  msg.segment = 42;
  ASSERT_TRUE(bridge.Publish(kStateChannel, msg));
  // Another channel is not delivered to this subscriber.
  ASSERT_TRUE(bridge.Publish("OTHER", msg));
  while (bridge.Handle(100) > 0) {
  }
  ASSERT_EQ(got.size(), 1u);
  const auto& r = got[0];
  EXPECT_EQ(r.utime, msg.utime);
  EXPECT_EQ(r.x_m, msg.x_m);
  EXPECT_EQ(r.y_m, msg.y_m);
  EXPECT_EQ(r.yaw_rad, msg.yaw_rad);
  EXPECT_EQ(r.speed_mps, msg.speed_mps);
  EXPECT_EQ(r.steer_rad, msg.steer_rad);
  EXPECT_EQ(r.xte_m, msg.xte_m);
  EXPECT_EQ(r.speed_cmd_mps, msg.speed_cmd_mps);
  EXPECT_EQ(r.steer_cmd_rad, msg.steer_cmd_rad);
  EXPECT_EQ(r.segment, msg.segment);
  EXPECT_EQ(bridge.published(), 2);
}

TEST(LcmBridgeTest, BadUrlIsAClearError) {
  try {
    LcmBridge bridge("nosuchprovider://x");
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("nosuchprovider://x"),
              std::string::npos);
  }
}

}  // namespace
}  // namespace furrow

// Every message type, typed, over memq://: the contract structs rebuilt on
// the receiving side equal the sent ones exactly (bits included).

namespace furrow {
namespace {

using namespace lcm_test;  // NOLINT

// Publishes ToMessage(x) on `channel` and returns what came back, rebuilt.
template <class Msg, class Part, class ToMsg>
std::optional<Part> RoundTrip(LcmBridge& bridge, const std::string& channel,
                              const Part& x, ToMsg to_msg) {
  std::vector<Msg> got;
  bridge.Subscribe<Msg>(channel, [&got](const Msg& m) { got.push_back(m); });
  const Msg sent = to_msg(x);
  EXPECT_TRUE(bridge.Publish(channel, sent));
  EXPECT_EQ(bridge.HandlePending(), 1);
  if (got.size() != 1) return std::nullopt;
  EXPECT_EQ(Encode(got[0]), Encode(sent));
  Part y{};
  EXPECT_TRUE(FromMessage(got[0], &y));
  EXPECT_EQ(Encode(to_msg(y)), Encode(sent));  // bits of the rebuilt struct
  return y;
}

TEST(LcmBridgeTest, EveryContractMessageRoundTripsExactly) {
  Values v(99);
  const ContractChannels ch;
  for (int i = 0; i < 50; ++i) {
    // A fresh bridge per round, so each subscription sees its one message.
    LcmBridge bridge("memq://");
    const TimeNs now = v.I64();
    auto at = [now](const auto& part) { return ToMessage(part, now); };

    const PoseMeasurement pose = RandomPose(v);
    EXPECT_EQ(RoundTrip<furrow_lcm::pose_t>(bridge, ch.pose, pose, at), pose);
    const GnssMeasurement gnss = RandomGnss(v);
    EXPECT_EQ(RoundTrip<furrow_lcm::gnss_t>(bridge, ch.gnss, gnss, at), gnss);
    const ImuMeasurement imu = RandomImu(v);
    EXPECT_EQ(RoundTrip<furrow_lcm::imu_t>(bridge, ch.imu, imu, at), imu);
    const EncoderMeasurement enc = RandomEncoders(v);
    EXPECT_EQ(RoundTrip<furrow_lcm::encoders_t>(bridge, ch.encoders, enc, at),
              enc);
    const VisionMeasurement vis = RandomVision(v);
    EXPECT_EQ(RoundTrip<furrow_lcm::vision_t>(bridge, ch.vision, vis, at), vis);
    const RadiusMeasurement rad = RandomRadius(v);
    EXPECT_EQ(RoundTrip<furrow_lcm::radius_t>(bridge, ch.radius, rad, at), rad);
    const ArmMeasurement arm = RandomArm(v);
    EXPECT_EQ(RoundTrip<furrow_lcm::arm_t>(bridge, ch.arm, arm, at), arm);

    const TagEdge edge = RandomEdge(v);
    const long index = v.I64();
    EXPECT_EQ(RoundTrip<furrow_lcm::tag_edge_t>(
                  bridge, ch.tag_edge, edge,
                  [&](const TagEdge& e) { return ToMessage(e, index, now); }),
              edge);

    const Controlled cmd = RandomControlled(v);
    const long tick = v.I64();
    EXPECT_EQ(RoundTrip<furrow_lcm::command_t>(
                  bridge, ch.command, cmd,
                  [&](const Controlled& c) { return ToMessage(c, tick, now); }),
              cmd);

    MissionReport est = RandomReport(v);
    est.radius_mode = static_cast<RadiusMode>(i % 4);
    const TimeNs est_t = v.I64();
    EXPECT_EQ(RoundTrip<furrow_lcm::estimator_state_t>(
                  bridge, ch.estimate, est,
                  [&](const MissionReport& r) {
                    return ToMessage(r, est_t, now);
                  }),
              est);
    HealthWarning ev =
        RandomWarning(v, "reader 1 missed 3 tags that reader 0 read");
    ev.kind = HealthWarning::Kind::kReaderMissing;
    EXPECT_EQ(RoundTrip<furrow_lcm::event_t>(bridge, ch.event, ev, at), ev);

    // The lockstep tick and the simulator's state have no contract struct:
    // compare the decoded messages.
    std::vector<furrow_lcm::control_tick_t> ticks;
    bridge.Subscribe<furrow_lcm::control_tick_t>(
        ch.tick,
        [&](const furrow_lcm::control_tick_t& m) { ticks.push_back(m); });
    const auto tk = MakeControlTick(tick, now);
    ASSERT_TRUE(bridge.Publish(ch.tick, tk));
    EXPECT_EQ(bridge.HandlePending(), 1);
    ASSERT_EQ(ticks.size(), 1u);
    EXPECT_EQ(ticks[0].tick, tick);
    EXPECT_EQ(ticks[0].t_ns, now);
    EXPECT_EQ(ticks[0].utime, UtimeFromNs(now));
    EXPECT_EQ(bridge.decode_failures(), 0);
  }
}

// The raw-bytes check of vision_t's landmark count sits where the count is.
TEST(LcmBridgeTest, VisionCountOffsetIsPinned) {
  VisionMeasurement m;
  m.count = 5;
  const auto bytes = Encode(ToMessage(m, 0));
  const std::uint8_t* p = bytes.data() + lcm_detail::kVisionCountOffset;
  EXPECT_EQ((p[0] << 24) | (p[1] << 16) | (p[2] << 8) | p[3], 5);
  furrow_lcm::landmark_t l{};
  EXPECT_EQ(l.getEncodedSize() - 8, lcm_detail::kLandmarkEncodedSize);
  EXPECT_EQ(static_cast<int>(bytes.size()),
            lcm_detail::kVisionCountOffset + 4 +
                5 * lcm_detail::kLandmarkEncodedSize + 1 + 4 + 8 + 8);
}

// Garbage, foreign types, truncated messages and corrupt lengths on typed
// channels are counted per channel and dropped; good messages still arrive.
TEST(LcmBridgeTest, UndecodableMessagesAreCountedAndIgnored) {
  LcmBridge bridge("memq://");
  const ContractChannels ch;
  int poses = 0, visions = 0, events = 0;
  bridge.Subscribe<furrow_lcm::pose_t>(
      ch.pose, [&](const furrow_lcm::pose_t&) { ++poses; });
  bridge.Subscribe<furrow_lcm::vision_t>(
      ch.vision, [&](const furrow_lcm::vision_t&) { ++visions; });
  bridge.Subscribe<furrow_lcm::event_t>(
      ch.event, [&](const furrow_lcm::event_t&) { ++events; });

  long pose_bad = 0, vision_bad = 0, event_bad = 0;
  // Random garbage of many lengths (0 included).
  std::mt19937 rng(3);
  for (int n = 0; n < 200; n += 7) {
    std::vector<std::uint8_t> junk(static_cast<std::size_t>(n));
    for (auto& b : junk) b = static_cast<std::uint8_t>(rng());
    ASSERT_TRUE(bridge.PublishRaw(ch.pose, junk.data(), n));
    ++pose_bad;
  }
  // A foreign type: a valid gnss_t on the pose channel.
  const auto gnss = Encode(ToMessage(GnssMeasurement{1, true, 2, 3.0, 4.0}, 0));
  ASSERT_TRUE(
      bridge.PublishRaw(ch.pose, gnss.data(), static_cast<int>(gnss.size())));
  ++pose_bad;
  // Truncated, and with a trailing byte.
  std::vector<std::uint8_t> pose =
      Encode(ToMessage(PoseMeasurement{5, true, 1, 2, 3}, 0));
  for (int cut : {1, 8, static_cast<int>(pose.size()) - 1}) {
    ASSERT_TRUE(bridge.PublishRaw(ch.pose, pose.data(), cut));
    ++pose_bad;
  }
  pose.push_back(0);
  ASSERT_TRUE(
      bridge.PublishRaw(ch.pose, pose.data(), static_cast<int>(pose.size())));
  ++pose_bad;
  pose.pop_back();

  // vision_t with a corrupt landmark count: huge, negative, too large for
  // the bytes that follow. None may allocate or throw.
  VisionMeasurement vm;
  vm.count = 2;
  std::vector<std::uint8_t> vis = Encode(ToMessage(vm, 0));
  for (std::uint32_t bad : {0x7fffffffu, 0xffffffffu, 0x80000000u, 3u}) {
    std::vector<std::uint8_t> c = vis;
    std::uint8_t* p = c.data() + lcm_detail::kVisionCountOffset;
    p[0] = static_cast<std::uint8_t>(bad >> 24);
    p[1] = static_cast<std::uint8_t>(bad >> 16);
    p[2] = static_cast<std::uint8_t>(bad >> 8);
    p[3] = static_cast<std::uint8_t>(bad);
    ASSERT_TRUE(
        bridge.PublishRaw(ch.vision, c.data(), static_cast<int>(c.size())));
    ++vision_bad;
  }
  // event_t with a negative or zero string length (the generated decoder
  // throws std::length_error for these).
  std::vector<std::uint8_t> ev =
      Encode(MakeEvent(1, "k", "t", 0.0, 0));
  const std::size_t kind_len_at = 8 + 8 + 8;  // hash, utime, t_ns
  ASSERT_EQ(ev[kind_len_at + 3], 2);          // "k" + NUL
  for (const std::uint8_t b : {std::uint8_t{0x00}, std::uint8_t{0xff}}) {
    std::vector<std::uint8_t> c = ev;
    for (std::size_t j = 0; j < 4; ++j) c[kind_len_at + j] = b;
    ASSERT_TRUE(
        bridge.PublishRaw(ch.event, c.data(), static_cast<int>(c.size())));
    ++event_bad;
  }

  // Good ones, after all that.
  ASSERT_TRUE(
      bridge.PublishRaw(ch.pose, pose.data(), static_cast<int>(pose.size())));
  ASSERT_TRUE(bridge.Publish(ch.vision, ToMessage(vm, 0)));
  ASSERT_TRUE(
      bridge.PublishRaw(ch.event, ev.data(), static_cast<int>(ev.size())));

  const long total = pose_bad + vision_bad + event_bad + 3;
  EXPECT_EQ(bridge.HandlePending(), total);
  EXPECT_EQ(poses, 1);
  EXPECT_EQ(visions, 1);
  EXPECT_EQ(events, 1);
  EXPECT_EQ(bridge.received(), total);
  EXPECT_EQ(bridge.decode_failures(), pose_bad + vision_bad + event_bad);
  EXPECT_EQ(bridge.decode_failures(ch.pose), pose_bad);
  EXPECT_EQ(bridge.decode_failures(ch.vision), vision_bad);
  EXPECT_EQ(bridge.decode_failures(ch.event), event_bad);
  EXPECT_EQ(bridge.decode_failures("NO_SUCH_CHANNEL"), 0);
}

// A vision_t whose count does not match its array cannot be encoded (the
// generated encoder would read past the vector): refused and counted.
TEST(LcmBridgeTest, InconsistentMessageIsNotSent) {
  LcmBridge bridge("memq://");
  furrow_lcm::vision_t m = ToMessage(VisionMeasurement{}, 0);
  m.count = 4;
  EXPECT_FALSE(bridge.Publish("FURROW_VISION", m));
  EXPECT_EQ(bridge.send_failures(), 1);
  EXPECT_EQ(bridge.published(), 0);
}

// A handler's exception does not cross LCM's C code: Handle() rethrows it
// after LCM returns, and the bridge keeps working.
TEST(LcmBridgeTest, HandlerExceptionIsRethrownFromHandle) {
  LcmBridge bridge("memq://");
  int calls = 0;
  bridge.Subscribe<furrow_lcm::control_tick_t>(
      "FURROW_TICK", [&](const furrow_lcm::control_tick_t& t) {
        ++calls;
        if (t.tick == 1) throw std::runtime_error("tick 1 refused");
      });
  ASSERT_TRUE(bridge.Publish("FURROW_TICK", MakeControlTick(1, 0)));
  ASSERT_TRUE(bridge.Publish("FURROW_TICK", MakeControlTick(2, 0)));
  EXPECT_THROW(
      {
        try {
          bridge.Handle(100);
        } catch (const std::runtime_error& e) {
          EXPECT_STREQ(e.what(), "tick 1 refused");
          throw;
        }
      },
      std::runtime_error);
  EXPECT_EQ(bridge.HandlePending(), 1);
  EXPECT_EQ(calls, 2);
  EXPECT_EQ(bridge.decode_failures(), 0);
}

// HandleFor returns once its time is up, whether or not anything arrives.
TEST(LcmBridgeTest, HandleForReturnsAfterItsDuration) {
  LcmBridge bridge("memq://");
  int n = 0;
  bridge.Subscribe<furrow_lcm::control_tick_t>(
      "FURROW_TICK", [&](const furrow_lcm::control_tick_t&) { ++n; });
  using Clock = std::chrono::steady_clock;
  auto t0 = Clock::now();
  EXPECT_EQ(bridge.HandleFor(150), 0);
  auto ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - t0);
  EXPECT_GE(ms.count(), 145);
  EXPECT_LT(ms.count(), 1000);

  for (int k = 0; k < 3; ++k) {
    ASSERT_TRUE(bridge.Publish("FURROW_TICK", MakeControlTick(k, 0)));
  }
  t0 = Clock::now();
  EXPECT_EQ(bridge.HandleFor(100), 3);
  ms = std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - t0);
  EXPECT_GE(ms.count(), 95);
  EXPECT_EQ(n, 3);
  EXPECT_EQ(bridge.HandleFor(0), 0);
  EXPECT_EQ(bridge.Handle(0), 0);
}

// A log written through the bridge (file://...?mode=w) reads back, with
// lcm::LogFile, to the same decoded values on the same channels.
TEST(LcmBridgeTest, LogWrittenThroughTheBridgeReadsBack) {
  namespace fs = std::filesystem;
  const furrow_test::TempDir dir;
  const fs::path log = dir.path() / "bridge.lcmlog";
  Values v(11);
  const ContractChannels ch;
  std::vector<std::vector<std::uint8_t>> sent;
  std::vector<std::string> channels;
  std::vector<GnssMeasurement> gnss;
  std::vector<VisionMeasurement> vision;
  {
    LcmBridge bridge("file://" + log.string() + "?mode=w");
    for (int k = 0; k < 20; ++k) {
      const TimeNs t = k * 50'000'000LL;
      gnss.push_back(RandomGnss(v));
      vision.push_back(RandomVision(v));
      const auto g = ToMessage(gnss.back(), t);
      const auto w = ToMessage(vision.back(), t);
      const auto c = ToMessage(RandomControlled(v), k, t);
      ASSERT_TRUE(bridge.Publish(ch.gnss, g));
      ASSERT_TRUE(bridge.Publish(ch.vision, w));
      ASSERT_TRUE(bridge.Publish(ch.command, c));
      sent.push_back(Encode(g));
      sent.push_back(Encode(w));
      sent.push_back(Encode(c));
      channels.insert(channels.end(), {ch.gnss, ch.vision, ch.command});
    }
    EXPECT_EQ(bridge.published(), 60);
  }
  ::lcm::LogFile file(log.string(), "r");
  ASSERT_TRUE(file.good());
  std::size_t i = 0;
  while (const ::lcm::LogEvent* ev = file.readNextEvent()) {
    ASSERT_LT(i, sent.size());
    EXPECT_EQ(ev->channel, channels[i]);
    const auto* data = static_cast<const std::uint8_t*>(ev->data);
    EXPECT_EQ(std::vector<std::uint8_t>(data, data + ev->datalen), sent[i]);
    if (ev->channel == ch.gnss) {
      furrow_lcm::gnss_t m;
      ASSERT_TRUE(lcm_detail::Decode(data, ev->datalen, &m));
      GnssMeasurement g;
      FromMessage(m, &g);
      EXPECT_EQ(g, gnss[i / 3]);
    } else if (ev->channel == ch.vision) {
      furrow_lcm::vision_t m;
      ASSERT_TRUE(lcm_detail::Decode(data, ev->datalen, &m));
      VisionMeasurement w;
      ASSERT_TRUE(FromMessage(m, &w));
      EXPECT_EQ(w, vision[i / 3]);
    }
    ++i;
  }
  EXPECT_EQ(i, sent.size());
}

}  // namespace
}  // namespace furrow

// End to end: `furrow run --lcm file://...` writes an LCM log of the state at
// the requested rate; every event decodes, in time order, on FURROW_STATE.

namespace furrow {
namespace {

// A string length of INT32_MIN would make the generated decoder read far
// past the buffer: the bridge rejects it before decoding.
TEST(LcmBridgeTest, AnEventWithAnImpossibleStringLengthIsRejected) {
  LcmBridge bridge("memq://");
  int delivered = 0;
  bridge.Subscribe<furrow_lcm::event_t>(
      "FURROW_EVENT", [&](const furrow_lcm::event_t&) { ++delivered; });
  const std::vector<std::uint8_t> bytes =
      lcm_test::Encode(MakeEvent(0, "watchdog_stop", "x", 0.0, 0));
  ASSERT_TRUE(bridge.PublishRaw("FURROW_EVENT", bytes.data(),
                                static_cast<int>(bytes.size())));
  std::vector<std::uint8_t> bad = bytes;
  const std::size_t at = lcm_detail::kEventKindOffset;
  bad[at] = 0x80;  // kind's length: INT32_MIN
  bad[at + 1] = bad[at + 2] = bad[at + 3] = 0;
  ASSERT_TRUE(bridge.PublishRaw("FURROW_EVENT", bad.data(),
                                static_cast<int>(bad.size())));
  bridge.HandlePending();
  EXPECT_EQ(delivered, 1);
  EXPECT_EQ(bridge.decode_failures("FURROW_EVENT"), 1);
  // The offset is where the kind's length is: the intact message says 14
  // ("watchdog_stop" and its NUL).
  EXPECT_EQ(bytes[at + 3], 14);
}

TEST(LcmBridgeTest, CliPublishesStateToAnLcmLog) {
  namespace fs = std::filesystem;
  const furrow_test::TempDir tmp;
  const fs::path& dir = tmp.path();
  const std::string log = (dir / "state.lcmlog").string();
  const std::string cmd =
      std::string(FURROW_CLI) +
      " run " FURROW_SOURCE_DIR
      "/config/scenarios/lego_tractor.yaml --duration 10 --quiet --out " +
      (dir / "out").string() + " --lcm-rate 10 --lcm 'file://" + log +
      "?mode=w'";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;

  ::lcm::LogFile file(log, "r");
  ASSERT_TRUE(file.good());
  long n = 0;
  std::int64_t last_utime = -1;
  double last_x = -1.0;
  std::map<std::string, long> others;
  while (const ::lcm::LogEvent* ev = file.readNextEvent()) {
    if (ev->channel != std::string(kStateChannel)) {
      // The in-process controller's contract stream goes along.
      ++others[ev->channel];
      continue;
    }
    furrow_lcm::vehicle_state_t msg;
    ASSERT_GE(msg.decode(ev->data, 0, ev->datalen), 0);
    // 10 Hz: utime = 100 ms steps from 0.
    EXPECT_EQ(msg.utime, n * 100'000);
    EXPECT_GT(msg.utime, last_utime);
    EXPECT_GE(msg.x_m, last_x);  // the first pass runs east
    last_utime = msg.utime;
    last_x = msg.x_m;
    ++n;
  }
  EXPECT_EQ(n, 101);                      // t = 0, 0.1, ..., 10 s
  // The commands at the control period (0.05 s); the ticks go to
  // --lcm-log only, never to the network, where a lockstep controller would
  // step on them.
  EXPECT_EQ(others["FURROW_COMMAND"], 201);
  EXPECT_EQ(others.count("FURROW_TICK"), 0u);
  EXPECT_EQ(others["FURROW_POSE"], 201);
  EXPECT_NEAR(last_x, 10.0 * 0.2, 0.05);  // 0.2 m/s for 10 s, less the lag
}

}  // namespace
}  // namespace furrow
