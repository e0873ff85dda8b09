#include "furrow/dse/study.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <set>

#include "furrow/core/error.h"
#include "furrow/core/random.h"
#include "furrow/dse/task_pool.h"

namespace furrow {

const char* SearchMethodName(SearchMethod m) {
  switch (m) {
    case SearchMethod::kGrid: return "grid";
    case SearchMethod::kRefine: return "refine";
    case SearchMethod::kGoldenSection: return "golden_section";
    case SearchMethod::kNlopt: return "nlopt";
  }
  return "?";
}

int Study::DesignIndex(const std::string& n) const {
  for (std::size_t i = 0; i < design.size(); ++i) {
    if (design[i].name == n) return static_cast<int>(i);
  }
  return -1;
}

void Study::Check() const {
  std::set<std::string> names;
  for (const auto& p : design) {
    if (p.name.empty()) throw ArgumentError("a design parameter has no name");
    if (!names.insert(p.name).second) {
      throw ArgumentError("design parameter '" + p.name + "' is defined twice");
    }
    if (p.GridSize() == 0) {
      throw ArgumentError("design parameter '" + p.name + "' has no values");
    }
  }
  for (const auto& p : test_set.parameters) {
    if (!names.insert(p.name).second) {
      throw ArgumentError("test parameter '" + p.name +
                          "' has the name of another parameter");
    }
  }
  if (test_set.size() == 0) throw ArgumentError("the test set has no instances");
  if (!criterion.cost) throw ArgumentError("the study has no cost");
  std::set<std::string> listed;
  auto need_range = [this, &listed](const std::string& n, const char* what) {
    const int i = DesignIndex(n);
    if (i < 0) {
      throw ArgumentError(std::string(what) + " parameter '" + n +
                          "' is not a design parameter");
    }
    const DesignParameter& p = design[static_cast<std::size_t>(i)];
    if (p.kind != ParameterKind::kRange) {
      throw ArgumentError(std::string(what) + " parameter '" + n +
                          "' must be a range (min, max, step)");
    }
    if (!listed.insert(n).second) {
      throw ArgumentError(std::string(what) + " parameter '" + n + "' is listed twice");
    }
    // A search's bounds are the range: it needs an interval to search.
    if (std::string(what) == "searched" && !(p.range.max > p.range.min)) {
      throw ArgumentError("searched parameter '" + n + "' has min = max = " +
                          FormatExact(p.range.min) + "; expected max > min");
    }
  };
  switch (search.method) {
    case SearchMethod::kGrid: break;
    case SearchMethod::kRefine:
      if (search.refine_parameters.empty()) {
        throw ArgumentError("refinement needs at least one parameter to refine");
      }
      if (search.refine_levels < 1 || search.refine_levels > 10) {
        throw ArgumentError("refine levels = " + std::to_string(search.refine_levels) +
                            "; expected 1 to 10");
      }
      for (const auto& n : search.refine_parameters) need_range(n, "refined");
      break;
    case SearchMethod::kGoldenSection:
      if (search.parameters.size() != 1) {
        throw ArgumentError("golden-section search takes exactly one parameter, got " +
                            std::to_string(search.parameters.size()));
      }
      need_range(search.parameters[0], "searched");
      break;
    case SearchMethod::kNlopt:
      if (search.parameters.empty()) {
        throw ArgumentError("an NLopt search needs at least one parameter");
      }
      for (const auto& n : search.parameters) need_range(n, "searched");
      if (search.max_evaluations < 1) {
        throw ArgumentError("max evaluations = " + std::to_string(search.max_evaluations) +
                            "; expected >= 1");
      }
      break;
  }
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
const char* const kSeedPath = "simulation.seed";

std::string Key(const std::vector<ParameterValue>& design,
                const std::vector<std::string>& test_labels, std::uint64_t seed) {
  std::vector<std::string> labels;
  for (const auto& v : design) labels.push_back(v.label);
  return RunKey(labels, test_labels, seed);
}

GoldenSectionOptions GoldenOptions(const Study& st, const DesignParameter& p) {
  GoldenSectionOptions o;
  o.lower = p.range.min;
  o.upper = p.range.max;
  o.tolerance = st.search.tolerance;
  o.max_evaluations = st.search.max_evaluations;
  o.ties_prefer_larger = st.search.ties_prefer_larger;
  return o;
}

// Evaluations per search (the E of the run id).
long EvaluationsPerSearch(const Study& st) {
  switch (st.search.method) {
    case SearchMethod::kGoldenSection: {
      const auto& p = st.design[static_cast<std::size_t>(st.DesignIndex(st.search.parameters[0]))];
      return GoldenSectionEvaluations(GoldenOptions(st, p));
    }
    case SearchMethod::kNlopt: return st.search.max_evaluations;
    default: return 1;
  }
}

// The candidates of the design parameters other than `skip` (searched
// ones get a placeholder), last parameter fastest, made one at a time from
// their index: a grid is never a list of all its candidates.
class CandidateGrid {
 public:
  CandidateGrid(const Study& st, const std::set<std::size_t>& skip) : st_(st) {
    for (std::size_t k = 0; k < st.design.size(); ++k) {
      sizes_.push_back(skip.count(k) ? 1 : st.design[k].GridSize());
      skip_.push_back(skip.count(k) != 0);
      count_ *= sizes_.back();
    }
  }
  // The number of candidates (bounded by CountRuns before a grid is made).
  std::size_t size() const { return count_; }
  // Candidate c; `digits` (if not null) receives its index along each axis.
  std::vector<ParameterValue> At(std::size_t c, std::vector<std::size_t>* digits = nullptr) const {
    std::vector<std::size_t> d(sizes_.size());
    for (std::size_t k = sizes_.size(); k-- > 0;) {
      d[k] = c % sizes_[k];
      c /= sizes_[k];
    }
    std::vector<ParameterValue> out;
    out.reserve(d.size());
    for (std::size_t k = 0; k < d.size(); ++k) {
      out.push_back(skip_[k] ? ParameterValue{} : st_.design[k].GridValue(d[k]));
    }
    if (digits != nullptr) *digits = std::move(d);
    return out;
  }

 private:
  const Study& st_;
  std::vector<std::size_t> sizes_;
  std::vector<bool> skip_;
  std::size_t count_ = 1;
};

// Thrown by a run started after the study was stopped (an observer threw);
// RunStudy replaces it by the observer's exception.
struct StudyStopped {};

// Saturating 64-bit arithmetic for run counts.
constexpr std::uint64_t kMaxU64 = std::numeric_limits<std::uint64_t>::max();
std::uint64_t SatMul(std::uint64_t a, std::uint64_t b) {
  if (a != 0 && b > kMaxU64 / a) return kMaxU64;
  return a * b;
}
std::uint64_t SatAdd(std::uint64_t a, std::uint64_t b) {
  return b > kMaxU64 - a ? kMaxU64 : a + b;
}
std::string Count(std::uint64_t n) {
  return n == kMaxU64 ? "more than 18446744073709551614" : std::to_string(n);
}

class Engine {
 public:
  Engine(const Study& st, const RunFunction& run, const StudyOptions& opt)
      : st_(st),
        run_(run),
        opt_(opt),
        pool_(opt.jobs > 0 ? opt.jobs : TaskPool::DefaultThreads()),
        evals_(EvaluationsPerSearch(st)),
        instances_(st.test_set.size()) {
    seed_from_test_ = st.test_set.Sets(kSeedPath);
    for (std::size_t i = 0; i < instances_; ++i) {
      std::vector<std::string> labels;
      const auto& inst = st.test_set.instances[i];
      for (std::size_t k = 0; k < st.test_set.parameters.size(); ++k) {
        labels.push_back(st.test_set.parameters[k].values.at(inst.at(k)).label);
      }
      test_labels_.push_back(std::move(labels));
      test_settings_.push_back(st.test_set.Settings(i));
      // 63 bits: scenario seeds are non-negative int64.
      std::uint64_t seed = DeriveSeed(st.seed, i) >> 1;
      if (seed_from_test_) {
        for (const auto& s : test_settings_.back()) {
          if (s.path != kSeedPath) continue;
          std::size_t used = 0;
          long long v = -1;
          try {
            v = std::stoll(s.yaml, &used);
          } catch (const std::exception&) {
            used = 0;
          }
          if (used != s.yaml.size() || v < 0) {
            throw ArgumentError("test seed '" + s.yaml + "' (" + s.origin +
                                "): expected an integer >= 0");
          }
          seed = static_cast<std::uint64_t>(v);
        }
      }
      seeds_.push_back(seed);
    }
  }

  std::size_t instances() const { return instances_; }

  // pool.ParallelFor, stopped when an observer throws; then rethrows the
  // observer's exception (never returns with runs missing).
  void For(std::size_t n, const std::function<void(std::size_t)>& fn) {
    try {
      pool_.ParallelFor(n, fn, &stop_);
    } catch (...) {
      // Once stopped, whatever a task threw is a consequence of the stop.
      if (!stop_.load()) throw;
    }
    if (stop_.load()) std::rethrow_exception(observer_error_);
  }

  RunRequest Request(std::size_t cand, std::size_t inst, int eval,
                     const std::vector<ParameterValue>& design) const {
    RunRequest r;
    r.candidate = cand;
    r.instance = inst;
    r.evaluation = eval;
    r.run_id = (static_cast<long>(cand) * evals_ + eval) * static_cast<long>(instances_) +
               static_cast<long>(inst);
    r.design = design;
    r.seed = seeds_[inst];
    r.settings = st_.fixed;
    for (const auto& v : design) {
      r.settings.insert(r.settings.end(), v.settings.begin(), v.settings.end());
    }
    const auto& ts = test_settings_[inst];
    r.settings.insert(r.settings.end(), ts.begin(), ts.end());
    if (!seed_from_test_) r.settings.push_back({kSeedPath, std::to_string(r.seed), "the study seed"});
    r.key = Key(design, test_labels_[inst], r.seed);
    return r;
  }

  RunRecord Execute(const RunRequest& r) {
    if (stop_.load()) throw StudyStopped{};
    RunRecord rec;
    rec.request = r;
    bool have = false;
    {
      std::lock_guard<std::mutex> g(mutex_);
      const auto it = memo_.find(r.key);
      if (it != memo_.end()) {
        rec.outcome = it->second;
        have = true;
      }
    }
    if (!have && opt_.cache != nullptr) {
      const auto it = opt_.cache->find(r.key);
      if (it != opt_.cache->end()) {
        rec.outcome = it->second;
        have = true;
        rec.resumed = true;
      }
    }
    rec.cached = have;
    if (!have) {
      const auto t0 = std::chrono::steady_clock::now();
      rec.outcome = OutcomeOrFailure([this, &r] { return run_(r); });
      // A run function that measured its run where it ran (another
      // process) keeps its own figure; else the time of the call.
      if (!(rec.outcome.wall_time_s > 0.0)) {
        rec.outcome.wall_time_s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      }
    }
    if (rec.outcome.ok()) {
      rec.cost = st_.criterion.RunCost(rec.outcome.metrics);
      rec.viable = st_.criterion.Viable(rec.outcome.metrics);
    } else {
      rec.cost = std::numeric_limits<double>::quiet_NaN();
      rec.viable = false;
    }
    std::lock_guard<std::mutex> g(mutex_);
    // After an observer threw, a run that finishes is not reported.
    if (stop_.load()) throw StudyStopped{};
    if (opt_.observer != nullptr) {
      try {
        opt_.observer->OnRun(rec);
      } catch (...) {
        observer_error_ = std::current_exception();
        stop_.store(true);
        throw StudyStopped{};
      }
    }
    memo_.emplace(r.key, rec.outcome);
    if (rec.cached) {
      ++cached_;
      if (rec.resumed) ++resumed_;
    } else {
      ++executed_;
    }
    records_.push_back(rec);
    return rec;
  }

  // Runs one design point over every test instance, in parallel.
  std::vector<RunRecord> RunInstances(std::size_t cand, int eval,
                                      const std::vector<ParameterValue>& design) {
    std::vector<RunRecord> out(instances_);
    For(instances_, [&](std::size_t i) {
      out[i] = Execute(Request(cand, i, eval, design));
    });
    return out;
  }

  // Runs candidates first, first + 1, ..., first + n - 1 over every
  // instance in one batch; design(k) makes the k-th of them when its runs
  // start.
  std::vector<std::vector<RunRecord>> RunCandidates(
      std::size_t first, std::size_t n,
      const std::function<std::vector<ParameterValue>(std::size_t)>& design) {
    std::vector<std::vector<RunRecord>> out(n, std::vector<RunRecord>(instances_));
    For(n * instances_, [&](std::size_t j) {
      const std::size_t c = j / instances_, i = j % instances_;
      out[c][i] = Execute(Request(first + c, i, 0, design(c)));
    });
    return out;
  }

  double Cost(const std::vector<RunRecord>& recs) const {
    std::vector<double> c;
    for (const auto& r : recs) c.push_back(r.cost);
    const double v = AggregateValues(c, st_.criterion.over_test_set);
    return std::isnan(v) ? kInf : v;
  }

  CandidateSummary Summarise(std::size_t index, std::vector<ParameterValue> design,
                             const std::vector<RunRecord>& recs) const {
    CandidateSummary s;
    s.index = index;
    s.design = std::move(design);
    s.runs = static_cast<int>(recs.size());
    bool all_viable = !recs.empty();
    std::vector<double> costs;
    for (const auto& r : recs) {
      if (!r.outcome.ok()) ++s.failed;
      all_viable = all_viable && r.viable;
      costs.push_back(r.cost);
      s.run_ids.push_back(r.request.run_id);
    }
    s.viable = all_viable && s.failed == 0;
    s.cost = AggregateValues(costs, st_.criterion.over_test_set);
    s.cost_stats = ComputeStats(costs);
    for (const auto& m : st_.metrics) {
      std::vector<double> v;
      for (const auto& r : recs) {
        const auto it = r.outcome.metrics.find(m);
        v.push_back(it == r.outcome.metrics.end()
                        ? std::numeric_limits<double>::quiet_NaN()
                        : it->second);
      }
      s.metrics[m] = ComputeStats(v);
    }
    return s;
  }

  StudyResult Finish(std::vector<CandidateSummary> cands,
                     std::vector<SearchOutcome> searches) {
    StudyResult res;
    std::vector<std::size_t> order;
    for (std::size_t i = 0; i < cands.size(); ++i) {
      if (cands[i].viable) order.push_back(i);
    }
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      const double ca = cands[a].cost, cb = cands[b].cost;
      const bool fa = std::isfinite(ca), fb = std::isfinite(cb);
      if (fa != fb) return fa;
      if (fa && ca != cb) return ca < cb;
      return cands[a].index < cands[b].index;
    });
    for (std::size_t r = 0; r < order.size(); ++r) {
      cands[order[r]].rank = static_cast<int>(r) + 1;
    }
    if (!order.empty()) res.best = cands[order[0]].index;
    for (const auto& c : cands) {
      if (c.viable) ++res.viable;
    }
    res.candidates = std::move(cands);
    res.searches = std::move(searches);
    res.runs = std::move(records_);
    std::sort(res.runs.begin(), res.runs.end(), [](const RunRecord& a, const RunRecord& b) {
      return a.request.run_id < b.request.run_id;
    });
    for (const auto& r : res.runs) {
      if (!r.outcome.ok()) ++res.failed;
    }
    res.executed = executed_;
    res.cached = cached_;
    res.resumed = resumed_;
    return res;
  }

