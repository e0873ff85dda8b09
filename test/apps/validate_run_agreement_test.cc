// `furrow validate` and `furrow run` give the same verdict on the same
// scenario: every shipped scenario passes both, and every broken variant
// of one (made here by editing a copy of config/) fails both with exit 2
// and the same message, located at a file, line and column. A variant that
// `run` refused but `validate` passed would be an input error found only
// after the user had started a long run.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "../file_text.h"
#include "../shell_quote.h"
#include "../temp_dir.h"

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

const fs::path kConfig = fs::path(FURROW_SOURCE_DIR) / "config";

using furrow_test::ShellQuote;

struct CliResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

CliResult Cli(const fs::path& dir, const std::vector<std::string>& args) {
  std::string cmd = "exec ";
  cmd += ShellQuote(FURROW_CLI);
  for (const auto& a : args) {
    cmd += ' ';
    cmd += ShellQuote(a);
  }
  cmd += " </dev/null >";
  cmd += ShellQuote((dir / "stdout.txt").string());
  cmd += " 2>";
  cmd += ShellQuote((dir / "stderr.txt").string());
  const int status = std::system(cmd.c_str());
  CliResult r;
  r.out = furrow_test::ReadFile(dir / "stdout.txt");
  r.err = furrow_test::ReadFile(dir / "stderr.txt");
  if (status == -1 || !WIFEXITED(status)) {
    ADD_FAILURE() << "furrow did not exit normally: " << cmd << "\n" << r.err;
  } else {
    r.exit_code = WEXITSTATUS(status);
  }
  return r;
}

