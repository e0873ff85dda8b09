// LCM: a published state comes back over memq:// and decodes to the same
// values.
#include "furrow/lcm/lcm_bridge.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

namespace furrow {
namespace {

TEST(LcmBridgeTest, StateRoundTripsOverMemq) {
  LcmBridge bridge("memq://");
  std::vector<furrow_lcm::vehicle_state_t> got;
  bridge.Subscribe(kStateChannel,
                   [&got](const furrow_lcm::vehicle_state_t& m) { got.push_back(m); });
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

// End to end: `furrow run --lcm file://...` writes an LCM log of the state at
// the requested rate; every event decodes, in time order, on FURROW_STATE.
#include <lcm/lcm-cpp.hpp>

#include <cstdlib>
#include <filesystem>

namespace furrow {
namespace {

TEST(LcmBridgeTest, CliPublishesStateToAnLcmLog) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "furrow_lcm_log_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string log = (dir / "state.lcmlog").string();
  const std::string cmd =
      std::string(FURROW_CLI) + " run " FURROW_SOURCE_DIR
      "/config/scenarios/lego_tractor.yaml --duration 10 --quiet --out " +
      (dir / "out").string() + " --lcm-rate 10 --lcm 'file://" + log +
      "?mode=w'";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;

  ::lcm::LogFile file(log, "r");
  ASSERT_TRUE(file.good());
  long n = 0;
  std::int64_t last_utime = -1;
  double last_x = -1.0;
  while (const ::lcm::LogEvent* ev = file.readNextEvent()) {
    ASSERT_EQ(ev->channel, std::string(kStateChannel));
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
  EXPECT_EQ(n, 101);  // t = 0, 0.1, ..., 10 s
  EXPECT_NEAR(last_x, 10.0 * 0.2, 0.05);  // 0.2 m/s for 10 s, less the lag
  fs::remove_all(dir);
}

}  // namespace
}  // namespace furrow