 private:
  const Study& st_;
  const RunFunction& run_;
  const StudyOptions& opt_;
  TaskPool pool_;
  long evals_;
  std::size_t instances_;
  bool seed_from_test_ = false;
  std::vector<std::vector<std::string>> test_labels_;
  std::vector<std::vector<ParameterSetting>> test_settings_;
  std::vector<std::uint64_t> seeds_;
  std::mutex mutex_;
  std::atomic<bool> stop_{false};        // an observer threw
  std::exception_ptr observer_error_;    // what it threw
  std::map<std::string, RunOutcome> memo_;
  std::vector<RunRecord> records_;
  int executed_ = 0, cached_ = 0, resumed_ = 0;
};

StudyResult RunGrid(const Study& st, Engine* eng) {
  const CandidateGrid grid(st, {});
  std::vector<std::vector<RunRecord>> recs = eng->RunCandidates(
      0, grid.size(), [&grid](std::size_t c) { return grid.At(c); });
  std::vector<CandidateSummary> cands;
  cands.reserve(grid.size());
  for (std::size_t c = 0; c < grid.size(); ++c) {
    cands.push_back(eng->Summarise(c, recs[c].front().request.design, recs[c]));
  }
  recs.clear();

  if (st.search.method == SearchMethod::kRefine) {
    // Per refined parameter: the candidates' positions in units of
    // step / 2^level, exact integers.
    std::vector<std::size_t> axes;
    for (const auto& n : st.search.refine_parameters) {
      axes.push_back(static_cast<std::size_t>(st.DesignIndex(n)));
    }
    std::vector<std::map<std::size_t, long>> units(cands.size());  // axis -> k
    std::vector<std::size_t> digits;
    for (std::size_t c = 0; c < cands.size(); ++c) {
      grid.At(c, &digits);
      for (std::size_t a : axes) units[c][a] = static_cast<long>(digits[a]);
    }
    for (int level = 1; level <= st.search.refine_levels; ++level) {
      for (auto& u : units) {
        for (auto& [a, k] : u) k *= 2;
      }
      std::vector<std::vector<ParameterValue>> new_designs;
      std::vector<std::map<std::size_t, long>> new_units;
      std::set<std::string> seen;
      for (std::size_t a : axes) {
        const DesignParameter& p = st.design[a];
        const double unit = p.range.step / std::ldexp(1.0, level);
        // Group by every other value; sort each group along the axis.
        std::map<std::string, std::vector<std::size_t>> groups;
        for (std::size_t c = 0; c < cands.size(); ++c) {
          std::string g;
          for (std::size_t k = 0; k < st.design.size(); ++k) {
            if (k != a) g += cands[c].design[k].label + '\x1f';
          }
          groups[g].push_back(c);
        }
        for (auto& [g, members] : groups) {
          std::sort(members.begin(), members.end(), [&](std::size_t x, std::size_t y) {
            return units[x][a] < units[y][a];
          });
          for (std::size_t m = 0; m + 1 < members.size(); ++m) {
            const std::size_t lo = members[m], hi = members[m + 1];
            if (cands[lo].viable == cands[hi].viable) continue;
            const long klo = units[lo][a], khi = units[hi][a];
            if (khi - klo < 2) continue;  // already adjacent at this level
            const long kmid = (klo + khi) / 2;
            std::vector<ParameterValue> d = cands[lo].design;
            d[a] = p.Numeric(p.range.min + static_cast<double>(kmid) * unit);
            std::string key;
            for (const auto& v : d) key += v.label + '\x1f';
            if (!seen.insert(key).second) continue;
            auto u = units[lo];
            u[a] = kmid;
            new_designs.push_back(std::move(d));
            new_units.push_back(std::move(u));
          }
        }
      }
      if (new_designs.empty()) break;
      const std::size_t first = cands.size();
      std::vector<std::vector<RunRecord>> nrecs = eng->RunCandidates(
          first, new_designs.size(), [&new_designs](std::size_t i) { return new_designs[i]; });
      for (std::size_t i = 0; i < new_designs.size(); ++i) {
        cands.push_back(eng->Summarise(first + i, new_designs[i], nrecs[i]));
        units.push_back(new_units[i]);
      }
    }
  }
  return eng->Finish(std::move(cands), {});
}

