// The deployable controller node and the simulator's side of software in the
// loop, over LCM's in-process provider (memq://): one bridge carries both
// sides, so the lockstep exchange runs in one thread, deterministically.

#include "furrow/deploy/controller_node.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <algorithm>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "../lcm/contract_test_values.h"
#include "../temp_dir.h"
#include "furrow/deploy/replay.h"
#include "furrow/deploy/software_in_the_loop.h"
#include "furrow/io/scenario_loader.h"
#include "furrow/lcm/event_log.h"
#include "furrow/lcm/lcm_bridge.h"
#include "furrow/sim/scenario_runner.h"

namespace furrow {
namespace {

std::string ScenarioPath(const std::string& name) {
  return std::string(FURROW_SOURCE_DIR) + "/config/scenarios/" + name;
}

Scenario LoadShort(const std::string& name, double duration_s) {
  Scenario sc = LoadScenario(ScenarioPath(name)).scenario;
  sc.sim.duration_ns = FromSeconds(duration_s);
  return sc;
}

// Bitwise equality of two traces (TraceRow holds 8-byte fields only).
void ExpectSameTrace(const std::vector<TraceRow>& a,
                     const std::vector<TraceRow>& b) {
  ASSERT_EQ(a.size(), b.size());
  static_assert(sizeof(TraceRow) % 8 == 0);
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(std::memcmp(&a[i], &b[i], sizeof(TraceRow)), 0)
        << "row " << i << " at t = " << a[i].t_s << " s: x " << a[i].x_m
        << " vs " << b[i].x_m << ", steer cmd " << a[i].steer_cmd_rad << " vs "
        << b[i].steer_cmd_rad;
  }
}

// The scenario run with its controller behind LCM (a lockstep node on the
// same memq bridge) against the in-process run.
struct SilRun {
  ScenarioResult result;
  RemoteMissionStats remote;
  ControllerNodeStats node;
};

SilRun RunLockstep(const Scenario& sc, LcmLogWriter* log = nullptr) {
  LcmBridge bridge("memq://");
  ControllerNodeOptions no;
  no.lockstep = true;
  no.watchdog_max_age_s = 0.0;  // furrow-controller --lockstep's default
  ControllerNode node(&bridge, nullptr, sc.mission, no);
  RemoteMissionOptions ro;
  ro.lockstep = true;
  ro.expect_estimate = sc.mission.kind == ControllerKind::kEkfHeadingError;
  ro.timeout_s = 5.0;
  auto remote = std::make_unique<RemoteMission>(&bridge, log, ro);
  const RemoteMission* r = remote.get();
  SilRun out;
  out.result = RunScenario(sc, {}, remote.get());
  EXPECT_FALSE(r->timed_out()) << r->message();
  out.remote = r->stats();
  out.node = node.stats();
  return out;
}

TEST(SoftwareInTheLoopTest, LockstepTraceEqualsInProcessForMethodOne) {
  const Scenario sc = LoadShort("lego_tractor.yaml", 40.0);
  const ScenarioResult in_process = RunScenario(sc);
  const SilRun sil = RunLockstep(sc);
  ExpectSameTrace(sil.result.trace, in_process.trace);
  EXPECT_EQ(sil.result.run.status, in_process.run.status);
  EXPECT_EQ(sil.result.xte.max_abs_m, in_process.xte.max_abs_m);
  EXPECT_GT(sil.remote.ticks, 700);  // 40 s at 0.05 s
  EXPECT_EQ(sil.remote.commands, sil.remote.ticks);
  EXPECT_EQ(sil.node.mission_steps, sil.remote.ticks);
  EXPECT_EQ(sil.remote.resends, 0);
}

// A pose sensor at 1 Hz: most ticks carry no monitored message at all, and
// the controller still steps as the in-process one does.
TEST(SoftwareInTheLoopTest, LockstepTraceEqualsInProcessWithASlowSensor) {
  Scenario sc = LoadShort("lego_tractor.yaml", 20.0);
  sc.sensors.pose.period_ns = kNsPerSec;
  const ScenarioResult in_process = RunScenario(sc);
  const SilRun sil = RunLockstep(sc);
  ExpectSameTrace(sil.result.trace, in_process.trace);
  EXPECT_LT(sil.remote.monitored_messages, 30);  // one pose a second
  EXPECT_EQ(sil.node.watchdog_stops, 0);
}

TEST(SoftwareInTheLoopTest, LockstepTraceEqualsInProcessForRouteTrackers) {
  const Scenario sc = LoadShort("lego_coverage.yaml", 30.0);
  const ScenarioResult in_process = RunScenario(sc);
  const SilRun sil = RunLockstep(sc);
  ExpectSameTrace(sil.result.trace, in_process.trace);
  EXPECT_EQ(sil.result.coverage.worked_area_m2,
            in_process.coverage.worked_area_m2);
}

// The EKF, tag readers, vision and the feeding sequence: the metrics that
// come from the controller's report (localisation, wheel radius, feeding)
// are the same too, and so is route completion.
// Feeding arms behind LCM: the deployed controller reads the arm encoders
// (arm_t) and sends the joint demands (command_t), and the run is the
// in-process one bit for bit: the trace, the true joint positions, where
// every portion landed and the collision checks.
TEST(SoftwareInTheLoopTest, LockstepArmFeedingRunEqualsInProcess) {
  const Scenario sc = LoadScenario(ScenarioPath("mink_feeding_arms.yaml")).scenario;
  const ScenarioResult in_process = RunScenario(sc);
  const SilRun sil = RunLockstep(sc);
  const ScenarioResult& r = sil.result;
  ExpectSameTrace(r.trace, in_process.trace);
  ASSERT_EQ(r.collision_trace.size(), in_process.collision_trace.size());
  double lift = 0.0;
  for (std::size_t k = 0; k < r.collision_trace.size(); ++k) {
    ASSERT_EQ(std::memcmp(r.collision_trace[k].arm_q.data(),
                          in_process.collision_trace[k].arm_q.data(), 4 * sizeof(double)),
              0)
        << "row " << k;
    lift = std::max(lift, r.collision_trace[k].arm_q[0]);
  }
  EXPECT_GT(lift, 0.5);  // the arms did deploy
  ASSERT_TRUE(r.has_feeding);
  EXPECT_EQ(r.feeding.b_tot, 40);
  EXPECT_EQ(r.feeding.b_suc, in_process.feeding.b_suc);
  EXPECT_EQ(r.feeding.landing_error_m.size(), in_process.feeding.landing_error_m.size());
  for (std::size_t i = 0; i < r.feeding.landing_error_m.size(); ++i) {
    EXPECT_EQ(std::memcmp(&r.feeding.landing_error_m[i], &in_process.feeding.landing_error_m[i],
                          sizeof(double)),
              0)
        << "portion " << i;
  }
  EXPECT_EQ(r.collision.contacts, in_process.collision.contacts);
  EXPECT_EQ(r.collision.min_clearance_m, in_process.collision.min_clearance_m);
}

TEST(SoftwareInTheLoopTest, LockstepFeedingRunEqualsInProcessInEveryMetric) {
  const Scenario sc = LoadScenario(ScenarioPath("mink_feeding.yaml")).scenario;
  const ScenarioResult in_process = RunScenario(sc);
  const SilRun sil = RunLockstep(sc);
  const ScenarioResult& r = sil.result;
  ExpectSameTrace(r.trace, in_process.trace);
  EXPECT_EQ(r.route_complete, in_process.route_complete);
  ASSERT_TRUE(r.has_feeding);
  EXPECT_EQ(r.feeding.b_suc, in_process.feeding.b_suc);
  EXPECT_EQ(r.feeding.landed_kg, in_process.feeding.landed_kg);
  EXPECT_EQ(r.feeding.max_placement_error_m,
            in_process.feeding.max_placement_error_m);
  ASSERT_TRUE(r.has_localization);
  EXPECT_EQ(r.localization.rms_m, in_process.localization.rms_m);
  EXPECT_EQ(r.localization.ekf.landmark_updates,
            in_process.localization.ekf.landmark_updates);
  EXPECT_EQ(r.localization.ekf.tag_updates,
            in_process.localization.ekf.tag_updates);
  EXPECT_GT(r.localization.ekf.landmark_updates, 0);
  ASSERT_TRUE(r.has_wheel_radius);
  EXPECT_EQ(r.wheel_radius.rms_error_m, in_process.wheel_radius.rms_error_m);
  EXPECT_EQ(r.warnings.size(), in_process.warnings.size());
  EXPECT_GT(in_process.feeding.b_suc, 0);
  EXPECT_EQ(sil.node.decode_failures, 0);
}

// An in-process run's contract stream, logged, and the lockstep run's log
// are the same bytes: the stream is a function of the run alone.
TEST(SoftwareInTheLoopTest, InProcessAndLockstepLogsAreIdentical) {
  const Scenario sc = LoadShort("mink_dual_tag.yaml", 20.0);
  const furrow_test::TempDir tmp;
  const std::filesystem::path& dir = tmp.path();
  const std::string a = (dir / "in_process.lcmlog").string();
  const std::string b = (dir / "lockstep.lcmlog").string();
  {
    LcmLogWriter log(a);
    std::unique_ptr<MissionTask> m = MakeInProcessMission(sc);
    std::vector<ExtraObserver> extra;
    extra.push_back({"contract_stream", sc.mission.control_period_ns,
                     std::make_unique<ContractStreamObserver>(nullptr, &log,
                                                              m.get())});
    RunScenario(sc, std::move(extra), m.get());
    log.Close();
  }
  {
    LcmLogWriter log(b);
    RunLockstep(sc, &log);
    log.Close();
  }
  const auto size = std::filesystem::file_size(a);
  EXPECT_GT(size, 10000u);
  EXPECT_EQ(size, std::filesystem::file_size(b));
  LcmLogReader ra(a), rb(b);
  LogRecord x, y;
  long n = 0;
  while (ra.Next(&x)) {
    ASSERT_TRUE(rb.Next(&y)) << "lockstep log ends at event " << n;
    ASSERT_EQ(x.channel, y.channel) << "event " << n;
    ASSERT_EQ(x.timestamp_us, y.timestamp_us) << "event " << n;
    ASSERT_EQ(x.data, y.data) << "event " << n << " on " << x.channel;
    ++n;
  }
  EXPECT_FALSE(rb.Next(&y));
  EXPECT_GT(n, 1000);

  // And it replays to the same decisions.
  const ReplayReport rep = ReplayLog(a, sc.mission);
  EXPECT_TRUE(rep.same()) << rep.BriefReport();
  EXPECT_EQ(rep.compared, rep.ticks);
  EXPECT_GT(rep.ticks, 300);
}

TEST(SoftwareInTheLoopTest, AMissingControllerTimesOutAndTheRunKeepsItsTrace) {
  Scenario sc = LoadShort("lego_tractor.yaml", 10.0);
  LcmBridge bridge("memq://");
  RemoteMissionOptions ro;
  ro.first_timeout_s = 0.2;
  ro.timeout_s = 0.2;
  ro.resend_s = 0.05;
  auto remote = std::make_unique<RemoteMission>(&bridge, nullptr, ro);
  const RemoteMission* r = remote.get();
  const ScenarioResult res = RunScenario(sc, {}, remote.get());
  EXPECT_TRUE(r->timed_out());
  EXPECT_NE(r->message().find("did not answer control tick 0"),
            std::string::npos)
      << r->message();
  EXPECT_NE(r->message().find("FURROW_COMMAND"), std::string::npos);
  EXPECT_GE(r->stats().resends, 2);  // 0.2 s at 0.05 s
  // The run stopped at the first instant, failed, with what it had
  // recorded.
  EXPECT_EQ(res.run.end_time_ns, 0);
  EXPECT_EQ(res.run.status, RunStatus::kFailed);
  EXPECT_EQ(res.run.message, r->message());
  EXPECT_FALSE(res.route_complete);
  EXPECT_FALSE(res.trace.empty());
  EXPECT_NE(r->message().find("none received yet"), std::string::npos);
}

TEST(SoftwareInTheLoopTest, RemoteOptionsAreChecked) {
  RemoteMissionOptions o;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why));
  o.timeout_s = 0.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("timeout_s = 0"), std::string::npos) << why;
  LcmBridge bridge("memq://");
  EXPECT_THROW(RemoteMission(&bridge, nullptr, o), ArgumentError);
}

