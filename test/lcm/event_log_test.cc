// LCM event logs: typed round trips with exact fields, byte-identical files
// from the same events, the byte format pinned by hand, LCM's own reader and
// writer and lcm-logplayer on our logs, truncated and corrupt logs, errors,
// and no heap allocation per event once warm.
#include "furrow/lcm/event_log.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <furrow_lcm/command_t.hpp>
#include <furrow_lcm/event_t.hpp>
#include <furrow_lcm/imu_t.hpp>
#include <furrow_lcm/pose_t.hpp>
#include <furrow_lcm/vision_t.hpp>
#include <iterator>
#include <lcm/lcm-cpp.hpp>
#include <random>
#include <regex>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "furrow/core/error.h"
#include "../sim/counting_allocator.h"  // counts every allocation in g_allocs
#include "../temp_dir.h"
#include "contract_test_values.h"

namespace furrow {
namespace {

namespace fs = std::filesystem;
using lcm_test::Encode;
using lcm_test::Values;

std::uint64_t Bits(double d) {
  std::uint64_t b;
  std::memcpy(&b, &d, sizeof b);
  return b;
}

std::vector<std::uint8_t> ReadBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void WriteBytes(const fs::path& p, const std::vector<std::uint8_t>& b,
                std::size_t n) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(b.data()),
            static_cast<std::streamsize>(n));
}

bool Matches(const std::string& s, const std::string& re) {
  return std::regex_search(s, std::regex(re));
}

// ---- a deterministic mixed stream of messages -------------------------------

// One event as it must appear in the file.
struct Expected {
  std::string channel;
  std::int64_t timestamp_us = 0;
  std::vector<std::uint8_t> bytes;
};

// Events cycle through five types: pose, command, vision, event, imu.
struct Scenario {
  std::vector<furrow_lcm::pose_t> poses;
  std::vector<furrow_lcm::command_t> commands;
  std::vector<furrow_lcm::vision_t> visions;
  std::vector<furrow_lcm::event_t> events;
  std::vector<furrow_lcm::imu_t> imus;
  std::vector<Expected> in_order;
  // Byte offset where each event starts, and the file size at the end.
  std::vector<std::int64_t> starts;
};

constexpr int kKinds = 5;
const char* const kChannels[kKinds] = {"FURROW_POSE", "FURROW_COMMAND",
                                       "FURROW_VISION", "FURROW_EVENT",
                                       "FURROW_IMU"};

Scenario MakeScenario(std::uint64_t seed, int n) {
  Values v(seed);
  Scenario s;
  std::int64_t offset = 0;
  for (int i = 0; i < n; ++i) {
    const std::int64_t t_us = 250 * std::int64_t{i};
    std::vector<std::uint8_t> bytes;
    switch (i % kKinds) {
      case 0: {
        furrow_lcm::pose_t m{};
        m.utime = t_us;
        m.stamp_ns = v.I64();
        m.valid = v.B();
        m.x_m = v.D();
        m.y_m = v.D();
        m.yaw_rad = v.D();
        s.poses.push_back(m);
        bytes = Encode(m);
        break;
      }
      case 1: {
        furrow_lcm::command_t m{};
        m.utime = t_us;
        m.tick = v.I64();
        m.t_ns = v.I64();
        m.speed_cmd_mps = v.D();
        m.steer_cmd_rad = v.D();
        m.left_speed_cmd_mps = v.D();
        m.right_speed_cmd_mps = v.D();
        m.dispense_rate_kgps = v.D();
        m.drive_torque_cmd_nm = v.D();
        s.commands.push_back(m);
        bytes = Encode(m);
        break;
      }
      case 2: {
        furrow_lcm::vision_t m{};
        m.utime = t_us;
        m.stamp_ns = v.I64();
        m.valid = v.B();
        m.seq = v.I64();
        m.count = static_cast<std::int32_t>(v.rng()() % 9);
        for (int k = 0; k < m.count; ++k) {
          furrow_lcm::landmark_t l{};
          l.id = v.I32();
          l.range_m = v.D();
          l.bearing_rad = v.D();
          m.landmarks.push_back(l);
        }
        m.wall_valid = v.B();
        m.wall_index = v.I32();
        m.wall_distance_m = v.D();
        m.wall_angle_rad = v.D();
        s.visions.push_back(m);
        bytes = Encode(m);
        break;
      }
      case 3: {
        furrow_lcm::event_t m{};
        m.utime = t_us;
        m.t_ns = v.I64();
        m.kind = "reader_missing";
        m.text = "reader " + std::to_string(i) + " missed tag \xC3\xA9";
        m.reader = v.I32();
        m.tag_id = v.I32();
        m.value = v.D();
        s.events.push_back(m);
        bytes = Encode(m);
        break;
      }
      default: {
        furrow_lcm::imu_t m{};
        m.utime = t_us;
        m.stamp_ns = v.I64();
        m.valid = v.B();
        m.seq = v.I64();
        m.yaw_rate_radps = v.D();
        m.roll_rate_radps = v.D();
        s.imus.push_back(m);
        bytes = Encode(m);
        break;
      }
    }
    s.starts.push_back(offset);
    offset += kLogEventHeaderBytes +
              static_cast<std::int64_t>(std::strlen(kChannels[i % kKinds])) +
              static_cast<std::int64_t>(bytes.size());
    s.in_order.push_back(Expected{kChannels[i % kKinds], t_us, bytes});
  }
  s.starts.push_back(offset);
  return s;
}

