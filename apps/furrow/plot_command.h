#pragma once
// `furrow plot` and `furrow report` (see plot_command.cc): thin layers that
// find the plotting scripts and their Python and run them.

#include <string>
#include <vector>

namespace furrow_cli {

/// A file looked for along a search path: `path` is empty when no place
/// held it; `tried` lists every place looked at, in order, with why it did
/// not count ("unset", "absent").
struct Lookup {
  std::string path;
  std::vector<std::string> tried;
  /// "a (unset), b (absent), ..." for a message.
  std::string Tried() const;
};

/// A data file of Furrow, `relative` to a data directory (e.g.
/// "scripts/plot_run.py"), searched in order under $FURROW_DATA_DIR,
/// <the running executable's directory>/../share/furrow (/proc/self/exe)
/// and the source tree furrow was built from (FURROW_SOURCE_DIR).
Lookup FindDataFile(const std::string& relative);

/// The Python of the plotting scripts: $FURROW_PLOT_PYTHON, else
/// $FURROW_VENV/bin/python, else FURROW_SOURCE_DIR/.venv-plot/bin/python,
/// else python3 on PATH. A variable that is set names the one to use:
/// when it does not name an executable, `path` is empty and `error` says
/// so (a misspelt venv never silently becomes another Python).
struct PythonLookup : Lookup {
  std::string error;
};
PythonLookup FindPlotPython();

/// What an output directory is: a run (`furrow run --out DIR`: trace.csv)
/// or a study (`furrow study --out DIR`: summary.json and runs.csv).
enum class OutputKind { kRun, kStudy, kNeither };

/// The kind of `dir`; for kNeither, `*error` names the directory, the files
/// looked for and what it holds.
OutputKind ClassifyOutputDir(const std::string& dir, std::string* error);

struct PlotArgs {
  std::string dir;
  std::string out_dir;  ///< Empty: DIR/plots.
  std::vector<std::string> metrics;
};

/// Renders a run's (scripts/plot_run.py) or a study's
/// (scripts/plot_study.py) figures. 0 done, 1 failed, 2 bad input (the
/// directory, its files, the options), 3 a defect in a script.
int PlotCommand(const PlotArgs& args);

struct ReportArgs {
  std::string dir;
  std::string out_file;  ///< Empty: DIR/report.html.
  bool quiet = false;     ///< Nothing on stdout or stderr on success.
};

/// Writes one self-contained HTML report of a run or a study directory
/// (scripts/report.py). Exit codes as PlotCommand.
int ReportCommand(const ReportArgs& args);

}  // namespace furrow_cli
