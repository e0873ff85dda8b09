#pragma once
/// @file
/// Studies on disk: loading a study file (config/studies/README.md gives
/// the schema), running its scenario with each run's settings, and the
/// study directory:
///   runs.csv        every run (design and test values, seed, status,
///                   message, metrics, cost, viable, wall time); appended
///                   and flushed as each run finishes, rewritten in run-id
///                   order at the end;
///   paths.csv       each run's path (run_id, x_m, y_m), decimated;
///   candidates.csv  per candidate: min/mean/max of each metric over its
///                   test set, viable, rank;
///   searches.csv    per search (golden section, NLopt): the best point;
///   summary.json    the study and its outcome;
///   route.csv       the base scenario's route;
///   tables          e.g. the viable speed per CG shift as a speed
///                   schedule the scenario's controller reads.
/// Everything but the wall_time_s column is identical for any --jobs and
/// for a resumed study.

#include <cstdio>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "furrow/dse/study.h"
#include "furrow/io/scenario_loader.h"

namespace furrow {

/// A table written from the candidates: for each value of x, the largest
/// value of y such that the candidate and every one with the same x and a
/// smaller y are viable (the thesis' viable speed per CG shift).
struct StudyTable {
  std::string x;     ///< Design parameter along the table.
  std::string y;     ///< Design parameter whose largest viable value is kept.
  std::string file;  ///< Output file name in the study directory.
  /// Writes the table as a controller.speed_schedule mapping.
  bool speed_schedule = true;
};

/// A loaded study file.
struct LoadedStudy {
  Study study;
  std::string study_path;
  std::string description;
  std::vector<StudyTable> tables;
  std::vector<std::string> map_parameters;  ///< Plot: the viable map axes.
  std::vector<std::string> plot_metrics;    ///< Plot: box-plot metrics.
  double path_spacing_m = 0.25;             ///< Stored path decimation;
                                            ///< 0 stores no paths.
};

/// Loads and checks a study file: the base scenario and every design and
/// test value are loaded once on their own, so that a misspelt path or an
/// out-of-range value is reported now, at the study file's line. Throws
/// InputError.
LoadedStudy LoadStudy(const std::string& path);

/// The metric columns of every study, in order.
const std::vector<std::string>& StudyMetricNames();

/// The metrics of one run of a scenario (NaN where not measured).
MetricMap ScenarioMetrics(const LoadedScenario& scenario, const ScenarioResult& result);

/// Runs a request on the study's scenario: loads it with the request's
/// settings (a load error is status "load_error"), runs it (a solver
/// failure is "failed", with the metrics up to the failure), and keeps the
/// path decimated to `path_spacing_m`.
RunOutcome RunStudyScenario(const LoadedStudy& study, const RunRequest& request);

/// Appends each finished run to DIR/runs.csv and DIR/paths.csv, flushed
/// per run. With `resume`, first reads the runs already there (ignoring a
/// torn last line) as the cache; the file must have been written by the
/// same study (same columns), else InputError.
class StudyJournal : public RunObserver {
 public:
  StudyJournal(const LoadedStudy& study, const std::string& dir, bool resume);
  ~StudyJournal() override;
  StudyJournal(const StudyJournal&) = delete;
  StudyJournal& operator=(const StudyJournal&) = delete;

  /// Earlier runs by key (empty without resume).
  const std::map<std::string, RunOutcome>& cache() const { return cache_; }
  void OnRun(const RunRecord& record) override;
  /// Closes the journal files.
  void Close();

 private:
  const LoadedStudy& study_;
  std::string dir_;
  std::map<std::string, RunOutcome> cache_;
  std::FILE* runs_ = nullptr;
  std::FILE* paths_ = nullptr;
};

/// The header of runs.csv for this study.
std::vector<std::string> RunsCsvColumns(const LoadedStudy& study);

/// Writes candidates.csv, searches.csv, summary.json, route.csv and the
/// tables, and rewrites runs.csv and paths.csv in run-id order. Returns the
/// files written.
std::vector<std::string> WriteStudyOutputs(const LoadedStudy& study,
                                           const StudyResult& result,
                                           const std::string& dir);

/// A few lines for the terminal: runs, failures, viable candidates, the
/// best candidate and the tables.
std::string StudyBriefReport(const LoadedStudy& study, const StudyResult& result);

}  // namespace furrow
