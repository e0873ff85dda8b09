// The deployment check: a logged stream replayed into a controller gives the
// logged commands when the controller is the same, and names the first
// differences when it is not.

#include "furrow/deploy/replay.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "furrow/deploy/software_in_the_loop.h"
#include "furrow/io/scenario_loader.h"
#include "furrow/lcm/event_log.h"
#include "furrow/sim/scenario_runner.h"
#include "../temp_dir.h"

namespace furrow {
namespace {

class ReplayTest : public ::testing::Test {
 protected:
  void SetUp() override {
    sc_ = LoadScenario(std::string(FURROW_SOURCE_DIR) +
                       "/config/scenarios/mink_feeding.yaml")
              .scenario;
    sc_.sim.duration_ns = FromSeconds(25.0);
    log_ = Path("run.lcmlog");
    LcmLogWriter log(log_);
    std::unique_ptr<MissionTask> m = MakeInProcessMission(sc_);
    std::vector<ExtraObserver> extra;
    extra.push_back({"contract_stream", sc_.mission.control_period_ns,
                     std::make_unique<ContractStreamObserver>(nullptr, &log,
                                                              m.get())});
    RunScenario(sc_, std::move(extra), m.get());
    log.Close();
  }
  std::string Path(const std::string& name) const {
    return (dir_ / name).string();
  }
  // Copies the log, keeping the records `keep` accepts (and changing them).
  template <class Keep>
  std::string Filter(const std::string& name, Keep keep) const {
    const std::string out = Path(name);
    LcmLogReader in(log_);
    LcmLogWriter w(out);
    LogRecord r;
    long n = 0;
    while (in.Next(&r)) {
      if (keep(n++, &r)) {
        w.Write(r.channel, r.timestamp_us, r.data.data(),
                static_cast<int>(r.data.size()));
      }
    }
    w.Close();
    return out;
  }