StudyResult RunSearch(const Study& st, Engine* eng) {
  std::set<std::size_t> searched;
  std::vector<std::size_t> axes;
  for (const auto& n : st.search.parameters) {
    axes.push_back(static_cast<std::size_t>(st.DesignIndex(n)));
    searched.insert(axes.back());
  }
  const CandidateGrid configs(st, searched);
  const bool per_instance = st.search.per_instance;
  const std::size_t n_inst = eng->instances();
  const std::size_t tasks = per_instance ? configs.size() * n_inst : configs.size();
  const long max_evals = EvaluationsPerSearch(st);

  struct TaskResult {
    SearchOutcome outcome;
    std::vector<RunRecord> best_runs;
  };
  std::vector<TaskResult> results(tasks);

  eng->For(tasks, [&](std::size_t t) {
    const std::size_t c = per_instance ? t / n_inst : t;
    const std::size_t inst = per_instance ? t % n_inst : 0;
    const std::vector<ParameterValue> config = configs.At(c);
    int eval = 0;
    std::vector<std::pair<std::vector<double>, std::vector<RunRecord>>> evaluated;
    auto design_at = [&](const std::vector<double>& x) {
      std::vector<ParameterValue> d = config;
      for (std::size_t j = 0; j < axes.size(); ++j) d[axes[j]] = st.design[axes[j]].Numeric(x[j]);
      return d;
    };
    auto cost_at = [&](const std::vector<double>& x) {
      if (eval >= max_evals) return kInf;  // beyond the run-id budget
      const auto d = design_at(x);
      std::vector<RunRecord> recs;
      if (per_instance) {
        recs.push_back(eng->Execute(eng->Request(c, inst, eval, d)));
      } else {
        recs = eng->RunInstances(c, eval, d);
      }
      ++eval;
      const double f = eng->Cost(recs);
      evaluated.emplace_back(x, std::move(recs));
      return f;
    };
    SearchOutcome so;
    so.candidate = c;
    so.instance = per_instance ? static_cast<long>(inst) : -1;
    if (st.search.method == SearchMethod::kGoldenSection) {
      const auto& p = st.design[axes[0]];
      const GoldenSectionResult g = GoldenSectionSearch(
          [&](double x) { return cost_at({x}); }, GoldenOptions(st, p));
      so.x_best = {g.x_best};
      so.f_best = g.f_best;
      so.evaluations = g.evaluations;
      so.converged = g.converged;
      so.message = g.message;
    } else {
      NloptOptions o;
      o.algorithm = st.search.algorithm;
      for (std::size_t a : axes) {
        o.lower.push_back(st.design[a].range.min);
        o.upper.push_back(st.design[a].range.max);
      }
      o.xtol_rel = st.search.xtol_rel;
      o.max_evaluations = st.search.max_evaluations;
      o.nonfinite_value = 1e30;
      o.seed = DeriveSeed(st.seed, 1000003u + t);
      const NloptResult r = NloptMinimize(cost_at, o);
      so.x_best = r.x_best;
      so.f_best = r.f_best;
      so.evaluations = r.evaluations;
      so.converged = r.success;
      so.message = r.termination;
    }
    // The runs at the best point (the first evaluation there).
    for (const auto& [x, recs] : evaluated) {
      if (x == so.x_best) {
        results[t].best_runs = recs;
        break;
      }
    }
    so.viable = !results[t].best_runs.empty();
    for (const auto& r : results[t].best_runs) so.viable = so.viable && r.viable;
    results[t].outcome = so;
  });

  std::vector<CandidateSummary> cands;
  std::vector<SearchOutcome> searches;
  for (std::size_t c = 0; c < configs.size(); ++c) {
    std::vector<RunRecord> recs;
    std::vector<ParameterValue> design = configs.At(c);
    std::map<std::string, std::vector<double>> best;
    // The tasks of candidate c, in order.
    const std::size_t t_end = per_instance ? (c + 1) * n_inst : c + 1;
    for (std::size_t t = per_instance ? c * n_inst : c; t < t_end; ++t) {
      const auto& tr = results[t];
      searches.push_back(tr.outcome);
      recs.insert(recs.end(), tr.best_runs.begin(), tr.best_runs.end());
      for (std::size_t j = 0; j < axes.size(); ++j) {
        if (j < tr.outcome.x_best.size()) {
          if (tr.outcome.viable) best[st.design[axes[j]].name].push_back(tr.outcome.x_best[j]);
          if (!per_instance) design[axes[j]] = st.design[axes[j]].Numeric(tr.outcome.x_best[j]);
        }
      }
    }
    CandidateSummary s = eng->Summarise(c, design, recs);
    for (const auto& [name, v] : best) s.best[name] = ComputeStats(v);
    cands.push_back(std::move(s));
  }
  return eng->Finish(std::move(cands), std::move(searches));
}

}  // namespace

