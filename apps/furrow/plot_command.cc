// `furrow plot` and `furrow report`: which directory it is, which script
// and which Python; the figures and the report are drawn in Python
// (scripts/plot_run.py, scripts/plot_study.py, scripts/report.py).

#include "plot_command.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include "study_command.h"

extern char** environ;

namespace furrow_cli {
namespace {

namespace fs = std::filesystem;

std::string Env(const char* name) {
  const char* v = std::getenv(name);
  return v != nullptr ? std::string(v) : std::string();
}

bool IsFile(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

bool IsExecutable(const fs::path& p) {
  return IsFile(p) && ::access(p.c_str(), X_OK) == 0;
}

// The directory of the running executable, or empty.
fs::path ExecutableDir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : exe.parent_path();
}

// Runs `argv` (argv[0] an absolute path) and maps its exit code: 0 ok,
// 2 bad input, 3 a defect in the script, anything else failed.
int Spawn(std::vector<std::string> args) {
  std::vector<char*> argv;
  for (auto& s : args) argv.push_back(s.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int err = posix_spawn(&pid, args[0].c_str(), nullptr, nullptr, argv.data(), environ);
  if (err != 0) {
    std::fprintf(stderr, "error: cannot start %s: %s\n", args[0].c_str(),
                 std::generic_category().message(err).c_str());
    return kExitSimFailed;
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return kExitSimFailed;
  }
  if (!WIFEXITED(status)) {
    std::fprintf(stderr, "error: %s %s ended by signal %d\n", args[0].c_str(), args[1].c_str(),
                 WIFSIGNALED(status) ? WTERMSIG(status) : 0);
    return kExitSimFailed;
  }
  switch (WEXITSTATUS(status)) {
    case 0:
      return kExitOk;
    case 2:
      return kExitBadInput;
    case 3:
      return kExitInternal;
    default:
      return kExitSimFailed;
  }
}

// The script and the Python, or an exit code having said what is missing.
int FindScriptAndPython(const std::string& script, std::string* script_path,
                        std::string* python) {
  const Lookup s = FindDataFile("scripts/" + script);
  if (s.path.empty()) {
    std::fprintf(stderr,
                 "error: cannot find Furrow's scripts/%s: looked in %s; set FURROW_DATA_DIR to "
                 "the directory that holds scripts/\n",
                 script.c_str(), s.Tried().c_str());
    return kExitSimFailed;
  }
  const PythonLookup py = FindPlotPython();
  if (py.path.empty()) {
    if (!py.error.empty()) {
      std::fprintf(stderr, "error: %s\n", py.error.c_str());
    } else {
      std::fprintf(stderr,
                   "error: no Python for the plots: looked for %s; create the plotting venv "
                   "with `bash %s/scripts/setup_plot_env.sh` (or set FURROW_PLOT_PYTHON)\n",
                   py.Tried().c_str(), FURROW_SOURCE_DIR);
    }
    return kExitBadInput;
  }
  *script_path = s.path;
  *python = py.path;
  return kExitOk;
}

// The directory's kind, or kNeither having said why.
OutputKind Classify(const std::string& dir) {
  std::string error;
  const OutputKind kind = ClassifyOutputDir(dir, &error);
  if (kind == OutputKind::kNeither) std::fprintf(stderr, "error: %s\n", error.c_str());
  return kind;
}

}  // namespace

std::string Lookup::Tried() const {
  std::string out;
  for (const auto& t : tried) out += (out.empty() ? "" : ", ") + t;
  return out;
}

Lookup FindDataFile(const std::string& relative) {
  Lookup r;
  std::vector<std::pair<std::string, fs::path>> roots;
  const std::string data_dir = Env("FURROW_DATA_DIR");
  if (data_dir.empty()) {
    r.tried.push_back("$FURROW_DATA_DIR (unset)");
  } else {
    roots.emplace_back("$FURROW_DATA_DIR", data_dir);
  }
  const fs::path exe_dir = ExecutableDir();
  if (!exe_dir.empty()) roots.emplace_back("", exe_dir / ".." / "share" / "furrow");
  roots.emplace_back("", fs::path(FURROW_SOURCE_DIR));
  for (const auto& [name, root] : roots) {
    const fs::path p = root / relative;
    if (IsFile(p)) {
      r.path = p.lexically_normal().string();
      return r;
    }
    r.tried.push_back((name.empty() ? "" : name + " = ") + p.lexically_normal().string() +
                      " (absent)");
  }
  return r;
}

PythonLookup FindPlotPython() {
  PythonLookup r;
  const std::string python = Env("FURROW_PLOT_PYTHON");
  if (!python.empty()) {
    if (IsExecutable(python)) {
      r.path = python;
    } else {
      r.error = "FURROW_PLOT_PYTHON=" + python + ": not an executable file (expected the "
                "Python that runs the plotting scripts, e.g. .venv-plot/bin/python)";
    }
    return r;
  }
  r.tried.push_back("$FURROW_PLOT_PYTHON (unset)");
  const std::string venv = Env("FURROW_VENV");
  if (!venv.empty()) {
    const fs::path p = fs::path(venv) / "bin" / "python";
    if (IsExecutable(p)) {
      r.path = p.string();
    } else {
      r.error = "FURROW_VENV=" + venv + ": no plotting environment there (no executable " +
                p.string() + "); create it with `FURROW_VENV=" + venv + " bash " +
                FURROW_SOURCE_DIR + "/scripts/setup_plot_env.sh`";
    }
    return r;
  }
  r.tried.push_back("$FURROW_VENV (unset)");
  const fs::path source_venv = fs::path(FURROW_SOURCE_DIR) / ".venv-plot" / "bin" / "python";
  if (IsExecutable(source_venv)) {
    r.path = source_venv.string();
    return r;
  }
  r.tried.push_back(source_venv.string() + " (absent)");
  const std::string path = Env("PATH");
  std::size_t at = 0;
  while (at <= path.size()) {
    const std::size_t colon = std::min(path.find(':', at), path.size());
    const std::string dir = path.substr(at, colon - at);
    if (!dir.empty() && IsExecutable(fs::path(dir) / "python3")) {
      r.path = (fs::path(dir) / "python3").string();
      return r;
    }
    at = colon + 1;
  }
  r.tried.push_back("python3 on PATH (none)");
  return r;
}

OutputKind ClassifyOutputDir(const std::string& dir, std::string* error) {
  std::error_code ec;
  const fs::path d(dir);
  if (!fs::exists(d, ec)) {
    *error = dir + ": no such directory (expected a run directory from `furrow run SCENARIO "
             "--out DIR` or a study directory from `furrow study STUDY --out DIR`)";
    return OutputKind::kNeither;
  }
  if (!fs::is_directory(d, ec)) {
    *error = dir + ": not a directory (expected a run or a study directory)";
    return OutputKind::kNeither;
  }
  const bool summary = IsFile(d / "summary.json");
  if (IsFile(d / "runs.csv")) {
    if (summary) return OutputKind::kStudy;
    *error = dir + ": an unfinished study directory (runs.csv but no summary.json): finish "
             "it with `furrow study STUDY --out " + dir + " --resume`";
    return OutputKind::kNeither;
  }
  if (IsFile(d / "trace.csv")) return OutputKind::kRun;
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(d, ec)) names.push_back(e.path().filename());
  std::sort(names.begin(), names.end());
  std::string held;
  for (const auto& n : names) {
    if (held.size() > 200) {
      held += ", ...";
      break;
    }
    held += (held.empty() ? "" : ", ") + n;
  }
  *error = dir + ": neither a run directory (looked for trace.csv, summary.json, written by "
           "`furrow run SCENARIO --out DIR`) nor a study directory (looked for summary.json, "
           "runs.csv, candidates.csv, written by `furrow study STUDY --out DIR`); it holds " +
           (held.empty() ? std::string("nothing") : held);
  return OutputKind::kNeither;
}

int PlotCommand(const PlotArgs& a) {
  const OutputKind kind = Classify(a.dir);
  if (kind == OutputKind::kNeither) return kExitBadInput;
  if (kind == OutputKind::kRun && !a.metrics.empty()) {
    std::fprintf(stderr, "error: --metric %s: box plots of a metric are a study's; %s is a run "
                 "directory (trace.csv)\n", a.metrics[0].c_str(), a.dir.c_str());
    return kExitBadInput;
  }
  std::string script, python;
  const int found = FindScriptAndPython(
      kind == OutputKind::kRun ? "plot_run.py" : "plot_study.py", &script, &python);
  if (found != kExitOk) return found;
  std::vector<std::string> args = {python, script, a.dir};
  if (!a.out_dir.empty()) {
    args.push_back("--out");
    args.push_back(a.out_dir);
  }
  for (const auto& m : a.metrics) {
    args.push_back("--metric");
    args.push_back(m);
  }
  return Spawn(std::move(args));
}

int ReportCommand(const ReportArgs& a) {
  if (Classify(a.dir) == OutputKind::kNeither) return kExitBadInput;
  std::string script, python;
  const int found = FindScriptAndPython("report.py", &script, &python);
  if (found != kExitOk) return found;
  std::vector<std::string> args = {python, script, a.dir};
  if (!a.out_file.empty()) {
    args.push_back("--out");
    args.push_back(a.out_file);
  }
  if (a.quiet) args.push_back("--quiet");
  return Spawn(std::move(args));
}

}  // namespace furrow_cli
