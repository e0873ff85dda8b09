#pragma once
/// @file
/// The journal of a study directory, written as each run finishes so that
/// a killed study resumes where it stopped:
///   runs.csv               every run (design and test values, seed,
///                          status, message, metrics, cost, viable, wall
///                          time), one row per run, appended and flushed;
///   paths.csv              each run's path (run_id, x_m, y_m), written
///                          before its runs.csv row;
///   study_fingerprint.txt  what the runs depend on beyond their keys (the
///                          scenario files' hashes, the 'set' fields, every
///                          design and test value's settings).

#include <cstdio>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "furrow/dse/study.h"
#include "furrow/io/study_loader.h"

namespace furrow {

/// Appends each finished run to DIR/runs.csv and DIR/paths.csv, flushed
/// per run. Without `resume`, DIR must not hold a runs.csv (nothing is
/// overwritten). With `resume`, first reads the runs already there as the
/// cache: a torn last line of either file is cut off, a path whose run has
/// no row is dropped; the file must have been written by the same study
/// (same columns, unchanged fingerprint), else InputError.
class StudyJournal : public RunObserver {
 public:
  /// Opens (creating DIR if needed) the journal of `study`, which must
  /// outlive it. Throws InputError naming the file and line at fault.
  StudyJournal(const LoadedStudy& study, const std::string& dir, bool resume);
  /// Closes the journal files (see Close).
  ~StudyJournal() override;
  /// Not copyable: it owns the open files.
  StudyJournal(const StudyJournal&) = delete;
  StudyJournal& operator=(const StudyJournal&) = delete;

  /// Earlier runs by key (empty without resume).
  const std::map<std::string, RunOutcome>& cache() const { return cache_; }
  /// Appends the run's path, then its row (a cached run is already there).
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

/// The header of runs.csv for this study: run_id, candidate, instance,
/// evaluation, the design and test parameters, seed, status, message, the
/// metrics, cost, viable, wall_time_s.
std::vector<std::string> RunsCsvColumns(const LoadedStudy& study);

/// The runs.csv line of a run (RunsCsvColumns order, ended by '\n').
std::string RunsCsvRow(const LoadedStudy& study, const RunRecord& record);

/// The paths.csv lines of a run's path ("run_id,x_m,y_m" per point; "" for
/// an empty path).
std::string PathsCsvRows(long run_id, const std::vector<std::pair<double, double>>& path);

}  // namespace furrow