// Writes the scenario with the typed Write<Msg>.
void WriteScenario(const Scenario& s, LcmLogWriter* w) {
  for (std::size_t i = 0; i < s.in_order.size(); ++i) {
    const std::size_t k = i / kKinds;
    const std::string& ch = s.in_order[i].channel;
    const std::int64_t t = s.in_order[i].timestamp_us;
    switch (i % kKinds) {
      case 0:
        w->Write(ch, t, s.poses[k]);
        break;
      case 1:
        w->Write(ch, t, s.commands[k]);
        break;
      case 2:
        w->Write(ch, t, s.visions[k]);
        break;
      case 3:
        w->Write(ch, t, s.events[k]);
        break;
      default:
        w->Write(ch, t, s.imus[k]);
        break;
    }
  }
}

void ExpectSame(const furrow_lcm::pose_t& a, const furrow_lcm::pose_t& b) {
  EXPECT_EQ(a.utime, b.utime);
  EXPECT_EQ(a.stamp_ns, b.stamp_ns);
  EXPECT_EQ(a.valid, b.valid);
  EXPECT_EQ(Bits(a.x_m), Bits(b.x_m));
  EXPECT_EQ(Bits(a.y_m), Bits(b.y_m));
  EXPECT_EQ(Bits(a.yaw_rad), Bits(b.yaw_rad));
}
void ExpectSame(const furrow_lcm::command_t& a,
                const furrow_lcm::command_t& b) {
  EXPECT_EQ(a.utime, b.utime);
  EXPECT_EQ(a.tick, b.tick);
  EXPECT_EQ(a.t_ns, b.t_ns);
  EXPECT_EQ(Bits(a.speed_cmd_mps), Bits(b.speed_cmd_mps));
  EXPECT_EQ(Bits(a.steer_cmd_rad), Bits(b.steer_cmd_rad));
  EXPECT_EQ(Bits(a.left_speed_cmd_mps), Bits(b.left_speed_cmd_mps));
  EXPECT_EQ(Bits(a.right_speed_cmd_mps), Bits(b.right_speed_cmd_mps));
  EXPECT_EQ(Bits(a.dispense_rate_kgps), Bits(b.dispense_rate_kgps));
  EXPECT_EQ(Bits(a.drive_torque_cmd_nm), Bits(b.drive_torque_cmd_nm));
}
void ExpectSame(const furrow_lcm::vision_t& a, const furrow_lcm::vision_t& b) {
  EXPECT_EQ(a.utime, b.utime);
  EXPECT_EQ(a.stamp_ns, b.stamp_ns);
  EXPECT_EQ(a.valid, b.valid);
  EXPECT_EQ(a.seq, b.seq);
  ASSERT_EQ(a.count, b.count);
  ASSERT_EQ(a.landmarks.size(), b.landmarks.size());
  for (std::size_t i = 0; i < a.landmarks.size(); ++i) {
    EXPECT_EQ(a.landmarks[i].id, b.landmarks[i].id);
    EXPECT_EQ(Bits(a.landmarks[i].range_m), Bits(b.landmarks[i].range_m));
    EXPECT_EQ(Bits(a.landmarks[i].bearing_rad),
              Bits(b.landmarks[i].bearing_rad));
  }
  EXPECT_EQ(a.wall_valid, b.wall_valid);
  EXPECT_EQ(a.wall_index, b.wall_index);
  EXPECT_EQ(Bits(a.wall_distance_m), Bits(b.wall_distance_m));
  EXPECT_EQ(Bits(a.wall_angle_rad), Bits(b.wall_angle_rad));
}
void ExpectSame(const furrow_lcm::event_t& a, const furrow_lcm::event_t& b) {
  EXPECT_EQ(a.utime, b.utime);
  EXPECT_EQ(a.t_ns, b.t_ns);
  EXPECT_EQ(a.kind, b.kind);
  EXPECT_EQ(a.text, b.text);
  EXPECT_EQ(a.reader, b.reader);
  EXPECT_EQ(a.tag_id, b.tag_id);
  EXPECT_EQ(Bits(a.value), Bits(b.value));
}
void ExpectSame(const furrow_lcm::imu_t& a, const furrow_lcm::imu_t& b) {
  EXPECT_EQ(a.utime, b.utime);
  EXPECT_EQ(a.stamp_ns, b.stamp_ns);
  EXPECT_EQ(a.valid, b.valid);
  EXPECT_EQ(a.seq, b.seq);
  EXPECT_EQ(Bits(a.yaw_rate_radps), Bits(b.yaw_rate_radps));
  EXPECT_EQ(Bits(a.roll_rate_radps), Bits(b.roll_rate_radps));
}