// ---- the node alone ---------------------------------------------------------

// Drives a lockstep node by hand: pose messages and ticks on memq.
class NodeHarness {
 public:
  explicit NodeHarness(double watchdog_s,
                       const std::string& scenario = "lego_tractor.yaml")
      : bridge_("memq://") {
    const Scenario sc = LoadShort(scenario, 10.0);
    ControllerNodeOptions o;
    o.lockstep = true;
    o.watchdog_max_age_s = watchdog_s;
    node_ = std::make_unique<ControllerNode>(&bridge_, nullptr,
                                             sc.mission, o);
    bridge_.Subscribe<furrow_lcm::command_t>(
        "FURROW_COMMAND",
        [this](const furrow_lcm::command_t& c) { commands.push_back(c); });
    bridge_.Subscribe<furrow_lcm::estimator_state_t>(
        "FURROW_ESTIMATE",
        [this](const furrow_lcm::estimator_state_t& e) {
          estimates.push_back(e);
        });
    bridge_.Subscribe<furrow_lcm::event_t>(
        "FURROW_EVENT",
        [this](const furrow_lcm::event_t& e) { events.push_back(e); });
  }
  // One control instant: the pose (if `with_input`) and the tick.
  void Tick(TimeNs t, bool with_input, double x_m = -1.0) {
    if (with_input) {
      PoseMeasurement p;
      p.stamp_ns = t;
      p.valid = true;
      p.x_m = x_m >= 0.0 ? x_m : 0.01 * ToSeconds(t);
      bridge_.Publish("FURROW_POSE", ToMessage(p, t));
    }
    bridge_.Publish("FURROW_TICK", MakeControlTick(tick_++, t));
    bridge_.HandlePending();
  }
  void NewRun() {
    bridge_.Publish("FURROW_TICK", MakeControlTick(kNewRunTick, 0));
    bridge_.HandlePending();
    tick_ = 0;
  }
  std::vector<furrow_lcm::estimator_state_t> estimates;
  LcmBridge& bridge() { return bridge_; }
  ControllerNode& node() { return *node_; }
  std::vector<furrow_lcm::command_t> commands;
  std::vector<furrow_lcm::event_t> events;

