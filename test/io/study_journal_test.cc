// Tests of StudyJournal: the runs it journals read back as the resume cache
// exactly, a torn last line of runs.csv or paths.csv is cut off, and a
// directory written by another study or already holding a study is refused
// with a message naming the file; a journal that runs out of space (a
// file-size limit in a child process) stops at a complete run, says so, and
// resumes to the uninterrupted journal.

#include "furrow/io/study_journal.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "../file_text.h"
#include "../input_error_message.h"
#include "../temp_dir.h"
#include "furrow/core/error.h"
#include "furrow/io/csv_table.h"
#include "furrow/io/study_loader.h"
#include "study_fixture.h"

namespace furrow {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using furrow_test::ReadFile;

class StudyJournalTest : public ::testing::Test {
 protected:
  void SetUp() override {
    study_ = LoadStudy(furrow_test::WriteSmallStudy(dir_).string());
    out_ = (dir_ / "out").string();
  }

  // Runs the study with the journal open on out_ and returns the result.
  StudyResult RunJournalled(const RunFunction& run, bool resume = false) {
    StudyJournal journal(study_, out_, resume);
    StudyOptions options;
    options.jobs = 1;
    options.observer = &journal;
    options.cache = &journal.cache();
    return RunStudy(study_.study, run, options);
  }