template <class Msg>
void ExpectDecodesAs(const LogRecord& r, const Msg& want) {
  Msg got{};
  ASSERT_TRUE(Decode(r, &got)) << "event " << r.event_number;
  ExpectSame(got, want);
}

// Reads every event of `path` (until the end or the damage).
std::vector<LogRecord> ReadAll(const fs::path& path, std::string* error) {
  LcmLogReader reader(path.string());
  std::vector<LogRecord> out;
  LogRecord r;
  while (reader.Next(&r)) out.push_back(r);
  EXPECT_FALSE(reader.Next(&r)) << "Next after the end";
  if (error != nullptr) *error = reader.error();
  EXPECT_EQ(reader.events_read(), static_cast<std::int64_t>(out.size()));
  return out;
}

class EventLogTest : public ::testing::Test {
 protected:
  fs::path File(const std::string& name) const { return dir_ / name; }

  fs::path WriteLog(const Scenario& s, const std::string& name) const {
    const fs::path p = File(name);
    LcmLogWriter w(p.string());
    WriteScenario(s, &w);
    w.Close();
    return p;
  }

  furrow_test::TempDir tmp_;
  fs::path dir_ = tmp_.path();
};

// ---- round trip and format --------------------------------------------------

TEST_F(EventLogTest, EveryTypeRoundTripsExactly) {
  const Scenario s = MakeScenario(7, 100);
  const fs::path p = File("round_trip.lcmlog");
  {
    LcmLogWriter w(p.string());
    EXPECT_TRUE(w.is_open());
    EXPECT_EQ(w.path(), p.string());
    WriteScenario(s, &w);
    EXPECT_EQ(w.events_written(), 100);
    EXPECT_EQ(w.bytes_written(), s.starts.back());
    w.Close();
    EXPECT_FALSE(w.is_open());
    w.Close();  // a no-op
  }
  EXPECT_EQ(static_cast<std::int64_t>(fs::file_size(p)), s.starts.back());

  LcmLogReader reader(p.string());
  EXPECT_EQ(reader.file_size(), s.starts.back());
  LogRecord r;
  for (int i = 0; i < 100; ++i) {
    EXPECT_EQ(reader.byte_offset(), s.starts[static_cast<std::size_t>(i)]);
    ASSERT_TRUE(reader.Next(&r)) << i << ": " << reader.error();
    const Expected& e = s.in_order[static_cast<std::size_t>(i)];
    EXPECT_EQ(r.event_number, i);
    EXPECT_EQ(r.timestamp_us, e.timestamp_us);
    EXPECT_EQ(r.channel, e.channel);
    EXPECT_EQ(r.data, e.bytes);
    const std::size_t k = static_cast<std::size_t>(i / kKinds);
    switch (i % kKinds) {
      case 0:
        ExpectDecodesAs(r, s.poses[k]);
        break;
      case 1:
        ExpectDecodesAs(r, s.commands[k]);
        break;
      case 2:
        ExpectDecodesAs(r, s.visions[k]);
        break;
      case 3:
        ExpectDecodesAs(r, s.events[k]);
        break;
      default:
        ExpectDecodesAs(r, s.imus[k]);
        break;
    }
  }
  EXPECT_FALSE(reader.Next(&r));
  EXPECT_FALSE(reader.failed()) << reader.error();
  EXPECT_EQ(reader.error(), "");
  EXPECT_EQ(reader.events_read(), 100);
  EXPECT_EQ(reader.byte_offset(), s.starts.back());
}

TEST_F(EventLogTest, DecodeRejectsBytesOfAnotherTypeOrLength) {
  const Scenario s = MakeScenario(8, 5);
  std::vector<LogRecord> recs = ReadAll(WriteLog(s, "types.lcmlog"), nullptr);
  ASSERT_EQ(recs.size(), 5u);
  furrow_lcm::pose_t pose{};
  furrow_lcm::command_t command{};
  furrow_lcm::vision_t vision{};
  EXPECT_TRUE(Decode(recs[0], &pose));
  EXPECT_FALSE(Decode(recs[0], &command));  // pose bytes: wrong fingerprint
  EXPECT_FALSE(Decode(recs[1], &pose));
  EXPECT_FALSE(Decode(recs[4], &vision));
  LogRecord shorter = recs[0];
  shorter.data.pop_back();
  EXPECT_FALSE(Decode(shorter, &pose));
  LogRecord longer = recs[0];
  longer.data.push_back(0);
  EXPECT_FALSE(Decode(longer, &pose));
  LogRecord empty = recs[0];
  empty.data.clear();
  EXPECT_FALSE(Decode(empty, &pose));
  LogRecord flipped = recs[0];
  flipped.data[0] ^= 0x01;  // the fingerprint's first byte
  EXPECT_FALSE(Decode(flipped, &pose));
}

