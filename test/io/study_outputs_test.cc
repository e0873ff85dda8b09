// Tests of WriteStudyOutputs and StudyBriefReport on a small study whose
// runs are stood in for (study_fixture.h): the files written, the table of
// the largest viable speed per CG shift, candidates.csv, runs.csv and
// paths.csv in run-id order, summary.json and the terminal report; an
// output that cannot be written (a file-size limit in a child process)
// leaves every file whole and says which one failed.

#include "furrow/io/study_outputs.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "../file_text.h"
#include "../temp_dir.h"
#include "furrow/dse/design_space.h"
#include "furrow/io/csv_table.h"
#include "furrow/io/study_journal.h"
#include "furrow/io/study_loader.h"
#include "study_fixture.h"

namespace furrow {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using furrow_test::Lines;
using furrow_test::ReadFile;

class StudyOutputsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    fs::create_directories(dir_ / "out");
    study_ = LoadStudy(furrow_test::WriteSmallStudy(dir_).string());
    StudyOptions options;
    options.jobs = 2;
    result_ = RunStudy(study_.study, furrow_test::FakeRun, options);
  }
  fs::path Out(const std::string& file) const { return dir_ / "out" / file; }

  furrow_test::TempDir tmp_;
  fs::path dir_ = tmp_.path();
  LoadedStudy study_;
  StudyResult result_;
};

TEST_F(StudyOutputsTest, WritesEveryFileAndReturnsItsPath) {
  const std::vector<std::string> written =
      WriteStudyOutputs(study_, result_, (dir_ / "out").string());
  std::vector<std::string> want;
  for (const char* f : {"runs.csv", "paths.csv", "candidates.csv", "route.csv",
                        "speed_schedule.yaml", "summary.json"}) {
    want.push_back(Out(f).string());
  }
  EXPECT_EQ(written, want);  // a grid writes no searches.csv
  for (const auto& f : written) EXPECT_TRUE(fs::exists(f)) << f;
  EXPECT_FALSE(fs::exists(Out("searches.csv")));
  // Written beside and renamed: no temporary file is left.
  for (const auto& e : fs::directory_iterator(dir_ / "out")) {
    EXPECT_NE(e.path().extension(), ".tmp") << e.path();
  }
}

TEST_F(StudyOutputsTest, TheTableIsTheLargestViableSpeedPerCgShift) {
  WriteStudyOutputs(study_, result_, (dir_ / "out").string());
  // 2 m/s breaks the constraint only with the CG shifted back (FakeRun).
  EXPECT_EQ(ReadFile(Out("speed_schedule.yaml")),
            "# The largest viable speed_mps for each cg_shift_back_m from study small:\n"
            "# the value at which it and every smaller one is viable (xte_max_m <= 0.2 in "
            "every test condition).\n"
            "# Use it as controller.speed_schedule of the scenario.\n"
            "parameter: cg_shift_back_m\n"
            "table:\n"
            "  - [0, 2]\n"
            "  - [0.1, 1]\n");
}

TEST_F(StudyOutputsTest, CandidatesHaveTheirStatsViabilityAndRank) {
  WriteStudyOutputs(study_, result_, (dir_ / "out").string());
  const CsvRecords c = ParseCsvRecords(ReadFile(Out("candidates.csv")));
  ASSERT_EQ(c.rows.size(), 5u);
  const std::vector<std::string>& h = c.rows[0];
  EXPECT_EQ(std::vector<std::string>(h.begin(), h.begin() + 11),
            (std::vector<std::string>{"candidate", "cg_shift_back_m", "speed_mps", "runs",
                                      "failed", "viable", "rank", "cost", "cost_min",
                                      "cost_mean", "cost_max"}));
  EXPECT_EQ(h.size(), 11u + 3u * study_.study.metrics.size());
  // candidate, design, runs, failed, viable, rank; then the costs: the
  // largest xte_max_m of the two frictions, and its min, mean and max.
  const std::vector<std::vector<std::string>> want = {{"0", "0", "1", "2", "0", "1", "1"},
                                                      {"1", "0", "2", "2", "0", "1", "2"},
                                                      {"2", "0.1", "1", "2", "0", "1", "3"},
                                                      {"3", "0.1", "2", "2", "0", "0", ""}};
  const std::vector<double> cost_min = {0.05, 0.1, 0.1, 0.2};
  for (std::size_t i = 0; i < want.size(); ++i) {
    const std::vector<std::string>& row = c.rows[i + 1];
    ASSERT_EQ(row.size(), h.size());
    EXPECT_EQ(std::vector<std::string>(row.begin(), row.begin() + 7), want[i]);
    const double cost_max = cost_min[i] * 1.15;
    EXPECT_NEAR(std::stod(row[7]), cost_max, 1e-12) << i;
    EXPECT_NEAR(std::stod(row[8]), cost_min[i], 1e-12) << i;
    EXPECT_NEAR(std::stod(row[9]), (cost_min[i] + cost_max) / 2, 1e-12) << i;
    EXPECT_EQ(row[10], row[7]) << i;
    // xte_max_m_min/mean/max are the cost's; an unmeasured metric is empty.
    const auto col = std::find(h.begin(), h.end(), "xte_max_m_min") - h.begin();
    EXPECT_EQ(std::vector<std::string>(row.begin() + col, row.begin() + col + 3),
              std::vector<std::string>(row.begin() + 8, row.begin() + 11));
    const auto unmeasured = std::find(h.begin(), h.end(), "b_tot_mean") - h.begin();
    EXPECT_EQ(row[static_cast<std::size_t>(unmeasured)], "") << i;
  }
}

