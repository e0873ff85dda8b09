#pragma once
/// @file
/// A design-space study: candidates from the design parameters, each run
/// over the test set, summarised min-mean-max, judged by a criterion, and
/// searched by a grid, coarse-to-fine refinement, golden-section search or
/// NLopt.
///
/// Runs are independent: each is a pure function of its settings and seed,
/// so a study gives identical results whatever the number of threads and
/// whatever order the runs finish in. A run's seed is the test instance's
/// own `simulation.seed` when the test set sets one, else
/// DeriveSeed(study seed, instance index): every candidate meets the same
/// noise in the same condition (common random numbers), which makes their
/// comparison fair and a search's cost smooth in its parameter.
///
/// Run ids are deterministic: ((candidate * E) + evaluation) * I + instance
/// for E evaluations per search (1 for grids) and I test instances.
///
/// Methods:
///   - kGrid: every combination of the design parameters' values.
///   - kRefine: the grid, then `refine_levels` passes that halve the step
///     of each refined range parameter and add the midpoint between every
///     two neighbouring candidates (all other values equal) of which one
///     is viable and the other is not (the thesis' 0.2 m/s, then 0.1 m/s).
///     New points are min + k * step / 2^level: exact grid values.
///   - kGoldenSection: over one range parameter in [min, max], for every
///     combination of the other parameters, either per test instance (the
///     thesis' d_t search: a best value per condition, shown as box plots)
///     or per candidate on the aggregated cost.
///   - kNlopt: an NLopt method over one or more range parameters, bounded
///     by their ranges, per candidate or per instance.
/// A failed run's cost is +infinity to a search.

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "furrow/dse/criterion.h"
#include "furrow/dse/design_space.h"
#include "furrow/dse/search.h"

namespace furrow {

/// How the design space is explored.
enum class SearchMethod { kGrid, kRefine, kGoldenSection, kNlopt };
const char* SearchMethodName(SearchMethod m);

/// Options of the search methods (see the file comment).
struct SearchSpec {
  SearchMethod method = SearchMethod::kGrid;
  std::vector<std::string> refine_parameters;  ///< kRefine: range names.
  int refine_levels = 1;                       ///< kRefine: >= 1.
  std::vector<std::string> parameters;  ///< Searched range parameters.
  bool per_instance = false;            ///< Search each test instance.
  double tolerance = 1e-3;              ///< Golden section: bracket width.
  bool ties_prefer_larger = true;       ///< Golden section: tie rule.
  int max_evaluations = 100;            ///< Per search.
  NloptAlgorithm algorithm = NloptAlgorithm::kBobyqa;
  double xtol_rel = 1e-4;               ///< NLopt.
};

/// A study: what to vary, over which conditions, judged how.
struct Study {
  std::string name = "study";
  std::string scenario_path;        ///< The base scenario.
  std::uint64_t seed = 1;           ///< Study seed.
  /// Settings applied to every run before the design and test values
  /// (the study's fixed changes to the base scenario).
  std::vector<ParameterSetting> fixed;
  std::vector<DesignParameter> design;
  TestSet test_set;
  Criterion criterion;
  SearchSpec search;
  std::vector<std::string> metrics;  ///< Recorded metric columns.