TEST_F(EventLogTest, SameEventsGiveByteIdenticalFiles) {
  const fs::path a = WriteLog(MakeScenario(11, 200), "a.lcmlog");
  const fs::path b = WriteLog(MakeScenario(11, 200), "b.lcmlog");
  const std::vector<std::uint8_t> ba = ReadBytes(a);
  ASSERT_GT(ba.size(), 200u * kLogEventHeaderBytes);
  EXPECT_EQ(ba, ReadBytes(b));

  // One timestamp one microsecond later changes the file, at that event.
  Scenario s = MakeScenario(11, 200);
  s.in_order[57].timestamp_us += 1;
  const std::vector<std::uint8_t> bc = ReadBytes(WriteLog(s, "c.lcmlog"));
  ASSERT_EQ(bc.size(), ba.size());
  std::size_t first_diff = 0;
  while (first_diff < ba.size() && ba[first_diff] == bc[first_diff]) {
    ++first_diff;
  }
  EXPECT_EQ(first_diff,
            static_cast<std::size_t>(s.starts[57] + 4 + 8 + 7));  // last byte
}

// The bytes of a two-event log, spelled out from the format's definition.
TEST_F(EventLogTest, BytesFollowTheDocumentedFormat) {
  const fs::path p = File("format.lcmlog");
  {
    LcmLogWriter w(p.string());
    const std::uint8_t payload[3] = {0xAA, 0xBB, 0xCC};
    w.Write("AB", 0x0102030405060708, payload, 3);
    w.Write("C", -2, nullptr, 0);  // empty data is allowed
    EXPECT_EQ(w.bytes_written(), 28 + 2 + 3 + 28 + 1);
  }  // the destructor closes
  const std::vector<std::uint8_t> want = {
      0xED, 0xA1, 0xDA, 0x01,                          // sync
      0,    0,    0,    0,    0,    0,    0,    0,     // event 0
      0x01, 0x02, 0x03, 0x04, 0x05, 0x06, 0x07, 0x08,  // timestamp
      0,    0,    0,    2,                             // channel length
      0,    0,    0,    3,                             // data length
      'A',  'B',  0xAA, 0xBB, 0xCC,                    //
      0xED, 0xA1, 0xDA, 0x01,                          // sync
      0,    0,    0,    0,    0,    0,    0,    1,     // event 1
      0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFE,  // timestamp -2
      0,    0,    0,    1,                             // channel length
      0,    0,    0,    0,                             // data length
      'C'};
  EXPECT_EQ(ReadBytes(p), want);
  std::string error;
  const std::vector<LogRecord> recs = ReadAll(p, &error);
  EXPECT_EQ(error, "");
  ASSERT_EQ(recs.size(), 2u);
  EXPECT_EQ(recs[0].timestamp_us, 0x0102030405060708);
  EXPECT_EQ(recs[0].data, (std::vector<std::uint8_t>{0xAA, 0xBB, 0xCC}));
  EXPECT_EQ(recs[1].event_number, 1);
  EXPECT_EQ(recs[1].timestamp_us, -2);
  EXPECT_EQ(recs[1].channel, "C");
  EXPECT_TRUE(recs[1].data.empty());
}

// ---- LCM's own tools on our logs, ours on theirs ----------------------------

TEST_F(EventLogTest, LcmsOwnReaderReadsOurLog) {
  const Scenario s = MakeScenario(21, 60);
  const fs::path p = WriteLog(s, "ours.lcmlog");
  ::lcm::LogFile log(p.string(), "r");
  ASSERT_TRUE(log.good());
  for (int i = 0; i < 60; ++i) {
    const ::lcm::LogEvent* e = log.readNextEvent();
    ASSERT_NE(e, nullptr) << i;
    const Expected& x = s.in_order[static_cast<std::size_t>(i)];
    EXPECT_EQ(e->eventnum, i);
    EXPECT_EQ(e->timestamp, x.timestamp_us);
    EXPECT_EQ(e->channel, x.channel);
    ASSERT_EQ(e->datalen, static_cast<std::int32_t>(x.bytes.size()));
    const auto* d = static_cast<const std::uint8_t*>(e->data);
    EXPECT_EQ(std::vector<std::uint8_t>(d, d + e->datalen), x.bytes);
  }
  EXPECT_EQ(log.readNextEvent(), nullptr);
}