std::vector<fs::path> ShippedScenarios() {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(kConfig / "scenarios")) {
    if (e.path().extension() == ".yaml") out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(ValidateRunAgreementTest, EveryShippedScenarioPassesBoth) {
  const std::vector<fs::path> scenarios = ShippedScenarios();
  ASSERT_GE(scenarios.size(), 9u);
  for (const fs::path& s : scenarios) {
    SCOPED_TRACE(s.string());
    const furrow_test::TempDir dir;
    const CliResult v = Cli(dir.path(), {"validate", s.string()});
    EXPECT_EQ(v.exit_code, 0) << v.err;
    EXPECT_THAT(v.out, HasSubstr(": ok (scenario '"));
    // A short run builds everything a full one does.
    const CliResult r = Cli(dir.path(), {"run", s.string(), "--duration", "0.5", "--quiet",
                                         "--out", (dir.path() / "out").string()});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(fs::exists(dir.path() / "out" / "summary.json"));
  }
}

// One edit of one file of a copy of config/: `from` (which must occur in
// the file) becomes `to`; an empty `from` appends `to`.
struct Edit {
  std::string file;  // relative to config/
  std::string from;
  std::string to;
};

struct BrokenCase {
  const char* name;
  const char* scenario;       // relative to config/scenarios/
  std::vector<Edit> edits;
  const char* field;          // expected "field '...'" ("" for none)
  const char* problem;        // a piece of the expected problem text
};

// The cases: one per class of input error that `run` could meet before
// its first step.
std::vector<BrokenCase> Cases() {
  return {
      {"ReaderZonesOverlap", "mink_feeding.yaml",
       {{"scenarios/mink_feeding.yaml", "mount_offset: [-0.3, 0.0]",
         "mount_offset: [0.58, 0.0]"}},
       "controller", "the zones overlap"},
      {"ReadersInTheWrongOrder", "mink_dual_tag.yaml",
       {{"scenarios/mink_dual_tag.yaml", "mount_offset: [-0.3, 0.0]",
         "mount_offset: [0.9, 0.0]"}},
       "", "reader 0"},
      {"UnknownKey", "lego_tractor.yaml",
       {{"scenarios/lego_tractor.yaml", "simulation:\n", "simulation:\n  durations_s: 3\n"}},
       "simulation.durations_s", "unknown key"},
      {"Latin1Name", "asubot_route.yaml",
       {{"scenarios/asubot_route.yaml", "name: asubot_route", "name: asubot_r\xE9seau"}},
       "", "invalid UTF-8 byte 0xE9"},
      {"SecondDocument", "lego_tractor.yaml",
       {{"scenarios/lego_tractor.yaml", "simulation:\n", "---\nsimulation:\n"}},
       "", "a second YAML document"},
      {"MissingCommandsFile", "lego_open_loop.yaml",
       {{"scenarios/lego_open_loop.yaml", "data/lego_commands.csv", "data/nothing.csv"}},
       "controller.commands", "cannot open"},
      {"CommandTimeTooLarge", "lego_open_loop.yaml",
       {{"scenarios/data/lego_commands.csv", "", "1e10,0.0,0.0\n"}},
       "t", "the nanosecond clock's range"},
      {"InvalidUtf8InCommands", "asubot_open_loop.yaml",
       {{"scenarios/data/asubot_commands.csv", "t,", "t\xFF,"}},
       "", "invalid UTF-8 byte 0xFF"},
      {"NegativeDispenseRate", "mink_feeder_open_loop.yaml",
       {{"scenarios/data/mink_feeder_commands.csv", "\n10.0,0.25,0.0,2.0", "\n10.0,0.25,0.0,-2.0"}},
       "dispense_rate", "expected >= 0"},
      {"TinyTagSpacing", "mink_feeding.yaml",
       {{"scenarios/mink_feeding.yaml", "tag_spacing_m: 2.0", "tag_spacing_m: 1.0e-7"}},
       "world.cage_row.tag_spacing_m", ""},
      {"TooManyTraceRows", "lego_tractor.yaml",
       {{"scenarios/lego_tractor.yaml", "log_period_s: 0.05", "log_period_s: 1.0e-6"}},
       "simulation.log_period_s", "trace rows"},
      {"CoverageWidthTooSmall", "lego_coverage.yaml",
       {{"scenarios/lego_coverage.yaml", "working_width_m: 0.25", "working_width_m: 1.0e-6"}},
       "route.coverage.working_width_m", "expected at most 10000"},
      {"CoverageFieldTooWide", "lego_coverage.yaml",
       {{"scenarios/lego_coverage.yaml", "[8.0, 3.0], [0.0, 3.0]", "[8.0, 3.0e6], [0.0, 3.0e6]"}},
       "route.coverage.working_width_m", "3000000 m across the passes"},
      {"ArmTimeBeyondTheClock", "mink_feeding.yaml",
       {{"scenarios/mink_feeding.yaml", "arm_deploy_time_s: 3.0", "arm_deploy_time_s: 1.0e300"}},
       "controller.feeding.arm_deploy_time_s", "expected in [0, 3600]"},
      {"DecimalCommaInUrdf", "asubot_route.yaml",
       {{"vehicles/asubot.urdf", "<mass value=\"", "<mass value=\"1,"}},
       "", ""},
      {"NegativeUrdfRadius", "asubot_route.yaml",
       {{"vehicles/asubot.urdf", "radius=\"", "radius=\"-"}},
       "", ""},
      {"WaypointBeyondTheMap", "lego_tractor.yaml",
       {{"scenarios/lego_tractor.yaml", "- [7.7000, 0.0000]", "- [7.7e300, 0.0000]"}},
       "route.waypoints[4][0]", "expected in [-10000000, 10000000]"},
      {"StartBeyondTheMap", "asubot_route.yaml",
       {{"scenarios/asubot_route.yaml", "initial_pose: {x_m: 0.0", "initial_pose: {x_m: 1.0e300"}},
       "initial_pose.x_m", "expected in [-10000000, 10000000]"},
      {"MaxStepBelowAMicrosecond", "asubot_route.yaml",
       {{"scenarios/asubot_route.yaml", "max_step_s: 0.05", "max_step_s: 1.0e-300"}},
       "simulation.integrator.max_step_s", "at least a microsecond"},
      {"ChassisMassLeftOut", "asubot_route.yaml",
       {{"vehicles/asubot.urdf", "<mass value=\"165\"/>", "<mass value=\"0\"/>"}},
       "", "mass 0 with inertia"},
      {"UrdfJointOriginBeyondAKilometre", "asubot_route.yaml",
       {{"vehicles/asubot.urdf", "<origin xyz=\"1.2 0.3 -0.0635\"",
         "<origin xyz=\"1e300 0.3 -0.0635\""}},
       "", "expected offsets within +/- 1000 m"},
      {"ArmCannotReachTheRow", "mink_feeding_arms.yaml",
       {{"scenarios/mink_feeding_arms.yaml", "cage_height_m: 0.9 ", "cage_height_m: 1.3 "}},
       "controller.feeding", "reach needed"},
      {"ArmWithoutAccelerationLimit", "mink_feeding_arms.yaml",
       {{"vehicles/mink_feeder_arm_double_prismatic.yaml", "prismatic_acceleration_mps2: 0.5",
         "revolute_acceleration_radps2: 0.5"}},
       "arms", "missing required key 'prismatic_acceleration_mps2'"},
      {"ArmLinkWithoutCollision", "mink_feeding_arms.yaml",
       {{"vehicles/mink_feeder_arm_double_prismatic.urdf",
         "<collision>\n      <origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>\n      <geometry><box size=\"0.08 0.08 0.12\"/></geometry>\n    </collision>\n",
         ""}},
       "", "has no <collision>"},
  };
}

class ValidateRunBrokenTest : public ::testing::TestWithParam<BrokenCase> {};

TEST_P(ValidateRunBrokenTest, BothExitTwoWithTheSameLocatedMessage) {
  const BrokenCase& c = GetParam();
  const furrow_test::TempDir dir;
  const fs::path config = dir.path() / "config";
  fs::copy(kConfig, config, fs::copy_options::recursive);
  for (const Edit& e : c.edits) {
    const fs::path f = config / e.file;
    std::string text = furrow_test::ReadFile(f);
    const std::size_t at = e.from.empty() ? text.size() : text.find(e.from);
    ASSERT_NE(at, std::string::npos) << e.file << " has no '" << e.from << "'";
    text.replace(at, e.from.size(), e.to);
    std::ofstream(f, std::ios::binary | std::ios::trunc) << text;
  }
  const std::string scenario = (config / "scenarios" / c.scenario).string();
  const CliResult v = Cli(dir.path(), {"validate", scenario});
  const fs::path out = dir.path() / "out";
  const CliResult r = Cli(dir.path(), {"run", scenario, "--out", out.string()});
  EXPECT_EQ(v.exit_code, 2) << v.err;
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(v.err, r.err);
  EXPECT_EQ(v.out, "");
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  // Located: "error: <a file under the copy>:<line>:<column>: ".
  EXPECT_TRUE(std::regex_search(
      v.err, std::regex("^error: " + std::regex_replace(config.string(), std::regex(R"([.^$|()\[\]{}*+?\\])"), R"(\$&)") +
                        R"([^:]+:[0-9]+:[0-9]+: )")))
      << v.err;
  if (*c.field != '\0') {
    EXPECT_THAT(v.err, HasSubstr(std::string("field '") + c.field + "'"));
  }
  EXPECT_THAT(v.err, HasSubstr(c.problem));
  EXPECT_THAT(v.err, Not(HasSubstr("internal error")));
}

INSTANTIATE_TEST_SUITE_P(Cases, ValidateRunBrokenTest, ::testing::ValuesIn(Cases()),
                         [](const ::testing::TestParamInfo<BrokenCase>& p) {
                           return std::string(p.param.name);
                         });

}  // namespace