 private:
  LcmBridge bridge_;
  std::unique_ptr<ControllerNode> node_;
  long tick_ = 0;
};

TEST(ControllerNodeTest, WatchdogStopsWhenInputStopsAndResumesAfter) {
  NodeHarness h(0.5);
  const TimeNs dt = FromSeconds(0.05);
  TimeNs t = 0;
  for (int k = 0; k < 20; ++k, t += dt) h.Tick(t, true);   // 0 - 0.95 s
  for (int k = 0; k < 20; ++k, t += dt) h.Tick(t, false);  // 1.0 - 1.95 s
  for (int k = 0; k < 20; ++k, t += dt) h.Tick(t, true);   // 2.0 - 2.95 s
  ASSERT_EQ(h.commands.size(), 60u);
  // Input fresh: the tracker drives.
  EXPECT_GT(h.commands[19].speed_cmd_mps, 0.0);
  // The newest input is from 0.95 s: at 1.45 s its age is 0.5 s (not over
  // the limit), from 1.50 s on it is over: safe stop.
  EXPECT_GT(h.commands[29].speed_cmd_mps, 0.0);
  for (int k = 30; k < 40; ++k) {
    EXPECT_EQ(h.commands[k].speed_cmd_mps, 0.0) << "tick " << k;
    EXPECT_EQ(h.commands[k].dispense_rate_kgps, 0.0);
    EXPECT_EQ(h.commands[k].steer_cmd_rad, h.commands[29].steer_cmd_rad);
  }
  // Input back at 2.0 s: control resumes at once.
  EXPECT_GT(h.commands[40].speed_cmd_mps, 0.0);
  ASSERT_EQ(h.events.size(), 2u);
  EXPECT_EQ(h.events[0].kind, "watchdog_stop");
  EXPECT_EQ(h.events[0].t_ns, FromSeconds(1.5));
  EXPECT_NEAR(h.events[0].value, 0.55, 1e-9);
  EXPECT_NE(h.events[0].text.find("limit 0.500 s"), std::string::npos)
      << h.events[0].text;
  EXPECT_EQ(h.events[1].kind, "watchdog_resume");
  EXPECT_EQ(h.events[1].t_ns, FromSeconds(2.0));
  EXPECT_EQ(h.node().stats().watchdog_stops, 1);
  EXPECT_EQ(h.node().stats().watchdog_resumes, 1);
  EXPECT_EQ(h.node().stats().mission_steps, 50);
}