TEST_F(EventLogTest, OurReaderReadsALogWrittenByLcm) {
  const Scenario s = MakeScenario(22, 40);
  const fs::path p = File("theirs.lcmlog");
  {
    ::lcm::LogFile log(p.string(), "w");
    ASSERT_TRUE(log.good());
    for (const Expected& x : s.in_order) {
      ::lcm::LogEvent e{};
      e.timestamp = x.timestamp_us;
      e.channel = x.channel;
      e.datalen = static_cast<std::int32_t>(x.bytes.size());
      e.data = const_cast<std::uint8_t*>(x.bytes.data());
      ASSERT_EQ(log.writeEvent(&e), 0);
    }
  }
  // LCM's writer and ours produce the same file from the same events.
  EXPECT_EQ(ReadBytes(p), ReadBytes(WriteLog(s, "ours.lcmlog")));
  std::string error;
  const std::vector<LogRecord> recs = ReadAll(p, &error);
  EXPECT_EQ(error, "");
  ASSERT_EQ(recs.size(), 40u);
  for (std::size_t i = 0; i < recs.size(); ++i) {
    EXPECT_EQ(recs[i].event_number, static_cast<std::int64_t>(i));
    EXPECT_EQ(recs[i].timestamp_us, s.in_order[i].timestamp_us);
    EXPECT_EQ(recs[i].channel, s.in_order[i].channel);
    EXPECT_EQ(recs[i].data, s.in_order[i].bytes);
  }
}

fs::path FindOnPath(const std::string& tool) {
  const char* path = std::getenv("PATH");
  std::string dirs = path != nullptr ? path : "/usr/bin:/bin";
  std::size_t begin = 0;
  while (begin <= dirs.size()) {
    std::size_t end = dirs.find(':', begin);
    if (end == std::string::npos) end = dirs.size();
    const fs::path candidate = fs::path(dirs.substr(begin, end - begin)) / tool;
    std::error_code ec;
    if (end > begin && fs::is_regular_file(candidate, ec)) return candidate;
    begin = end + 1;
  }
  return {};
}

// lcm-logplayer replays our log into LCM's file provider, which writes a new
// log (stamped with the wall-clock time of replay): every event arrives, in
// order, on its channel, with its bytes.
TEST_F(EventLogTest, LcmLogplayerReplaysOurLog) {
  const fs::path player = FindOnPath("lcm-logplayer");
  if (player.empty()) {
    GTEST_SKIP() << "lcm-logplayer not found on PATH (Debian: liblcm-bin)";
  }
  const Scenario s = MakeScenario(31, 50);  // 12.5 ms of simulated time
  const fs::path in = WriteLog(s, "in.lcmlog");
  const fs::path out = File("replayed.lcmlog");
  const std::string cmd = "'" + player.string() +
                          "' --speed=1000 --lcm-url='file://" + out.string() +
                          "?mode=w' '" + in.string() + "' > '" +
                          File("player.txt").string() + "' 2>&1";
  const int rc = std::system(cmd.c_str());
  const std::vector<std::uint8_t> said = ReadBytes(File("player.txt"));
  ASSERT_EQ(rc, 0) << cmd << "\n" << std::string(said.begin(), said.end());
  std::string error;
  const std::vector<LogRecord> recs = ReadAll(out, &error);
  EXPECT_EQ(error, "");
  ASSERT_EQ(recs.size(), 50u);
  for (std::size_t i = 0; i < recs.size(); ++i) {
    EXPECT_EQ(recs[i].event_number, static_cast<std::int64_t>(i));
    EXPECT_EQ(recs[i].channel, s.in_order[i].channel);
    EXPECT_EQ(recs[i].data, s.in_order[i].bytes);
    if (i > 0) {
      EXPECT_GE(recs[i].timestamp_us, recs[i - 1].timestamp_us);
    }
  }
  furrow_lcm::vision_t v{};
  ASSERT_TRUE(Decode(recs[2], &v));
  ExpectSame(v, s.visions[0]);
}

// ---- damaged logs -----------------------------------------------------------

// Every possible truncation: the complete events come back intact; a cut
// inside an event is reported with that event's number and start.
TEST_F(EventLogTest, EveryTruncationKeepsCompleteEventsAndSaysWhere) {
  const Scenario s = MakeScenario(41, 6);  // every type, one more pose
  const std::vector<std::uint8_t> full = ReadBytes(WriteLog(s, "full.lcmlog"));
  ASSERT_EQ(static_cast<std::int64_t>(full.size()), s.starts.back());
  const fs::path cut = File("cut.lcmlog");
  for (std::size_t n = 0; n <= full.size(); ++n) {
    WriteBytes(cut, full, n);
    std::size_t complete = 0;
    while (complete + 1 < s.starts.size() &&
           s.starts[complete + 1] <= static_cast<std::int64_t>(n)) {
      ++complete;
    }
    const bool at_boundary = s.starts[complete] == static_cast<std::int64_t>(n);
    std::string error;
    const std::vector<LogRecord> recs = ReadAll(cut, &error);
    ASSERT_EQ(recs.size(), complete) << "cut at " << n;
    for (std::size_t i = 0; i < complete; ++i) {
      ASSERT_EQ(recs[i].data, s.in_order[i].bytes) << "cut at " << n;
      ASSERT_EQ(recs[i].channel, s.in_order[i].channel) << "cut at " << n;
    }
    if (at_boundary) {
      ASSERT_EQ(error, "") << "cut at " << n;
      continue;
    }
    const std::string where = "event " + std::to_string(complete) +
                              " at byte " + std::to_string(s.starts[complete]);
    ASSERT_NE(error.find(cut.string() + ": "), std::string::npos) << error;
    ASSERT_NE(error.find("the log ends inside"), std::string::npos) << error;
    ASSERT_NE(error.find(where), std::string::npos)
        << "cut at " << n << ": " << error;
  }
}

