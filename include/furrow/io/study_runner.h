#pragma once
/// @file
/// The study runner: the adapter between dse (a RunRequest, a RunOutcome)
/// and sim (a scenario loaded with the request's settings and run), and the
/// metrics a study records of each run.

#include <string>
#include <vector>

#include "furrow/dse/study.h"
#include "furrow/io/scenario_loader.h"
#include "furrow/io/study_loader.h"
#include "furrow/sim/scenario_runner.h"

namespace furrow {

/// The metric columns of every study, in order.
const std::vector<std::string>& StudyMetricNames();

/// The metrics of one run of a scenario: every StudyMetricNames() entry,
/// NaN where not measured (no route, no feeding, ...).
MetricMap ScenarioMetrics(const LoadedScenario& scenario, const ScenarioResult& result);

/// Runs a request on the study's scenario: loads it with the request's
/// settings (a load error is status "load_error"), runs it (a solver
/// failure is "failed", with the metrics up to the failure), and keeps the
/// path decimated to `path_spacing_m` (a point once it is that far from the
/// last one kept; the first and last points always).
RunOutcome RunStudyScenario(const LoadedStudy& study, const RunRequest& request);

}  // namespace furrow
