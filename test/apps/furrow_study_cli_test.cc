// Tests of `furrow study` (FURROW_CLI) on the ASuBot route: results do not
// depend on --jobs, a killed study resumes to the uninterrupted results, an
// impossible combination is recorded and does not stop the study, an
// existing study directory is never overwritten, a study above --max-runs
// is refused before anything is written, a full disk stops a study with a
// true message and it resumes elsewhere, and the bundled studies load.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "furrow/core/error.h"
#include "furrow/io/scenario_loader.h"
#include "furrow/io/study_journal.h"
#include "furrow/io/study_loader.h"
#include "../file_text.h"
#include "../input_error_message.h"
#include "../temp_dir.h"

extern char** environ;

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const std::string kSourceDir = FURROW_SOURCE_DIR;

using furrow_test::ReadFile;
using furrow_test::Lines;
// runs.csv without its last column (wall_time_s, the one column that may
// differ between runs of the same study).
std::string WithoutWallTime(const std::string& csv) {
  std::string out;
  for (const auto& l : Lines(csv)) out += l.substr(0, l.rfind(',')) + "\n";
  return out;
}

struct Cli {
  int exit_code = -1;
  std::string out, err;
};

class FurrowStudyTest : public ::testing::Test {
 protected:
  // A study over the ASuBot route shortened to `duration_s`: CG shift x
  // speed, over two frictions.
  fs::path WriteStudy(const std::string& name, int n_cg, double duration_s,
                      const std::string& extra_design = "") {
    std::ostringstream s;
    s << "name: " << name << "\n"
      << "scenario: " << kSourceDir << "/config/scenarios/asubot_route.yaml\n"
      << "seed: 3\n"
      << "design:\n"
      << "  - name: cg_shift_back_m\n    path: cg_shift_back_m\n"
      << "    range: {min: 0.0, max: " << 0.1 * (n_cg - 1) << ", step: 0.1}\n"
      << "  - name: speed_mps\n    path: controller.cruise_speed_mps\n"
      << "    values: [1.0, 2.0]\n"
      << "  - name: length\n    alternatives:\n"
      << "      - {name: short, set: {simulation.duration_s: " << duration_s << "}}\n"
      << extra_design
      << "test_set:\n  product:\n"
      << "    - {name: friction, path: terrain.default_friction, values: [0.55, 0.7]}\n"
      << "criterion:\n  constraints:\n    - {metric: xte_max_m, le: 0.2}\n"
      << "  cost: {metric: xte_max_m}\n  over_test_set: max\n"
      << "tables:\n  - {x: cg_shift_back_m, y: speed_mps, file: speed_schedule.yaml}\n";
    const fs::path p = dir_ / (name + ".yaml");
    std::ofstream(p) << s.str();
    return p;
  }

  // Runs the CLI in a child process whose files may grow to `limit_bytes`
  // (the soft RLIMIT_FSIZE, SIGXFSZ ignored: a write past it fails with
  // EFBIG, as on a full disk). stdout and stderr are not limited.
  Cli RunWithFileSizeLimit(rlim_t limit_bytes, const std::vector<std::string>& args) {
    const fs::path out = dir_ / "stdout.txt", err = dir_ / "stderr.txt";
    std::vector<std::string> all = {FURROW_CLI};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    const int out_fd = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err_fd = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const pid_t pid = fork();
    if (pid == 0) {
      signal(SIGXFSZ, SIG_IGN);  // kept across exec
      struct rlimit rl {};
      getrlimit(RLIMIT_FSIZE, &rl);
      rl.rlim_cur = limit_bytes;
      if (setrlimit(RLIMIT_FSIZE, &rl) != 0) _exit(90);
      dup2(out_fd, STDOUT_FILENO);
      dup2(err_fd, STDERR_FILENO);
      const int null_fd = ::open("/dev/null", O_RDONLY);
      dup2(null_fd, STDIN_FILENO);
      execv(FURROW_CLI, argv.data());
      _exit(91);
    }
    ::close(out_fd);
    ::close(err_fd);
    int status = 0;
    waitpid(pid, &status, 0);
    Cli r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = ReadFile(out);
    r.err = ReadFile(err);
    return r;
  }

  Cli Run(const std::vector<std::string>& args) {
    const fs::path out = dir_ / "stdout.txt", err = dir_ / "stderr.txt";
    std::string cmd = "exec '" + std::string(FURROW_CLI) + "'";
    for (const auto& a : args) cmd += " '" + a + "'";
    cmd += " </dev/null >'" + out.string() + "' 2>'" + err.string() + "'";
    const int status = std::system(cmd.c_str());
    Cli r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = ReadFile(out);
    r.err = ReadFile(err);
    return r;
  }

  furrow_test::TempDir tmp_;
  fs::path dir_ = tmp_.path();
};