TEST_F(EventLogTest, ChoppedLogMessageNamesEventAndSizes) {
  const Scenario s = MakeScenario(42, 20);
  const std::vector<std::uint8_t> full = ReadBytes(WriteLog(s, "full.lcmlog"));
  const fs::path cut = File("chopped.lcmlog");
  WriteBytes(cut, full, full.size() - 10);
  LcmLogReader reader(cut.string());
  LogRecord r;
  int n = 0;
  while (reader.Next(&r)) ++n;
  EXPECT_EQ(n, 19);
  EXPECT_TRUE(reader.failed());
  const std::int64_t size19 = s.starts[20] - s.starts[19];
  EXPECT_EQ(reader.error(),
            cut.string() + ": the log ends inside event 19 at byte " +
                std::to_string(s.starts[19]) + " (the event needs " +
                std::to_string(size19) + " bytes, " +
                std::to_string(size19 - 10) + " are left)");
  EXPECT_EQ(reader.byte_offset(), s.starts[19]);
  // A cut inside the header says so.
  WriteBytes(cut, full, static_cast<std::size_t>(s.starts[19] + 5));
  LcmLogReader header_cut(cut.string());
  while (header_cut.Next(&r)) {
  }
  EXPECT_EQ(header_cut.error(),
            cut.string() + ": the log ends inside the header of event 19 " +
                "at byte " + std::to_string(s.starts[19]) +
                " (5 of its 28 bytes are there)");
}

TEST_F(EventLogTest, CorruptHeadersStopReadingWithWhereAndWhy) {
  const Scenario s = MakeScenario(43, 20);
  const std::vector<std::uint8_t> full = ReadBytes(WriteLog(s, "full.lcmlog"));
  const auto at = [&s](int event, int field_offset) {
    return static_cast<std::size_t>(s.starts[static_cast<std::size_t>(event)] +
                                    field_offset);
  };
  const fs::path p = File("corrupt.lcmlog");
  struct Case {
    std::size_t pos;
    std::vector<std::uint8_t> bytes;
    std::string message;  // after "<path>: "
  };
  const std::string b7 = std::to_string(s.starts[7]);
  const std::vector<Case> cases = {
      {at(7, 0),
       {0xED, 0xA1, 0xDA, 0x00},
       "no sync word at event 7 at byte " + b7 +
           " (found 0xEDA1DA00, expected 0xEDA1DA01): the log is corrupt or "
           "not an LCM log"},
      {at(7, 20),
       {0, 0, 0, 0},
       "event 7 at byte " + b7 +
           " has an impossible channel length 0 (1 to 999): the log is "
           "corrupt"},
      {at(7, 20),
       {0, 0, 0x03, 0xE8},
       "event 7 at byte " + b7 +
           " has an impossible channel length 1000 (1 to 999): the log is "
           "corrupt"},
      {at(7, 24),
       {0xFF, 0xFF, 0xFF, 0xFF},
       "event 7 at byte " + b7 +
           " has an impossible data length -1: the log is corrupt"},
      // LCM 1.3.1's own reader crashes on this one.
      {at(7, 24),
       {0x7F, 0xFF, 0xFF, 0xFF},
       "the log ends inside event 7 at byte " + b7 + " (the event needs " +
           std::to_string(
               28 + static_cast<std::int64_t>(s.in_order[7].channel.size()) +
               0x7FFFFFFF) +
           " bytes, " + std::to_string(s.starts.back() - s.starts[7]) +
           " are left)"},
  };
  for (const Case& c : cases) {
    std::vector<std::uint8_t> b = full;
    std::copy(c.bytes.begin(), c.bytes.end(), b.begin() + c.pos);
    WriteBytes(p, b, b.size());
    std::string error;
    const std::vector<LogRecord> recs = ReadAll(p, &error);
    ASSERT_EQ(recs.size(), 7u) << c.message;
    for (std::size_t i = 0; i < recs.size(); ++i) {
      EXPECT_EQ(recs[i].data, s.in_order[i].bytes);
      EXPECT_EQ(recs[i].timestamp_us, s.in_order[i].timestamp_us);
    }
    EXPECT_EQ(error, p.string() + ": " + c.message);
  }
}

