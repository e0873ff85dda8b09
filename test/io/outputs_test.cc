// The run output writers on a small hand-made ScenarioResult: trace.csv's
// exact header and rows (17 significant digits, so every double reads back
// bit for bit), and summary.json holding the documented fields, at their
// paths and of their types, with the values put in. summary.json is read
// both with nlohmann-json and with Python's json module, an independent
// reader, so that it is valid JSON whatever the names hold: quotes,
// backslashes, control characters.
#include "furrow/io/outputs.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "../file_text.h"
#include "../json_file.h"
#include "../temp_dir.h"
#include "furrow/control/mission_controller.h"

namespace furrow {
namespace {

using furrow_test::Lines;
using furrow_test::ReadFile;
using furrow_test::ReadJson;
using furrow_test::TempDir;

// The columns documented for trace.csv, written out here.
constexpr const char* kExpectedHeader =
    "t,x,y,yaw,speed,steer,xte,speed_cmd,steer_cmd,distance,segment,"
    "lateral_speed,yaw_rate,roll,mass,payload,rear_left_wheel_angle,"
    "rear_right_wheel_angle,rear_left_radius,rear_right_radius";

TraceRow Row(double t) {
  TraceRow r{};
  r.t_s = t;
  r.x_m = 1.25;
  r.y_m = -2.0;
  r.yaw_rad = 0.125;
  r.speed_mps = 0.25;
  r.steer_rad = -0.0625;
  r.xte_m = 0.5;
  r.speed_cmd_mps = 0.3;
  r.steer_cmd_rad = 0.0;
  r.distance_m = 10.0;
  r.segment = 2;
  r.lateral_speed_mps = 0.0;
  r.yaw_rate_radps = 0.5;
  r.roll_rad = 0.0;
  r.mass_kg = 120.0;
  r.payload_kg = 20.0;
  r.rear_left_wheel_rad = 3.0;
  r.rear_right_wheel_rad = 4.0;
  r.rear_left_radius_m = 0.2;
  r.rear_right_radius_m = 0.21;
  return r;
}

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream s(line);
  for (std::string f; std::getline(s, f, ',');) out.push_back(f);
  return out;
}

TEST(TraceCsvTest, HeaderAndRowsAreExact) {
  ASSERT_STREQ(kTraceHeader, kExpectedHeader);
  ScenarioResult r;
  r.trace = {Row(0.5), Row(1.0)};
  const TempDir dir;
  const std::string path = (dir.path() / "trace.csv").string();
  WriteTraceCsv(path, r);
  const std::string text = ReadFile(path);
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n');
  const std::vector<std::string> lines = Lines(text);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0], kExpectedHeader);
  // The shortest text that reads back exactly: 0.3, 0.2 and 0.21 are not
  // exact binary fractions, yet need no more digits to round-trip (the
  // DoublesRoundTripExactly test reads awkward values back bit for bit);
  // the segment is an integer.
  EXPECT_EQ(lines[1],
            "0.5,1.25,-2,0.125,0.25,-0.0625,0.5,0.3,0,10,2,"
            "0,0.5,0,120,20,3,4,0.2,0.21");
  EXPECT_EQ(lines[2].substr(0, 2), "1,");
}

// Awkward doubles read back bit for bit; a NaN (the xte without a route)
// reads back as a NaN; 20 fields a row.
TEST(TraceCsvTest, DoublesRoundTripExactly) {
  TraceRow row = Row(1.0 / 3.0);
  row.x_m = std::nextafter(1.0, 2.0);
  row.y_m = -1e-300;
  row.yaw_rad = 3.141592653589793;
  row.xte_m = std::numeric_limits<double>::quiet_NaN();
  row.segment = 12345;
  ScenarioResult r;
  r.trace = {row};
  const TempDir dir;
  const std::string path = (dir.path() / "trace.csv").string();
  WriteTraceCsv(path, r);
  const std::vector<std::string> lines = Lines(ReadFile(path));
  ASSERT_EQ(lines.size(), 2u);
  const std::vector<std::string> f = Split(lines[1]);
  ASSERT_EQ(f.size(), 20u) << lines[1];
  auto d = [&f](int i) { return std::strtod(f[static_cast<std::size_t>(i)].c_str(), nullptr); };
  EXPECT_EQ(d(0), 1.0 / 3.0);
  EXPECT_EQ(d(1), std::nextafter(1.0, 2.0));
  EXPECT_EQ(d(2), -1e-300);
  EXPECT_EQ(d(3), 3.141592653589793);
  EXPECT_TRUE(std::isnan(d(6))) << f[6];
  EXPECT_EQ(f[10], "12345");
}

TEST(TraceCsvTest, AnEmptyTraceIsTheHeaderAlone) {
  const TempDir dir;
  const std::string path = (dir.path() / "trace.csv").string();
  WriteTraceCsv(path, ScenarioResult{});
  EXPECT_EQ(ReadFile(path), std::string(kExpectedHeader) + "\n");
}

