#pragma once
/// @file
/// Loading a study file (config/studies/README.md gives the schema): the
/// study itself (dse::Study) and what `furrow study` writes and plots
/// beside it.

#include <cstdint>
#include <string>
#include <vector>

#include "furrow/dse/study.h"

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
  Study study;                 ///< What to vary, over which conditions, judged how.
  std::string study_path;      ///< The study file, as given to LoadStudy.
  std::string description;     ///< The file's free-text description.
  std::vector<StudyTable> tables;           ///< Tables to write.
  std::vector<std::string> map_parameters;  ///< Plot: the viable map axes.
  std::vector<std::string> plot_metrics;    ///< Plot: box-plot metrics.
  double path_spacing_m = 0.25;             ///< Stored path decimation;
                                            ///< 0 stores no paths.
};

/// Options of LoadStudy.
struct StudyLoadOptions {
  /// A study whose CountRuns is above this is refused (InputError at its
  /// 'design' key naming every parameter's size), counted from the sizes
  /// alone, before any candidate or test instance is made.
  std::uint64_t max_runs = kDefaultMaxRuns;
};

/// Loads and checks a study file: the base scenario and every design and
/// test value are loaded once on their own, so that a misspelt path or an
/// out-of-range value is reported now, at the study file's line. Throws
/// InputError.
LoadedStudy LoadStudy(const std::string& path, const StudyLoadOptions& options = {});

/// True when `path` reads as a YAML mapping with a study's own top-level
/// keys (`design`, `test_set`, `criterion` or `search`), false for anything
/// else (a scenario, an unreadable or malformed file): how `furrow
/// validate` tells a study from a scenario. Never throws.
bool IsStudyFile(const std::string& path);

}  // namespace furrow