// A flipped payload byte is invisible to the format (it has no checksum):
// the event reads, and decoding is what catches a damaged fingerprint.
TEST_F(EventLogTest, FlippedPayloadFingerprintFailsDecode) {
  const Scenario s = MakeScenario(44, 10);
  std::vector<std::uint8_t> b = ReadBytes(WriteLog(s, "full.lcmlog"));
  const std::size_t data5 = static_cast<std::size_t>(
      s.starts[5] + kLogEventHeaderBytes +
      static_cast<std::int64_t>(s.in_order[5].channel.size()));
  b[data5 + 3] ^= 0x10;
  const fs::path p = File("flipped.lcmlog");
  WriteBytes(p, b, b.size());
  std::string error;
  const std::vector<LogRecord> recs = ReadAll(p, &error);
  EXPECT_EQ(error, "");
  ASSERT_EQ(recs.size(), 10u);
  furrow_lcm::pose_t pose{};
  EXPECT_FALSE(Decode(recs[5], &pose));  // event 5 was the second pose
  ExpectDecodesAs(recs[0], s.poses[0]);
  ExpectDecodesAs(recs[6], s.commands[1]);
}

// Random byte flips anywhere: no crash, no runaway allocation, and every
// event before the damaged one intact; a flip in a sync word stops there.
TEST_F(EventLogTest, RandomFlipsNeverCrashAndKeepEarlierEvents) {
  const Scenario s = MakeScenario(45, 30);
  const std::vector<std::uint8_t> full = ReadBytes(WriteLog(s, "full.lcmlog"));
  const fs::path p = File("fuzz.lcmlog");
  std::mt19937_64 rng(12345);
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<std::uint8_t> b = full;
    const std::size_t pos = rng() % b.size();
    b[pos] ^= static_cast<std::uint8_t>(1 + rng() % 255);
    std::size_t damaged = 0;
    while (s.starts[damaged + 1] <= static_cast<std::int64_t>(pos)) ++damaged;
    WriteBytes(p, b, b.size());
    std::string error;
    const std::vector<LogRecord> recs = ReadAll(p, &error);
    ASSERT_LE(recs.size(), 30u);
    ASSERT_GE(recs.size(), damaged) << "flip at " << pos;
    for (std::size_t i = 0; i < damaged; ++i) {
      ASSERT_EQ(recs[i].data, s.in_order[i].bytes) << "flip at " << pos;
      ASSERT_EQ(recs[i].timestamp_us, s.in_order[i].timestamp_us);
    }
    if (static_cast<std::int64_t>(pos) < s.starts[damaged] + 4) {
      ASSERT_EQ(recs.size(), damaged);
      ASSERT_NE(error.find("no sync word at event " + std::to_string(damaged) +
                           " at byte " + std::to_string(s.starts[damaged])),
                std::string::npos)
          << error;
    }
  }
}

TEST_F(EventLogTest, NotALogIsReportedAtByteZero) {
  const fs::path p = File("text.lcmlog");
  std::ofstream(p) << "this is not an LCM log, it is a text file\n";
  std::string error;
  EXPECT_TRUE(ReadAll(p, &error).empty());
  EXPECT_EQ(error, p.string() +
                       ": no sync word at event 0 at byte 0 (found "
                       "0x74686973, expected 0xEDA1DA01): the log is corrupt "
                       "or not an LCM log");
  // An empty file is an empty log.
  std::ofstream(File("empty.lcmlog")).close();
  EXPECT_TRUE(ReadAll(File("empty.lcmlog"), &error).empty());
  EXPECT_EQ(error, "");
}

// ---- errors -----------------------------------------------------------------

TEST_F(EventLogTest, MissingOrUnopenableFilesThrowNamingThePath) {
  const std::string missing = File("no_such.lcmlog").string();
  try {
    LcmLogReader reader(missing);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "cannot open LCM log '" + missing +
                                         "' for reading: No such file or "
                                         "directory");
  }
  try {
    LcmLogReader reader(dir_.string());
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_TRUE(Matches(e.what(), "'" + dir_.string() + "'.*Is a directory"))
        << e.what();
  }
  const std::string no_dir = File("no_dir/x.lcmlog").string();
  try {
    LcmLogWriter writer(no_dir);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "cannot open LCM log '" + no_dir +
                                         "' for writing: No such file or "
                                         "directory");
  }
}