// Pins that --jobs is a plain integer in 0..256 (0: all cores): a negative,
// fractional, exponent, overflowing, non-numeric or too large value (which
// used to abort when the threads could not be started) is bad input naming
// the option, the value and the range, and no study directory is made.
TEST_F(FurrowStudyTest, BadJobsExitsTwoNamingTheRange) {
  const fs::path study = WriteStudy("badjobs", 1, 2.0);
  int k = 0;
  for (const char* jobs : {"-1", "257", "100000", "1.5", "1e2", "99999999999999999999",
                           "abc"}) {
    const fs::path out = dir_ / ("out_" + std::to_string(k++));
    const Cli r = Run({"study", study.string(), "--out", out.string(), "--jobs", jobs});
    EXPECT_EQ(r.exit_code, 2) << "--jobs " << jobs;
    EXPECT_THAT(r.err, HasSubstr("--jobs: " + std::string(jobs) +
                                 ": expected an integer in 0..256"));
    EXPECT_FALSE(fs::exists(out)) << "--jobs " << jobs;
  }
  const Cli help = Run({"study", "--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_THAT(help.out, HasSubstr("at most 256"));
}

// Pins that --jobs 0 keeps its meaning, all cores, and the maximum is
// accepted.
TEST_F(FurrowStudyTest, JobsZeroAndTheMaximumAreAccepted) {
  const fs::path study = WriteStudy("zerojobs", 1, 2.0);
  const Cli r0 = Run({"study", study.string(), "--out", (dir_ / "a").string(), "--jobs", "0"});
  EXPECT_EQ(r0.exit_code, 0) << r0.err;
  const Cli r1 = Run({"study", study.string(), "--out", (dir_ / "b").string(), "--jobs", "256"});
  EXPECT_EQ(r1.exit_code, 0) << r1.err;
  EXPECT_THAT(r1.err, HasSubstr("on 256 threads"));
}

TEST_F(FurrowStudyTest, ResultsDoNotDependOnTheJobCount) {
  const fs::path study = WriteStudy("jobs", 3, 20.0);
  const fs::path a = dir_ / "a", b = dir_ / "b";
  const Cli r1 = Run({"study", study.string(), "--out", a.string(), "--jobs", "1"});
  ASSERT_EQ(r1.exit_code, 0) << r1.err;
  const Cli r2 = Run({"study", study.string(), "--out", b.string(), "--jobs", "2"});
  ASSERT_EQ(r2.exit_code, 0) << r2.err;
  EXPECT_THAT(r1.out, HasSubstr("12 runs"));
  for (const char* f : {"candidates.csv", "summary.json", "paths.csv", "route.csv",
                        "speed_schedule.yaml"}) {
    EXPECT_EQ(ReadFile(a / f), ReadFile(b / f)) << f;
    EXPECT_FALSE(ReadFile(a / f).empty()) << f;
  }
  EXPECT_EQ(WithoutWallTime(ReadFile(a / "runs.csv")),
            WithoutWallTime(ReadFile(b / "runs.csv")));
  // 3 CG shifts x 2 speeds x 1 length = 6 candidates, x 2 frictions.
  EXPECT_EQ(Lines(ReadFile(a / "runs.csv")).size(), 13u);
  EXPECT_EQ(Lines(ReadFile(a / "candidates.csv")).size(), 7u);
}

TEST_F(FurrowStudyTest, TheSpeedTableIsAScheduleTheScenarioReads) {
  const fs::path study = WriteStudy("table", 3, 20.0);
  const fs::path out = dir_ / "out";
  ASSERT_EQ(Run({"study", study.string(), "--out", out.string()}).exit_code, 0);
  // The table's first row, [x, v].
  const std::string table = ReadFile(out / "speed_schedule.yaml");
  const auto row = table.find("  - [");
  ASSERT_NE(row, std::string::npos) << table;
  double x = 0.0, v = 0.0;
  ASSERT_EQ(std::sscanf(table.c_str() + row, "  - [%lf, %lf]", &x, &v), 2);
  // The same x and v in candidates.csv: viable, and no viable candidate at
  // that x is faster with every slower one viable (only 1.0 and 2.0 here).
  const std::string cands = ReadFile(out / "candidates.csv");
  char want[64];
  std::snprintf(want, sizeof(want), "%g,%g,short,2,0,1,", x, v);
  EXPECT_THAT(cands, HasSubstr(want));

  // A scenario at that CG shift reading the file cruises at v.
  std::string scen = ReadFile(kSourceDir + "/config/scenarios/asubot_route.yaml");
  auto replace = [&scen](const std::string& from, const std::string& to) {
    const auto at = scen.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    scen.replace(at, from.size(), to);
  };
  replace("../vehicles/", kSourceDir + "/config/vehicles/");
  replace("cg_shift_back_m: 0.0", "cg_shift_back_m: " + std::to_string(x));
  replace("  cruise_speed_mps: 1.5",
          "  cruise_speed_mps: 1.5\n  speed_schedule: out/speed_schedule.yaml");
  std::ofstream(dir_ / "scheduled.yaml") << scen;
  const furrow::LoadedScenario ls = furrow::LoadScenario((dir_ / "scheduled.yaml").string());
  EXPECT_DOUBLE_EQ(ls.scenario.mission.tracker.cruise_speed_mps, v);
}

TEST_F(FurrowStudyTest, PlotRendersTheFigures) {
  const fs::path study = WriteStudy("plot", 3, 20.0);
  const fs::path out = dir_ / "out";
  ASSERT_EQ(Run({"study", study.string(), "--out", out.string()}).exit_code, 0);
  const Cli r = Run({"plot", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f : {"paths.png", "viable_map.png", "boxplot_cost.png",
                        "boxplot_xte_max_m.png"}) {
    const fs::path png = out / "plots" / f;
    ASSERT_TRUE(fs::exists(png)) << f << "\n" << r.out << r.err;
    EXPECT_EQ(ReadFile(png).substr(1, 3), "PNG") << f;
  }
  const Cli missing = Run({"plot", (dir_ / "nothing").string()});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_THAT(missing.err, HasSubstr("nothing"));
}

TEST_F(FurrowStudyTest, AKilledStudyResumesToTheUninterruptedResults) {
  const fs::path study = WriteStudy("resume", 5, 60.0);
  const fs::path full = dir_ / "full", part = dir_ / "part";
  ASSERT_EQ(Run({"study", study.string(), "--out", full.string(), "--jobs", "2"}).exit_code, 0);

  // Start the same study, kill it (SIGKILL: no clean-up) once a few runs
  // are in its journal.
  std::vector<std::string> args = {FURROW_CLI, "study", study.string(), "--out",
                                   part.string(), "--jobs", "1", "--quiet"};
  std::vector<char*> argv;
  for (auto& s : args) argv.push_back(s.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, FURROW_CLI, nullptr, nullptr, argv.data(), environ), 0);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  std::size_t rows = 0;
  while (std::chrono::steady_clock::now() < deadline) {
    rows = Lines(ReadFile(part / "runs.csv")).size();
    if (rows >= 4) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the study finished before it could be killed";
  const std::size_t journal_rows = Lines(ReadFile(part / "runs.csv")).size() - 1;
  ASSERT_GE(journal_rows, 3u);
  ASSERT_LT(journal_rows, 20u);
  EXPECT_FALSE(fs::exists(part / "summary.json"));

  // Without --resume the directory is refused; with it the study finishes.
  const Cli refused = Run({"study", study.string(), "--out", part.string()});
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_THAT(refused.err, HasSubstr("--resume"));
  const Cli resumed = Run({"study", study.string(), "--out", part.string(), "--resume",
                           "--jobs", "2"});
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_THAT(resumed.out, HasSubstr(std::to_string(journal_rows) + " resumed"));
  for (const char* f : {"candidates.csv", "summary.json", "paths.csv", "speed_schedule.yaml"}) {
    EXPECT_EQ(ReadFile(full / f), ReadFile(part / f)) << f;
  }
  EXPECT_EQ(WithoutWallTime(ReadFile(full / "runs.csv")),
            WithoutWallTime(ReadFile(part / "runs.csv")));
}

// Lines of `text` whose first cell is `id` (paths.csv rows of one run).
std::string RowsOfRun(const std::string& text, const std::string& id) {
  std::string out;
  for (const auto& l : Lines(text)) {
    if (l.rfind(id + ",", 0) == 0) out += l + "\n";
  }
  return out;
}

TEST_F(FurrowStudyTest, AnOrphanPathDoesNotDoubleTheRerunsPath) {
  const fs::path study = WriteStudy("orphan", 2, 10.0);
  const fs::path full = dir_ / "full", part = dir_ / "part";
  ASSERT_EQ(Run({"study", study.string(), "--out", full.string(), "--jobs", "1"}).exit_code, 0);
  const std::string full_runs = ReadFile(full / "runs.csv");
  const std::string full_paths = ReadFile(full / "paths.csv");
  const std::vector<std::string> run_lines = Lines(full_runs);
  ASSERT_GE(run_lines.size(), 4u);
  ASSERT_FALSE(RowsOfRun(full_paths, "2").empty());

  // Killed after run 2's path was written, before its row: runs 0 and 1
  // journalled, paths of 0, 1 and 2.
  fs::create_directories(part);
  fs::copy_file(full / "study_fingerprint.txt", part / "study_fingerprint.txt");
  std::ofstream(part / "runs.csv") << run_lines[0] << "\n" << run_lines[1] << "\n"
                                   << run_lines[2] << "\n";
  std::ofstream(part / "paths.csv") << "run_id,x_m,y_m\n" << RowsOfRun(full_paths, "0")
                                    << RowsOfRun(full_paths, "1")
                                    << RowsOfRun(full_paths, "2");
  // Opening the journal drops the orphan path ...
  {
    const furrow::LoadedStudy loaded = furrow::LoadStudy(study.string());
    furrow::StudyJournal journal(loaded, part.string(), true);
    EXPECT_EQ(journal.cache().size(), 2u);
  }
  EXPECT_EQ(ReadFile(part / "paths.csv"), "run_id,x_m,y_m\n" + RowsOfRun(full_paths, "0") +
                                              RowsOfRun(full_paths, "1"));
  // ... so that when the resumed study journals run 2 again (and is killed
  // once more), run 2 has its path once, not twice.
  std::ofstream(part / "paths.csv", std::ios::app) << RowsOfRun(full_paths, "2");
  std::ofstream(part / "runs.csv", std::ios::app) << run_lines[3] << "\n";
  const Cli resumed = Run({"study", study.string(), "--out", part.string(), "--resume"});
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_EQ(ReadFile(part / "paths.csv"), full_paths);
  EXPECT_EQ(WithoutWallTime(ReadFile(part / "runs.csv")), WithoutWallTime(full_runs));
}

TEST_F(FurrowStudyTest, ADamagedJournalIsNamedNotACrash) {
  const fs::path study = WriteStudy("damaged", 2, 10.0);
  const fs::path out = dir_ / "out";
  ASSERT_EQ(Run({"study", study.string(), "--out", out.string(), "--jobs", "1"}).exit_code, 0);
  // The seed of the second run (line 3), a complete row: not torn, damaged.
  std::vector<std::string> lines = Lines(ReadFile(out / "runs.csv"));
  const std::vector<std::string> header = {"run_id", "candidate", "instance", "evaluation",
                                           "cg_shift_back_m", "speed_mps", "length", "friction",
                                           "seed"};
  std::string& row = lines[2];
  std::size_t at = 0;
  for (std::size_t k = 0; k + 1 < header.size(); ++k) at = row.find(',', at) + 1;
  row.replace(at, row.find(',', at) - at, "12x");
  {
    std::ofstream f(out / "runs.csv");
    for (const auto& l : lines) f << l << "\n";
  }
  const Cli r = Run({"study", study.string(), "--out", out.string(), "--resume"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("runs.csv:3"));
  EXPECT_THAT(r.err, HasSubstr("'seed'"));
  EXPECT_THAT(r.err, HasSubstr("12x"));

  // A damaged paths.csv row likewise.
  ASSERT_EQ(Run({"study", study.string(), "--out", (dir_ / "out2").string()}).exit_code, 0);
  std::ofstream(dir_ / "out2" / "paths.csv", std::ios::app) << "x7,1,2\n";
  const Cli r2 = Run({"study", study.string(), "--out", (dir_ / "out2").string(), "--resume"});
  EXPECT_EQ(r2.exit_code, 2) << r2.err;
  EXPECT_THAT(r2.err, HasSubstr("paths.csv:"));
  EXPECT_THAT(r2.err, HasSubstr("run_id"));
}

TEST_F(FurrowStudyTest, ResumeRefusesAChangedStudy) {
  const fs::path study = WriteStudy("changed", 2, 10.0);
  const fs::path out = dir_ / "out";
  ASSERT_EQ(Run({"study", study.string(), "--out", out.string()}).exit_code, 0);
  // The same columns, other friction values: the journalled runs no longer
  // belong to this study.
  std::string text = ReadFile(study);
  text.replace(text.find("[0.55, 0.7]"), 11, "[0.5, 0.7]");
  std::ofstream(study) << text;
  const Cli r = Run({"study", study.string(), "--out", out.string(), "--resume"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("changed since"));
  EXPECT_THAT(r.err, HasSubstr("0.55"));
}

TEST_F(FurrowStudyTest, ResumeRefusesAnEditedScenario) {
  std::string scen = ReadFile(kSourceDir + "/config/scenarios/asubot_route.yaml");
  scen.replace(scen.find("../vehicles/"), 12, kSourceDir + "/config/vehicles/");
  std::ofstream(dir_ / "base.yaml") << scen;
  std::string study = ReadFile(WriteStudy("edited", 2, 10.0));
  const std::string from = kSourceDir + "/config/scenarios/asubot_route.yaml";
  study.replace(study.find(from), from.size(), (dir_ / "base.yaml").string());
  std::ofstream(dir_ / "edited.yaml") << study;
  const fs::path out = dir_ / "out";
  ASSERT_EQ(Run({"study", (dir_ / "edited.yaml").string(), "--out", out.string()}).exit_code, 0);
  scen.replace(scen.find("lookahead_m: 2.0"), 16, "lookahead_m: 2.5");
  std::ofstream(dir_ / "base.yaml") << scen;
  const Cli r = Run({"study", (dir_ / "edited.yaml").string(), "--out", out.string(), "--resume"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("changed since"));
  EXPECT_THAT(r.err, HasSubstr("base.yaml"));
}

TEST_F(FurrowStudyTest, AnImpossibleCombinationIsRecordedNotFatal) {
  // Each value loads on its own; cruise 2.0 m/s with a 1.8 m/s top speed
  // does not.
  const fs::path study = WriteStudy(
      "impossible", 2, 10.0,
      "  - name: top_speed_mps\n    path: vehicle.drive.max_speed_mps\n"
      "    values: [2.5, 1.8]\n");
  const fs::path out = dir_ / "out";
  const Cli r = Run({"study", study.string(), "--out", out.string(), "--jobs", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string runs = ReadFile(out / "runs.csv");
  int load_errors = 0, ok = 0;
  for (const auto& l : Lines(runs)) {
    if (l.find(",load_error,") != std::string::npos) {
      ++load_errors;
      EXPECT_THAT(l, HasSubstr("max_speed_mps"));
    }
    if (l.find(",ok,") != std::string::npos) ++ok;
  }
  // 2 CG x (speed 2.0, top 1.8) x 2 frictions.
  EXPECT_EQ(load_errors, 4);
  EXPECT_EQ(ok, 12);
  EXPECT_THAT(r.out, HasSubstr("4 failed"));
}

TEST_F(FurrowStudyTest, BadStudyFilesExitTwoNamingTheLine) {
  const fs::path study = dir_ / "bad.yaml";
  std::ofstream(study) << "name: bad\n"
                       << "scenario: " << kSourceDir << "/config/scenarios/asubot_route.yaml\n"
                       << "design:\n"
                       << "  - name: speed_mps\n"
                       << "    path: controller.cruise_sped_mps\n"
                       << "    values: [1.0]\n"
                       << "criterion:\n  cost: {metric: xte_max_m}\n";
  const Cli r = Run({"study", study.string(), "--out", (dir_ / "o").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("cruise_sped_mps"));
  EXPECT_THAT(r.err, HasSubstr("bad.yaml:4"));
  EXPECT_THAT(r.err, HasSubstr("cruise_speed_mps"));  // the suggestion

  std::ofstream(study) << "name: bad\n"
                       << "scenario: " << kSourceDir << "/config/scenarios/asubot_route.yaml\n"
                       << "design:\n"
                       << "  - {name: speed_mps, path: controller.cruise_speed_mps, values: [1.0]}\n"
                       << "criterion:\n  cost: {metric: xte_maxx_m}\n";
  const Cli r2 = Run({"study", study.string(), "--out", (dir_ / "o").string()});
  EXPECT_EQ(r2.exit_code, 2);
  EXPECT_THAT(r2.err, HasSubstr("bad.yaml:6"));
  EXPECT_THAT(r2.err, HasSubstr("xte_maxx_m"));
}

TEST_F(FurrowStudyTest, AParameterNamedLikeAMetricWithoutUnitIsRejectedAtItsLine) {
  // "collisions" has no unit suffix: the suggested name must still be
  // formed (it once threw std::out_of_range and exited 1 without a line).
  const fs::path study = dir_ / "metric_name.yaml";
  std::ofstream(study) << "name: metric_name\n"
                       << "scenario: " << kSourceDir << "/config/scenarios/asubot_route.yaml\n"
                       << "design:\n"
                       << "  - {name: collisions, path: controller.cruise_speed_mps, values: [1.0]}\n"
                       << "criterion:\n  cost: {metric: xte_max_m}\n";
  const Cli r = Run({"study", study.string(), "--out", (dir_ / "o").string()});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("metric_name.yaml:4"));
  EXPECT_THAT(r.err, HasSubstr("collisions_set"));
  EXPECT_FALSE(fs::exists(dir_ / "o" / "runs.csv"));
}

TEST_F(FurrowStudyTest, ASearchOverAOneValueRangeIsRejectedAtItsLine) {
  // It used to exit 1 (golden section) or 2 without a line (NLopt), after
  // creating the study directory's journal.
  for (const char* method : {"golden_section", "nlopt"}) {
    SCOPED_TRACE(method);
    const fs::path study = dir_ / "one_value.yaml";
    std::ofstream(study) << "name: one_value\n"
                         << "scenario: " << kSourceDir << "/config/scenarios/asubot_route.yaml\n"
                         << "design:\n"
                         << "  - name: speed_mps\n"
                         << "    path: controller.cruise_speed_mps\n"
                         << "    range: {min: 1.0, max: 1.0, step: 0.1}\n"
                         << "criterion:\n  cost: {metric: xte_max_m}\n"
                         << "search:\n  method: " << method << "\n"
                         << "  parameters: [speed_mps]\n";
    const fs::path out = dir_ / (std::string("o_") + method);
    const Cli r = Run({"study", study.string(), "--out", out.string()});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_THAT(r.err, HasSubstr("one_value.yaml:11"));
    EXPECT_THAT(r.err, HasSubstr("max > min"));
    EXPECT_FALSE(fs::exists(out / "runs.csv"));
  }
}

TEST_F(FurrowStudyTest, ALongRangeLoadsWithoutAScenarioLoadPerValue) {
  // 100 001 grid values of a searched range (whose step a search does not
  // use): loading each against the scenario took minutes (hours at
  // 1e7 values), and the journal's fingerprint listed every value.
  const fs::path study = dir_ / "long_range.yaml";
  std::ofstream(study) << "name: long_range\n"
                       << "scenario: " << kSourceDir << "/config/scenarios/asubot_route.yaml\n"
                       << "design:\n"
                       << "  - name: speed_mps\n"
                       << "    path: controller.cruise_speed_mps\n"
                       << "    range: {min: 1.0, max: 2.0, step: 1.0e-5}\n"
                       << "criterion:\n  cost: {metric: xte_max_m}\n"
                       << "search:\n  method: golden_section\n"
                       << "  parameters: [speed_mps]\n  tolerance: 0.3\n";
  const auto t0 = std::chrono::steady_clock::now();
  const furrow::LoadedStudy loaded = furrow::LoadStudy(study.string());
  const double load_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(loaded.study.design[0].GridSize(), 100001u);
  EXPECT_LT(load_s, 20.0);
  {
    furrow::StudyJournal journal(loaded, (dir_ / "o").string(), false);
  }
  EXPECT_LT(fs::file_size(dir_ / "o" / "study_fingerprint.txt"), 1000u);

  // Its ends are still checked against the scenario.
  std::string text = ReadFile(study);
  text.replace(text.find("max: 2.0"), 8, "max: 3.0");
  std::ofstream(study) << text;
  SCOPED_TRACE("a range beyond the vehicle's top speed must not load");
  EXPECT_THAT(
      furrow::InputErrorMessage([&] { furrow::LoadStudy(study.string()); }),
      HasSubstr("max_speed_mps"));
}

TEST_F(FurrowStudyTest, AFieldReplacedByALaterParameterIsRejected) {
  // A run applies 'set', the design parameters, the test set and then its
  // seed; a later one that sets the same field made the earlier one do
  // nothing, silently (every candidate ran the test set's speed).
  const std::string head = "name: overlap\nscenario: " + kSourceDir +
                           "/config/scenarios/asubot_route.yaml\n"
                           "criterion:\n  cost: {metric: xte_max_m}\n";
  const std::string speed =
      "  - {name: speed_mps, path: controller.cruise_speed_mps, values: [1.0, 2.0]}\n";
  const struct {
    std::string body, line, what;
  } cases[] = {
      {"design:\n" + speed +
           "  - {name: again, path: controller.cruise_speed_mps, values: [1.5]}\n",
       "overlap.yaml:6", "design parameter 'again'"},
      {"design:\n" + speed + "test_set:\n  product:\n"
           "    - {name: s, path: controller.cruise_speed_mps, values: [1.5]}\n",
       "overlap.yaml:6", "test parameter 's'"},
      {"design:\n" + speed + "test_set:\n  product:\n"
           "    - {name: s, path: controller, values: [{cruise_speed_mps: 1.5}]}\n",
       "overlap.yaml:6", "test parameter 's' sets 'controller'"},
      {"design:\n" + speed + "  - {name: seed_set, path: simulation.seed, values: [1, 2]}\n",
       "overlap.yaml:7", "simulation.seed"},
      {"set: {simulation.seed: 4}\ndesign:\n" + speed, "overlap.yaml:5", "simulation.seed"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.body);
    const fs::path study = dir_ / "overlap.yaml";
    std::ofstream(study) << head << c.body;
    const Cli r = Run({"study", study.string(), "--out", (dir_ / "o").string()});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_THAT(r.err, HasSubstr(c.line));
    EXPECT_THAT(r.err, HasSubstr(c.what));
  }
  // Distinct fields are fine ('set' is meant to be overridden and is not
  // checked against the parameters).
  const fs::path study = dir_ / "nested.yaml";
  std::ofstream(study) << head << "set: {simulation.duration_s: 2}\n"
                       << "design:\n"
                       << "  - name: tracker\n    alternatives:\n"
                       << "      - {name: slow, set: {controller.cruise_speed_mps: 1.0}}\n"
                       << "test_set:\n  product:\n"
                       << "    - {name: f, path: terrain.default_friction, values: [0.6]}\n";
  const Cli ok = Run({"study", study.string(), "--out", (dir_ / "nested").string()});
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
}

TEST_F(FurrowStudyTest, ATestParameterDefinedTwiceIsNamedAtItsLine) {
  // It was reported by Study::Check at the file's first line.
  const fs::path study = dir_ / "twice.yaml";
  std::ofstream(study) << "name: twice\n"
                       << "scenario: " << kSourceDir << "/config/scenarios/asubot_route.yaml\n"
                       << "design:\n"
                       << "  - {name: speed_mps, path: controller.cruise_speed_mps, values: [1.0]}\n"
                       << "test_set:\n  product:\n"
                       << "    - {name: f, path: terrain.default_friction, values: [0.5]}\n"
                       << "    - {name: f, path: initial_pose.x_m, values: [0.0]}\n"
                       << "criterion:\n  cost: {metric: xte_max_m}\n";
  const Cli r = Run({"study", study.string(), "--out", (dir_ / "o").string()});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("twice.yaml:8"));
  EXPECT_THAT(r.err, HasSubstr("'f' is defined twice"));
}

// Pins the run limit: a study whose parameters multiply beyond --max-runs
// (default 10 million) is refused in well under a second with exit 2, a
// message naming every parameter and its size, the product and the limit,
// and no study directory; a 1e12-value range and a 1e9-instance test set are
// counted, not made; a study at the limit runs.
TEST_F(FurrowStudyTest, AStudyAboveMaxRunsIsRefusedBeforeAnythingIsWritten) {
  const std::string head = "name: big\nscenario: " + kSourceDir +
                           "/config/scenarios/asubot_route.yaml\ndesign:\n";
  const std::string criterion = "criterion:\n  cost: {metric: xte_max_m}\n";
  const fs::path grid = dir_ / "grid.yaml";
  std::ofstream(grid)
      << head
      << "  - {name: cg_shift_back_m, path: cg_shift_back_m, range: {min: 0, max: 0.999, step: 0.001}}\n"
      << "  - {name: speed_mps, path: controller.cruise_speed_mps, range: {min: 1, max: 1.999, step: 0.001}}\n"
      << "  - {name: friction_set, path: terrain.default_friction, range: {min: 0.1, max: 1.099, step: 0.001}}\n"
      << "test_set:\n  product:\n"
      << "    - {name: seed_set, path: simulation.seed, values: [1, 2, 3]}\n"
      << criterion;
  const fs::path range = dir_ / "range.yaml";
  std::ofstream(range)
      << head
      << "  - {name: speed_mps, path: controller.cruise_speed_mps, range: {min: 1, max: 2, step: 1.0e-12}}\n"
      << criterion;
  std::string thousand;
  for (int i = 0; i < 1000; ++i) thousand += (i ? ", " : "") + std::to_string(i);
  const fs::path tests = dir_ / "tests.yaml";
  std::ofstream(tests)
      << head << "  - {name: speed_mps, path: controller.cruise_speed_mps, values: [1.0, 2.0]}\n"
      << "test_set:\n  product:\n"
      << "    - {name: s1, path: simulation.seed, values: [" << thousand << "]}\n"
      << "    - {name: x1, path: initial_pose.x_m, values: [" << thousand << "]}\n"
      << "    - {name: y1, path: initial_pose.y_m, values: [" << thousand << "]}\n"
      << criterion;
  struct Case {
    fs::path study;
    std::string message;
  };
  for (const Case& c :
       {Case{grid, "grid.yaml:4:3: field 'design': study has cg_shift_back_m 1000 x speed_mps "
                   "1000 x friction_set 1000 = 1000000000 candidates x 3 test instances "
                   "(seed_set 3) = 3000000000 runs, above --max-runs 200000"},
        Case{range, "study has speed_mps 1000000000001 candidates x 1 test instance = "
                    "1000000000001 runs, above --max-runs 200000"},
        Case{tests, "study has speed_mps 2 candidates x 1000000000 test instances (s1 1000 x "
                    "x1 1000 x y1 1000) = 2000000000 runs, above --max-runs 200000"}}) {
    SCOPED_TRACE(c.study.string());
    const fs::path out = dir_ / ("out_" + c.study.stem().string());
    const auto t0 = std::chrono::steady_clock::now();
    const Cli r = Run({"study", c.study.string(), "--out", out.string()});
    const double took =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_THAT(r.err, HasSubstr(c.message));
    EXPECT_FALSE(fs::exists(out));
    EXPECT_LT(took, 20.0);
  }
  // --max-runs raises the limit; the count is still checked against it.
  const Cli raised = Run({"study", grid.string(), "--out", (dir_ / "raised").string(),
                          "--max-runs", "2999999999"});
  EXPECT_EQ(raised.exit_code, 2);
  EXPECT_THAT(raised.err, HasSubstr("= 3000000000 runs, above --max-runs 2999999999"));

  // A small study of 1 x 2 x 1 candidates x 2 frictions = 4 runs.
  const fs::path small = WriteStudy("small", 1, 2.0);
  const Cli below = Run({"study", small.string(), "--out", (dir_ / "below").string(),
                         "--max-runs", "3"});
  EXPECT_EQ(below.exit_code, 2);
  EXPECT_THAT(below.err, HasSubstr("cg_shift_back_m 1 x speed_mps 2 x length 1 = 2 candidates "
                                   "x 2 test instances (friction 2) = 4 runs, above "
                                   "--max-runs 3"));
  EXPECT_FALSE(fs::exists(dir_ / "below"));
  const Cli at = Run({"study", small.string(), "--out", (dir_ / "at").string(),
                      "--max-runs", "4", "--quiet"});
  EXPECT_EQ(at.exit_code, 0) << at.err;
}

// Pins that --max-runs is a plain integer in 1..1e12.
TEST_F(FurrowStudyTest, BadMaxRunsExitsTwoNamingTheRange) {
  const fs::path study = WriteStudy("badmax", 1, 2.0);
  for (const char* v : {"0", "-1", "1.5", "1e7", "1000000000001", "abc"}) {
    const fs::path out = dir_ / "out";
    const Cli r = Run({"study", study.string(), "--out", out.string(), "--max-runs", v});
    EXPECT_EQ(r.exit_code, 2) << "--max-runs " << v;
    EXPECT_THAT(r.err, HasSubstr("--max-runs: " + std::string(v) +
                                 ": expected an integer in 1..1000000000000"));
    EXPECT_FALSE(fs::exists(out)) << "--max-runs " << v;
  }
}

// Pins the study on a full disk (a file-size limit on the CLI's process):
// it stops at the first write that fails, exit 1, saying what is on disk
// (the runs journalled, every one reported done), what is lost and how to
// resume; the directory, copied elsewhere, resumes to outputs identical to
// an uninterrupted study's, file for file (runs.csv but for wall times).
TEST_F(FurrowStudyTest, AFullDiskStopsTheStudyTrulyAndItResumesElsewhere) {
  const fs::path study = WriteStudy("disk", 3, 10.0);
  const fs::path full = dir_ / "full", part = dir_ / "part", moved = dir_ / "moved";
  ASSERT_EQ(Run({"study", study.string(), "--out", full.string(), "--quiet"}).exit_code, 0);
  // paths.csv is the largest journal file: let it reach about half its size.
  const rlim_t limit = static_cast<rlim_t>(fs::file_size(full / "paths.csv") / 2);
  ASSERT_GT(limit, fs::file_size(full / "study_fingerprint.txt"));

  const Cli stopped = RunWithFileSizeLimit(
      limit, {"study", study.string(), "--out", part.string(), "--jobs", "2"});
  EXPECT_EQ(stopped.exit_code, 1) << stopped.err;
  EXPECT_THAT(stopped.err, HasSubstr("error: the study stopped: cannot write '" +
                                     (part / "paths.csv").string() + "': File too large"));
  const std::size_t rows = Lines(ReadFile(part / "runs.csv")).size() - 1;
  EXPECT_GT(rows, 0u);
  EXPECT_LT(rows, 12u);
  EXPECT_THAT(stopped.err, HasSubstr("runs.csv holds the " + std::to_string(rows) +
                                     " runs finished so far"));
  EXPECT_THAT(stopped.err, HasSubstr("every run reported done is kept"));
  EXPECT_THAT(stopped.err, HasSubstr("furrow study " + study.string() + " --out " +
                                     part.string() + " --resume"));
  EXPECT_THAT(stopped.err, ::testing::Not(HasSubstr("runs.csv keeps every run")));
  EXPECT_FALSE(fs::exists(part / "summary.json"));

  fs::copy(part, moved, fs::copy_options::recursive);
  const Cli resumed = Run({"study", study.string(), "--out", moved.string(), "--resume",
                           "--jobs", "2"});
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_THAT(resumed.out, HasSubstr(std::to_string(rows) + " resumed"));
  std::size_t compared = 0;
  for (const auto& e : fs::directory_iterator(full)) {
    const std::string f = e.path().filename().string();
    SCOPED_TRACE(f);
    ASSERT_TRUE(fs::exists(moved / f));
    if (f == "runs.csv") {
      EXPECT_EQ(WithoutWallTime(ReadFile(full / f)), WithoutWallTime(ReadFile(moved / f)));
    } else {
      EXPECT_EQ(ReadFile(full / f), ReadFile(moved / f));
    }
    ++compared;
  }
  EXPECT_GE(compared, 7u);
  for (const auto& e : fs::directory_iterator(moved)) {
    EXPECT_TRUE(fs::exists(full / e.path().filename())) << e.path();
  }
}

TEST(BundledStudies, EveryStudyFileLoads) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(kSourceDir + "/config/studies")) {
    if (e.path().extension() != ".yaml") continue;
    SCOPED_TRACE(e.path().string());
    const furrow::LoadedStudy s = furrow::LoadStudy(e.path().string());
    EXPECT_GE(furrow::EstimateRuns(s.study), 1);
    ++n;
  }
  EXPECT_GE(n, 3);
  for (const char* f : {"asubot_speed_cg.yaml", "mink_tag_spacing.yaml",
                        "mink_tag_spacing_quick.yaml"}) {
    EXPECT_TRUE(fs::exists(kSourceDir + "/config/studies/" + std::string(f))) << f;
  }
}

}  // namespace

namespace {

// An MPI launcher's environment (as mpirun sets it), faked for one child.
Cli RunUnderFakeLauncher(const std::vector<std::string>& args,
                                         const std::string& dir) {
  std::string cmd = "OMPI_COMM_WORLD_SIZE=3 OMPI_COMM_WORLD_RANK=0 exec '" +
                    std::string(FURROW_CLI) + "'";
  for (const auto& a : args) cmd += " '" + a + "'";
  cmd += " </dev/null >'" + dir + "/o.txt' 2>'" + dir + "/e.txt'";
  const int status = std::system(cmd.c_str());
  Cli r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = ReadFile(dir + "/o.txt");
  r.err = ReadFile(dir + "/e.txt");
  return r;
}

// Pins that only `furrow study` runs on several MPI processes: any other
// command started so exits 2 before doing anything (no MPI is started).
TEST(FurrowUnderMpiLauncher, OtherCommandsRefuse) {
  furrow_test::TempDir tmp;
  const auto r = RunUnderFakeLauncher(
      {"run", kSourceDir + "/config/scenarios/lego_tractor.yaml", "--out",
       (tmp.path() / "run").string()},
      tmp.path().string());
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("started as 3 processes by an MPI launcher "
                               "(OMPI_COMM_WORLD_SIZE)"));
  EXPECT_FALSE(fs::exists(tmp.path() / "run"));
}

// Pins that a build without MPI, started as several MPI processes, refuses
// clearly instead of running the whole study N times into one directory.
TEST(FurrowUnderMpiLauncher, ABuildWithoutMpiRefusesAStudy) {
  if (FURROW_TEST_WITH_MPI) GTEST_SKIP() << "built with MPI: apps_furrow_study_mpi_test";
  furrow_test::TempDir tmp;
  const auto r = RunUnderFakeLauncher(
      {"study", kSourceDir + "/config/studies/asubot_speed_cg.yaml", "--out",
       (tmp.path() / "out").string()},
      tmp.path().string());
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("this furrow was built without MPI"));
  EXPECT_FALSE(fs::exists(tmp.path() / "out"));
  const auto v = RunUnderFakeLauncher({"--version"}, tmp.path().string());
  EXPECT_THAT(v.out, HasSubstr("MPI studies: no"));
}

}  // namespace
