// Message catalog: every type of lcmtypes/*.lcm is recognised by its
// fingerprint and described field by field with exact values; unknown,
// truncated, oversized and random bytes give a diagnosis, never a crash or
// an exception; the channel a message came on does not matter.
#include "furrow/lcm/message_catalog.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <furrow_lcm/arm_t.hpp>
#include <furrow_lcm/command_t.hpp>
#include <furrow_lcm/control_tick_t.hpp>
#include <furrow_lcm/encoders_t.hpp>
#include <furrow_lcm/estimator_state_t.hpp>
#include <furrow_lcm/event_t.hpp>
#include <furrow_lcm/gnss_t.hpp>
#include <furrow_lcm/imu_t.hpp>
#include <furrow_lcm/landmark_t.hpp>
#include <furrow_lcm/pose_t.hpp>
#include <furrow_lcm/radius_t.hpp>
#include <furrow_lcm/tag_edge_t.hpp>
#include <furrow_lcm/vehicle_state_t.hpp>
#include <furrow_lcm/vision_t.hpp>
#include <limits>
#include <random>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "contract_test_values.h"
#include "furrow/lcm/lcm_bridge.h"

namespace furrow {
namespace {

using lcm_test::Encode;

DecodedMessage Describe(const std::vector<std::uint8_t>& b) {
  return DescribeMessage(b.data(), static_cast<int>(b.size()));
}

template <class Msg>
DecodedMessage DescribeEncoded(const Msg& m) {
  return Describe(Encode(m));
}

// One example of every message type, its expected description and utime.
struct Example {
  std::string type;
  std::vector<std::uint8_t> bytes;
  std::string text;
  bool has_utime = true;
  std::int64_t utime = 0;
};

std::vector<Example> Examples() {
  std::vector<Example> ex;
  {
    furrow_lcm::vehicle_state_t m{};
    m.utime = 123456789;
    m.x_m = 1.25;
    m.y_m = -0.5;
    m.yaw_rad = 3.0;
    m.speed_mps = 0.2;
    m.steer_rad = -0.1;
    m.xte_m = 0.0123456789;
    m.speed_cmd_mps = 0.25;
    m.steer_cmd_rad = 0.05;
    m.segment = 42;
    ex.push_back({"furrow_lcm.vehicle_state_t", Encode(m),
                  "utime=123456789 x_m=1.25 y_m=-0.5 yaw_rad=3 speed_mps=0.2 "
                  "steer_rad=-0.1 xte_m=0.0123457 speed_cmd_mps=0.25 "
                  "steer_cmd_rad=0.05 segment=42",
                  true, 123456789});
  }
  {
    furrow_lcm::pose_t m{};
    m.utime = 1500000;
    m.stamp_ns = 1500000123;
    m.valid = 1;
    m.x_m = 1.234;
    m.y_m = -0.5;
    m.yaw_rad = 0.25;
    ex.push_back({"furrow_lcm.pose_t", Encode(m),
                  "utime=1500000 stamp_ns=1500000123 valid=true x_m=1.234 "
                  "y_m=-0.5 yaw_rad=0.25",
                  true, 1500000});
  }
  {
    furrow_lcm::gnss_t m{};
    m.utime = -7;
    m.stamp_ns = std::numeric_limits<std::int64_t>::max();
    m.valid = 0;
    m.seq = 99;
    m.x_m = 1e-300;
    m.y_m = -12345678.9;
    ex.push_back({"furrow_lcm.gnss_t", Encode(m),
                  "utime=-7 stamp_ns=9223372036854775807 valid=false seq=99 "
                  "x_m=1e-300 y_m=-1.23457e+07",
                  true, -7});
  }
  {
    furrow_lcm::imu_t m{};
    m.utime = 2;
    m.stamp_ns = 2000;
    m.valid = 1;
    m.seq = 3;
    m.yaw_rate_radps = std::numeric_limits<double>::infinity();
    m.roll_rate_radps = -0.0;
    ex.push_back({"furrow_lcm.imu_t", Encode(m),
                  "utime=2 stamp_ns=2000 valid=true seq=3 yaw_rate_radps=inf "
                  "roll_rate_radps=-0",
                  true, 2});
  }
  {
    furrow_lcm::encoders_t m{};
    m.utime = 10;
    m.stamp_ns = 10001;
    m.valid = 1;
    m.seq = 4;
    m.rear_left_count = -123456789012;
    m.rear_right_count = 98765;
    m.steer_left_rad = 0.125;
    m.steer_right_rad = -0.0625;
    ex.push_back({"furrow_lcm.encoders_t", Encode(m),
                  "utime=10 stamp_ns=10001 valid=true seq=4 "
                  "rear_left_count=-123456789012 rear_right_count=98765 "
                  "steer_left_rad=0.125 steer_right_rad=-0.0625",
                  true, 10});
  }
  {
    furrow_lcm::tag_edge_t m{};
    m.utime = 11;
    m.index = 5;
    m.edge_ns = 11000;
    m.report_ns = 11500;
    m.reader = 1;
    m.tag_id = 17;
    m.entering = 1;
    m.rear_left_count = 400;
    m.rear_right_count = 401;
    ex.push_back({"furrow_lcm.tag_edge_t", Encode(m),
                  "utime=11 index=5 edge_ns=11000 report_ns=11500 reader=1 "
                  "tag_id=17 entering=true rear_left_count=400 "
                  "rear_right_count=401",
                  true, 11});
  }
  {
    furrow_lcm::landmark_t m{};
    m.id = -3;
    m.range_m = 2.5;
    m.bearing_rad = 0.1;
    ex.push_back({"furrow_lcm.landmark_t", Encode(m),
                  "id=-3 range_m=2.5 bearing_rad=0.1", false, 0});
  }
  {
    furrow_lcm::vision_t m{};
    m.utime = 12;
    m.stamp_ns = 12000;
    m.valid = 1;
    m.seq = 6;
    m.count = 2;
    m.landmarks.resize(2);
    m.landmarks[0].id = 3;
    m.landmarks[0].range_m = 1.5;
    m.landmarks[0].bearing_rad = -0.25;
    m.landmarks[1].id = 4;
    m.landmarks[1].range_m = 2.75;
    m.landmarks[1].bearing_rad = 0.5;
    m.wall_valid = 0;
    m.wall_index = -1;
    m.wall_distance_m = 0.3;
    m.wall_angle_rad = -0.02;
    ex.push_back({"furrow_lcm.vision_t", Encode(m),
                  "utime=12 stamp_ns=12000 valid=true seq=6 count=2 "
                  "landmarks=[{id=3,range_m=1.5,bearing_rad=-0.25},"
                  "{id=4,range_m=2.75,bearing_rad=0.5}] wall_valid=false "
                  "wall_index=-1 wall_distance_m=0.3 wall_angle_rad=-0.02",
                  true, 12});
  }
  {
    furrow_lcm::radius_t m{};
    m.utime = 13;
    m.stamp_ns = 13000;
    m.valid = 1;
    m.seq = 7;
    m.radius_m = 0.3315;
    ex.push_back({"furrow_lcm.radius_t", Encode(m),
                  "utime=13 stamp_ns=13000 valid=true seq=7 radius_m=0.3315",
                  true, 13});
  }
  {
    furrow_lcm::arm_t m{};
    m.utime = 18;
    m.stamp_ns = 18000;
    m.valid = 1;
    m.seq = 11;
    m.arm_a_q1 = 0.125;  // a prismatic joint, m
    m.arm_a_q2 = -0.5;   // a revolute one, rad
    m.arm_b_q1 = 0.0;
    m.arm_b_q2 = 1.5;
    ex.push_back({"furrow_lcm.arm_t", Encode(m),
                  "utime=18 stamp_ns=18000 valid=true seq=11 arm_a_q1=0.125 "
                  "arm_a_q2=-0.5 arm_b_q1=0 arm_b_q2=1.5",
                  true, 18});
  }
  {
    furrow_lcm::command_t m{};
    m.utime = 14;
    m.tick = 8;
    m.t_ns = 14000;
    m.speed_cmd_mps = 0.25;
    m.steer_cmd_rad = -0.125;
    m.left_speed_cmd_mps = 0.2;
    m.right_speed_cmd_mps = 0.3;
    m.dispense_rate_kgps = 0.05;
    m.drive_torque_cmd_nm = 12.5;
    m.arm_a_q1_cmd = 0.375;
    m.arm_a_q2_cmd = -0.75;
    m.arm_b_q1_cmd = 0.0;
    m.arm_b_q2_cmd = 1.25;
    m.done = 1;
    ex.push_back({"furrow_lcm.command_t", Encode(m),
                  "utime=14 tick=8 t_ns=14000 speed_cmd_mps=0.25 "
                  "steer_cmd_rad=-0.125 left_speed_cmd_mps=0.2 "
                  "right_speed_cmd_mps=0.3 dispense_rate_kgps=0.05 "
                  "drive_torque_cmd_nm=12.5 arm_a_q1_cmd=0.375 "
                  "arm_a_q2_cmd=-0.75 arm_b_q1_cmd=0 arm_b_q2_cmd=1.25 "
                  "done=true",
                  true, 14});
  }
  {
    furrow_lcm::control_tick_t m{};
    m.utime = 15;
    m.tick = 9;
    m.t_ns = 15000;
    ex.push_back({"furrow_lcm.control_tick_t", Encode(m),
                  "utime=15 tick=9 t_ns=15000", true, 15});
  }
  {
    furrow_lcm::estimator_state_t m{};
    m.utime = 16;
    m.t_ns = 16000;
    m.x_m = 10.5;
    m.y_m = -2.25;
    m.yaw_rad = 1.5;
    m.var_x_m2 = 0.0001;
    m.var_y_m2 = 0.0002;
    m.var_yaw_rad2 = 3e-05;
    m.cov_xy_m2 = -1e-06;
    m.wheel_radius_m = 0.33;
    m.wheel_radius_sigma_m = 0.001;
    m.radius_mode = furrow_lcm::estimator_state_t::RADIUS_ESTIMATOR;
    m.radius_passes = 7;
    m.predictions = 100001;
    m.landmark_updates = 21;
    m.wall_updates = 22;
    m.tag_updates = 23;
    m.gnss_updates = 0;
    m.rejected = 2;
    m.feeding_phase = furrow_lcm::estimator_state_t::FEEDING_DEPLOYING;
    m.next_target = -1;
    ex.push_back({"furrow_lcm.estimator_state_t", Encode(m),
                  "utime=16 t_ns=16000 x_m=10.5 y_m=-2.25 yaw_rad=1.5 "
                  "var_x_m2=0.0001 var_y_m2=0.0002 var_yaw_rad2=3e-05 "
                  "cov_xy_m2=-1e-06 wheel_radius_m=0.33 "
                  "wheel_radius_sigma_m=0.001 radius_mode=3 radius_passes=7 "
                  "predictions=100001 landmark_updates=21 wall_updates=22 "
                  "tag_updates=23 gnss_updates=0 rejected=2 feeding_phase=1 "
                  "next_target=-1",
                  true, 16});
  }
  {
    furrow_lcm::event_t m{};
    m.utime = 17;
    m.t_ns = 17000;
    m.kind = "reader_missing";
    m.text = "reader 1 saw no tag for 3 passes";
    m.reader = 1;
    m.tag_id = -1;
    m.value = 3;
    ex.push_back({"furrow_lcm.event_t", Encode(m),
                  "utime=17 t_ns=17000 kind=\"reader_missing\" "
                  "text=\"reader 1 saw no tag for 3 passes\" reader=1 "
                  "tag_id=-1 value=3",
                  true, 17});
  }
  return ex;
}

TEST(MessageCatalogTest, EveryTypeIsDescribedWithExactValues) {
  const std::vector<Example> examples = Examples();
  ASSERT_EQ(examples.size(), KnownMessageTypes().size());
  for (const Example& e : examples) {
    SCOPED_TRACE(e.type);
    const DecodedMessage d = Describe(e.bytes);
    EXPECT_EQ(d.type, e.type);
    EXPECT_TRUE(d.ok);
    EXPECT_EQ(d.text, e.text);
    EXPECT_EQ(d.has_utime, e.has_utime);
    EXPECT_EQ(d.utime, e.utime);
  }
}

// The catalog lists every struct of lcmtypes/*.lcm, so a new message type
// cannot be forgotten.
TEST(MessageCatalogTest, KnowsEveryTypeOfTheLcmFiles) {
  std::set<std::string> defined;
  const std::regex struct_re(R"(^\s*struct\s+([A-Za-z_][A-Za-z0-9_]*))");
  for (const auto& entry : std::filesystem::directory_iterator(
           std::filesystem::path(FURROW_SOURCE_DIR) / "lcmtypes")) {
    if (entry.path().extension() != ".lcm") continue;
    std::ifstream in(entry.path());
    std::string line;
    while (std::getline(in, line)) {
      line = line.substr(0, line.find("//"));  // comments may say "struct"
      std::smatch m;
      if (std::regex_search(line, m, struct_re)) {
        defined.insert("furrow_lcm." + m[1].str());
      }
    }
  }
  ASSERT_GE(defined.size(), 14u);
  const std::vector<std::string>& known = KnownMessageTypes();
  const std::set<std::string> known_set(known.begin(), known.end());
  EXPECT_EQ(known_set.size(), known.size()) << "duplicate catalog entries";
  EXPECT_EQ(known_set, defined);
}

// Every field is listed: a description never reports unlisted bytes, also
// with strings and arrays of every length that matters.
TEST(MessageCatalogTest, EveryFieldIsListed) {
  for (const Example& e : Examples()) {
    SCOPED_TRACE(e.type);
    const DecodedMessage d = Describe(e.bytes);
    EXPECT_TRUE(d.ok);
    EXPECT_EQ(d.text.find("does not list"), std::string::npos) << d.text;
  }
  for (int count = 0; count <= 8; ++count) {
    furrow_lcm::vision_t m{};
    m.count = count;
    m.landmarks.resize(static_cast<std::size_t>(count));
    const DecodedMessage d = DescribeEncoded(m);
    EXPECT_TRUE(d.ok);
    EXPECT_EQ(d.text.find("does not list"), std::string::npos) << d.text;
  }
  furrow_lcm::vision_t empty{};
  EXPECT_NE(DescribeEncoded(empty).text.find(" landmarks=[] "),
            std::string::npos);
}

TEST(MessageCatalogTest, StringsAreQuotedOnOneLine) {
  furrow_lcm::event_t m{};
  m.kind = "say \"hi\"\\";
  m.text = std::string("a\nb\tc\x1b[2J\x7f") + "\xc3\xa9" + "\xff" + "\xc2\x9b";
  const DecodedMessage d = DescribeEncoded(m);
  ASSERT_TRUE(d.ok);
  EXPECT_EQ(d.text,
            "utime=0 t_ns=0 kind=\"say \\\"hi\\\"\\\\\" "
            "text=\"a\\nb\\tc\\x1b[2J\\x7f\xc3\xa9\\xff\\xc2\\x9b\" "
            "reader=0 tag_id=0 value=0");
  for (char c : d.text) {
    EXPECT_FALSE(static_cast<unsigned char>(c) < 0x20) << d.text;
  }
}

TEST(MessageCatalogTest, UnknownFingerprintIsNamed) {
  std::vector<std::uint8_t> b = {0x01, 0x23, 0x45, 0x67, 0x89, 0xab,
                                 0xcd, 0xef, 1,    2,    3};
  const DecodedMessage d = Describe(b);
  EXPECT_EQ(d.type, "");
  EXPECT_FALSE(d.ok);
  EXPECT_FALSE(d.has_utime);
  EXPECT_EQ(d.text, "unknown type (fingerprint 0x0123456789abcdef) 11 bytes");
}

TEST(MessageCatalogTest, FingerprintIsTheBigEndianHash) {
  furrow_lcm::pose_t m{};
  const std::vector<std::uint8_t> b = Encode(m);
  std::uint64_t fp = 0;
  for (int i = 0; i < 8; ++i) fp = (fp << 8) | b[static_cast<std::size_t>(i)];
  ASSERT_EQ(static_cast<std::int64_t>(fp), furrow_lcm::pose_t::getHash());
  // A pose with its fingerprint's last byte changed is no longer a pose.
  std::vector<std::uint8_t> other = b;
  other[7] ^= 0x01;
  const DecodedMessage d = Describe(other);
  EXPECT_EQ(d.type, "");
  EXPECT_NE(d.text.find("unknown type (fingerprint 0x"), std::string::npos);
}

TEST(MessageCatalogTest, EmptyAndShortBuffers) {
  const DecodedMessage null = DescribeMessage(nullptr, 0);
  EXPECT_EQ(null.type, "");
  EXPECT_FALSE(null.ok);
  EXPECT_FALSE(null.text.empty());
  const std::uint8_t byte = 0;
  const DecodedMessage negative = DescribeMessage(&byte, -1);
  EXPECT_EQ(negative.type, "");
  EXPECT_FALSE(negative.ok);
  const DecodedMessage empty = DescribeMessage(&byte, 0);
  EXPECT_EQ(empty.type, "");
  EXPECT_FALSE(empty.ok);
  EXPECT_EQ(empty.text,
            "too short for an LCM message: 0 bytes (the fingerprint alone is "
            "8)");
}

// Every truncation of every type is malformed but still named by its
// fingerprint (from 8 bytes on); trailing bytes are malformed too.
TEST(MessageCatalogTest, TruncatedAndOversizedAreMalformed) {
  for (const Example& e : Examples()) {
    SCOPED_TRACE(e.type);
    const int n = static_cast<int>(e.bytes.size());
    for (int len = 0; len < n; ++len) {
      const DecodedMessage d = DescribeMessage(e.bytes.data(), len);
      EXPECT_FALSE(d.ok) << len;
      EXPECT_FALSE(d.has_utime) << len;
      if (len < 8) {
        EXPECT_EQ(d.type, "") << len;
      } else {
        EXPECT_EQ(d.type, e.type) << len;
        EXPECT_EQ(d.text.rfind("malformed " + e.type + ": " +
                                   std::to_string(len) + " bytes do not decode",
                               0),
                  0u)
            << d.text;
      }
    }
    std::vector<std::uint8_t> longer = e.bytes;
    longer.insert(longer.end(), {0, 0, 0});
    const DecodedMessage d = Describe(longer);
    EXPECT_EQ(d.type, e.type);
    EXPECT_FALSE(d.ok);
    EXPECT_EQ(d.text, "malformed " + e.type + ": 3 bytes after a " +
                          std::to_string(n) + "-byte message");
  }
}

// Corrupt length fields: an impossible landmark count or string length is
// malformed, without the decoder allocating for it.
TEST(MessageCatalogTest, CorruptLengthsAreMalformed) {
  furrow_lcm::vision_t v{};
  std::vector<std::uint8_t> b = Encode(v);
  const std::size_t at = lcm_detail::kVisionCountOffset;
  for (const std::uint32_t count :
       {0x7fffffffu, 0x80000000u, 0xffffffffu, 1u, 40000000u}) {
    b[at] = static_cast<std::uint8_t>(count >> 24);
    b[at + 1] = static_cast<std::uint8_t>(count >> 16);
    b[at + 2] = static_cast<std::uint8_t>(count >> 8);
    b[at + 3] = static_cast<std::uint8_t>(count);
    const DecodedMessage d = Describe(b);
    EXPECT_EQ(d.type, "furrow_lcm.vision_t");
    EXPECT_FALSE(d.ok) << count;
    EXPECT_NE(d.text.find("malformed"), std::string::npos);
  }
  furrow_lcm::event_t ev{};
  ev.kind = "k";
  std::vector<std::uint8_t> e = Encode(ev);
  const std::size_t kind_len_at = 8 + 8 + 8;  // fingerprint, utime, t_ns
  for (const std::uint32_t len :
       {0u, 0x7fffffffu, 0x80000000u, 0xffffffffu, 0xfffffffbu, 1000u}) {
    std::vector<std::uint8_t> c = e;
    c[kind_len_at] = static_cast<std::uint8_t>(len >> 24);
    c[kind_len_at + 1] = static_cast<std::uint8_t>(len >> 16);
    c[kind_len_at + 2] = static_cast<std::uint8_t>(len >> 8);
    c[kind_len_at + 3] = static_cast<std::uint8_t>(len);
    const DecodedMessage d = Describe(c);
    EXPECT_EQ(d.type, "furrow_lcm.event_t");
    EXPECT_FALSE(d.ok) << len;
  }
}

// Random bytes, with and without a known fingerprint in front: never a
// crash, never an exception, always one line of text.
TEST(MessageCatalogTest, RandomBytesNeverCrash) {
  std::mt19937_64 rng(20240611);
  const std::vector<Example> examples = Examples();
  int known = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const std::size_t len = rng() % 200;
    std::vector<std::uint8_t> b(len);
    for (auto& x : b) x = static_cast<std::uint8_t>(rng());
    if (trial % 2 == 0 && len >= 8) {
      const Example& e = examples[rng() % examples.size()];
      std::copy(e.bytes.begin(), e.bytes.begin() + 8, b.begin());
      // Half of these keep the real encoding's length fields too.
      if (trial % 4 == 0) {
        std::copy(e.bytes.begin(),
                  e.bytes.begin() + static_cast<std::ptrdiff_t>(
                                        std::min(len, e.bytes.size() / 2)),
                  b.begin());
      }
    }
    DecodedMessage d;
    EXPECT_NO_THROW(d = Describe(b));
    EXPECT_FALSE(d.text.empty());
    EXPECT_EQ(d.text.find('\n'), std::string::npos);
    if (!d.type.empty()) ++known;
    if (d.ok) {
      EXPECT_FALSE(d.type.empty());
    }
  }
  EXPECT_GT(known, 4000);  // the fingerprinted half is recognised
}

// Over the bridge (memq:// is in-process): a raw subscriber to every channel
// recognises a message by its fingerprint on whatever channel it came.
TEST(MessageCatalogTest, DecodesOnAnyChannel) {
  LcmBridge bridge("memq://");
  std::vector<DecodedMessage> got;
  bridge.SubscribeRaw(".*", [&got](const std::uint8_t* data, int size) {
    got.push_back(DescribeMessage(data, size));
    return true;
  });
  furrow_lcm::pose_t pose{};
  pose.utime = 42;
  pose.stamp_ns = 42000;
  pose.valid = 1;
  pose.x_m = 1.5;
  pose.y_m = 2.5;
  pose.yaw_rad = -1.25;
  ASSERT_TRUE(bridge.Publish("NOT_A_FURROW_CHANNEL_7", pose));
  furrow_lcm::gnss_t gnss{};
  gnss.utime = 43;
  gnss.seq = 5;
  gnss.x_m = 0.5;
  ASSERT_TRUE(bridge.Publish("FURROW_POSE", gnss));  // the "wrong" channel
  const std::uint8_t junk[] = {9, 9, 9, 9, 9, 9, 9, 9, 9};
  ASSERT_TRUE(bridge.PublishRaw("FURROW_GNSS", junk, sizeof(junk)));
  while (bridge.Handle(100) > 0) {
  }
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got[0].type, "furrow_lcm.pose_t");
  EXPECT_TRUE(got[0].ok);
  EXPECT_EQ(got[0].text,
            "utime=42 stamp_ns=42000 valid=true x_m=1.5 y_m=2.5 yaw_rad=-1.25");
  EXPECT_EQ(got[0].utime, 42);
  EXPECT_EQ(got[1].type, "furrow_lcm.gnss_t");
  EXPECT_TRUE(got[1].ok);
  EXPECT_EQ(got[1].text, "utime=43 stamp_ns=0 valid=false seq=5 x_m=0.5 y_m=0");
  EXPECT_EQ(got[2].type, "");
  EXPECT_EQ(got[2].text,
            "unknown type (fingerprint 0x0909090909090909) 9 bytes");
}

}  // namespace
}  // namespace furrow