// A stopped EKF controller still answers with its estimate, so a lockstep
// simulator waiting for both is not left waiting.
TEST(ControllerNodeTest, AStoppedEkfControllerStillSendsItsEstimate) {
  NodeHarness h(0.5, "mink_feeding.yaml");
  h.Tick(0, false);
  h.Tick(FromSeconds(0.05), false);
  ASSERT_EQ(h.commands.size(), 2u);
  ASSERT_EQ(h.estimates.size(), 2u);
  EXPECT_EQ(h.estimates[1].t_ns, FromSeconds(0.05));
  EXPECT_EQ(h.commands[1].speed_cmd_mps, 0.0);
  EXPECT_EQ(h.node().stats().mission_steps, 0);
}

// After a stop the route tracker's speed ramps up again from 0 (at most
// max_accel x period per step), not straight back to the cruise speed.
TEST(ControllerNodeTest, AfterAStopTheSpeedRampsUpAgain) {
  NodeHarness h(0.3, "lego_coverage.yaml");
  const Scenario sc = LoadShort("lego_coverage.yaml", 10.0);
  const double step = sc.mission.max_accel_mps2 * DurationSeconds(sc.mission.control_period_ns);
  const TimeNs dt = sc.mission.control_period_ns;
  TimeNs t = 0;
  const Vec2 start = sc.mission.route_elements.front().start;
  auto pose_tick = [&](bool input) { h.Tick(t, input, start.x()); t += dt; };
  for (int k = 0; k < 60; ++k) pose_tick(true);  // 3 s: at cruise
  const double cruise = h.commands.back().speed_cmd_mps;
  ASSERT_NEAR(cruise, sc.mission.tracker.cruise_speed_mps, 1e-12);
  for (int k = 0; k < 20; ++k) pose_tick(false);  // 1 s gap: stopped
  EXPECT_EQ(h.commands.back().speed_cmd_mps, 0.0);
  pose_tick(true);
  EXPECT_NEAR(h.commands.back().speed_cmd_mps, step, 1e-12);
  pose_tick(true);
  EXPECT_NEAR(h.commands.back().speed_cmd_mps, 2 * step, 1e-12);
}