  furrow_test::TempDir tmp_;
  std::filesystem::path dir_ = tmp_.path();
  Scenario sc_;
  std::string log_;
};

TEST_F(ReplayTest, TheSameControllerMakesTheSameDecisions) {
  const ReplayReport r = ReplayLog(log_, sc_.mission);
  EXPECT_TRUE(r.ticks_mode);
  EXPECT_TRUE(r.same()) << r.BriefReport();
  EXPECT_EQ(r.ticks, 501);  // t = 0, 0.05, ..., 25 s
  EXPECT_EQ(r.compared, 501);
  EXPECT_EQ(r.logged_commands, 501);
  EXPECT_GT(r.monitored_messages, 500);
  EXPECT_EQ(r.undecodable, 0);
}

TEST_F(ReplayTest, AChangedControllerIsCaughtAtItsFirstDifferentCommand) {
  MissionConfig changed = sc_.mission;
  changed.tracker.heading_gain *= 1.01;
  ReplayOptions o;
  o.max_differences = 3;
  const ReplayReport r = ReplayLog(log_, changed, o);
  EXPECT_FALSE(r.same());
  EXPECT_GT(r.differing, 10);
  ASSERT_EQ(r.differences.size(), 3u);
  EXPECT_EQ(r.differences[0].field, "steer_cmd_rad");
  EXPECT_NE(r.differences[0].logged, r.differences[0].replayed);
  // A tolerance larger than the differences accepts them.
  o.tolerance = 1.0;
  const ReplayReport loose = ReplayLog(log_, changed, o);
  EXPECT_EQ(loose.differing, 0) << loose.BriefReport();
  EXPECT_NE(r.BriefReport().find("steer_cmd_rad logged"), std::string::npos);
}

// The arm joint demands are compared like every other command field: a
// logged command with one changed is caught, naming the field.
TEST_F(ReplayTest, AChangedArmCommandIsCaughtByName) {
  const ContractChannels ch;
  long commands = 0;
  const std::string changed =
      Filter("arm.lcmlog", [&](long, LogRecord* r) {
        if (r->channel != ch.command) return true;
        furrow_lcm::command_t c{};
        EXPECT_EQ(c.decode(r->data.data(), 0,
                           static_cast<int>(r->data.size())),
                  static_cast<int>(r->data.size()));
        if (commands++ == 100) {
          c.arm_b_q2_cmd = 0.125;
          r->data.resize(static_cast<std::size_t>(c.getEncodedSize()));
          c.encode(r->data.data(), 0, static_cast<int>(r->data.size()));
        }
        return true;
      });
  const ReplayReport r = ReplayLog(changed, sc_.mission);
  EXPECT_FALSE(r.same());
  EXPECT_EQ(r.differing, 1) << r.BriefReport();
  ASSERT_EQ(r.differences.size(), 1u);
  EXPECT_EQ(r.differences[0].field, "arm_b_q2_cmd");
  EXPECT_EQ(r.differences[0].logged, 0.125);
  EXPECT_EQ(r.differences[0].replayed, 0.0);
}

TEST_F(ReplayTest, ADamagedLogIsUsedUpToTheDamageAndReported) {
  const std::string cut = Path("cut.lcmlog");
  std::filesystem::copy_file(log_, cut);
  std::filesystem::resize_file(cut, std::filesystem::file_size(log_) / 2 + 7);
  const ReplayReport r = ReplayLog(cut, sc_.mission);
  EXPECT_FALSE(r.log_complete);
  EXPECT_NE(r.log_error.find("cut.lcmlog"), std::string::npos) << r.log_error;
  EXPECT_FALSE(r.same());
  EXPECT_GT(r.compared, 100);
  EXPECT_EQ(r.differing, 0);
  // Damaged, nothing differs: incomplete rather than different, and the
  // report says how much was read and where the damage is.
  EXPECT_TRUE(r.damaged_without_difference());
  EXPECT_GT(r.damage_offset_bytes, 0);
  EXPECT_LE(r.damage_offset_bytes,
            static_cast<std::int64_t>(std::filesystem::file_size(cut)));
  EXPECT_NE(r.BriefReport().find(
                "compared only the part before the damage: " +
                std::to_string(r.records) + " events (" +
                std::to_string(r.ticks) + " ticks, " +
                std::to_string(r.compared) + " commands compared) before byte " +
                std::to_string(r.damage_offset_bytes)),
            std::string::npos)
      << r.BriefReport();
}

TEST_F(ReplayTest, AGarbageTailIsDamageAfterTheWholeLog) {
  const std::string tail = Path("tail.lcmlog");
  std::filesystem::copy_file(log_, tail);
  std::ofstream(tail, std::ios::app | std::ios::binary) << "not an event";
  const ReplayReport whole = ReplayLog(log_, sc_.mission);
  const ReplayReport r = ReplayLog(tail, sc_.mission);
  EXPECT_FALSE(r.log_complete);
  EXPECT_TRUE(r.damaged_without_difference());
  EXPECT_EQ(r.records, whole.records);
  EXPECT_EQ(r.compared, whole.compared);
  EXPECT_EQ(r.damage_offset_bytes,
            static_cast<std::int64_t>(std::filesystem::file_size(log_)));
  EXPECT_EQ(whole.damage_offset_bytes, -1);
  EXPECT_FALSE(whole.damaged_without_difference());
}

TEST_F(ReplayTest, AMissingLogThrowsNamingIt) {
  try {
    ReplayLog(Path("nope.lcmlog"), sc_.mission);
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("nope.lcmlog"), std::string::npos);
  }
}

// A free-running controller's log has no ticks: the replay steps at each
// logged command's instant on what was logged before it.
TEST_F(ReplayTest, ALogWithoutTicksIsReplayedAtTheCommandInstants) {
  const std::string no_ticks =
      Filter("no_ticks.lcmlog", [](long, LogRecord* r) {
        return r->channel != "FURROW_TICK";
      });
  const ReplayReport r = ReplayLog(no_ticks, sc_.mission);
  EXPECT_FALSE(r.ticks_mode);
  EXPECT_TRUE(r.same()) << r.BriefReport();
  EXPECT_EQ(r.compared, 501);
}

// Commands logged while the logged controller's watchdog held the vehicle
// are not compared (nor is the mission stepped there).
TEST_F(ReplayTest, CommandsUnderAWatchdogStopAreNotCompared) {
  long commands = 0;
  const std::string held = Path("held.lcmlog");
  {
    LcmLogReader in(log_);
    LcmLogWriter w(held);
    LogRecord r;
    while (in.Next(&r)) {
      if (r.channel == "FURROW_TICK") continue;
      if (r.channel == "FURROW_COMMAND" && ++commands == 491) {
        w.Write("FURROW_EVENT", r.timestamp_us,
                MakeEvent(0, "watchdog_stop", "", 0.0, 0));
      }
      if (r.channel == "FURROW_COMMAND" && commands >= 491) {
        furrow_lcm::command_t c{};
        ASSERT_TRUE(Decode(r, &c));
        c.speed_cmd_mps = 0.0;  // what a held controller sends
        w.Write(r.channel, r.timestamp_us, c);
        continue;
      }
      w.Write(r.channel, r.timestamp_us, r.data.data(),
              static_cast<int>(r.data.size()));
    }
    w.Close();
  }
  const ReplayReport r = ReplayLog(held, sc_.mission);
  EXPECT_EQ(r.skipped_watchdog, 11);  // commands 491 to 501
  EXPECT_EQ(r.compared, 490);
  EXPECT_TRUE(r.same()) << r.BriefReport();
}

}  // namespace
}  // namespace furrow