TEST_F(StudyOutputsTest, RunsAndPathsAreRewrittenInRunIdOrder) {
  WriteStudyOutputs(study_, result_, (dir_ / "out").string());
  std::string runs = FormatCsvRecord(RunsCsvColumns(study_));
  std::string paths = "run_id,x_m,y_m\n";
  for (const RunRecord& r : result_.runs) {
    runs += RunsCsvRow(study_, r);
    paths += PathsCsvRows(r.request.run_id, r.outcome.path);
  }
  EXPECT_EQ(ReadFile(Out("runs.csv")), runs);
  EXPECT_EQ(ReadFile(Out("paths.csv")), paths);
  EXPECT_EQ(Lines(ReadFile(Out("paths.csv"))).size(), 1u + 2u * 8u);
  EXPECT_EQ(Lines(ReadFile(Out("route.csv")))[0], "s_m,x_m,y_m,heading_rad,segment");
}

TEST_F(StudyOutputsTest, TheSummaryDescribesTheStudyAndItsOutcome) {
  WriteStudyOutputs(study_, result_, (dir_ / "out").string());
  const nlohmann::json s = nlohmann::json::parse(ReadFile(Out("summary.json")));
  EXPECT_EQ(s["study"], "small");
  EXPECT_EQ(s["method"], "grid");
  EXPECT_EQ(s["test_instances"], 2);
  EXPECT_EQ(s["criterion"],
            nlohmann::json::parse(R"({"cost": "xte_max_m", "over_test_set": "max",
                                      "constraints": ["xte_max_m <= 0.2"]})"));
  EXPECT_EQ(s["runs"], 8);
  EXPECT_EQ(s["failed"], 0);
  EXPECT_EQ(s["candidates"], 4);
  EXPECT_EQ(s["viable"], 3);
  EXPECT_EQ(s["best_candidate"], 0);
  // Numeric design values are numbers, exactly the candidate's.
  EXPECT_EQ(s["best"]["design"], nlohmann::json::parse(R"({"cg_shift_back_m": 0, "speed_mps": 1})"));
  EXPECT_TRUE(s["best"]["design"]["speed_mps"].is_number());
  EXPECT_EQ(s["best"]["cost"].get<double>(), result_.candidates[0].cost);
  EXPECT_TRUE(s["search_parameter"].is_null());
  EXPECT_EQ(s["map_parameters"], nlohmann::json::parse(R"(["cg_shift_back_m", "speed_mps"])"));
  EXPECT_EQ(s["tables"], nlohmann::json::parse(R"(["speed_schedule.yaml"])"));
}

// A name that is not valid UTF-8 (here a study file path given in Latin-1)
// is written with U+FFFD, so summary.json is always valid JSON.
TEST_F(StudyOutputsTest, TheSummaryIsValidJsonWhateverTheBytesOfItsNames) {
  study_.study_path = "caf\xE9.yaml";
  WriteStudyOutputs(study_, result_, (dir_ / "out").string());
  const nlohmann::json s = nlohmann::json::parse(ReadFile(Out("summary.json")));
  EXPECT_EQ(s["study_file"], "caf\xEF\xBF\xBD.yaml");
}

TEST_F(StudyOutputsTest, TheBriefReportNamesTheBestCandidateAndTheTable) {
  const std::string cost = FormatExact(result_.candidates[0].cost);
  EXPECT_EQ(StudyBriefReport(study_, result_),
            "study small (grid): 8 runs (8 run now, 0 resumed), 0 failed; 4 candidates, "
            "3 viable\n"
            "best: candidate 0 (cg_shift_back_m = 0, speed_mps = 1) cost " + cost + "\n"
            "speed_schedule.yaml: largest viable speed_mps per cg_shift_back_m: 0->2 "
            "0.1->1\n");
}

// Pins that an output that cannot be written is reported, not torn: with
// files limited to one byte less than the largest output, WriteStudyOutputs
// throws naming the file and the system's reason, every file in the
// directory is still the whole earlier version, and no temporary file is
// left behind.
TEST_F(StudyOutputsTest, AnOutputThatCannotBeWrittenLeavesEveryFileWhole) {
  const std::vector<std::string> written =
      WriteStudyOutputs(study_, result_, (dir_ / "out").string());
  std::map<std::string, std::string> before;
  std::uintmax_t largest = 0;
  for (const auto& f : written) {
    before[f] = ReadFile(f);
    largest = std::max<std::uintmax_t>(largest, fs::file_size(f));
  }
  const fs::path message_file = dir_ / "message.txt";
  const pid_t pid = fork();
  if (pid == 0) {
    signal(SIGXFSZ, SIG_IGN);
    struct rlimit rl {};
    getrlimit(RLIMIT_FSIZE, &rl);
    const rlim_t soft = rl.rlim_cur;
    rl.rlim_cur = static_cast<rlim_t>(largest - 1);
    if (setrlimit(RLIMIT_FSIZE, &rl) != 0) _exit(90);
    int code = 11;
    std::string message;
    try {
      WriteStudyOutputs(study_, result_, (dir_ / "out").string());
    } catch (const std::exception& e) {
      message = e.what();
      code = 10;
    }
    rl.rlim_cur = soft;
    setrlimit(RLIMIT_FSIZE, &rl);
    std::ofstream(message_file) << message;
    _exit(code);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 10) << "no output failed";
  EXPECT_THAT(ReadFile(message_file), ::testing::ContainsRegex(
                                          "cannot write '.*/out/[a-z_.]+\\.tmp': File too large"));
  for (const auto& [f, text] : before) EXPECT_EQ(ReadFile(f), text) << f;
  for (const auto& e : fs::directory_iterator(dir_ / "out")) {
    EXPECT_NE(e.path().extension(), ".tmp") << e.path();
  }
}

}  // namespace
}  // namespace furrow
