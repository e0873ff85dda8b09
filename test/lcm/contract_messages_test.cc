// The contract over LCM: every converter is exact (bit for bit, extreme
// values included), the publisher sends what changed and the assembler
// rebuilds each Monitored snapshot exactly (synthetic sequences with ring
// wrap-around, and a real mink-feeding run streamed over memq://).
#include "furrow/lcm/contract_messages.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "contract_test_values.h"
#include "furrow/control/ekf_tracker_controller.h"
#include "furrow/io/scenario_loader.h"
#include "furrow/lcm/lcm_bridge.h"
#include "furrow/sim/scenario_runner.h"

namespace furrow {
namespace {

using namespace lcm_test;  // NOLINT

// FromMessage(ToMessage(x)) == x, and the struct's bits survive too
// (operator== cannot tell -0.0 from 0.0): the rebuilt struct encodes to the
// same bytes.
template <class Part>
void ExpectExact(const Part& x, TimeNs now) {
  const auto msg = ToMessage(x, now);
  Part y{};
  ASSERT_TRUE(FromMessage(msg, &y));
  EXPECT_TRUE(x == y);
  EXPECT_EQ(Encode(ToMessage(y, now)), Encode(msg));
}

// ---- converters ------------------------------------------------------------

TEST(ContractMessagesTest, EveryPartConvertsExactly) {
  Values v(20240611);
  for (int i = 0; i < 500; ++i) {
    const TimeNs now = v.I64();
    ExpectExact(RandomPose(v), now);
    ExpectExact(RandomGnss(v), now);
    ExpectExact(RandomImu(v), now);
    ExpectExact(RandomEncoders(v), now);
    ExpectExact(RandomVision(v), now);
    ExpectExact(RandomRadius(v), now);
    ExpectExact(RandomArm(v), now);

    const TagEdge e = RandomEdge(v);
    const long index = v.I64();
    const auto em = ToMessage(e, index, now);
    EXPECT_EQ(em.index, index);
    TagEdge e2;
    ASSERT_TRUE(FromMessage(em, &e2));
    EXPECT_EQ(e, e2);
    EXPECT_EQ(Encode(ToMessage(e2, index, now)), Encode(em));

    const Controlled c = RandomControlled(v);
    const long tick = v.I64();
    const TimeNs t = v.I64();
    const bool done = (v.rng()() & 1) != 0;
    const auto cm = ToMessage(c, tick, t, done);
    EXPECT_EQ(cm.done, done);
    EXPECT_EQ(cm.tick, tick);
    EXPECT_EQ(cm.t_ns, t);
    EXPECT_EQ(cm.utime, UtimeFromNs(t));
    Controlled c2;
    ASSERT_TRUE(FromMessage(cm, &c2));
    EXPECT_EQ(c, c2);
    EXPECT_EQ(Encode(ToMessage(c2, tick, t, cm.done)), Encode(cm));

    const MissionReport r = RandomReport(v);
    const TimeNs at = v.I64();
    const auto rm = ToMessage(r, at, now);
    EXPECT_EQ(rm.t_ns, at);
    EXPECT_EQ(rm.utime, UtimeFromNs(now));
    MissionReport r2;
    TimeNs at2 = 0;
    ASSERT_TRUE(FromMessage(rm, &r2, &at2));
    EXPECT_EQ(at2, at);
    EXPECT_TRUE(r == r2);
    EXPECT_EQ(Encode(ToMessage(r2, at2, now)), Encode(rm));

    ExpectExact(RandomWarning(v, "tag " + std::to_string(i)), now);
  }
}

TEST(ContractMessagesTest, NanPayloadsAndSignedZerosKeepTheirBits) {
  const std::uint64_t patterns[] = {
      0x7ff8000000000001ull,  // quiet NaN with a payload
      0xfff0000000000abcull,  // negative signalling NaN
      0x8000000000000000ull,  // -0.0
      0x0000000000000001ull,  // smallest subnormal
  };
  for (std::uint64_t bits : patterns) {
    double d;
    std::memcpy(&d, &bits, sizeof d);
    GnssMeasurement g{1, true, 2, d, -d};
    GnssMeasurement g2;
    FromMessage(ToMessage(g, 0), &g2);
    std::uint64_t b1, b2;
    std::memcpy(&b1, &g2.x_m, sizeof b1);
    std::memcpy(&b2, &g2.y_m, sizeof b2);
    EXPECT_EQ(b1, bits);
    EXPECT_EQ(b2, bits ^ 0x8000000000000000ull);
  }
}

TEST(ContractMessagesTest, UtimeIsTheFloorOfMicroseconds) {
  EXPECT_EQ(UtimeFromNs(0), 0);
  EXPECT_EQ(UtimeFromNs(999), 0);
  EXPECT_EQ(UtimeFromNs(1000), 1);
  EXPECT_EQ(UtimeFromNs(123'456'789), 123'456);
  EXPECT_EQ(UtimeFromNs(-1), -1);
  EXPECT_EQ(UtimeFromNs(-1000), -1);
  EXPECT_EQ(UtimeFromNs(-1001), -2);
  EXPECT_EQ(UtimeFromNs(std::numeric_limits<TimeNs>::min()),
            std::numeric_limits<TimeNs>::min() / 1000 - 1);
  EXPECT_EQ(ToMessage(PoseMeasurement{}, 2'500'000).utime, 2500);
}

TEST(ContractMessagesTest, VisionSendsOnlyTheLandmarksInView) {
  VisionMeasurement m;
  m.count = 2;
  m.landmarks[0] = {7, 1.5, 0.25};
  m.landmarks[1] = {9, 2.5, -0.25};
  const auto msg = ToMessage(m, 0);
  ASSERT_EQ(msg.count, 2);
  ASSERT_EQ(msg.landmarks.size(), 2u);
  EXPECT_EQ(msg.landmarks[1].id, 9);

  // A stale frame on the receiver is fully replaced, unused slots included.
  VisionMeasurement out;
  for (auto& l : out.landmarks) l = {1, 1.0, 1.0};
  out.count = 8;
  ASSERT_TRUE(FromMessage(msg, &out));
  EXPECT_EQ(out, m);
}

TEST(ContractMessagesTest, VisionWithABadCountIsRejected) {
  VisionMeasurement before;
  before.seq = 5;
  furrow_lcm::vision_t msg = ToMessage(VisionMeasurement{}, 0);
  msg.count = VisionMeasurement::kCapacity + 1;
  msg.landmarks.resize(static_cast<std::size_t>(msg.count));
  VisionMeasurement out = before;
  EXPECT_FALSE(FromMessage(msg, &out));
  EXPECT_EQ(out, before);
  msg.count = 3;  // does not match the array
  EXPECT_FALSE(FromMessage(msg, &out));
  msg.count = -1;
  msg.landmarks.clear();
  EXPECT_FALSE(FromMessage(msg, &out));

  MonitoredAssembler a;
  EXPECT_FALSE(a.Apply(msg));
  EXPECT_EQ(a.rejected(), 1);
  EXPECT_EQ(a.monitored(), Monitored{});
}

// The int8 radius mode follows furrow::RadiusMode's order.
TEST(ContractMessagesTest, RadiusModeValuesFollowTheControllerEnum) {
  EXPECT_EQ(static_cast<int>(RadiusMode::kStatic),
            furrow_lcm::estimator_state_t::RADIUS_STATIC);
  EXPECT_EQ(static_cast<int>(RadiusMode::kPreCalibration),
            furrow_lcm::estimator_state_t::RADIUS_PRECALIBRATION);
  EXPECT_EQ(static_cast<int>(RadiusMode::kDualTag),
            furrow_lcm::estimator_state_t::RADIUS_DUAL_TAG);
  EXPECT_EQ(static_cast<int>(RadiusMode::kEstimator),
            furrow_lcm::estimator_state_t::RADIUS_ESTIMATOR);
  MissionReport s;
  s.radius_mode = static_cast<RadiusMode>(1000);  // does not fit int8
  s.has_feeding = true;
  s.feeding_phase = static_cast<FeedingPhase>(-200);
  EXPECT_EQ(ToMessage(s, 0, 0).radius_mode, -1);
  EXPECT_EQ(ToMessage(s, 0, 0).feeding_phase, -1);
}

// The int8 feeding phase follows furrow::FeedingPhase's order.
TEST(ContractMessagesTest, FeedingPhaseValuesFollowTheSequencerEnum) {
  using M = furrow_lcm::estimator_state_t;
  EXPECT_EQ(static_cast<int>(FeedingPhase::kApproach), M::FEEDING_APPROACH);
  EXPECT_EQ(static_cast<int>(FeedingPhase::kDeploying), M::FEEDING_DEPLOYING);
  EXPECT_EQ(static_cast<int>(FeedingPhase::kFeeding), M::FEEDING_FEEDING);
  EXPECT_EQ(static_cast<int>(FeedingPhase::kRetracting),
            M::FEEDING_RETRACTING);
  EXPECT_EQ(static_cast<int>(FeedingPhase::kDone), M::FEEDING_DONE);
}

TEST(ContractMessagesTest, ChannelsTakeAPrefix) {
  const ContractChannels c = ContractChannels::WithPrefix("R2_");
  EXPECT_EQ(c.pose, "R2_FURROW_POSE");
  EXPECT_EQ(c.arm, "R2_FURROW_ARM");
  EXPECT_EQ(c.tick, "R2_FURROW_TICK");
  EXPECT_EQ(c.state, "R2_FURROW_STATE");
  EXPECT_EQ(ContractChannels{}.state, std::string(kStateChannel));
}

// ---- publisher and assembler
// -------------------------------------------------

// Feeds the publisher's messages straight into an assembler.
struct Loopback {
  MonitoredPublisher pub;
  MonitoredAssembler asm_;
  std::vector<std::string> channels;
  int Send(const Monitored& m, TimeNs now) {
    return pub.Publish(m, now, [this](const std::string& ch, const auto& msg) {
      channels.push_back(ch);
      asm_.Apply(msg);
    });
  }
};

void AppendEdge(Monitored* m, const TagEdge& e) {
  m->tags.ring[static_cast<std::size_t>(m->tags.total % TagEdges::kCapacity)] =
      e;
  ++m->tags.total;
}

TEST(ContractMessagesTest, PublisherSendsOnlyWhatChanged) {
  Loopback lb;
  Monitored m;
  EXPECT_EQ(lb.Send(m, 0), 0);  // nothing differs from Monitored{}
  m.gnss = {10, true, 1, 1.0, 2.0};
  m.imu = {10, true, 1, 0.1, 0.0};
  EXPECT_EQ(lb.Send(m, 10), 2);
  EXPECT_EQ(lb.channels,
            (std::vector<std::string>{"FURROW_GNSS", "FURROW_IMU"}));
  EXPECT_EQ(lb.Send(m, 20), 0);
  m.imu.seq = 2;  // a new sample, even with the same values
  AppendEdge(&m, TagEdge{15, 20, 0, 3, true, 100, 101});
  AppendEdge(&m, TagEdge{16, 20, 1, 3, true, 102, 103});
  const MonitoredChanges ch = ChangedParts(lb.pub.last(), m);
  EXPECT_TRUE(ch.imu);
  EXPECT_FALSE(ch.gnss);
  EXPECT_EQ(ch.first_edge, 0);
  EXPECT_EQ(ch.end_edge, 2);
  EXPECT_EQ(ch.messages(), 3);
  lb.channels.clear();
  EXPECT_EQ(lb.Send(m, 20), 3);
  EXPECT_EQ(lb.channels,
            (std::vector<std::string>{"FURROW_IMU", "FURROW_TAG_EDGE",
                                      "FURROW_TAG_EDGE"}));
  EXPECT_EQ(lb.asm_.monitored(), m);
  // A value changed in place (no new seq or stamp) is still sent, even
  // just the sign of a zero (operator== cannot see it; atan2 can).
  m.pose.x_m = -0.0;
  EXPECT_TRUE(m == lb.asm_.monitored());
  EXPECT_FALSE(SameBits(m, lb.asm_.monitored()));
  EXPECT_TRUE(ChangedParts(lb.pub.last(), m).pose);
  EXPECT_EQ(lb.Send(m, 30), 1);
  EXPECT_TRUE(SameBits(m, lb.asm_.monitored()));
}

// A long synthetic run: every part changes at its own rate, tag edges come
// in bursts (up to 40 at once, beyond the ring's 32), and the assembled
// Monitored equals every snapshot.
TEST(ContractMessagesTest, AssemblerRebuildsEverySnapshotAcrossRingWraps) {
  Values v(7);
  Loopback lb;
  Monitored m;
  long edges_sent = 0;
  for (int k = 1; k <= 2000; ++k) {
    const TimeNs t = k * 10'000'000LL;
    m.imu = {t, true, m.imu.seq + 1, v.D(), v.D()};
    if (k % 2 == 0)
      m.encoders = {t,     true, m.encoders.seq + 1, v.I64(), v.I64(),
                    v.D(), v.D()};
    if (k % 5 == 0) m.pose = {t, true, v.D(), v.D(), v.D()};
    if (k % 10 == 0) m.gnss = {t - 3, true, m.gnss.seq + 1, v.D(), v.D()};
    if (k % 7 == 0) {
      VisionMeasurement f = RandomVision(v);
      f.seq = m.vision.seq + 1;
      m.vision = f;
    }
    if (k % 50 == 0) m.radius = {t, true, m.radius.seq + 1, v.D()};
    if (k % 3 == 0) {
      m.arm = {t, true, m.arm.seq + 1, v.D(), v.D(), v.D(), v.D()};
    }
    const std::uint64_t r = v.rng()() % 100;
    const int burst = r < 70   ? 0
                      : r < 95 ? 1 + static_cast<int>(r % 3)
                               : 33 + static_cast<int>(r % 8);
    for (int i = 0; i < burst; ++i) AppendEdge(&m, RandomEdge(v));
    const long expected_edges = std::min<long>(burst, TagEdges::kCapacity);
    const long before = lb.asm_.applied();
    lb.Send(m, t);
    edges_sent += expected_edges;
    ASSERT_EQ(lb.asm_.monitored(), m) << "snapshot " << k;
    ASSERT_TRUE(SameBits(lb.asm_.monitored(), m)) << "snapshot " << k;
    ASSERT_GE(lb.asm_.applied() - before, expected_edges);
  }
  EXPECT_GT(m.tags.total, 3 * TagEdges::kCapacity);
  EXPECT_EQ(lb.asm_.ignored_edges(), 0);
  EXPECT_EQ(lb.asm_.rejected(), 0);
  // Bursts longer than the ring lost their oldest edges on the sender; the
  // assembler sees that as a jump in the index.
  EXPECT_EQ(lb.asm_.missed_edges(), m.tags.total - edges_sent);
}

TEST(ContractMessagesTest, AssemblerIgnoresDuplicateAndLateEdges) {
  MonitoredAssembler a;
  TagEdge e{5, 6, 1, 42, false, 7, 8};
  EXPECT_TRUE(a.Apply(ToMessage(e, 0, 0)));
  EXPECT_TRUE(a.Apply(ToMessage(e, 1, 0)));
  EXPECT_FALSE(a.Apply(ToMessage(e, 1, 0)));   // duplicate
  EXPECT_FALSE(a.Apply(ToMessage(e, 0, 0)));   // late
  EXPECT_FALSE(a.Apply(ToMessage(e, -3, 0)));  // impossible
  EXPECT_EQ(a.ignored_edges(), 3);
  EXPECT_EQ(a.monitored().tags.total, 2);
  EXPECT_TRUE(a.Apply(ToMessage(e, 5, 0)));  // 2, 3, 4 were lost
  EXPECT_EQ(a.missed_edges(), 3);
  EXPECT_EQ(a.monitored().tags.total, 6);
  EXPECT_EQ(a.monitored().tags.at(5), e);
  a.Reset();
  EXPECT_EQ(a.monitored(), Monitored{});
  EXPECT_EQ(a.ignored_edges(), 0);
}

// Edge k of a long stream lands at ring[k % 32], and the at() view agrees
// with the sender's for the last 32.
TEST(ContractMessagesTest, RingWrapsBeyondItsCapacity) {
  Loopback lb;
  Monitored m;
  for (int k = 0; k < 100; ++k) {
    AppendEdge(&m, TagEdge{k, k + 1, k % 2, 1000 + k, k % 2 == 0, k, -k});
    lb.Send(m, k);
  }
  const TagEdges& got = lb.asm_.monitored().tags;
  EXPECT_EQ(got.total, 100);
  for (long k = got.total - TagEdges::kCapacity; k < got.total; ++k) {
    EXPECT_EQ(got.at(k).tag_id, 1000 + k);
    EXPECT_EQ(&got.at(k), &got.ring[static_cast<std::size_t>(k % 32)]);
  }
  EXPECT_EQ(got, m.tags);
  EXPECT_EQ(lb.asm_.missed_edges(), 0);
}

// ---- a real run, streamed over memq://
// ----------------------------------------

class MonitoredCapture final : public ObserverTask {
 public:
  explicit MonitoredCapture(std::vector<std::pair<TimeNs, Monitored>>* out)
      : out_(out) {}
  void Observe(const Snapshot& s) override {
    out_->emplace_back(s.t_ns, *s.monitored);
  }

 private:
  std::vector<std::pair<TimeNs, Monitored>>* out_;
};

// Captures Snapshot::monitored at every observer instant (10 ms) of a real
// run, streams the snapshots over memq:// and checks that the receiver
// rebuilds each one exactly. 60 s reach the first tags (2 m apart).
void StreamRealRun(const std::string& scenario, double duration_s) {
  LoadedScenario loaded = LoadScenario(scenario);
  loaded.scenario.sim.duration_ns = FromSeconds(duration_s);
  std::vector<std::pair<TimeNs, Monitored>> snaps;
  std::vector<ExtraObserver> extra;
  extra.push_back(
      {"capture", 10'000'000, std::make_unique<MonitoredCapture>(&snaps)});
  const ScenarioResult r = RunScenario(loaded.scenario, std::move(extra));
  ASSERT_TRUE(r.run.ok()) << r.run.message;
  ASSERT_GT(snaps.size(), static_cast<std::size_t>(duration_s * 90));
  // The run exercised every kind of part the scenario has.
  const Monitored& last = snaps.back().second;
  EXPECT_GT(last.imu.seq, 0);
  EXPECT_GT(last.encoders.seq, 0);
  EXPECT_GT(last.vision.seq, 0);
  EXPECT_GE(last.tags.total, 8);
  bool saw_landmarks = false;
  for (const auto& s : snaps) saw_landmarks |= s.second.vision.count > 0;
  EXPECT_TRUE(saw_landmarks);

  LcmBridge bridge("memq://");
  MonitoredAssembler assembler;
  SubscribeMonitored(&bridge, &assembler);
  MonitoredPublisher publisher;
  long messages = 0;
  for (const auto& [t, m] : snaps) {
    messages += PublishMonitored(&bridge, &publisher, m, t);
    ASSERT_GE(bridge.HandlePending(), 0);
    ASSERT_EQ(assembler.monitored(), m) << "t " << t;
    ASSERT_TRUE(SameBits(assembler.monitored(), m)) << "t " << t;
  }
  EXPECT_EQ(bridge.send_failures(), 0);
  EXPECT_EQ(bridge.decode_failures(), 0);
  EXPECT_EQ(assembler.applied(), messages);
  EXPECT_EQ(assembler.ignored_edges() + assembler.missed_edges(), 0);
  // Far fewer messages than parts x snapshots: only new data travels.
  EXPECT_LT(messages, static_cast<long>(snaps.size()) * 7 / 2);
  std::printf("%s, %.0f s: %zu snapshots, %ld messages, %ld tag edges\n",
              loaded.scenario.name.c_str(), duration_s, snaps.size(), messages,
              last.tags.total);
}

TEST(ContractMessagesTest, MinkFeedingRunIsRebuiltExactlyOverLcm) {
  StreamRealRun(FURROW_SOURCE_DIR "/config/scenarios/mink_feeding.yaml", 60.0);
}

}  // namespace
}  // namespace furrow
