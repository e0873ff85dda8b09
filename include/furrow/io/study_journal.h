#pragma once
/// @file
/// The journal of a study directory, written as each run finishes so that
/// a killed study resumes where it stopped:
///   runs.csv               every run (design and test values, seed,
///                          status, message, metrics, cost, viable, wall
///                          time), one row per run, appended with one
///                          write(2) per row and fsync'd at least every
///                          kJournalSyncInterval_s and when closed;
///   paths.csv              each run's path (run_id, x_m, y_m), written
///                          before its runs.csv row;
///   study_fingerprint.txt  what the runs depend on beyond their keys (the
///                          scenario files' hashes, the 'set' fields, every
///                          design and test value's settings).
/// A new journal's three files appear whole (written beside and renamed),
/// runs.csv last: a study stopped while starting leaves no runs.csv, and a
/// re-run starts afresh. Every write is checked: at the first failure (a
/// full disk, a file-size limit, an I/O error) the files are cut back to
/// their last complete row and JournalError is thrown, so runs.csv holds
/// exactly the runs reported done and --resume continues from them.

#include <chrono>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "furrow/dse/study.h"
#include "furrow/io/study_loader.h"

namespace furrow {

/// The longest time between two fsyncs of the journal files, seconds.
constexpr double kJournalSyncInterval_s = 2.0;

/// A journal file could not be written or synced; the message names the
/// file and the system's reason ("No space left on device", "File too
/// large").
class JournalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Appends each finished run to DIR/runs.csv and DIR/paths.csv, flushed
/// per run. Without `resume`, DIR must not hold a runs.csv (nothing is
/// overwritten). With `resume`, first reads the runs already there as the
/// cache: a torn last line of either file is cut off, a path whose run has
/// no row is dropped; the file must have been written by the same study
/// (same columns, unchanged fingerprint), else InputError.
class StudyJournal : public RunObserver {
 public:
  /// Opens (creating DIR if needed) the journal of `study`, which must
  /// outlive it. Throws InputError naming the file and line at fault (a
  /// journal of another study, a damaged row), JournalError when a file
  /// cannot be written (nothing is lost: no run has been made).
  StudyJournal(const LoadedStudy& study, const std::string& dir, bool resume);
  /// Closes the journal files (see Close), ignoring errors.
  ~StudyJournal() override;
  /// Not copyable: it owns the open files.
  StudyJournal(const StudyJournal&) = delete;
  StudyJournal& operator=(const StudyJournal&) = delete;

  /// Earlier runs by key (empty without resume).
  const std::map<std::string, RunOutcome>& cache() const { return cache_; }
  /// Appends the run's path, then its row (a cached run is already there),
  /// each with a checked write; fsyncs both files when the last fsync is
  /// kJournalSyncInterval_s old. At the first failure cuts both files back
  /// to the last complete run, closes them and throws JournalError (the
  /// study then stops: see RunObserver::OnRun); later calls do nothing.
  void OnRun(const RunRecord& record) override;
  /// Fsyncs and closes the journal files; throws JournalError if that
  /// fails. Does nothing when already closed.
  void Close();
  /// Complete runs in runs.csv: those read back on resume plus those
  /// appended since.
  std::size_t journalled() const { return cache_.size() + appended_; }
  /// True once a write failed (the journal is then closed).
  bool failed() const { return failed_; }

 private:
  // Cuts both files back to their last complete run and closes them.
  void Abandon();
  // Fsyncs both files; throws JournalError.
  void Sync();

  const LoadedStudy& study_;
  std::string dir_;
  std::string runs_path_, paths_path_;
  std::map<std::string, RunOutcome> cache_;
  int runs_fd_ = -1;
  int paths_fd_ = -1;
  long long runs_bytes_ = 0;   // runs.csv's size after its last complete row
  long long paths_bytes_ = 0;  // paths.csv's size after its last complete path
  std::size_t appended_ = 0;
  bool failed_ = false;
  std::chrono::steady_clock::time_point last_sync_;
};

/// What the runs of `study` depend on beyond their keys, the text of
/// study_fingerprint.txt: the base scenario and the content hash (FNV-1a
/// 64) of every file it reads, the 'set' fields, and the settings of every
/// design and test value.
std::string StudyFingerprint(const Study& study);

/// "" when the fingerprints are equal; else the first difference, for a
/// process comparing its own (`here`) with rank 0's (`reference`): "file
/// 'PATH' has content hash H1 here but H0 on rank 0", or the first
/// differing line of both.
std::string DescribeFingerprintDifference(const std::string& reference,
                                          const std::string& here);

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