TEST_F(EventLogTest, WriteFailureThrowsNamingThePath) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  LcmLogWriter w("/dev/full");
  const std::vector<std::uint8_t> payload(1000, 0x5A);
  try {
    // More than stdio's buffer: the failure shows at a write or the flush.
    for (int i = 0; i < 100; ++i) {
      w.Write("FURROW_POSE", i, payload.data(), 1000);
    }
    w.Flush();
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_TRUE(
        Matches(e.what(), "LCM log '/dev/full': No space left on device"))
        << e.what();
    EXPECT_EQ(w.error(), e.what());
  }
  // The failure is final: stdio dropped what it had buffered, so a later
  // write, flush or close must not look like success.
  EXPECT_THROW(w.Write("FURROW_POSE", 100, payload.data(), 1),
               std::runtime_error);
  EXPECT_THROW(w.Flush(), std::runtime_error);
  try {
    w.Close();
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), w.error() + " (the log is incomplete)");
  }
  EXPECT_FALSE(w.is_open());
  EXPECT_NO_THROW(w.Close());
}

TEST_F(EventLogTest, InvalidWritesThrowAndWriteNothing) {
  const fs::path p = File("invalid.lcmlog");
  LcmLogWriter w(p.string());
  const std::uint8_t byte = 1;
  EXPECT_THROW(w.Write("", 0, &byte, 1), ArgumentError);
  EXPECT_NO_THROW(w.Write(std::string(63, 'C'), 0, &byte, 1));
  try {
    w.Write(std::string(64, 'C'), 0, &byte, 1);
    FAIL() << "expected ArgumentError";
  } catch (const ArgumentError& e) {
    EXPECT_TRUE(Matches(e.what(), "'" + p.string() +
                                      "'.* has 64 bytes; it "
                                      "must have 1 to 63"))
        << e.what();
  }
  EXPECT_THROW(w.Write("X", 0, &byte, -1), ArgumentError);
  EXPECT_THROW(w.Write("X", 0, nullptr, 1), ArgumentError);
  furrow_lcm::vision_t bad{};
  bad.count = 2;  // but no landmarks
  try {
    w.Write("FURROW_VISION", 0, bad);
    FAIL() << "expected ArgumentError";
  } catch (const ArgumentError& e) {
    EXPECT_TRUE(Matches(e.what(), "channel 'FURROW_VISION' cannot be encoded"))
        << e.what();
  }
  EXPECT_EQ(w.events_written(), 1);
  w.Close();
  try {
    w.Write("X", 0, &byte, 1);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "LCM log '" + p.string() +
                                         "' is closed: cannot write on "
                                         "channel 'X'");
  }
  std::string error;
  const std::vector<LogRecord> recs = ReadAll(p, &error);
  EXPECT_EQ(error, "");
  ASSERT_EQ(recs.size(), 1u);
  EXPECT_EQ(recs[0].channel, std::string(63, 'C'));
}

TEST_F(EventLogTest, MovedWriterAndReaderKeepTheirFile) {
  const Scenario s = MakeScenario(51, 10);
  const fs::path p = File("moved.lcmlog");
  LcmLogWriter a(p.string());
  WriteScenario(s, &a);
  LcmLogWriter b(std::move(a));
  EXPECT_TRUE(b.is_open());
  EXPECT_EQ(b.events_written(), 10);
  b.Close();
  LcmLogReader r1(p.string());
  LogRecord r;
  ASSERT_TRUE(r1.Next(&r));
  LcmLogReader r2(std::move(r1));
  ASSERT_TRUE(r2.Next(&r));
  EXPECT_EQ(r.event_number, 1);
  EXPECT_EQ(r.data, s.in_order[1].bytes);
}

// ---- allocation -------------------------------------------------------------

TEST_F(EventLogTest, NoHeapAllocationPerEventOnceWarm) {
  FURROW_SKIP_WITHOUT_ALLOCATION_COUNTING();
  const Scenario s = MakeScenario(61, 50);
  const fs::path p = File("alloc.lcmlog");
  {
    LcmLogWriter w(p.string());
    WriteScenario(s, &w);  // warm-up: the buffer grows to the largest
    const std::string pose_ch = "FURROW_POSE", vision_ch = "FURROW_VISION";
    const long before = g_allocs.load();
    for (int i = 0; i < 1000; ++i) {
      w.Write(pose_ch, 1'000'000 + i,
              s.poses[static_cast<std::size_t>(i % 10)]);
      w.Write(vision_ch, 1'000'000 + i,
              s.visions[static_cast<std::size_t>(i % 10)]);
    }
    EXPECT_EQ(g_allocs.load() - before, 0);
    w.Close();
  }
  LcmLogReader reader(p.string());
  LogRecord r;
  r.channel.reserve(kMaxLogWriteChannelBytes);
  r.data.reserve(4096);
  ASSERT_TRUE(reader.Next(&r));  // warm-up: stdio allocates its buffer
  const long before = g_allocs.load();
  int n = 1;
  while (reader.Next(&r)) ++n;
  EXPECT_EQ(g_allocs.load() - before, 0);
  EXPECT_EQ(n, 2050);
  EXPECT_FALSE(reader.failed());
}

}  // namespace
}  // namespace furrow