  furrow_test::TempDir tmp_;
  fs::path dir_ = tmp_.path();
  LoadedStudy study_;
  std::string out_;
};

// Equal, or both NaN.
void ExpectSameNumber(double a, double b, const std::string& what) {
  if (std::isnan(a) || std::isnan(b)) {
    EXPECT_TRUE(std::isnan(a) && std::isnan(b)) << what << ": " << a << " vs " << b;
  } else {
    EXPECT_EQ(a, b) << what;
  }
}

TEST_F(StudyJournalTest, ColumnsNameTheParametersAndMetrics) {
  const std::vector<std::string> c = RunsCsvColumns(study_);
  ASSERT_EQ(c.size(), 4u + 2u + 1u + 3u + study_.study.metrics.size() + 3u);
  EXPECT_EQ(std::vector<std::string>(c.begin(), c.begin() + 10),
            (std::vector<std::string>{"run_id", "candidate", "instance", "evaluation",
                                      "cg_shift_back_m", "speed_mps", "friction", "seed",
                                      "status", "message"}));
  EXPECT_EQ(c[10], study_.study.metrics[0]);
  EXPECT_EQ(std::vector<std::string>(c.end() - 3, c.end()),
            (std::vector<std::string>{"cost", "viable", "wall_time_s"}));
}

TEST_F(StudyJournalTest, JournalledRunsReadBackAsTheResumeCache) {
  // A message with a comma, quotes and a line break is one quoted cell.
  const std::string message = "step 3, \"near\" the limit\nsecond line";
  const StudyResult first = RunJournalled([&](const RunRequest& r) {
    RunOutcome o = furrow_test::FakeRun(r);
    if (r.run_id == 1) {
      o.status = "failed";
      o.message = message;
    }
    return o;
  });
  ASSERT_EQ(first.runs.size(), 8u);
  const std::string runs = ReadFile(fs::path(out_) / "runs.csv");
  const std::string paths = ReadFile(fs::path(out_) / "paths.csv");
  EXPECT_EQ(ParseCsvRecords(runs).rows.size(), 9u);  // the header and 8 runs
  EXPECT_THAT(paths, ::testing::StartsWith("run_id,x_m,y_m\n0,0,0\n"));

  StudyJournal journal(study_, out_, true);
  ASSERT_EQ(journal.cache().size(), 8u);
  for (const RunRecord& r : first.runs) {
    const auto it = journal.cache().find(r.request.key);
    ASSERT_NE(it, journal.cache().end()) << r.request.key;
    const RunOutcome& o = it->second;
    EXPECT_EQ(o.status, r.outcome.status);
    EXPECT_EQ(o.message, r.outcome.message);
    EXPECT_EQ(o.path, r.outcome.path);
    // The wall time (measured by RunStudy) is kept to the microsecond.
    EXPECT_NEAR(o.wall_time_s, r.outcome.wall_time_s, 5e-7);
    for (const auto& m : study_.study.metrics) {
      const auto want = r.outcome.metrics.find(m);
      ExpectSameNumber(o.metrics.at(m),
                       want == r.outcome.metrics.end() ? NAN : want->second, m);
    }
  }
  EXPECT_EQ(journal.cache().at(first.runs[1].request.key).message, message);
  journal.Close();
  // Opening to resume leaves complete files as they were.
  EXPECT_EQ(ReadFile(fs::path(out_) / "runs.csv"), runs);
  EXPECT_EQ(ReadFile(fs::path(out_) / "paths.csv"), paths);
}

TEST_F(StudyJournalTest, ATornLastRowIsCutOffAndRunAgain) {
  RunJournalled(furrow_test::FakeRun);
  const fs::path runs_path = fs::path(out_) / "runs.csv";
  const fs::path paths_path = fs::path(out_) / "paths.csv";
  const std::string runs = ReadFile(runs_path);
  const std::string paths = ReadFile(paths_path);
  // Killed while writing: half a row in each file, no line break.
  std::ofstream(runs_path, std::ios::app) << "8,0,0,1,0,1,0.55,3,ok,";
  std::ofstream(paths_path, std::ios::app) << "7,1.5";
  {
    StudyJournal journal(study_, out_, true);
    EXPECT_EQ(journal.cache().size(), 8u);
  }
  EXPECT_EQ(ReadFile(runs_path), runs);
  EXPECT_EQ(ReadFile(paths_path), paths);

  // A journal holding only the first three rows: the resumed study runs
  // the other five and journals them after them.
  std::vector<std::string> lines = furrow_test::Lines(runs);
  std::ofstream(runs_path) << lines[0] << "\n" << lines[1] << "\n" << lines[2] << "\n"
                           << lines[3] << "\n" << lines[4].substr(0, 9);
  int executed = 0;
  const StudyResult resumed = RunJournalled(
      [&](const RunRequest& r) {
        ++executed;
        return furrow_test::FakeRun(r);
      },
      true);
  EXPECT_EQ(executed, 5);
  EXPECT_EQ(resumed.resumed, 3);
  EXPECT_EQ(ParseCsvRecords(ReadFile(runs_path)).rows.size(), 9u);
  EXPECT_EQ(ReadFile(runs_path).substr(0, lines[0].size() + lines[1].size() +
                                              lines[2].size() + lines[3].size() + 4),
            lines[0] + "\n" + lines[1] + "\n" + lines[2] + "\n" + lines[3] + "\n");
}

TEST_F(StudyJournalTest, AnExistingStudyIsNotOverwritten) {
  RunJournalled(furrow_test::FakeRun);
  SCOPED_TRACE("a directory that holds a study must not open");
  const InputError e =
      CatchInputError([&] { StudyJournal journal(study_, out_, false); });
  EXPECT_EQ(e.where().file, (fs::path(out_) / "runs.csv").string());
  EXPECT_THAT(e.what(), HasSubstr("pass --resume to continue it"));
}

TEST_F(StudyJournalTest, AJournalOfAnotherStudyIsRefused) {
  RunJournalled(furrow_test::FakeRun);
  const fs::path runs_path = fs::path(out_) / "runs.csv";
  std::string runs = ReadFile(runs_path);
  runs.replace(runs.find("speed_mps"), 9, "speed_kph");
  std::ofstream(runs_path) << runs;
  SCOPED_TRACE("another study's journal must not resume");
  const InputError e =
      CatchInputError([&] { StudyJournal journal(study_, out_, true); });
  EXPECT_EQ(e.where().file, runs_path.string());
  EXPECT_EQ(e.where().line, 1);
  EXPECT_THAT(e.what(), HasSubstr("was written by a different study: columns are "
                                  "'run_id,candidate,instance,evaluation,"
                                  "cg_shift_back_m,speed_kph,"));
}

TEST_F(StudyJournalTest, RowsAreTheColumnsInOrder) {
  RunRecord r;
  r.request.run_id = 5;
  r.request.candidate = 2;
  r.request.instance = 1;
  r.request.design = {study_.study.design[0].GridValue(1), study_.study.design[1].values.at(0)};
  r.request.seed = 42;
  r.outcome.status = "ok";
  r.outcome.metrics["xte_max_m"] = 0.125;
  r.outcome.wall_time_s = 1.5;
  r.cost = 0.125;
  r.viable = true;
  const std::string row = RunsCsvRow(study_, r);
  const std::vector<std::vector<std::string>> cells = ParseCsvRecords(row).rows;
  ASSERT_EQ(cells.size(), 1u);
  EXPECT_EQ(cells[0].size(), RunsCsvColumns(study_).size());
  const std::string labels = r.request.design[0].label + "," + r.request.design[1].label +
                             "," + study_.study.test_set.parameters[0].values.at(1).label;
  EXPECT_THAT(row, ::testing::StartsWith("5,2,1,0," + labels + ",42,ok,,"));
  EXPECT_THAT(row, ::testing::EndsWith(",0.125,1,1.500000\n"));
  EXPECT_EQ(PathsCsvRows(5, {{0.0, 1.0}, {0.25, -2.5}}), "5,0,1\n5,0.25,-2.5\n");
  EXPECT_EQ(PathsCsvRows(5, {}), "");
}

// Runs `body` in a forked child whose files may grow to `limit_bytes`
// (the soft RLIMIT_FSIZE, with SIGXFSZ ignored so that a write past it
// fails with EFBIG, as on a full disk); then, with the limit lifted, writes
// what body put in *message to `message_file`. Returns the child's exit
// code (body's value).
int InChildWithFileSizeLimit(rlim_t limit_bytes, const fs::path& message_file,
                             const std::function<int(std::string*)>& body) {
  const pid_t pid = fork();
  if (pid == 0) {
    signal(SIGXFSZ, SIG_IGN);
    struct rlimit rl {};
    getrlimit(RLIMIT_FSIZE, &rl);
    const rlim_t soft = rl.rlim_cur;
    rl.rlim_cur = limit_bytes;
    int code = 90;
    std::string message;
    if (setrlimit(RLIMIT_FSIZE, &rl) == 0) {
      try {
        code = body(&message);
      } catch (...) {
        code = 91;
      }
    }
    rl.rlim_cur = soft;
    setrlimit(RLIMIT_FSIZE, &rl);
    std::ofstream(message_file) << message;
    _exit(code);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// runs.csv without its last column (wall_time_s).
std::string WithoutWallTime(const std::string& csv) {
  std::string out;
  std::istringstream is(csv);
  for (std::string l; std::getline(is, l);) out += l.substr(0, l.rfind(',')) + "\n";
  return out;
}

// Pins the journal on a full disk: the first write that fails stops the
// study with JournalError naming the file and the reason; runs.csv and
// paths.csv end at a complete run (no torn row, no orphan path) that every
// reported run is in; and resuming without the limit gives the journal of
// an uninterrupted study, byte for byte but for the wall times.
TEST_F(StudyJournalTest, AFullDiskStopsTheStudyAtACompleteRunAndResumes) {
  const std::string full = (dir_ / "full").string();
  {
    StudyJournal journal(study_, full, false);
    StudyOptions options;
    options.jobs = 1;
    options.observer = &journal;
    RunStudy(study_.study, furrow_test::FakeRun, options);
    journal.Close();
  }
  const std::string full_runs = ReadFile(fs::path(full) / "runs.csv");
  const std::string full_paths = ReadFile(fs::path(full) / "paths.csv");
  const std::size_t header = full_runs.find('\n') + 1;
  // Room for the header and about half of the runs.
  const rlim_t limit = static_cast<rlim_t>(header + (full_runs.size() - header) / 2);
  ASSERT_GT(fs::file_size(fs::path(full) / "study_fingerprint.txt"), 0u);
  ASSERT_LT(fs::file_size(fs::path(full) / "study_fingerprint.txt"), limit);

  const fs::path message_file = dir_ / "message.txt";
  const int code = InChildWithFileSizeLimit(limit, message_file, [&](std::string* message) {
    StudyJournal journal(study_, out_, false);
    StudyOptions options;
    options.jobs = 1;
    options.observer = &journal;
    try {
      RunStudy(study_.study, furrow_test::FakeRun, options);
    } catch (const JournalError& e) {
      *message = std::string(e.what()) + "\n" + std::to_string(journal.journalled()) + "\n" +
                 (journal.failed() ? "1" : "0");
      return 10;
    }
    return 11;
  });
  ASSERT_EQ(code, 10) << "the study did not stop at the file-size limit";
  const std::string message = ReadFile(message_file);
  EXPECT_THAT(message, HasSubstr("cannot write '" + out_ + "/runs.csv': File too large"));

  const std::string runs = ReadFile(fs::path(out_) / "runs.csv");
  const std::string paths = ReadFile(fs::path(out_) / "paths.csv");
  EXPECT_LE(runs.size(), limit);
  EXPECT_EQ(ParseCsvRecords(runs).complete_bytes, runs.size()) << "a torn row";
  EXPECT_EQ(ParseCsvRecords(paths).complete_bytes, paths.size()) << "a torn path";
  const std::size_t rows = ParseCsvRecords(runs).rows.size() - 1;
  EXPECT_GT(rows, 0u);
  EXPECT_LT(rows, study_.study.design.size() * 4u);
  // What the journal said it holds is what is there, a prefix of the
  // uninterrupted journal, and paths.csv holds the paths of those runs only.
  EXPECT_THAT(message, HasSubstr("\n" + std::to_string(rows) + "\n1"));
  EXPECT_EQ(WithoutWallTime(full_runs).substr(0, WithoutWallTime(runs).size()),
            WithoutWallTime(runs));
  EXPECT_EQ(full_paths.substr(0, paths.size()), paths);
  std::size_t full_path_rows = 0;
  for (const auto& r : ParseCsvRecords(paths).rows) full_path_rows += r[0] != "run_id";
  EXPECT_EQ(full_path_rows, rows * 2) << "FakeRun's paths have two points";

  // A re-run without --resume is refused as for any started study; with
  // --resume, without the limit, the study finishes to the same journal.
  EXPECT_THROW(StudyJournal(study_, out_, false), InputError);
  {
    StudyJournal journal(study_, out_, true);
    EXPECT_EQ(journal.cache().size(), rows);
    StudyOptions options;
    options.jobs = 1;
    options.observer = &journal;
    options.cache = &journal.cache();
    const StudyResult r = RunStudy(study_.study, furrow_test::FakeRun, options);
    EXPECT_EQ(r.resumed, static_cast<int>(rows));
    journal.Close();
  }
  EXPECT_EQ(WithoutWallTime(ReadFile(fs::path(out_) / "runs.csv")), WithoutWallTime(full_runs));
  EXPECT_EQ(ReadFile(fs::path(out_) / "paths.csv"), full_paths);
}

// Pins a journal that cannot even start (its header does not fit): a
// JournalError, no runs.csv and no temporary file left behind, so the same
// study then starts in that directory as if nothing had happened.
TEST_F(StudyJournalTest, AJournalThatCannotStartLeavesNothingToRefuse) {
  const fs::path message_file = dir_ / "message.txt";
  const int code = InChildWithFileSizeLimit(64, message_file, [&](std::string* message) {
    try {
      StudyJournal journal(study_, out_, false);
    } catch (const JournalError& e) {
      *message = e.what();
      return 10;
    }
    return 11;
  });
  ASSERT_EQ(code, 10);
  EXPECT_THAT(ReadFile(message_file), HasSubstr("File too large"));
  EXPECT_FALSE(fs::exists(fs::path(out_) / "runs.csv"));
  for (const auto& e : fs::directory_iterator(out_)) {
    EXPECT_NE(e.path().extension(), ".tmp") << e.path();
  }
  const StudyResult r = RunJournalled(furrow_test::FakeRun);
  EXPECT_EQ(r.executed, static_cast<int>(r.runs.size()));
}

// Pins how a process tells its study files from rank 0's: the same
// fingerprint is no difference; an edited file is named with both hashes;
// any other difference quotes the first differing line of both.
TEST(FingerprintDifference, NamesTheEditedFileOrTheFirstDifferingLine) {
  const std::string ref =
      "scenario s.yaml\nfile s.yaml 00000000000000aa\nfile v.yaml 00000000000000bb\nset\n";
  EXPECT_EQ(DescribeFingerprintDifference(ref, ref), "");
  std::string edited = ref;
  edited.replace(edited.find("bb"), 2, "cc");
  EXPECT_EQ(DescribeFingerprintDifference(ref, edited),
            "file 'v.yaml' has content hash 00000000000000cc here but 00000000000000bb on "
            "rank 0");
  const std::string other = "scenario t.yaml\nfile t.yaml 00000000000000aa\n";
  EXPECT_EQ(DescribeFingerprintDifference(ref, other),
            "line 1 of the study's fingerprint is 'scenario t.yaml' here but 'scenario "
            "s.yaml' on rank 0");
  EXPECT_THAT(DescribeFingerprintDifference(ref, ref + "  x = 1\n"), HasSubstr("line 5"));
}

// Pins that the fingerprint holds each base-scenario file's content hash,
// so that a worker can tell an edited copy: a copy of the scenario with one
// comment added is named as the file that differs.
TEST_F(StudyJournalTest, TheFingerprintTellsAnEditedScenarioCopy) {
  Study st = study_.study;
  const fs::path copy = dir_ / "scenario_copy.yaml";
  std::string text = ReadFile(st.scenario_path);
  const std::string from = "../vehicles/";
  text.replace(text.find(from), from.size(), std::string(FURROW_SOURCE_DIR) + "/config/vehicles/");
  std::ofstream(copy) << text;
  st.scenario_path = copy.string();
  const std::string before = StudyFingerprint(st);
  EXPECT_EQ(before, StudyFingerprint(st));
  std::ofstream(copy, std::ios::app) << "# edited\n";
  EXPECT_THAT(DescribeFingerprintDifference(before, StudyFingerprint(st)),
              HasSubstr("file '" + copy.string() + "' has content hash "));
}

}  // namespace
}  // namespace furrow
