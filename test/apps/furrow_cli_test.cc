// Tests of the `furrow` executable (FURROW_CLI): exit codes (0 ok, 1 the
// simulation failed, 2 bad input), what it prints, and the files `run`
// writes. Each test runs the program through /bin/sh with stdout and stderr
// redirected to files in its own temporary directory.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "../file_text.h"
#include "../json_file.h"
#include "../shell_quote.h"
#include "../temp_dir.h"

namespace {

namespace fs = std::filesystem;
using ::testing::ContainsRegex;
using ::testing::HasSubstr;
using ::testing::StartsWith;

const std::string kSourceDir = FURROW_SOURCE_DIR;
const std::string kDefaultScenario =
    kSourceDir + "/config/scenarios/lego_tractor.yaml";
const std::string kLegoVehicleYaml =
    kSourceDir + "/config/vehicles/lego_nxt.yaml";
constexpr double kControlPeriodS = 0.05;  // controller.period_s, log_period_s

// A small valid scenario (3 waypoints, 30 s); tests replace single lines.
//   1 name: probe
//   2 vehicle: <source>/config/vehicles/lego_nxt.yaml
//   3 pose_sensor:
//   4   period_s: 0.05
//   5 controller:
//   6   type: heading_error
//   7   period_s: 0.05
//   8   lookahead_m: 0.2
//   9   heading_gain: 1.5
//  10   cruise_speed_mps: 0.2
//  11 route:
//  12   waypoints:
//  13     - [0.0, 0.0]
//  14     - [1.0, 0.0]
//  15     - [2.0, 0.5]
//  16 simulation:
//  17   duration_s: 30
//  18   seed: 7
std::vector<std::string> BaseLines() {
  return {
      "name: probe",
      "vehicle: " + kLegoVehicleYaml,
      "pose_sensor:",
      "  period_s: 0.05",
      "controller:",
      "  type: heading_error",
      "  period_s: 0.05",
      "  lookahead_m: 0.2",
      "  heading_gain: 1.5",
      "  cruise_speed_mps: 0.2",
      "route:",
      "  waypoints:",
      "    - [0.0, 0.0]",
      "    - [1.0, 0.0]",
      "    - [2.0, 0.5]",
      "simulation:",
      "  duration_s: 30",
      "  seed: 7",
  };
}

std::string Join(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += l + "\n";
  return s;
}

// BaseLines() with 1-based line `line` replaced by `text`.
std::string BaseWithLine(std::size_t line, const std::string& text) {
  auto lines = BaseLines();
  lines.at(line - 1) = text;
  return Join(lines);
}

using furrow_test::Lines;
using furrow_test::ReadFile;
using furrow_test::ReadJson;

using furrow_test::ShellQuote;

struct CliResult {
  int exit_code = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};

class FurrowCliTest : public ::testing::Test {
 protected:
  // Runs `furrow args...` and returns its exit status and output. A process
  // killed by a signal (a crash) is a test failure.
  CliResult Cli(const std::vector<std::string>& args) {
    const fs::path out = dir_ / "stdout.txt";
    const fs::path err = dir_ / "stderr.txt";
    // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on
    // operator+(const char*, std::string&&) once this is inlined enough.
    std::string cmd = "exec ";
    cmd += ShellQuote(FURROW_CLI);
    for (const auto& a : args) {
      cmd += ' ';
      cmd += ShellQuote(a);
    }
    for (const auto& [redirect, path] :
         {std::pair<const char*, std::string>{" <", "/dev/null"},
          {" >", out.string()}, {" 2>", err.string()}}) {
      cmd += redirect;
      cmd += ShellQuote(path);
    }
    const int status = std::system(cmd.c_str());
    CliResult r;
    r.out = ReadFile(out);
    r.err = ReadFile(err);
    if (status == -1) {
      ADD_FAILURE() << "could not run: " << cmd;
    } else if (!WIFEXITED(status)) {
      ADD_FAILURE() << "furrow did not exit normally (signal "
                    << (WIFSIGNALED(status) ? WTERMSIG(status) : -1)
                    << "): " << cmd << "\nstderr:\n"
                    << r.err;
    } else {
      r.exit_code = WEXITSTATUS(status);
    }
    return r;
  }

  std::string Write(const std::string& name, const std::string& text) const {
    const fs::path p = dir_ / name;
    std::ofstream f(p, std::ios::binary);
    f << text;
    return p.string();
  }
  std::string Path(const std::string& name) const {
    return (dir_ / name).string();
  }