// Tick -1 starts a new run: the next tick 0 is stepped on a fresh mission
// instead of being ignored as old.
TEST(ControllerNodeTest, ANewRunStartsAfreshOnTheSameNode) {
  NodeHarness h(0.0);
  const TimeNs dt = FromSeconds(0.05);
  for (int k = 0; k < 10; ++k) h.Tick(k * dt, true);
  const std::vector<furrow_lcm::command_t> first = h.commands;
  h.commands.clear();
  h.NewRun();
  for (int k = 0; k < 10; ++k) h.Tick(k * dt, true);
  ASSERT_EQ(h.commands.size(), 10u);
  for (int k = 0; k < 10; ++k) {
    EXPECT_EQ(h.commands[k].tick, k);
    EXPECT_EQ(h.commands[k].speed_cmd_mps, first[k].speed_cmd_mps);
    EXPECT_EQ(h.commands[k].steer_cmd_rad, first[k].steer_cmd_rad);
  }
  EXPECT_EQ(h.node().stats().runs, 1);
  EXPECT_EQ(h.node().stats().mission_steps, 20);
}

TEST(ControllerNodeTest, WithoutAnyInputItHoldsTheVehicleStopped) {
  NodeHarness h(0.5);
  h.Tick(0, false);
  h.Tick(FromSeconds(0.05), false);
  ASSERT_EQ(h.commands.size(), 2u);
  EXPECT_EQ(h.commands[0].speed_cmd_mps, 0.0);
  ASSERT_EQ(h.events.size(), 1u);  // announced once
  EXPECT_EQ(h.events[0].kind, "watchdog_stop");
  EXPECT_EQ(h.node().stats().mission_steps, 0);
}

// The arm joint encoders (arm_t on FURROW_ARM) are a monitored part like
// the others: the node's Monitored holds them bit for bit, and they count
// as fresh input for the watchdog.
TEST(ControllerNodeTest, ArmEncodersReachTheNodesMonitoredExactly) {
  NodeHarness h(0.5);
  lcm_test::Values v(4242);
  for (int k = 0; k < 5; ++k) {
    const TimeNs t = k * FromSeconds(0.05);
    ArmMeasurement arm = lcm_test::RandomArm(v);
    arm.stamp_ns = t;
    h.bridge().Publish("FURROW_ARM", ToMessage(arm, t));
    h.Tick(t, false);
    EXPECT_TRUE(SameFields<furrow_lcm::arm_t>(h.node().monitored().arm, arm))
        << "tick " << k;
  }
  ASSERT_EQ(h.commands.size(), 5u);
  EXPECT_TRUE(h.events.empty());  // never stale: no watchdog stop
  EXPECT_EQ(h.node().stats().mission_steps, 5);
  EXPECT_EQ(h.bridge().decode_failures(), 0);
}

