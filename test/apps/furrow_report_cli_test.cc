// Tests of `furrow plot` and `furrow report` (FURROW_CLI): a directory that
// is neither a run nor a study, a malformed trace.csv, the options that do
// not apply, where the scripts and their Python are looked for, how the
// scripts' exit codes come back, and the figures and report of a real run.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "../file_text.h"
#include "../shell_quote.h"
#include "../temp_dir.h"

namespace {

namespace fs = std::filesystem;
using furrow_test::ReadFile;
using furrow_test::ShellQuote;
using ::testing::HasSubstr;

const std::string kSourceDir = FURROW_SOURCE_DIR;

struct CliResult {
  int exit_code = -1;
  std::string out, err;
};

// The variables of the script lookup, unset unless a test sets them.
const char* const kLookupVariables[] = {"FURROW_DATA_DIR", "FURROW_PLOT_PYTHON"};

class FurrowReportCliTest : public ::testing::Test {
 protected:
  // Runs `exe args...` with `env` set (and the lookup variables not given
  // there unset when `clean`).
  CliResult Cli(const std::vector<std::string>& args,
                const std::vector<std::pair<std::string, std::string>>& env = {},
                bool clean = true, const std::string& exe = FURROW_CLI) {
    std::string cmd = "exec env";
    if (clean) {
      for (const char* v : kLookupVariables) {
        cmd += " -u ";
        cmd += v;
      }
    }
    for (const auto& [k, v] : env) {
      cmd += ' ';
      cmd += ShellQuote(k + "=" + v);
    }
    cmd += ' ';
    cmd += ShellQuote(exe);
    for (const auto& a : args) {
      cmd += ' ';
      cmd += ShellQuote(a);
    }
    const fs::path out = dir_ / "stdout.txt", err = dir_ / "stderr.txt";
    cmd += " </dev/null >" + ShellQuote(out.string()) + " 2>" + ShellQuote(err.string());
    const int status = std::system(cmd.c_str());
    CliResult r;
    r.out = ReadFile(out);
    r.err = ReadFile(err);
    if (status == -1 || !WIFEXITED(status)) {
      ADD_FAILURE() << "did not exit normally: " << cmd << "\n" << r.err;
    } else {
      r.exit_code = WEXITSTATUS(status);
    }
    return r;
  }

  std::string Dir(const std::string& name) const {
    const fs::path p = dir_ / name;
    fs::create_directories(p);
    return p.string();
  }

  void Write(const fs::path& p, const std::string& text, bool executable = false) const {
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
    if (executable) ::chmod(p.c_str(), 0755);
  }

  // A stand-in for scripts/<name>: a shell script (run by /bin/sh as the
  // "Python") that prints where it is and its arguments, and exits `code`.
  void FakeScript(const fs::path& data_dir, const std::string& name, int code = 0) const {
    Write(data_dir / "scripts" / name,
          "echo \"fake $0 $*\"\nexit " + std::to_string(code) + "\n");
  }

  furrow_test::TempDir tmp_;
  fs::path dir_ = tmp_.path();
};

TEST_F(FurrowReportCliTest, NeitherRunNorStudyIsBadInputNamingWhatItLookedFor) {
  const std::string d = Dir("notes");
  Write(fs::path(d) / "notes.txt", "x");
  for (const char* command : {"plot", "report"}) {
    const CliResult r = Cli({command, d});
    EXPECT_EQ(r.exit_code, 2) << command << ": " << r.err;
    EXPECT_THAT(r.err, HasSubstr(d + ": neither a run directory")) << command;
    for (const char* f : {"trace.csv", "summary.json", "runs.csv", "candidates.csv"}) {
      EXPECT_THAT(r.err, HasSubstr(f)) << command;
    }
    EXPECT_THAT(r.err, HasSubstr("it holds notes.txt")) << command;
    EXPECT_EQ(r.out, "");
  }
}

TEST_F(FurrowReportCliTest, MissingDirectoryAndFile) {
  const std::string missing = (dir_ / "nowhere").string();
  const std::string file = (dir_ / "file.txt").string();
  Write(file, "x");
  for (const char* command : {"plot", "report"}) {
    CliResult r = Cli({command, missing});
    EXPECT_EQ(r.exit_code, 2) << command;
    EXPECT_THAT(r.err, HasSubstr(missing + ": no such directory"));
    r = Cli({command, file});
    EXPECT_EQ(r.exit_code, 2) << command;
    EXPECT_THAT(r.err, HasSubstr(file + ": not a directory"));
  }
}

TEST_F(FurrowReportCliTest, UnfinishedStudySaysHowToFinishIt) {
  const std::string d = Dir("study");
  Write(fs::path(d) / "runs.csv", "run_id\n");
  const CliResult r = Cli({"report", d});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("runs.csv but no summary.json"));
  EXPECT_THAT(r.err, HasSubstr("--resume"));
}

