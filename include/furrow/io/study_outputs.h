#pragma once
/// @file
/// What a finished study leaves in its directory besides the journal
/// (study_journal.h), and its report on the terminal:
///   runs.csv, paths.csv  rewritten in run-id order;
///   candidates.csv       per candidate: min/mean/max of each metric over
///                        its test set, viable, rank;
///   searches.csv         per search (golden section, NLopt): the best point;
///   summary.json         the study and its outcome;
///   route.csv            the base scenario's route;
///   tables               e.g. the viable speed per CG shift as a speed
///                        schedule the scenario's controller reads.
/// Everything but the wall_time_s column is identical for any --jobs and
/// for a resumed study.

#include <string>
#include <vector>

#include "furrow/dse/study.h"
#include "furrow/io/study_loader.h"

namespace furrow {

/// Writes candidates.csv, searches.csv, summary.json, route.csv and the
/// tables, and rewrites runs.csv and paths.csv in run-id order, each file
/// whole or not at all (written beside and renamed). Returns the files
/// written. Throws std::runtime_error naming a file that cannot be written.
std::vector<std::string> WriteStudyOutputs(const LoadedStudy& study,
                                           const StudyResult& result,
                                           const std::string& dir);

/// A few lines for the terminal: runs, failures, viable candidates, the
/// best candidate and the tables.
std::string StudyBriefReport(const LoadedStudy& study, const StudyResult& result);

}  // namespace furrow