RunOutcome OutcomeOrFailure(const std::function<RunOutcome()>& call) {
  RunOutcome out;
  try {
    out = call();
  } catch (const std::exception& e) {
    out = RunOutcome{};
    out.status = "failed";
    out.message = e.what();
  } catch (...) {
    // Anything thrown is a failed run, never the end of the study.
    out = RunOutcome{};
    out.status = "failed";
    out.message = "unknown exception (not a std::exception)";
  }
  return out;
}

std::string RunKey(const std::vector<std::string>& design_labels,
                   const std::vector<std::string>& test_labels, std::uint64_t seed) {
  std::string k;
  for (const auto& l : design_labels) k += l + '\x1f';
  k += '\x1e';
  for (const auto& l : test_labels) k += l + '\x1f';
  return k + '\x1e' + std::to_string(seed);
}

long EstimateRuns(const Study& st) {
  std::set<std::size_t> skip;
  if (st.search.method == SearchMethod::kGoldenSection ||
      st.search.method == SearchMethod::kNlopt) {
    for (const auto& n : st.search.parameters) {
      const int i = st.DesignIndex(n);
      if (i >= 0) skip.insert(static_cast<std::size_t>(i));
    }
  }
  std::uint64_t n = 1;
  for (std::size_t k = 0; k < st.design.size(); ++k) {
    if (skip.count(k) == 0) n = SatMul(n, st.design[k].GridSize());
  }
  constexpr std::uint64_t kLongMax = static_cast<std::uint64_t>(std::numeric_limits<long>::max());
  const long configs = static_cast<long>(std::min(n, kLongMax / 4));
  const long inst = static_cast<long>(st.test_set.size());
  switch (st.search.method) {
    case SearchMethod::kGrid: return configs * inst;
    case SearchMethod::kRefine: {
      // Each level adds at most one point per border crossing; guess a
      // fifth of the grid per level.
      return configs * inst + st.search.refine_levels * std::max(1L, configs / 5) * inst;
    }
    default: return configs * inst * EvaluationsPerSearch(st);
  }
}