TEST_F(FurrowReportCliTest, MetricIsAStudysOption) {
  const std::string d = Dir("run");
  Write(fs::path(d) / "trace.csv", "t,x,y\n0,0,0\n0.1,0.1,0\n");
  const CliResult r = Cli({"plot", d, "--metric", "cost"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--metric cost"));
  EXPECT_THAT(r.err, HasSubstr(d + " is a run directory"));
}

TEST_F(FurrowReportCliTest, MalformedTraceNamesFileLineAndColumn) {
  const std::string d = Dir("run");
  const std::string trace = (fs::path(d) / "trace.csv").string();
  Write(trace, "t,x,y,speed\n0,0,0,0\n0.1,0.1,north,0.2\n");
  for (const char* command : {"plot", "report"}) {
    const CliResult r = Cli({command, d});
    EXPECT_EQ(r.exit_code, 2) << command << "\n" << r.out << r.err;
    EXPECT_THAT(r.err, HasSubstr(trace + ":3: column 'y': 'north' is not a number")) << command;
    EXPECT_THAT(r.err, ::testing::Not(HasSubstr("Traceback")));
  }
  EXPECT_FALSE(fs::exists(fs::path(d) / "report.html"));
  Write(trace, "t,x,y\n0,0,0\n0.1,0.1\n");
  const CliResult ragged = Cli({"plot", d});
  EXPECT_EQ(ragged.exit_code, 2);
  EXPECT_THAT(ragged.err, HasSubstr(trace + ":3: 2 fields, the header has 3"));
}

TEST_F(FurrowReportCliTest, DataDirComesFirstThenTheSourceTree) {
  const std::string run = Dir("run");
  Write(fs::path(run) / "trace.csv", "t,x,y\n0,0,0\n");
  const fs::path data = dir_ / "data";
  FakeScript(data, "report.py");
  FakeScript(data, "plot_run.py");
  CliResult r = Cli({"report", run, "--out", "r.html"},
                    {{"FURROW_DATA_DIR", data.string()}, {"FURROW_PLOT_PYTHON", "/bin/sh"}});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "fake " + (data / "scripts" / "report.py").string() + " " + run +
                       " --out r.html\n");
  r = Cli({"plot", run}, {{"FURROW_DATA_DIR", data.string()}, {"FURROW_PLOT_PYTHON", "/bin/sh"}});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "fake " + (data / "scripts" / "plot_run.py").string() + " " + run + "\n");
  // A data directory without the script: the next place, here the source
  // tree (the build's bin/../share/furrow has none).
  r = Cli({"report", run},
          {{"FURROW_DATA_DIR", Dir("empty")}, {"FURROW_PLOT_PYTHON", "/bin/echo"}});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, kSourceDir + "/scripts/report.py " + run + "\n");
}

TEST_F(FurrowReportCliTest, ShareFurrowBesideTheExecutable) {
  // An installed layout: PREFIX/bin/furrow and PREFIX/share/furrow/scripts.
  const fs::path prefix = dir_ / "prefix";
  fs::create_directories(prefix / "bin");
  fs::copy_file(FURROW_CLI, prefix / "bin" / "furrow");
  FakeScript(prefix / "share" / "furrow", "report.py");
  const std::string run = Dir("run");
  Write(fs::path(run) / "trace.csv", "t,x,y\n0,0,0\n");
  const std::string exe = (prefix / "bin" / "furrow").string();
  CliResult r = Cli({"report", run}, {{"FURROW_PLOT_PYTHON", "/bin/sh"}}, true, exe);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out,
            "fake " + (prefix / "share" / "furrow" / "scripts" / "report.py").string() + " " +
                run + "\n");
  // $FURROW_DATA_DIR before it.
  const fs::path data = dir_ / "data";
  FakeScript(data, "report.py");
  r = Cli({"report", run},
          {{"FURROW_DATA_DIR", data.string()}, {"FURROW_PLOT_PYTHON", "/bin/sh"}}, true, exe);
  EXPECT_THAT(r.out, HasSubstr("fake " + (data / "scripts" / "report.py").string()));
}

