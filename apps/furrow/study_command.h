#pragma once
// `furrow study` (see study_command.cc) and the exit codes of every command.

#include <cstdint>
#include <string>
#include <vector>

#include "furrow/dse/mpi_runner.h"
#include "furrow/dse/study.h"

namespace furrow_cli {

constexpr int kExitOk = 0;
constexpr int kExitSimFailed = 1;
constexpr int kExitBadInput = 2;
/// An exception no input check explains: a defect in Furrow itself.
constexpr int kExitInternal = 3;

struct StudyArgs {
  std::string study;
  std::string out_dir;
  int jobs = 0;  ///< 0: all hardware threads; at most TaskPool::kMaxThreads.
  bool jobs_given = false;  ///< --jobs was on the command line.
  /// Refuse (exit 2, before writing in out_dir) a study of more runs.
  std::uint64_t max_runs = furrow::kDefaultMaxRuns;
  bool resume = false;
  bool quiet = false;
};

/// Runs a study file into out_dir. 0 done; 1 the study failed (a run
/// could not be journalled, the outputs could not be written, the threads
/// could not start), with what is on disk and how to resume; 2 bad input.
///
/// With `mpi` (a process of an MPI job), every rank calls it: rank 0 runs
/// the study and writes DIR, the others serve its runs (mpi_runner.h).
/// Each worker first checks that its study files hash as rank 0's.
int StudyCommand(const StudyArgs& args, furrow::MpiSession* mpi = nullptr);

}  // namespace furrow_cli
