// The run output writers on a small hand-made ScenarioResult: trace.csv's
// exact header and rows (17 significant digits, so every double reads back
// bit for bit), and summary.json read back by Python's json module (so it
// is valid JSON whatever the names hold: quotes, backslashes, control
// characters) holding the documented fields with the values put in.
#include "furrow/io/outputs.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "../file_text.h"
#include "../temp_dir.h"
#include "furrow/control/mission_controller.h"

namespace furrow {
namespace {

using furrow_test::Lines;
using furrow_test::ReadFile;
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

// Python reads the file and prints the fields; the strings come back in
// the second file as raw UTF-8, so their escaping is checked by
// round trip, not by restating it.
constexpr const char* kReadBack = R"py(
import json, sys
with open(sys.argv[1], encoding='utf-8') as f:
    d = json.load(f)
with open(sys.argv[2], 'w', encoding='utf-8', newline='') as f:
    f.write(d['scenario'] + '\0' + d['scenario_file'] + '\0' +
            d['warnings'][0]['message'])
# Numbers as floats: JSON does not tell 3 from 3.0, neither does the test.
def norm(v):
    if isinstance(v, bool) or v is None or isinstance(v, str):
        return v
    if isinstance(v, (int, float)):
        return float(v)
    if isinstance(v, list):
        return [norm(x) for x in v]
    return {k: norm(x) for k, x in v.items()}
def show(k, v):
    print(k, json.dumps(norm(v), sort_keys=True))
for k in ['status', 'end_reason', 'controller', 'seed', 'sim_time_s',
          'wall_time_s', 'realtime_factor', 'distance_m', 'route_length_m',
          'route_complete', 'has_route', 'xte_samples', 'xte_mean_m',
          'xte_max_m', 'final_pose', 'instants']:
    show(k, d[k])
show('xte_rms_m', round(d['xte_rms_m'], 12))
show('xte_per_segment', [sorted(s) for s in d['xte_per_segment']])
w = d['warnings'][0]
show('warning', [w['t_s'], w['kind'], w['reader'], w['tag'], w['value']])
show('integrator', [d['integrator']['method'], d['integrator']['steps'],
                    d['integrator']['rhs_evals']])
dp = d['design_parameters']
show('design', [dp['cruise_speed_mps'], dp['control_period_s'],
                'lookahead_m' in dp, 'lookahead_time_s' in dp])
show('pacing', sorted(d['pacing']) if 'pacing' in d else None)
)py";

TEST(SummaryJsonTest, IsValidJsonWithTheDocumentedFields) {
  const SmallRun run = MakeRun();
  const TempDir dir;
  const std::string json = (dir.path() / "summary.json").string();
  const std::string strings = (dir.path() / "strings.txt").string();
  WriteSummaryJson(json, run.loaded, run.result);
  const std::string out = Python(kReadBack, json, strings);
  const std::vector<std::string> expected = {
      "status \"ok\"",
      "end_reason \"controllers_done\"",
      "controller \"path_tracker\"",
      "seed 7.0",
      "sim_time_s 12.5",
      "wall_time_s 0.5",
      "realtime_factor 25.0",
      "distance_m 3.25",
      "route_length_m 3.0",
      "route_complete true",
      "has_route true",
      "xte_samples 2.0",
      "xte_mean_m 0.2",
      "xte_max_m 0.3",
      "final_pose {\"x_m\": 1.25, \"y_m\": -2.0, \"yaw_rad\": 0.125}",
      "instants 250.0",
      // sqrt((0.01 + 0.09) / 2)
      "xte_rms_m 0.22360679775",
      "xte_per_segment [[\"samples\", \"segment\", \"xte_max_m\", \"xte_mean_m\"]]",
      "warning [2.0, \"tag_unread\", -1.0, 3.0, 1.0]",
      "integrator [\"" +
          std::string(IntegratorMethodName(run.loaded.scenario.sim.integrator.method)) +
          "\", 42.0, 99.0]",
      "design [0.35, 0.04, true, true]",
      "pacing null",
  };
  const std::vector<std::string> got = furrow_test::Lines(out);
  ASSERT_EQ(got.size(), expected.size()) << out;
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(got[i], expected[i]);
  }
  const std::string back = ReadFile(strings);
  EXPECT_EQ(back, kAwkwardName + '\0' + run.loaded.scenario_path + '\0' +
                      run.result.warnings[0].message);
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
  const std::string out = Python(
      "import json, sys\n"
      "d = json.load(open(sys.argv[1], encoding='utf-8'))\n"
      "print(d['status'])\n"
      "print(d['message'])\n"
      "print(' '.join(sorted(d['pacing'])))\n"
      "print(float(d['pacing']['target_factor']), float(d['pacing']['instants']))\n",
      json, (dir.path() / "unused").string());
  const std::vector<std::string> got = furrow_test::Lines(out);
  ASSERT_EQ(got.size(), 4u) << out;
  EXPECT_EQ(got[0], "failed");
  EXPECT_EQ(got[1], run.result.run.message);
  EXPECT_EQ(got[2],
            "achieved_factor deadline_tolerance_s instants lateness_max_s "
            "lateness_mean_s lateness_p50_s lateness_p99_s missed_deadlines "
            "paced_wall_s target_factor window_factor window_factor_min "
            "window_s");
  EXPECT_EQ(got[3], "1.0 10.0");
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