  /// Throws ArgumentError naming what is inconsistent (unknown searched
  /// parameter, a search over a non-range parameter, no cost, ...).
  void Check() const;
  /// Index of the design parameter `name`, or -1.
  int DesignIndex(const std::string& name) const;
};

/// One run to execute.
struct RunRequest {
  long run_id = 0;
  std::size_t candidate = 0;
  std::size_t instance = 0;
  int evaluation = 0;
  std::vector<ParameterValue> design;       ///< One per design parameter.
  std::uint64_t seed = 1;
  std::vector<ParameterSetting> settings;   ///< Fixed, design, test, seed.
  std::string key;  ///< Content key: design labels, instance and seed.
};

/// What a run produced.
struct RunOutcome {
  std::string status = "ok";  ///< "ok", "failed" (solver) or "load_error".
  std::string message;
  MetricMap metrics;
  /// The run's wall time: RunStudy's measure of the call, unless the run
  /// function reports a positive one (measured where the run ran).
  double wall_time_s = 0.0;
  std::vector<std::pair<double, double>> path;  ///< Decimated x, y (m).
  /// A picture's data (JSON text, or empty): the first instance's run of a
  /// candidate may carry its vehicle and world at its first feeding stop.
  std::string scene;
  bool ok() const { return status == "ok"; }
};

/// A finished run.
struct RunRecord {
  RunRequest request;
  RunOutcome outcome;
  double cost = 0.0;     ///< Criterion cost (NaN if not computable).
  bool viable = false;   ///< ok and every constraint holds.
  bool cached = false;   ///< Not run: taken from the resume cache or from
                         ///< an identical earlier run of this study.
  bool resumed = false;  ///< Cached from the resume cache (StudyOptions::cache).
};

/// Runs one request; must be thread-safe. Throwing is reported as a
/// failed run with the exception's message, never stops the study.
using RunFunction = std::function<RunOutcome(const RunRequest&)>;

/// Calls `call` and returns its outcome; anything it throws becomes a
/// failed outcome (status "failed", the exception's message), as RunStudy
/// records a run that throws. The MPI workers use it too, so a run that
/// throws on another process is recorded exactly as here.
RunOutcome OutcomeOrFailure(const std::function<RunOutcome()>& call);

/// Per-candidate summary over its test-set runs.
struct CandidateSummary {
  std::size_t index = 0;
  std::vector<ParameterValue> design;  ///< Searched parameters: the best
                                       ///< value (per-candidate search) or
                                       ///< an empty label (per instance).
  int runs = 0;
  int failed = 0;
  bool viable = false;
  int rank = 0;                        ///< 1 = best viable; 0 = not viable.
  double cost = 0.0;                   ///< Aggregated over the test set.
  Stats cost_stats;
  std::map<std::string, Stats> metrics;
  std::vector<long> run_ids;           ///< The runs summarised.
  /// Per-instance searches: the best value of each searched parameter,
  /// over the instances whose best runs are viable (count: how many).
  std::map<std::string, Stats> best;
};

/// The outcome of one search.
struct SearchOutcome {
  std::size_t candidate = 0;
  long instance = -1;                  ///< -1 for a per-candidate search.
  std::vector<double> x_best;          ///< One per searched parameter.
  double f_best = 0.0;
  bool viable = false;                 ///< The runs at x_best are viable.
  int evaluations = 0;
  bool converged = false;
  std::string message;
};

/// Called once per finished run, serialised (never concurrently).
class RunObserver {
 public:
  virtual ~RunObserver() = default;
  /// A run finished. Throwing stops the study: no run starts after it, the
  /// runs in progress finish without being passed here, and RunStudy
  /// rethrows this exception (a journal that cannot write stops the study
  /// rather than compute runs it cannot keep).
  virtual void OnRun(const RunRecord& record) = 0;
};

/// The most runs a study makes unless told otherwise (StudyOptions::max_runs,
/// `furrow study --max-runs`): 200,000, twice the thesis' full mink test
/// set. Every run's record (settings, metrics, path) stays in memory until
/// the outputs are written, about 50 kB a run on asubot_route at the
/// default path spacing: the default keeps that to about 10 GB.
constexpr std::uint64_t kDefaultMaxRuns = 200000;

/// An upper bound of the runs a study makes, counted from the sizes of its
/// parameters without making a single candidate (see CountRuns).
struct RunCount {
  std::uint64_t runs = 0;  ///< The bound; UINT64_MAX when it overflows.
  bool overflow = false;   ///< The product does not fit in 64 bits.
  /// How it was counted, naming every parameter and its size, e.g.
  /// "study has cg_shift_back_m 5 x speed_mps 6 = 30 candidates x 3 test
  /// instances (friction 3) = 90 runs".
  std::string explanation;
};

/// Counts the runs of `study` (whose searched and refined parameters must
/// name its range parameters) over `test_instances` instances, in
/// saturating 64-bit arithmetic:
///   - grid: the product of the design parameters' grid sizes (candidates)
///     x test_instances;
///   - refine: the candidates the levels can reach, at most both
///     C (1 + A)^L (each level adds at most one point per candidate and
///     refined axis) and the product of (n - 1) 2^L + 1 over the A refined
///     axes of n values times the other sizes, x test_instances;
///   - golden_section, nlopt: the product of the other parameters' sizes
///     (configurations) x the evaluations per search (GoldenSectionEvaluations,
///     or max_evaluations, which bound every search) x test_instances.
RunCount CountRuns(const Study& study, std::uint64_t test_instances);

/// CountRuns(study, study.test_set.size()).
RunCount CountRuns(const Study& study);

/// Running options (these do not change results).
struct StudyOptions {
  int jobs = 0;  ///< Threads, <= TaskPool::kMaxThreads; 0 = all hardware threads.
  /// Outcomes of earlier runs by RunRequest::key (resume); may be null.
  const std::map<std::string, RunOutcome>* cache = nullptr;
  RunObserver* observer = nullptr;  ///< Journal, progress; may be null.
  /// RunStudy refuses (ArgumentError, before any run) a study whose
  /// CountRuns is above this.
  std::uint64_t max_runs = kDefaultMaxRuns;
};

/// Everything a study found.
struct StudyResult {
  std::vector<CandidateSummary> candidates;
  std::vector<SearchOutcome> searches;
  std::vector<RunRecord> runs;  ///< Sorted by run id.
  int failed = 0;
  int viable = 0;
  std::optional<std::size_t> best;  ///< Candidate of rank 1.
  int executed = 0;                 ///< Runs executed now.
  int cached = 0;                   ///< Runs not run (see RunRecord::cached).
  int resumed = 0;                  ///< Of those, from the resume cache; the
                                    ///< rest repeat a run of this study.
};

/// The resume key of a run: its design labels, test labels and seed.
std::string RunKey(const std::vector<std::string>& design_labels,
                   const std::vector<std::string>& test_labels, std::uint64_t seed);

/// An estimate of the runs a study makes (exact for grids), for progress.
long EstimateRuns(const Study& study);

/// Runs the study. Throws ArgumentError for an inconsistent study or one
/// of more than options.max_runs runs (before any run), and rethrows what
/// the observer throws (see RunObserver::OnRun). Candidates are made one at
/// a time from their index (the last design parameter varying fastest),
/// never as a list of the whole grid.
StudyResult RunStudy(const Study& study, const RunFunction& run,
                     const StudyOptions& options);

}  // namespace furrow