TEST(TraceCsvTest, AnUnwritablePathThrowsNamingIt) {
  const TempDir dir;
  const std::string path = (dir.path() / "no_such_dir" / "trace.csv").string();
  try {
    WriteTraceCsv(path, ScenarioResult{});
    ADD_FAILURE() << "did not throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

// Runs `python3 -c code json_path out_path` and returns its standard
// output; a non-zero exit (json.load failing, say) fails the test.
std::string Python(const std::string& code, const std::string& json_path,
                   const std::string& out_path) {
  const TempDir scripts("script");
  const std::string script = scripts.Write("check.py", code);
  const std::string cmd =
      "python3 '" + script + "' '" + json_path + "' '" + out_path + "' 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) {
    ADD_FAILURE() << "cannot run " << cmd;
    return "";
  }
  std::string out;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p) != nullptr) out += buf;
  const int status = pclose(p);
  EXPECT_EQ(status, 0) << cmd << "\n" << out;
  return out;
}

// A name with a quote, a backslash, a tab, a newline and control
// characters 0x01 and 0x1f.
const std::string kAwkwardName =
    std::string("he said \"hi\" \\ back\tslash\nnew") + '\x01' + "end" + '\x1f';

struct SmallRun {
  LoadedScenario loaded;
  ScenarioResult result;
};

SmallRun MakeRun() {
  SmallRun s;
  s.loaded.scenario.name = kAwkwardName;
  s.loaded.scenario_path = "C:\\runs\\\"a\".yaml";
  s.loaded.scenario.seed = 7;
  s.loaded.scenario.mission.kind = ControllerKind::kPathTracker;
  s.loaded.scenario.mission.control_period_ns = 40 * kNsPerMs;
  s.loaded.scenario.mission.tracker.cruise_speed_mps = 0.35;
  ScenarioResult& r = s.result;
  r.run.status = RunStatus::kControllersDone;
  r.run.end_time_ns = 12'500 * kNsPerMs;
  r.run.wall_time_s = 0.5;
  r.run.integrator.steps = 42;
  r.run.integrator.rhs_evals = 99;
  r.run.instants = 250;
  r.has_route = true;
  r.route_complete = true;
  r.route_length_m = 3.0;
  r.distance_m = 3.25;
  r.xte.Add(0.1);
  r.xte.Add(-0.3);
  r.xte_per_element.resize(1);
  r.xte_per_element[0].Add(0.1);
  r.xte_per_element[0].Add(-0.3);
  r.trace = {Row(12.5)};
  HealthWarning w;
  w.kind = HealthWarning::Kind::kTagUnread;
  w.t_ns = 2 * kNsPerSec;
  w.tag_id = 3;
  w.value = 1.0;
  w.message = "tag \"3\"\\unread\x02";
  r.warnings.push_back(w);
  return s;
}

// Python reads the file and writes its strings to the second file as raw
// UTF-8, so their escaping is checked by an independent reader's round
// trip, not by restating it.
constexpr const char* kReadBack = R"py(
import json, sys
with open(sys.argv[1], encoding='utf-8') as f:
    d = json.load(f)
with open(sys.argv[2], 'w', encoding='utf-8', newline='') as f:
    f.write(d['scenario'] + '\0' + d['scenario_file'] + '\0' +
            d['warnings'][0]['message'])
)py";

// Expects `j` to be an integer (a count, an id: never written as 3.0)
// equal to `want`.
void ExpectInteger(const nlohmann::json& j, std::int64_t want) {
  ASSERT_TRUE(j.is_number_integer()) << j;
  EXPECT_EQ(j.get<std::int64_t>(), want);
}