// The safe stop zeroes what moves the vehicle or the fodder and holds the
// steer and the arm joint demands (position demands: held, an arm stays
// where it is).
TEST(ControllerNodeTest, TheSafeStopHoldsTheSteerAndTheArms) {
  Controlled c{0.4, 0.1, 0.3, 0.5, 0.02, 7.0, 0.25, -0.5, 1.0, -0.0};
  ApplySafeStop(&c);
  EXPECT_EQ(c.speed_cmd_mps, 0.0);
  EXPECT_EQ(c.left_speed_cmd_mps, 0.0);
  EXPECT_EQ(c.right_speed_cmd_mps, 0.0);
  EXPECT_EQ(c.dispense_rate_kgps, 0.0);
  EXPECT_EQ(c.drive_torque_cmd_nm, 0.0);
  EXPECT_EQ(c.steer_cmd_rad, 0.1);
  EXPECT_EQ(c.arm_a_q1_cmd, 0.25);
  EXPECT_EQ(c.arm_a_q2_cmd, -0.5);
  EXPECT_EQ(c.arm_b_q1_cmd, 1.0);
  EXPECT_TRUE(std::signbit(c.arm_b_q2_cmd));
}

TEST(ControllerNodeTest, MalformedAndForeignMessagesAreCountedAndIgnored) {
  NodeHarness h(0.0);
  h.Tick(0, true);
  const Monitored before = h.node().monitored();
  // Garbage bytes, a truncated pose and a GNSS fix on the pose channel.
  const std::uint8_t garbage[] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};
  h.bridge().PublishRaw("FURROW_POSE", garbage, sizeof garbage);
  const std::vector<std::uint8_t> bytes =
      lcm_test::Encode(ToMessage(before.pose, 0));
  h.bridge().PublishRaw("FURROW_POSE", bytes.data(),
                        static_cast<int>(bytes.size()) - 3);
  h.bridge().Publish("FURROW_POSE", ToMessage(GnssMeasurement{}, 0));
  h.bridge().PublishRaw("FURROW_TICK", garbage, 0);
  h.bridge().HandlePending();
  EXPECT_EQ(h.bridge().decode_failures("FURROW_POSE"), 3);
  EXPECT_EQ(h.bridge().decode_failures("FURROW_TICK"), 1);
  EXPECT_TRUE(SameBits(h.node().monitored(), before));
  // Still working: the next instant is answered.
  h.Tick(FromSeconds(0.05), true);
  ASSERT_EQ(h.commands.size(), 2u);
  EXPECT_EQ(h.commands[1].tick, 1);
  EXPECT_EQ(h.node().monitored().pose.stamp_ns, FromSeconds(0.05));
}

TEST(ControllerNodeTest, ARepeatedTickIsAnsweredAgainWithoutASecondStep) {
  NodeHarness h(0.0);
  h.Tick(0, true);
  h.Tick(FromSeconds(0.05), true);
  h.bridge().Publish("FURROW_TICK", MakeControlTick(1, FromSeconds(0.05)));
  h.bridge().Publish("FURROW_TICK", MakeControlTick(0, 0));  // older: ignored
  h.bridge().HandlePending();
  ASSERT_EQ(h.commands.size(), 3u);
  EXPECT_EQ(h.commands[2].tick, 1);
  EXPECT_EQ(h.commands[2].speed_cmd_mps, h.commands[1].speed_cmd_mps);
  EXPECT_EQ(h.commands[2].steer_cmd_rad, h.commands[1].steer_cmd_rad);
  EXPECT_EQ(h.node().stats().mission_steps, 2);
  EXPECT_EQ(h.node().stats().repeated_ticks, 2);
}

TEST(ControllerNodeTest, OptionsAreChecked) {
  ControllerNodeOptions o;
  std::string why;
  o.control_period_s = -1.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("control_period_s = -1"), std::string::npos) << why;
  o.control_period_s = 0.05;
  o.watchdog_max_age_s = std::nan("");
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("watchdog_max_age_s"), std::string::npos) << why;
}

TEST(ControllerNodeTest, PlaybackIsNotAMissionController) {
  MissionConfig c;
  c.kind = ControllerKind::kPlayback;
  try {
    MissionController m(c);
    FAIL() << "expected ArgumentError";
  } catch (const ArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("playback"), std::string::npos);
  }
}

}  // namespace
}  // namespace furrow
