// The wire form of run requests and outcomes: every field survives the
// trip bit for bit (NaN payloads, -0, infinities, empty and binary
// strings), and damaged bytes are refused with the field named.

#include "furrow/dse/run_codec.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace furrow {
namespace {

using ::testing::HasSubstr;

std::uint64_t Bits(double x) {
  std::uint64_t b = 0;
  std::memcpy(&b, &x, sizeof(b));
  return b;
}

double FromBits(std::uint64_t b) {
  double x = 0.0;
  std::memcpy(&x, &b, sizeof(x));
  return x;
}

RunRequest SampleRequest() {
  RunRequest r;
  r.run_id = 1234567890123L;
  r.candidate = 42;
  r.instance = 7;
  r.evaluation = 3;
  ParameterValue a;
  a.label = "0.30000000000000004";
  a.number = 0.1 + 0.2;
  a.numeric = true;
  a.settings = {{"controller.cruise_speed_mps", "0.30000000000000004", "study.yaml:12"}};
  ParameterValue b;
  b.label = "Pre-calibration";
  b.number = std::numeric_limits<double>::quiet_NaN();
  b.numeric = false;
  b.settings = {{"controller.localization.radius_mode", "precalibration", "s.yaml:3"},
                {"a.b", std::string("with\0nul", 8), ""}};
  r.design = {a, b, ParameterValue{}};
  r.seed = 0xfedcba9876543210ull;
  r.settings = a.settings;
  r.settings.insert(r.settings.end(), b.settings.begin(), b.settings.end());
  r.key = std::string("0.3\x1f" "Pre\x1f\x1e" "0.55\x1f\x1e" "17");
  return r;
}

TEST(RunCodec, ARequestSurvivesTheTripFieldForField) {
  const RunRequest r = SampleRequest();
  const RunRequest d = DecodeRunRequest(EncodeRunRequest(r));
  EXPECT_EQ(d.run_id, r.run_id);
  EXPECT_EQ(d.candidate, r.candidate);
  EXPECT_EQ(d.instance, r.instance);
  EXPECT_EQ(d.evaluation, r.evaluation);
  ASSERT_EQ(d.design.size(), r.design.size());
  for (std::size_t i = 0; i < r.design.size(); ++i) {
    EXPECT_EQ(d.design[i].label, r.design[i].label);
    EXPECT_EQ(Bits(d.design[i].number), Bits(r.design[i].number));
    EXPECT_EQ(d.design[i].numeric, r.design[i].numeric);
    ASSERT_EQ(d.design[i].settings.size(), r.design[i].settings.size());
    for (std::size_t k = 0; k < r.design[i].settings.size(); ++k) {
      EXPECT_EQ(d.design[i].settings[k].path, r.design[i].settings[k].path);
      EXPECT_EQ(d.design[i].settings[k].yaml, r.design[i].settings[k].yaml);
      EXPECT_EQ(d.design[i].settings[k].origin, r.design[i].settings[k].origin);
    }
  }
  EXPECT_EQ(d.seed, r.seed);
  ASSERT_EQ(d.settings.size(), r.settings.size());
  EXPECT_EQ(d.settings[2].yaml, std::string("with\0nul", 8));
  EXPECT_EQ(d.key, r.key);
  // Encoding is a function of the fields: the same bytes again.
  EXPECT_EQ(EncodeRunRequest(d), EncodeRunRequest(r));
}

TEST(RunCodec, AnOutcomeSurvivesBitForBit) {
  RunOutcome o;
  o.status = "failed";
  o.message = "CVODE: at t = 12.5 s, mxstep steps taken";
  const double nan_payload = FromBits(0x7ff8000000001234ull);
  o.metrics = {{"xte_max_m", 0.1 + 0.2},
               {"b_suc", -0.0},
               {"loc_error_max_m", std::numeric_limits<double>::infinity()},
               {"nan_metric", nan_payload},
               {"tiny", std::numeric_limits<double>::denorm_min()}};
  o.wall_time_s = 0.0123;
  for (int i = 0; i < 1000; ++i) o.path.emplace_back(std::sin(i * 0.1), i / 3.0);
  o.scene = "{\"vehicle\": [1, 2]}";
  const RunOutcome d = DecodeRunOutcome(EncodeRunOutcome(o));
  EXPECT_EQ(d.status, o.status);
  EXPECT_EQ(d.message, o.message);
  ASSERT_EQ(d.metrics.size(), o.metrics.size());
  for (const auto& [k, v] : o.metrics) {
    ASSERT_EQ(d.metrics.count(k), 1u) << k;
    EXPECT_EQ(Bits(d.metrics.at(k)), Bits(v)) << k;
  }
  EXPECT_EQ(Bits(d.wall_time_s), Bits(o.wall_time_s));
  ASSERT_EQ(d.path.size(), o.path.size());
  for (std::size_t i = 0; i < o.path.size(); ++i) {
    EXPECT_EQ(Bits(d.path[i].first), Bits(o.path[i].first));
    EXPECT_EQ(Bits(d.path[i].second), Bits(o.path[i].second));
  }
  EXPECT_EQ(d.scene, o.scene);
}

TEST(RunCodec, AnEmptyOutcomeAndRequestRoundTrip) {
  const RunOutcome o = DecodeRunOutcome(EncodeRunOutcome(RunOutcome{}));
  EXPECT_EQ(o.status, "ok");
  EXPECT_TRUE(o.metrics.empty());
  EXPECT_TRUE(o.path.empty());
  const RunRequest r = DecodeRunRequest(EncodeRunRequest(RunRequest{}));
  EXPECT_TRUE(r.design.empty());
  EXPECT_EQ(r.seed, 1u);
}

TEST(RunCodec, EveryTruncationIsRefusedNamingTheField) {
  const std::string bytes = EncodeRunRequest(SampleRequest());
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    try {
      DecodeRunRequest(bytes.substr(0, n));
      ADD_FAILURE() << "a request cut to " << n << " bytes was accepted";
    } catch (const std::runtime_error& e) {
      EXPECT_THAT(e.what(), HasSubstr("malformed run request message at byte"));
    }
  }
  EXPECT_THROW(DecodeRunRequest(bytes + "x"), std::runtime_error);
}

TEST(RunCodec, AHugeCountOrLengthIsRefusedNotAllocated) {
  RunOutcome o;
  o.path = {{1.0, 2.0}};
  std::string bytes = EncodeRunOutcome(o);
  // The path count sits after magic, status, message, metric count and
  // wall time: 8 + (8 + 2) + 8 + 8 + 8 bytes. Make it 2^62.
  const std::size_t at = 8 + 10 + 8 + 8 + 8;
  for (int i = 0; i < 8; ++i) bytes[at + i] = i == 7 ? '\x40' : '\0';
  try {
    DecodeRunOutcome(bytes);
    FAIL() << "accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("(path): its count runs past the end"));
  }
}

TEST(RunCodec, ARequestIsNotReadAsAnOutcome) {
  try {
    DecodeRunOutcome(EncodeRunRequest(SampleRequest()));
    FAIL() << "accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("(magic)"));
  }
}

}  // namespace
}  // namespace furrow