TEST_F(FurrowReportCliTest, ScriptExitCodesComeBack) {
  const std::string run = Dir("run");
  Write(fs::path(run) / "trace.csv", "t,x,y\n0,0,0\n");
  // 0 ok, 2 bad input, 3 a defect in the script; anything else failed.
  for (const auto& [script_code, furrow_code] :
       std::vector<std::pair<int, int>>{{0, 0}, {2, 2}, {3, 3}, {1, 1}, {7, 1}}) {
    const fs::path data = dir_ / ("data" + std::to_string(script_code));
    FakeScript(data, "report.py", script_code);
    const CliResult r = Cli(
        {"report", run}, {{"FURROW_DATA_DIR", data.string()}, {"FURROW_PLOT_PYTHON", "/bin/sh"}});
    EXPECT_EQ(r.exit_code, furrow_code) << "script exit " << script_code << "\n" << r.err;
  }
}

TEST_F(FurrowReportCliTest, APythonThatIsNotThereIsNamed) {
  const std::string run = Dir("run");
  Write(fs::path(run) / "trace.csv", "t,x,y\n0,0,0\n");
  CliResult r = Cli({"plot", run}, {{"FURROW_PLOT_PYTHON", "/no/such/python"}});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("FURROW_PLOT_PYTHON=/no/such/python: not an executable file"));
  // FURROW_VENV, set, is the venv to use: a missing one is not replaced by
  // another Python.
  r = Cli({"report", run}, {{"FURROW_VENV", "/no/such/venv"}});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("FURROW_VENV=/no/such/venv: no plotting environment there (no "
                               "executable /no/such/venv/bin/python)"));
}

// Counts the non-overlapping occurrences of `what` in `text`.
std::size_t Count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos;
       at = text.find(what, at + what.size())) {
    ++n;
  }
  return n;
}

TEST_F(FurrowReportCliTest, FiguresAndReportOfARealRun) {
  const std::string run = (dir_ / "run").string();
  CliResult r = Cli({"run", kSourceDir + "/config/scenarios/lego_tractor.yaml", "--out", run,
                     "--quiet", "--report"},
                    {}, false);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "") << "--quiet prints nothing";
  const std::string html = ReadFile(fs::path(run) / "report.html");
  ASSERT_FALSE(html.empty());

  r = Cli({"plot", run}, {}, false);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::vector<std::string> written;
  for (std::size_t at = 0; at < r.out.size();) {
    const std::size_t nl = r.out.find('\n', at);
    written.push_back(r.out.substr(at, nl - at));
    at = nl == std::string::npos ? r.out.size() : nl + 1;
  }
  for (const char* f : {"path.png", "time_series.png"}) {
    const fs::path png = fs::path(run) / "plots" / f;
    EXPECT_NE(std::find(written.begin(), written.end(), png.string()), written.end())
        << f << " not printed:\n" << r.out;
    EXPECT_EQ(ReadFile(png).substr(1, 3), "PNG") << f;
  }
  // The report holds every figure `furrow plot` draws, inline.
  EXPECT_EQ(Count(html, "<img "), written.size());
  EXPECT_EQ(Count(html, "src=\"data:image/png;base64,"), written.size());
  EXPECT_THAT(html, HasSubstr("<h1>Run lego_tractor</h1>"));
  EXPECT_THAT(html, ::testing::Not(HasSubstr("<script")));

  const std::string out = (dir_ / "elsewhere" / "r.html").string();
  r = Cli({"report", run, "--out", out}, {}, false);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, out + "\n");
  EXPECT_TRUE(fs::exists(out));
}

}  // namespace