  furrow_test::TempDir tmp_;
  fs::path dir_ = tmp_.path();
};

// ---------------------------------------------------------------------------
// Information options.

// Pins the version string and exit code 0.
TEST_F(FurrowCliTest, VersionPrintsVersion) {
  const CliResult r = Cli({"--version"});
  EXPECT_EQ(r.exit_code, 0);
  // The version, then whether `mpirun -n N furrow study` is built in.
  EXPECT_TRUE(r.out == "furrow 0.1.0\nMPI studies: no (built without FURROW_WITH_MPI)\n" ||
              r.out.rfind("furrow 0.1.0\nMPI studies: yes (", 0) == 0)
      << r.out;
  EXPECT_EQ(r.err, "");
}

// Pins that --help lists both subcommands and exits 0.
TEST_F(FurrowCliTest, HelpListsSubcommands) {
  const CliResult r = Cli({"--help"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_THAT(r.out, HasSubstr("Usage:"));
  EXPECT_THAT(r.out, ContainsRegex("\n +run +Run a scenario"));
  EXPECT_THAT(r.out, ContainsRegex("\n +validate +Check a scenario or a study file"));
  EXPECT_THAT(r.out, HasSubstr("--version"));
}

// Pins that `run --help` lists the run options and exits 0.
TEST_F(FurrowCliTest, RunHelpListsOptions) {
  const CliResult r = Cli({"run", "--help"});
  EXPECT_EQ(r.exit_code, 0);
  for (const char* opt :
       {"--out", "--duration", "--seed", "--lcm", "--realtime", "--quiet"}) {
    EXPECT_THAT(r.out, HasSubstr(opt));
  }
}

// ---------------------------------------------------------------------------
// validate and run on good input.

// Pins that the default scenario validates, with its waypoint count.
TEST_F(FurrowCliTest, ValidateDefaultScenario) {
  const CliResult r = Cli({"validate", kDefaultScenario});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr(kDefaultScenario + ": ok"));
  EXPECT_THAT(r.out, HasSubstr("scenario 'lego_tractor'"));
  EXPECT_THAT(r.out, HasSubstr("vehicle 'lego_nxt' [kinematic_bicycle]"));
  EXPECT_THAT(r.out, HasSubstr("110 waypoints"));
  EXPECT_EQ(r.err, "");
}

// Pins the outputs of a full run of the default scenario: trace.csv has the
// documented header and one row per control period from t = 0 to the end
// time in summary.json, and summary.json has the documented keys.
TEST_F(FurrowCliTest, RunDefaultScenarioWritesTraceAndSummary) {
  const std::string out = Path("out");
  const CliResult r = Cli({"run", kDefaultScenario, "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("status        ok"));
  EXPECT_THAT(r.out, HasSubstr(out + "/trace.csv"));
  EXPECT_THAT(r.out, HasSubstr(out + "/summary.json"));

  ASSERT_TRUE(fs::exists(fs::path(out) / "summary.json"));
  const nlohmann::json s = ReadJson(fs::path(out) / "summary.json");
  EXPECT_EQ(s.at("status"), "ok");
  const double sim_time_s = s.at("sim_time_s").get<double>();
  EXPECT_GT(s.at("wall_time_s").get<double>(), 0.0);
  EXPECT_GT(s.at("realtime_factor").get<double>(), 0.0);
  const double distance_m = s.at("distance_m").get<double>();
  const double route_length_m = s.at("route_length_m").get<double>();
  const double xte_mean_m = s.at("xte_mean_m").get<double>();
  const double xte_rms_m = s.at("xte_rms_m").get<double>();
  const double xte_max_m = s.at("xte_max_m").get<double>();
  // The integrator's counters are integers in the "integrator" object.
  const nlohmann::json& integrator = s.at("integrator");
  EXPECT_TRUE(integrator.at("steps").is_number_integer()) << integrator;
  EXPECT_TRUE(integrator.at("rhs_evals").is_number_integer()) << integrator;
  const double steps = integrator.at("steps").get<double>();
  const double rhs_evals = integrator.at("rhs_evals").get<double>();

  // The shipped route is meant to be driven to its end well within 600 s.
  EXPECT_EQ(s.at("route_complete"), true);
  EXPECT_GT(sim_time_s, 0.0);
  EXPECT_LT(sim_time_s, 600.0);
  EXPECT_NEAR(route_length_m, 71.38, 0.01);  // as in the scenario's comment
  EXPECT_GT(distance_m, 0.9 * route_length_m);
  EXPECT_LE(xte_mean_m, xte_rms_m);
  EXPECT_LE(xte_rms_m, xte_max_m);
  EXPECT_GT(steps, 0.0);
  EXPECT_GE(rhs_evals, steps);

  ASSERT_TRUE(fs::exists(fs::path(out) / "trace.csv"));
  const std::vector<std::string> lines =
      Lines(ReadFile(fs::path(out) / "trace.csv"));
  ASSERT_FALSE(lines.empty());
  EXPECT_THAT(lines[0], StartsWith("t,x,y,yaw,speed,steer,xte"));
  const long rows = static_cast<long>(lines.size()) - 1;
  EXPECT_EQ(rows, std::lround(sim_time_s / kControlPeriodS) + 1);
  // Row k is at t = k * 0.05 s, and every row has as many columns as the
  // header.
  const auto columns = [](const std::string& l) {
    return std::count(l.begin(), l.end(), ',') + 1;
  };
  for (long k = 0; k < rows; ++k) {
    const std::string& row = lines[static_cast<std::size_t>(k) + 1];
    ASSERT_EQ(columns(row), columns(lines[0])) << "row " << k << ": " << row;
    EXPECT_NEAR(std::stod(row.substr(0, row.find(','))),
                static_cast<double>(k) * kControlPeriodS, 1e-9)
        << "row " << k;
  }
}

// Pins that --duration overrides the scenario's duration.
TEST_F(FurrowCliTest, DurationOverrideSetsSimTime) {
  const std::string out = Path("out");
  const CliResult r =
      Cli({"run", kDefaultScenario, "--out", out, "--duration", "5"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json s = ReadJson(fs::path(out) / "summary.json");
  EXPECT_EQ(s.at("sim_time_s").get<double>(), 5.0);
  EXPECT_EQ(s.at("route_complete"), false);
  const auto lines = Lines(ReadFile(fs::path(out) / "trace.csv"));
  EXPECT_EQ(lines.size(), 1u + 101u);  // header + rows at 0, 0.05, ..., 5 s
}

// Pins that --quiet prints nothing on success but still writes the outputs.
TEST_F(FurrowCliTest, QuietPrintsNothing) {
  const std::string out = Path("out");
  const CliResult r = Cli(
      {"run", kDefaultScenario, "--out", out, "--duration", "1", "--quiet"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err, "");
  EXPECT_TRUE(fs::exists(fs::path(out) / "trace.csv"));
  EXPECT_TRUE(fs::exists(fs::path(out) / "summary.json"));
}

// Pins reproducibility: the same --seed gives a byte-identical trace, and
// the seed is used (a different one changes a noisy run). The scenario has
// pose-sensor noise so that the seed matters.
TEST_F(FurrowCliTest, SameSeedGivesIdenticalTrace) {
  auto lines = BaseLines();
  lines.insert(lines.begin() + 4, {"  position_noise_m: 0.01",
                                   "  yaw_noise_deg: 1.0"});
  const std::string scenario = Write("noisy.yaml", Join(lines));
  auto run = [&](const std::string& out, const std::string& seed) {
    const CliResult r = Cli({"run", scenario, "--out", Path(out), "--seed",
                             seed, "--duration", "10", "--quiet"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return ReadFile(fs::path(Path(out)) / "trace.csv");
  };
  const std::string a = run("a", "42");
  const std::string b = run("b", "42");
  const std::string c = run("c", "43");
  ASSERT_FALSE(a.empty());
  EXPECT_TRUE(a == b) << "two runs with --seed 42 differ";
  EXPECT_FALSE(a == c) << "--seed 42 and --seed 43 gave the same trace";
  const nlohmann::json seed = ReadJson(fs::path(Path("a")) / "summary.json").at("seed");
  ASSERT_TRUE(seed.is_number_unsigned()) << seed;
  EXPECT_EQ(seed.get<std::uint64_t>(), 42u);
}

// Pins that the default scenario's own seed also reproduces exactly.
TEST_F(FurrowCliTest, DefaultScenarioIsReproducible) {
  auto run = [&](const std::string& out) {
    const CliResult r = Cli({"run", kDefaultScenario, "--out", Path(out),
                             "--seed", "1", "--duration", "20", "--quiet"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return ReadFile(fs::path(Path(out)) / "trace.csv");
  };
  const std::string a = run("a");
  ASSERT_FALSE(a.empty());
  EXPECT_TRUE(a == run("b"));
}

// ---------------------------------------------------------------------------
// Bad input: exit code 2 and a located message on stderr.

struct MalformedCase {
  const char* name;
  std::string (*text)();
  int line;           // 1-based line the message must name
  const char* field;  // field the message must name ("" for none)
  const char* problem;
};

// Names the case in test listings (instead of a byte dump).
void PrintTo(const MalformedCase& c, std::ostream* os) { *os << c.name; }

std::string BrokenYaml() { return BaseWithLine(8, "  lookahead_m: 0.2: 3"); }
std::string UnknownKey() {
  auto lines = BaseLines();
  lines.insert(lines.begin() + 8, "  lookahead_mm: 0.2");  // new line 9
  return Join(lines);
}
std::string WrongType() { return BaseWithLine(8, "  lookahead_m: fast"); }
std::string NegativeValue() { return BaseWithLine(8, "  lookahead_m: -0.2"); }
std::string EmptyRoute() {
  auto lines = BaseLines();
  lines.erase(lines.begin() + 12, lines.begin() + 15);  // lines 13-15
  lines[11] = "  waypoints: []";
  return Join(lines);
}

const MalformedCase kMalformedCases[] = {
    {"BrokenYaml", BrokenYaml, 8, "", "YAML syntax error"},
    {"UnknownKey", UnknownKey, 9, "controller.lookahead_mm",
     "unknown key 'lookahead_mm'"},
    {"WrongType", WrongType, 8, "controller.lookahead_m",
     "value 'fast' is not a number"},
    {"NegativeValue", NegativeValue, 8, "controller.lookahead_m",
     "value -0.2 is out of range; expected > 0"},
    {"EmptyRoute", EmptyRoute, 12, "route.waypoints",
     "sequence has 0 entries; expected at least 2"},
};

class FurrowCliMalformedTest
    : public FurrowCliTest,
      public ::testing::WithParamInterface<MalformedCase> {
 protected:
  // Checks exit code 2 and "error: <file>:<line>:<col>: field '<field>': "
  // followed by the problem on stderr.
  void ExpectBadInput(const CliResult& r, const std::string& path) {
    const MalformedCase& c = GetParam();
    EXPECT_EQ(r.exit_code, 2);
    std::string prefix = "error: " + path + ":" + std::to_string(c.line) + ":";
    EXPECT_THAT(r.err, HasSubstr(prefix)) << "stderr:\n" << r.err;
    if (*c.field != '\0') {
      EXPECT_THAT(r.err, HasSubstr(std::string("field '") + c.field + "': "));
    }
    EXPECT_THAT(r.err, HasSubstr(c.problem));
  }
};

// Pins that `run` rejects the malformed scenario with exit code 2, names the
// file and line on stderr, and writes no outputs.
TEST_P(FurrowCliMalformedTest, RunExitsTwoNamingFileAndLine) {
  const std::string path = Write("bad.yaml", GetParam().text());
  const std::string out = Path("out");
  const CliResult r = Cli({"run", path, "--out", out});
  ExpectBadInput(r, path);
  EXPECT_FALSE(fs::exists(out)) << "outputs written for bad input";
}

// Pins the same for `validate`.
TEST_P(FurrowCliMalformedTest, ValidateExitsTwoNamingFileAndLine) {
  const std::string path = Write("bad.yaml", GetParam().text());
  const CliResult r = Cli({"validate", path});
  ExpectBadInput(r, path);
  EXPECT_EQ(r.out, "");
}

INSTANTIATE_TEST_SUITE_P(
    Cases, FurrowCliMalformedTest, ::testing::ValuesIn(kMalformedCases),
    [](const ::testing::TestParamInfo<MalformedCase>& param_info) {
      return std::string(param_info.param.name);
    });

// Pins that a URDF value urdfdom would misread (the ASuBot chassis mass
// with a decimal comma, which urdfdom took as 0 kg) makes `validate` exit 2,
// the message at the vehicle file's `urdf` key and naming the URDF's line.
TEST_F(FurrowCliTest, ValidateRejectsADecimalCommaInTheUrdf) {
  fs::create_directories(Path("scenarios"));
  fs::create_directories(Path("vehicles"));
  const std::string scenario = Path("scenarios/asubot_route.yaml");
  const std::string vehicle = Path("vehicles/asubot.yaml");
  const std::string urdf = Path("vehicles/asubot.urdf");
  fs::copy_file(kSourceDir + "/config/scenarios/asubot_route.yaml", scenario);
  fs::copy_file(kSourceDir + "/config/vehicles/asubot.yaml", vehicle);
  std::ifstream in(kSourceDir + "/config/vehicles/asubot.urdf");
  std::stringstream text;
  text << in.rdbuf();
  std::string u = text.str();
  const std::string good = "<mass value=\"165\"/>";
  ASSERT_NE(u.find(good), std::string::npos);
  u.replace(u.find(good), good.size(), "<mass value=\"165,0\"/>");
  std::ofstream(urdf) << u;
  EXPECT_EQ(Cli({"validate", kSourceDir + "/config/scenarios/asubot_route.yaml"})
                .exit_code,
            0);
  const CliResult r = Cli({"validate", scenario});
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_THAT(r.err, HasSubstr(vehicle + ":9:7: "));
  EXPECT_THAT(r.err, HasSubstr("urdf"));
  EXPECT_THAT(r.err, HasSubstr("the URDF it names is not usable: " + urdf +
                               ":21:"));
  EXPECT_THAT(r.err, HasSubstr("'165,0' in link 'base_link'"));
  EXPECT_EQ(r.out, "");
}

// Pins that a scenario path that does not exist is bad input (exit 2).
TEST_F(FurrowCliTest, NonexistentScenarioExitsTwo) {
  const std::string path = Path("no/such/scenario.yaml");
  const std::string message =
      "error: " + path + ": cannot open the file for reading";
  const CliResult run = Cli({"run", path, "--out", Path("out")});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_THAT(run.err, HasSubstr(message));
  const CliResult validate = Cli({"validate", path});
  EXPECT_EQ(validate.exit_code, 2);
  EXPECT_THAT(validate.err, HasSubstr(message));
}

// Pins that an unknown option is a usage error (exit 2), at the top level
// and after a subcommand, and that it writes no outputs.
TEST_F(FurrowCliTest, UnknownOptionExitsTwo) {
  EXPECT_EQ(Cli({"--bogus"}).exit_code, 2);
  const std::string out = Path("out");
  const CliResult r = Cli({"run", kDefaultScenario, "--out", out, "--bogus"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--bogus"));
  EXPECT_FALSE(fs::exists(out));
}

// Pins that a missing or unknown subcommand is a usage error (exit 2).
TEST_F(FurrowCliTest, MissingOrUnknownSubcommandExitsTwo) {
  const CliResult none = Cli({});
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_THAT(none.err, HasSubstr("subcommand"));
  EXPECT_EQ(Cli({"frobnicate"}).exit_code, 2);
}

// Pins that `run` and `validate` need a scenario argument (exit 2).
TEST_F(FurrowCliTest, MissingScenarioArgumentExitsTwo) {
  const CliResult run = Cli({"run"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_THAT(run.err, HasSubstr("scenario is required"));
  EXPECT_EQ(Cli({"validate"}).exit_code, 2);
}

// Pins that out-of-range or non-numeric --duration values are bad input.
TEST_F(FurrowCliTest, BadDurationExitsTwo) {
  for (const char* d : {"0", "-1", "1e9", "abc"}) {
    const std::string out = Path(std::string("out_") + d);
    const CliResult r =
        Cli({"run", kDefaultScenario, "--out", out, "--duration", d});
    EXPECT_EQ(r.exit_code, 2) << "--duration " << d;
    EXPECT_THAT(r.err, HasSubstr("--duration")) << "--duration " << d;
    EXPECT_FALSE(fs::exists(out)) << "--duration " << d;
  }
}

// Pins that --seed is parsed strictly in simulation.seed's range
// (0..2^63-1): negative values would wrap, exponents saturate, fractions
// truncate; all of them, and values past the range, are bad input naming
// the option and the range, before anything is written.
TEST_F(FurrowCliTest, BadSeedExitsTwoNamingTheRange) {
  int k = 0;
  for (const char* seed : {"-5", "1e23", "1.5", "9223372036854775808",
                           "18446744073709551616", "+5", "0x10", "abc", ""}) {
    const std::string out = Path("out_" + std::to_string(k++));
    const CliResult r = Cli({"run", kDefaultScenario, "--out", out, "--seed", seed});
    EXPECT_EQ(r.exit_code, 2) << "--seed '" << seed << "'";
    EXPECT_THAT(r.err, HasSubstr("--seed")) << "--seed '" << seed << "'";
    EXPECT_THAT(r.err, HasSubstr("0..9223372036854775807")) << "--seed '" << seed << "'";
    EXPECT_FALSE(fs::exists(out)) << "--seed '" << seed << "'";
  }
}

// Pins that the largest seed the scenario file accepts is also accepted on
// the command line and reaches summary.json unchanged.
TEST_F(FurrowCliTest, LargestSeedIsAccepted) {
  const std::string out = Path("out");
  const CliResult r = Cli({"run", kDefaultScenario, "--out", out, "--seed",
                           "9223372036854775807", "--duration", "1", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Written as the integer it is (no exponent, no rounding through a
  // double), and read back as that integer.
  EXPECT_THAT(ReadFile(fs::path(out) / "summary.json"),
              HasSubstr("\"seed\": 9223372036854775807,"));
  const nlohmann::json seed = ReadJson(fs::path(out) / "summary.json").at("seed");
  ASSERT_TRUE(seed.is_number_unsigned()) << seed;
  EXPECT_EQ(seed.get<std::uint64_t>(), 9223372036854775807u);
}

// ---------------------------------------------------------------------------
// --realtime [FACTOR]: real-time pacing.

// Pins that `--realtime 20` paces a 2 s run (at least 0.1 s of wall time: a
// lower bound, safe on a loaded machine) and reports the pacing in
// summary.json and in the printed summary.
TEST_F(FurrowCliTest, RealtimeRunIsPacedAndReportsPacing) {
  const std::string out = Path("out");
  const auto start = std::chrono::steady_clock::now();
  const CliResult r = Cli({"run", kDefaultScenario, "--duration", "2",
                           "--realtime", "20", "--out", out});
  const double elapsed_s = std::chrono::duration<double>(
                               std::chrono::steady_clock::now() - start)
                               .count();
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_GE(elapsed_s, 0.1);
  EXPECT_THAT(r.out, ContainsRegex("\npacing +x20 target: lateness p50 "
                                   "[0-9.]+ ms, p99 [0-9.]+ ms, max [0-9.]+ ms; "
                                   "[0-9]+ of [0-9]+ instants late by more "
                                   "than 1 ms; achieved x[0-9.]+ overall"));
  const nlohmann::json s = ReadJson(fs::path(out) / "summary.json");
  EXPECT_EQ(s.at("sim_time_s").get<double>(), 2.0);
  EXPECT_GE(s.at("wall_time_s").get<double>(), 0.1);
  ASSERT_TRUE(s.contains("pacing")) << s.dump(2);
  const nlohmann::json& pacing = s.at("pacing");
  ASSERT_TRUE(pacing.is_object() && !pacing.empty()) << pacing;
  EXPECT_EQ(pacing.at("target_factor").get<double>(), 20.0);
  EXPECT_EQ(pacing.at("deadline_tolerance_s").get<double>(), 1e-3);
  // Counts are integers: every 0.05 s, 0 to 2 s.
  ASSERT_TRUE(pacing.at("instants").is_number_integer()) << pacing;
  EXPECT_EQ(pacing.at("instants").get<long>(), 41);
  ASSERT_TRUE(pacing.at("missed_deadlines").is_number_integer()) << pacing;
  EXPECT_GE(pacing.at("missed_deadlines").get<long>(), 0);
  const double p50 = pacing.at("lateness_p50_s").get<double>();
  const double p99 = pacing.at("lateness_p99_s").get<double>();
  const double max = pacing.at("lateness_max_s").get<double>();
  EXPECT_GE(p50, 0.0);
  EXPECT_LE(p50, p99);
  EXPECT_LE(p99, max * (1.0 + 1e-12));
  EXPECT_GE(pacing.at("lateness_mean_s").get<double>(), 0.0);
  // No instant runs early, so the overall factor cannot exceed the target.
  const double achieved = pacing.at("achieved_factor").get<double>();
  EXPECT_GT(achieved, 0.0);
  EXPECT_LE(achieved, 20.0 * (1.0 + 1e-9));
  EXPECT_EQ(pacing.at("window_s").get<double>(), 5.0);
  EXPECT_GT(pacing.at("window_factor").get<double>(), 0.0);
  EXPECT_GT(pacing.at("window_factor_min").get<double>(), 0.0);
  EXPECT_GE(pacing.at("paced_wall_s").get<double>(), 0.1);
}

// Pins that --realtime alone is real time (factor 1) and does not swallow
// the option after it; and that an unpaced run has no "pacing".
TEST_F(FurrowCliTest, RealtimeWithoutValueIsRealTime) {
  const std::string out = Path("out");
  const auto start = std::chrono::steady_clock::now();
  const CliResult r = Cli({"run", kDefaultScenario, "--duration", "0.3",
                           "--realtime", "--out", out});
  const double elapsed_s = std::chrono::duration<double>(
                               std::chrono::steady_clock::now() - start)
                               .count();
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_GE(elapsed_s, 0.3);
  const nlohmann::json s = ReadJson(fs::path(out) / "summary.json");
  EXPECT_EQ(s.at("pacing").at("target_factor").get<double>(), 1.0);

  const std::string fast = Path("fast");
  ASSERT_EQ(Cli({"run", kDefaultScenario, "--duration", "0.3", "--out", fast})
                .exit_code,
            0);
  const nlohmann::json fast_summary = ReadJson(fs::path(fast) / "summary.json");
  EXPECT_TRUE(fast_summary.is_object()) << fast_summary;
  EXPECT_FALSE(fast_summary.contains("pacing")) << fast_summary.at("pacing");
  // Nor anywhere deeper in the document.
  EXPECT_THAT(ReadFile(fs::path(fast) / "summary.json"),
              ::testing::Not(HasSubstr("\"pacing\"")));
}

// Pins that a --realtime value that is not a positive number is bad input,
// named with what was expected.
TEST_F(FurrowCliTest, BadRealtimeExitsTwo) {
  for (const char* v : {"-1", "abc", "0", "inf", "nan", "2x"}) {
    const std::string out = Path(std::string("out_") + v);
    const CliResult r = Cli({"run", kDefaultScenario, "--duration", "1",
                             "--realtime", v, "--out", out});
    EXPECT_EQ(r.exit_code, 2) << "--realtime " << v;
    EXPECT_THAT(r.err, HasSubstr(std::string("error: --realtime ") + v +
                                 ": expected a real-time factor, a number in "
                                 "(0, 1e9]"))
        << "--realtime " << v;
    EXPECT_FALSE(fs::exists(out)) << "--realtime " << v;
  }
}

// Pins that an --out path that cannot be a directory is bad input.
TEST_F(FurrowCliTest, OutThatIsAFileExitsTwo) {
  const std::string file = Write("not_a_dir", "x");
  const CliResult r = Cli({"run", kDefaultScenario, "--out", file});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--out " + file));
}

// `validate` should reject everything `run` rejects as bad input.
TEST_F(FurrowCliTest, ValidateRejectsWhatRunRejects) {
  const std::string path =
      Write("tiny.yaml", BaseWithLine(7, "  period_s: 1.0e-10"));
  const CliResult v = Cli({"validate", path});
  EXPECT_EQ(v.exit_code, 2);
  const CliResult r = Cli({"run", path, "--out", Path("out")});
  EXPECT_EQ(r.exit_code, 2);
  for (const CliResult* x : {&v, &r}) {
    EXPECT_THAT(x->err, HasSubstr("error: " + path + ":7:13: field "
                                  "'controller.period_s': "));
  }
}

// The asubot open-loop command file as pandas' DataFrame.to_csv() writes it
// on Windows (the row index under an empty header cell, CRLF), and as a
// spreadsheet exports it (a BOM, every cell quoted): both play back to the
// trace of the original file, byte for byte.
TEST_F(FurrowCliTest, CommandFilesFromPandasAndSpreadsheetsPlayBack) {
  const std::string src = std::string(FURROW_SOURCE_DIR) + "/config/scenarios/";
  std::vector<std::vector<std::string>> rows;  // t, speed, steer
  {
    std::istringstream in(ReadFile(src + "data/asubot_commands.csv"));
    std::string line;
    bool header = true;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#') continue;
      if (header) {
        ASSERT_EQ(line, "t,speed,steer");
        header = false;
        continue;
      }
      std::vector<std::string> cells;
      std::stringstream cs(line);
      for (std::string c; std::getline(cs, c, ',');) cells.push_back(c);
      ASSERT_EQ(cells.size(), 3u) << line;
      rows.push_back(cells);
    }
  }
  ASSERT_GT(rows.size(), 2u);
  std::string pandas = ",t,speed,steer\r\n", sheet = "\xEF\xBB\xBF\"t\",\"speed\",\"steer\"\r\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    pandas += std::to_string(i) + "," + rows[i][0] + "," + rows[i][1] + "," + rows[i][2] + "\r\n";
    sheet += "\"" + rows[i][0] + "\",\"" + rows[i][1] + "\",\"" + rows[i][2] + "\"\r\n";
  }
  std::string scenario = ReadFile(src + "asubot_open_loop.yaml");
  const std::string vehicle = "../vehicles/";
  scenario.replace(scenario.find(vehicle), vehicle.size(), src + "../vehicles/");
  const std::string commands = "data/asubot_commands.csv";
  const auto at = scenario.find(commands);
  ASSERT_NE(at, std::string::npos);
  const CliResult ref = Cli({"run", src + "asubot_open_loop.yaml", "--out", Path("ref"),
                             "--quiet"});
  ASSERT_EQ(ref.exit_code, 0) << ref.err;
  for (const auto& [name, text] : {std::pair<std::string, std::string>{"pandas", pandas},
                                   {"sheet", sheet}}) {
    Write(name + ".csv", text);
    std::string s = scenario;
    s.replace(at, commands.size(), Path(name + ".csv"));
    const std::string path = Write(name + ".yaml", s);
    const CliResult r = Cli({"run", path, "--out", Path(name), "--quiet"});
    ASSERT_EQ(r.exit_code, 0) << name << ": " << r.err;
    EXPECT_EQ(ReadFile(Path(name) + "/trace.csv"), ReadFile(Path("ref") + "/trace.csv")) << name;
  }
}

// Pins `run --set`: the run equals a run of the scenario file edited the
// same way (trace byte for byte), and summary.json records the overrides in
// order; a misspelt path gets the loader's "did you mean", a malformed
// option says what it expects, and nothing is written for either.
TEST_F(FurrowCliTest, RunSetIsAnEditedScenarioAndIsRecorded) {
  const std::string src = std::string(FURROW_SOURCE_DIR) + "/config/scenarios/";
  std::string text = ReadFile(src + "asubot_route.yaml");
  auto replace = [&text](const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  };
  replace("../vehicles/", src + "../vehicles/");
  replace("cruise_speed_mps: 1.5", "cruise_speed_mps: 1.2");
  replace("duration_s: 200", "duration_s: 25");
  const std::string edited = Write("edited.yaml", text);
  ASSERT_EQ(Cli({"run", edited, "--out", Path("edited"), "--quiet"}).exit_code, 0);
  const CliResult r = Cli({"run", src + "asubot_route.yaml", "--out", Path("set"), "--set",
                           "controller.cruise_speed_mps=1.2", "--set",
                           "simulation.duration_s=25", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(ReadFile(Path("set") + "/trace.csv"), ReadFile(Path("edited") + "/trace.csv"));
  // Exactly the two overrides, in the order given, each value the YAML text
  // as given (a string, not a number).
  EXPECT_EQ(ReadJson(Path("set") + "/summary.json").at("overrides"),
            nlohmann::json::parse(R"([{"path": "controller.cruise_speed_mps", "value": "1.2"},
                                      {"path": "simulation.duration_s", "value": "25"}])"));
  EXPECT_EQ(ReadJson(Path("edited") + "/summary.json").at("overrides"),
            nlohmann::json::array());

  const CliResult typo = Cli({"run", src + "asubot_route.yaml", "--out", Path("typo"), "--set",
                              "controller.cruise_sped_mps=1.2"});
  EXPECT_EQ(typo.exit_code, 2);
  EXPECT_THAT(typo.err, HasSubstr("unknown key 'cruise_sped_mps'; did you mean "
                                  "'cruise_speed_mps'?"));
  EXPECT_THAT(typo.err, HasSubstr("from --set controller.cruise_sped_mps=1.2"));
  EXPECT_FALSE(fs::exists(Path("typo")));
  for (const char* bad : {"nothing", "=1", "controller.cruise_speed_mps="}) {
    const CliResult m = Cli({"run", src + "asubot_route.yaml", "--out", Path("bad"), "--set",
                             bad});
    EXPECT_EQ(m.exit_code, 2) << bad;
    EXPECT_THAT(m.err, HasSubstr("--set '" + std::string(bad) + "': expected PATH=VALUE"));
    EXPECT_FALSE(fs::exists(Path("bad"))) << bad;
  }
}

// Pins `validate` on study files: every bundled study is ok with its run
// count; a study whose design sets a misspelt field is refused at the
// study's line, exit 2, as `furrow study` would refuse it.
TEST_F(FurrowCliTest, ValidateChecksAStudyWithoutRunningIt) {
  const std::string dir = std::string(FURROW_SOURCE_DIR) + "/config/studies/";
  for (const char* f : {"asubot_speed_cg.yaml", "mink_tag_spacing_quick.yaml",
                        "mink_feeding_arms.yaml"}) {
    const CliResult r = Cli({"validate", dir + f});
    EXPECT_EQ(r.exit_code, 0) << f << r.err;
    EXPECT_THAT(r.out, HasSubstr(": ok (study '")) << f;
    EXPECT_THAT(r.out, ContainsRegex("= (at most )?[0-9]+ runs\\)")) << f;
  }
  const std::string bad = Write(
      "bad_study.yaml",
      "name: x\nscenario: " + std::string(FURROW_SOURCE_DIR) +
          "/config/scenarios/asubot_route.yaml\ndesign:\n"
          "  - {name: s, path: controller.cruise_sped_mps, values: [1]}\n"
          "test_set: {product: [{name: f, path: terrain.default_friction, values: [0.5]}]}\n"
          "criterion: {cost: {metric: xte_max_m}}\n");
  const CliResult r = Cli({"validate", bad});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("did you mean 'cruise_speed_mps'?"));
  EXPECT_THAT(r.err, HasSubstr(bad + ":4:5 design parameter 's'"));
}

// A CSV file written by furrow, as columns by header name (cells as text).
std::map<std::string, std::vector<std::string>> CsvColumns(const std::string& path) {
  std::map<std::string, std::vector<std::string>> cols;
  const std::vector<std::string> lines = Lines(ReadFile(path));
  if (lines.empty()) {
    ADD_FAILURE() << path << " is empty";
    return cols;
  }
  auto cells = [](const std::string& line) {
    std::vector<std::string> out;
    std::stringstream s(line);
    for (std::string f; std::getline(s, f, ',');) out.push_back(f);
    if (!line.empty() && line.back() == ',') out.emplace_back();
    return out;
  };
  const std::vector<std::string> names = cells(lines[0]);
  for (std::size_t k = 1; k < lines.size(); ++k) {
    const std::vector<std::string> c = cells(lines[k]);
    if (c.size() != names.size()) {
      ADD_FAILURE() << path << ":" << k + 1 << ": " << c.size() << " cells for "
                    << names.size() << " columns";
      return {};
    }
    for (std::size_t i = 0; i < c.size(); ++i) cols[names[i]].push_back(c[i]);
  }
  return cols;
}

// Pins the run directory of an EKF feeding run against the run's own
// summary, recomputed from the files: the trace's estimate against the
// truth gives summary.json's localization error (mean and max over the
// same instants), its cumulative correction counters end at the summary's,
// its odometry radius at the summary's final one, and its feeding phase
// starts approaching and ends done; feeding.csv's successes are b_suc and
// its errors the placement errors; route.csv ends at the route's length;
// columns.json describes every trace column.
TEST_F(FurrowCliTest, RunDirectoryHoldsWhatTheRunKnows) {
  const std::string out = Path("feeding");
  const CliResult r = Cli({"run", kSourceDir + "/config/scenarios/mink_feeding.yaml", "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f : {"trace.csv", "summary.json", "columns.json", "route.csv", "feeding.csv",
                        "scene.json"}) {
    EXPECT_TRUE(fs::is_regular_file(fs::path(out) / f)) << f;
    EXPECT_THAT(r.out, HasSubstr((fs::path(out) / f).string())) << f;
  }
  EXPECT_FALSE(fs::exists(fs::path(out) / "coverage.json"));
  const nlohmann::json s = ReadJson(out + "/summary.json");
  auto trace = CsvColumns(out + "/trace.csv");
  ASSERT_FALSE(trace.empty());
  const std::size_t n = trace["t"].size();
  ASSERT_EQ(n, s.at("localization").at("samples").get<std::size_t>());
  double sum = 0.0, max = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double d = std::hypot(std::stod(trace["est_x"][k]) - std::stod(trace["x"][k]),
                                std::stod(trace["est_y"][k]) - std::stod(trace["y"][k]));
    sum += d;
    max = std::max(max, d);
    EXPECT_GE(std::stod(trace["est_var_x"][k]), 0.0);
  }
  EXPECT_NEAR(sum / static_cast<double>(n),
              s.at("localization").at("error_mean_m").get<double>(), 1e-12);
  EXPECT_EQ(max, s.at("localization").at("error_max_m").get<double>());
  for (const char* c : {"landmark_updates", "wall_updates", "tag_updates", "gnss_updates",
                        "rejected"}) {
    EXPECT_EQ(std::stol(trace[c].back()), s.at("localization").at(c).get<long>()) << c;
    EXPECT_EQ(trace[c].front(), "0") << c;
  }
  EXPECT_EQ(std::stod(trace["radius_used"].back()),
            s.at("wheel_radius").at("final_used_m").get<double>());
  EXPECT_EQ(trace["feeding_phase"].front(), "approach");
  EXPECT_EQ(trace["feeding_phase"].back(), "done");
  const std::set<std::string> phases(trace["feeding_phase"].begin(), trace["feeding_phase"].end());
  EXPECT_EQ(phases, (std::set<std::string>{"approach", "deploying", "feeding", "retracting", "done"}));
  EXPECT_EQ(std::stol(trace["feeding_target"].back()), s.at("feeding").at("b_tot").get<long>());

  auto feeding = CsvColumns(out + "/feeding.csv");
  ASSERT_EQ(feeding["success"].size(), s.at("feeding").at("b_tot").get<std::size_t>());
  long successes = 0;
  for (std::size_t k = 0; k < feeding["success"].size(); ++k) {
    successes += std::stol(feeding["success"][k]);
    EXPECT_EQ(std::stod(feeding["error_m"][k]),
              s.at("feeding").at("placement_error_m").at(k).get<double>());
  }
  EXPECT_EQ(successes, s.at("feeding").at("b_suc").get<long>());

  auto route = CsvColumns(out + "/route.csv");
  ASSERT_FALSE(route["s_m"].empty());
  EXPECT_NEAR(std::stod(route["s_m"].back()), s.at("route_length_m").get<double>(), 1e-9);

  const nlohmann::json columns = ReadJson(out + "/columns.json");
  EXPECT_EQ(columns.at("trace.csv").size(), trace.size());
  for (const auto& [name, cells] : trace) {
    EXPECT_TRUE(columns.at("trace.csv").contains(name)) << name;
  }
}

// Pins coverage.json of lego_coverage against summary.json's coverage:
// the cells counted by state, times the cell's area, are the worked,
// overlapped and missed areas.
TEST_F(FurrowCliTest, CoverageCellsAreTheSummarysAreas) {
  const std::string out = Path("coverage");
  ASSERT_EQ(Cli({"run", kSourceDir + "/config/scenarios/lego_coverage.yaml", "--out", out,
                 "--quiet"})
                .exit_code,
            0);
  const nlohmann::json s = ReadJson(out + "/summary.json");
  const nlohmann::json g = ReadJson(out + "/coverage.json");
  double count[4] = {0, 0, 0, 0};
  for (const auto& row : g.at("rows")) {
    for (char c : row.get<std::string>()) ++count[c - '0'];
  }
  const double cell = g.at("cell_m").get<double>();
  EXPECT_EQ(cell, s.at("coverage").at("cell_m").get<double>());
  const double a = cell * cell;
  EXPECT_NEAR((count[2] + count[3]) * a, s.at("coverage").at("worked_area_m2").get<double>(), 1e-6);
  EXPECT_NEAR(count[3] * a, s.at("coverage").at("overlapped_area_m2").get<double>(), 1e-6);
  EXPECT_NEAR(count[1] * a, s.at("coverage").at("missed_area_m2").get<double>(), 1e-6);
  EXPECT_NEAR((count[1] + count[2] + count[3]) * a,
              s.at("coverage").at("field_area_m2").get<double>(), 1e-6);
}

// The shipped GeoJSON field (a WGS84 polygon with a pond) runs to the end
// of its route; summary.json records the field's source and the local
// frame's origin, and the field area leaves the pond out.
TEST_F(FurrowCliTest, GeoJsonFieldScenarioCompletes) {
  const std::string out = Path("skovgaard");
  const CliResult r = Cli({"run", kSourceDir + "/config/scenarios/skovgaard_coverage.yaml",
                           "--out", out, "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json s = ReadJson(fs::path(out) / "summary.json");
  EXPECT_EQ(s.at("status"), "ok");
  EXPECT_TRUE(s.at("route_complete").get<bool>());
  const nlohmann::json& c = s.at("coverage");
  EXPECT_EQ(c.at("field").at("crs"), "OGC:CRS84");
  EXPECT_EQ(c.at("field").at("feature"), "feature 'Skovgaard mark 7'");
  EXPECT_EQ(c.at("field").at("holes"), 1);
  EXPECT_EQ(c.at("field").at("origin_from"), "bounding box centre");
  EXPECT_NEAR(c.at("field").at("origin_lon_lat_deg").at(0).get<double>(), 10.1343, 1e-3);
  EXPECT_NEAR(c.at("field").at("origin_lon_lat_deg").at(1).get<double>(), 56.2220, 1e-3);
  // The field less the pond (about 18,100 m^2 less 700 m^2), to the grid.
  EXPECT_NEAR(c.at("field_area_m2").get<double>(), 18104.0, 60.0);
  EXPECT_LT(c.at("missed_area_m2").get<double>(), 0.05 * c.at("field_area_m2").get<double>());
  const CliResult v =
      Cli({"validate", kSourceDir + "/config/scenarios/skovgaard_coverage.yaml"});
  EXPECT_EQ(v.exit_code, 0) << v.err;
  EXPECT_NE(v.out.find("local ENU origin lon 10.134"), std::string::npos) << v.out;
}

// A broken GeoJSON field is bad input (exit 2) for validate and run, named
// at its file, line and column; a CRS the scenario names that PROJ does
// not know is named at the scenario's key.
TEST_F(FurrowCliTest, BadGeoJsonFieldIsALocatedError) {
  const std::string field = Write("bad.geojson", R"({"type": "Feature", "properties": {"name": "east"},
 "geometry": {"type": "Polygon", "coordinates": [
  [[10.13, 56.22], [10.131, 56.221], [10.131, 56.22], [10.13, 56.221], [10.13, 56.22]]]}})");
  std::string yaml = ReadFile(kSourceDir + "/config/scenarios/skovgaard_coverage.yaml");
  yaml.replace(yaml.find("../vehicles/"), 12, kSourceDir + "/config/vehicles/");
  yaml.replace(yaml.find("geojson: ../fields/skovgaard.geojson"),
               std::string("geojson: ../fields/skovgaard.geojson").size(), "geojson: bad.geojson");
  yaml.replace(yaml.find("      feature: Skovgaard mark 7\n"),
               std::string("      feature: Skovgaard mark 7\n").size(), "");
  const std::string scenario = Write("bad_field.yaml", yaml);
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"validate", scenario},
        std::vector<std::string>{"run", scenario, "--out", Path("o"), "--quiet"}}) {
    const std::string& cmd = args[0];
    const CliResult r = Cli(args);
    EXPECT_EQ(r.exit_code, 2) << cmd;
    EXPECT_NE(r.err.find(field + ":3:4: field 'geometry.coordinates[0][0]': feature 'east': the "
                                 "outer ring at position 0 is self-intersecting: edge 0-1 meets "
                                 "edge 2-3"),
              std::string::npos)
        << cmd << ": " << r.err;
  }
  std::string with_crs = yaml;
  with_crs.replace(with_crs.find("geojson: bad.geojson"), std::string("geojson: bad.geojson").size(),
                   "geojson: bad.geojson\n      crs: EPSG:999999");
  const CliResult r = Cli({"validate", Write("bad_crs.yaml", with_crs)});
  const std::string line = std::to_string(
      1 + std::count(with_crs.begin(), with_crs.begin() + static_cast<std::ptrdiff_t>(
                                                              with_crs.find("crs: EPSG:999999")),
                     '\n'));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bad_crs.yaml:" + line + ":12: field 'route.coverage.field.crs': 'EPSG:999999' is "
                       "not a CRS PROJ knows"),
            std::string::npos)
      << r.err;
}

// Pins that `run` never overwrites an earlier run by accident: a non-empty
// --out is refused (exit 2, the earlier files untouched) unless --force,
// which removes the earlier run's files and plots/ (no stale coverage.json
// of another scenario beside the new trace) and keeps everything else; an existing
// empty directory is fine as it is.
TEST_F(FurrowCliTest, RunRefusesANonEmptyOutUnlessForced) {
  const std::string out = Path("d");
  const std::string coverage = kSourceDir + "/config/scenarios/lego_coverage.yaml";
  const std::string route = kSourceDir + "/config/scenarios/asubot_route.yaml";
  fs::create_directories(out);
  ASSERT_EQ(Cli({"run", coverage, "--out", out, "--duration", "5", "--quiet"}).exit_code, 0);
  ASSERT_TRUE(fs::exists(out + "/coverage.json"));
  const std::string first = ReadFile(out + "/trace.csv");
  const CliResult again = Cli({"run", route, "--out", out, "--duration", "2"});
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_THAT(again.err, HasSubstr("--out " + out + ": the directory is not empty; pass --force"));
  EXPECT_EQ(ReadFile(out + "/trace.csv"), first);
  Write("d/notes.txt", "mine\n");
  fs::create_directories(out + "/plots");
  Write("d/plots/path.png", "an earlier run's figure");
  const CliResult forced = Cli({"run", route, "--out", out, "--duration", "2", "--force", "--quiet"});
  ASSERT_EQ(forced.exit_code, 0) << forced.err;
  EXPECT_FALSE(fs::exists(out + "/coverage.json"));
  EXPECT_FALSE(fs::exists(out + "/plots"));
  EXPECT_EQ(ReadFile(out + "/notes.txt"), "mine\n");
  EXPECT_EQ(ReadJson(out + "/summary.json").at("scenario"), "asubot_route");
}

}  // namespace