TEST(SummaryJsonTest, IsValidJsonWithTheDocumentedFields) {
  const SmallRun run = MakeRun();
  const TempDir dir;
  const std::string json = (dir.path() / "summary.json").string();
  const std::string strings = (dir.path() / "strings.txt").string();
  WriteSummaryJson(json, run.loaded, run.result);
  EXPECT_EQ(Python(kReadBack, json, strings), "");
  const std::string back = ReadFile(strings);
  EXPECT_EQ(back, kAwkwardName + '\0' + run.loaded.scenario_path + '\0' +
                      run.result.warnings[0].message);

  const nlohmann::json s = ReadJson(json);
  EXPECT_EQ(s.at("scenario"), kAwkwardName);
  EXPECT_EQ(s.at("scenario_file"), run.loaded.scenario_path);
  EXPECT_EQ(s.at("status"), "ok");
  EXPECT_EQ(s.at("end_reason"), "controllers_done");
  EXPECT_EQ(s.at("controller"), "path_tracker");
  ASSERT_TRUE(s.at("seed").is_number_unsigned()) << s.at("seed");
  EXPECT_EQ(s.at("seed").get<std::uint64_t>(), 7u);
  EXPECT_EQ(s.at("sim_time_s").get<double>(), 12.5);
  EXPECT_EQ(s.at("wall_time_s").get<double>(), 0.5);
  EXPECT_EQ(s.at("realtime_factor").get<double>(), 25.0);
  EXPECT_EQ(s.at("distance_m").get<double>(), 3.25);
  EXPECT_EQ(s.at("route_length_m").get<double>(), 3.0);
  EXPECT_EQ(s.at("route_complete"), true);
  EXPECT_EQ(s.at("has_route"), true);
  ExpectInteger(s.at("xte_samples"), 2);
  EXPECT_EQ(s.at("xte_mean_m").get<double>(), 0.2);
  EXPECT_EQ(s.at("xte_max_m").get<double>(), 0.3);
  // sqrt((0.01 + 0.09) / 2), to 12 decimals.
  EXPECT_NEAR(s.at("xte_rms_m").get<double>(), 0.22360679775, 5e-13);
  EXPECT_EQ(s.at("final_pose"),
            nlohmann::json::parse(R"({"x_m": 1.25, "y_m": -2.0, "yaw_rad": 0.125})"));
  ExpectInteger(s.at("instants"), 250);

  const nlohmann::json& segments = s.at("xte_per_segment");
  ASSERT_TRUE(segments.is_array()) << segments;
  ASSERT_EQ(segments.size(), 1u) << segments;
  EXPECT_EQ(segments[0], nlohmann::json::parse(R"({"segment": 0, "samples": 2,
                                                    "xte_mean_m": 0.2, "xte_max_m": 0.3})"));
  ExpectInteger(segments[0].at("segment"), 0);
  ExpectInteger(segments[0].at("samples"), 2);

  const nlohmann::json& warnings = s.at("warnings");
  ASSERT_TRUE(warnings.is_array()) << warnings;
  ASSERT_EQ(warnings.size(), 1u) << warnings;
  const nlohmann::json& w = warnings[0];
  EXPECT_EQ(w.at("t_s").get<double>(), 2.0);
  EXPECT_EQ(w.at("kind"), "tag_unread");
  ExpectInteger(w.at("reader"), -1);
  ExpectInteger(w.at("tag"), 3);
  EXPECT_EQ(w.at("value").get<double>(), 1.0);
  EXPECT_EQ(w.at("message"), run.result.warnings[0].message);

  const nlohmann::json& integrator = s.at("integrator");
  EXPECT_EQ(integrator.at("method"),
            IntegratorMethodName(run.loaded.scenario.sim.integrator.method));
  ExpectInteger(integrator.at("steps"), 42);
  ExpectInteger(integrator.at("rhs_evals"), 99);

  const nlohmann::json& design = s.at("design_parameters");
  EXPECT_EQ(design.at("cruise_speed_mps").get<double>(), 0.35);
  EXPECT_EQ(design.at("control_period_s").get<double>(), 0.04);
  EXPECT_TRUE(design.contains("lookahead_m")) << design;
  EXPECT_TRUE(design.contains("lookahead_time_s")) << design;

  EXPECT_FALSE(s.contains("pacing")) << s.at("pacing");
}

// A failed run says "failed"; a paced run adds "pacing" with the
// documented keys.
TEST(SummaryJsonTest, FailedAndPacedRunsAddWhatTheHeaderSays) {
  SmallRun run = MakeRun();
  run.result.run.status = RunStatus::kFailed;
  run.result.run.message = "integrator failed at t = 1 s: \"flag -3\"";
  PacingStats p;
  p.target_factor = 1.0;
  p.instants = 10;
  run.result.run.pacing = p;
  const TempDir dir;
  const std::string json = (dir.path() / "summary.json").string();
  WriteSummaryJson(json, run.loaded, run.result);
  const nlohmann::json s = ReadJson(json);
  EXPECT_EQ(s.at("status"), "failed");
  EXPECT_EQ(s.at("message"), run.result.run.message);
  const nlohmann::json& pacing = s.at("pacing");
  ASSERT_TRUE(pacing.is_object()) << pacing;
  std::vector<std::string> keys;
  for (const auto& item : pacing.items()) keys.push_back(item.key());
  EXPECT_EQ(keys, (std::vector<std::string>{
                      "achieved_factor", "deadline_tolerance_s", "instants", "lateness_max_s",
                      "lateness_mean_s", "lateness_p50_s", "lateness_p99_s", "missed_deadlines",
                      "paced_wall_s", "target_factor", "window_factor", "window_factor_min",
                      "window_s"}));
  EXPECT_EQ(pacing.at("target_factor").get<double>(), 1.0);
  ExpectInteger(pacing.at("instants"), 10);
}

TEST(SummaryJsonTest, AnUnwritablePathThrowsNamingIt) {
  const SmallRun run = MakeRun();
  const TempDir dir;
  const std::string path = (dir.path() / "no_such_dir" / "summary.json").string();
  try {
    WriteSummaryJson(path, run.loaded, run.result);
    ADD_FAILURE() << "did not throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace furrow