RunCount CountRuns(const Study& st, std::uint64_t test_instances) {
  const SearchMethod method = st.search.method;
  const bool search = method == SearchMethod::kGoldenSection || method == SearchMethod::kNlopt;
  std::set<std::size_t> searched, refined;
  for (const auto& n : search ? st.search.parameters : st.search.refine_parameters) {
    const int i = st.DesignIndex(n);
    if (i >= 0) (search ? searched : refined).insert(static_cast<std::size_t>(i));
  }
  if (method == SearchMethod::kGrid) refined.clear();
  std::string factors;
  std::uint64_t grid = 1;
  std::size_t shown = 0;
  for (std::size_t k = 0; k < st.design.size(); ++k) {
    if (searched.count(k)) continue;
    const std::uint64_t n = st.design[k].GridSize();
    grid = SatMul(grid, n);
    factors += (shown++ ? " x " : "") + st.design[k].name + " " + std::to_string(n);
  }
  RunCount out;
  std::string text = "study has ";
  if (shown == 0) {
    text += "1 configuration";
  } else {
    text += factors + (shown > 1 ? " = " + Count(grid) : "") +
            (search ? " configurations" : " candidates");
  }
  std::uint64_t per_instance_runs = grid;
  if (method == SearchMethod::kRefine) {
    // Each level adds at most one midpoint per candidate and refined axis;
    // and every candidate lies on the refined axes' grid of step / 2^L.
    const int levels = st.search.refine_levels;
    std::uint64_t by_growth = grid;
    for (int l = 0; l < levels; ++l) by_growth = SatMul(by_growth, 1 + refined.size());
    std::uint64_t by_lattice = 1;
    for (std::size_t k = 0; k < st.design.size(); ++k) {
      const std::uint64_t n = st.design[k].GridSize();
      by_lattice = SatMul(by_lattice, refined.count(k)
                                          ? SatAdd(SatMul(n - 1, std::uint64_t{1} << levels), 1)
                                          : n);
    }
    per_instance_runs = std::min(by_growth, by_lattice);
    text += ", refined " + std::to_string(levels) + " level" + (levels == 1 ? "" : "s") +
            " to at most " + Count(per_instance_runs);
  } else if (search) {
    long evals = st.search.max_evaluations;
    if (method == SearchMethod::kGoldenSection) {
      try {
        evals = EvaluationsPerSearch(st);
      } catch (const ArgumentError&) {
        // Invalid options: Check reports them; max_evaluations bounds it.
      }
    }
    per_instance_runs = SatMul(grid, static_cast<std::uint64_t>(std::max(1L, evals)));
    std::string over;
    for (const auto& n : st.search.parameters) over += (over.empty() ? "" : ", ") + n;
    text += " x " + std::to_string(evals) + " evaluations per " + SearchMethodName(method) +
            " search (over " + over + ")";
  }
  std::string tests;
  for (const auto& p : st.test_set.parameters) {
    tests += (tests.empty() ? "" : " x ") + p.name + " " + std::to_string(p.values.size());
  }
  text += " x " + Count(test_instances) + " test instance" + (test_instances == 1 ? "" : "s");
  if (!tests.empty()) text += " (" + tests + ")";
  out.runs = SatMul(per_instance_runs, test_instances);
  out.overflow = out.runs == kMaxU64;
  text += " = " + std::string(method == SearchMethod::kGrid ? "" : "at most ") +
          Count(out.runs) + " run" + (out.runs == 1 ? "" : "s");
  out.explanation = text;
  return out;
}

RunCount CountRuns(const Study& study) { return CountRuns(study, study.test_set.size()); }

StudyResult RunStudy(const Study& study, const RunFunction& run,
                     const StudyOptions& options) {
  study.Check();
  if (!run) throw ArgumentError("RunStudy needs a run function");
  const RunCount count = CountRuns(study);
  if (count.runs > options.max_runs) {
    throw ArgumentError(count.explanation + ", above the limit of " +
                        std::to_string(options.max_runs) + " runs (StudyOptions::max_runs)");
  }
  Engine eng(study, run, options);
  if (study.search.method == SearchMethod::kGrid ||
      study.search.method == SearchMethod::kRefine) {
    return RunGrid(study, &eng);
  }
  return RunSearch(study, &eng);
}

}  // namespace furrow
