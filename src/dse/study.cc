#include "furrow/dse/study.h"

#include <algorithm>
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
    if (p.values.empty()) {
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
// ones get a placeholder), last parameter fastest.
std::vector<std::vector<ParameterValue>> Combinations(
    const Study& st, const std::set<std::size_t>& skip) {
  std::vector<std::vector<ParameterValue>> out(1);
  for (std::size_t k = 0; k < st.design.size(); ++k) {
    std::vector<std::vector<ParameterValue>> next;
    if (skip.count(k)) {
      for (auto& c : out) c.push_back(ParameterValue{});
      continue;
    }
    for (const auto& c : out) {
      for (const auto& v : st.design[k].values) {
        auto n = c;
        n.push_back(v);
        next.push_back(std::move(n));
      }
    }
    out = std::move(next);
  }
  return out;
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

  TaskPool& pool() { return pool_; }
  std::size_t instances() const { return instances_; }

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
      try {
        rec.outcome = run_(r);
      } catch (const std::exception& e) {
        rec.outcome = RunOutcome{};
        rec.outcome.status = "failed";
        rec.outcome.message = e.what();
      } catch (...) {
        // Anything thrown is a failed run, never the end of the study.
        rec.outcome = RunOutcome{};
        rec.outcome.status = "failed";
        rec.outcome.message = "unknown exception (not a std::exception)";
      }
      rec.outcome.wall_time_s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    if (rec.outcome.ok()) {
      rec.cost = st_.criterion.RunCost(rec.outcome.metrics);
      rec.viable = st_.criterion.Viable(rec.outcome.metrics);
    } else {
      rec.cost = std::numeric_limits<double>::quiet_NaN();
      rec.viable = false;
    }
    std::lock_guard<std::mutex> g(mutex_);
    memo_.emplace(r.key, rec.outcome);
    if (rec.cached) {
      ++cached_;
      if (rec.resumed) ++resumed_;
    } else {
      ++executed_;
    }
    if (opt_.observer != nullptr) opt_.observer->OnRun(rec);
    records_.push_back(rec);
    return rec;
  }

  // Runs one design point over every test instance, in parallel.
  std::vector<RunRecord> RunInstances(std::size_t cand, int eval,
                                      const std::vector<ParameterValue>& design) {
    std::vector<RunRecord> out(instances_);
    pool_.ParallelFor(instances_, [&](std::size_t i) {
      out[i] = Execute(Request(cand, i, eval, design));
    });
    return out;
  }

  // Runs many (candidate, design) points over every instance in one batch.
  std::vector<std::vector<RunRecord>> RunCandidates(
      const std::vector<std::size_t>& cands,
      const std::vector<std::vector<ParameterValue>>& designs) {
    std::vector<std::vector<RunRecord>> out(cands.size(),
                                            std::vector<RunRecord>(instances_));
    pool_.ParallelFor(cands.size() * instances_, [&](std::size_t j) {
      const std::size_t c = j / instances_, i = j % instances_;
      out[c][i] = Execute(Request(cands[c], i, 0, designs[c]));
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
  std::map<std::string, RunOutcome> memo_;
  std::vector<RunRecord> records_;
  int executed_ = 0, cached_ = 0, resumed_ = 0;
};

StudyResult RunGrid(const Study& st, Engine* eng) {
  std::vector<std::vector<ParameterValue>> designs = Combinations(st, {});
  std::vector<std::size_t> idx(designs.size());
  for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
  std::vector<std::vector<RunRecord>> recs = eng->RunCandidates(idx, designs);
  std::vector<CandidateSummary> cands;
  for (std::size_t c = 0; c < designs.size(); ++c) {
    cands.push_back(eng->Summarise(c, designs[c], recs[c]));
  }

  if (st.search.method == SearchMethod::kRefine) {
    // Per refined parameter: the candidates' positions in units of
    // step / 2^level, exact integers.
    std::vector<std::size_t> axes;
    for (const auto& n : st.search.refine_parameters) {
      axes.push_back(static_cast<std::size_t>(st.DesignIndex(n)));
    }
    std::vector<std::map<std::size_t, long>> units(cands.size());  // axis -> k
    for (std::size_t c = 0; c < cands.size(); ++c) {
      for (std::size_t a : axes) {
        const auto& p = st.design[a];
        const auto& vals = p.values;
        const auto it = std::find_if(vals.begin(), vals.end(), [&](const ParameterValue& v) {
          return v.label == cands[c].design[a].label;
        });
        units[c][a] = static_cast<long>(it - vals.begin());
      }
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
      std::vector<std::size_t> new_idx;
      for (std::size_t i = 0; i < new_designs.size(); ++i) new_idx.push_back(cands.size() + i);
      std::vector<std::vector<RunRecord>> nrecs = eng->RunCandidates(new_idx, new_designs);
      for (std::size_t i = 0; i < new_designs.size(); ++i) {
        cands.push_back(eng->Summarise(new_idx[i], new_designs[i], nrecs[i]));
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
  const std::vector<std::vector<ParameterValue>> configs = Combinations(st, searched);
  const bool per_instance = st.search.per_instance;
  const std::size_t n_inst = eng->instances();
  const std::size_t tasks = per_instance ? configs.size() * n_inst : configs.size();
  const long max_evals = EvaluationsPerSearch(st);

  struct TaskResult {
    SearchOutcome outcome;
    std::vector<RunRecord> best_runs;
  };
  std::vector<TaskResult> results(tasks);

  eng->pool().ParallelFor(tasks, [&](std::size_t t) {
    const std::size_t c = per_instance ? t / n_inst : t;
    const std::size_t inst = per_instance ? t % n_inst : 0;
    int eval = 0;
    std::vector<std::pair<std::vector<double>, std::vector<RunRecord>>> evaluated;
    auto design_at = [&](const std::vector<double>& x) {
      std::vector<ParameterValue> d = configs[c];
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
    std::vector<ParameterValue> design = configs[c];
    std::map<std::string, std::vector<double>> best;
    for (std::size_t t = 0; t < tasks; ++t) {
      const std::size_t tc = per_instance ? t / n_inst : t;
      if (tc != c) continue;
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
  const long configs = static_cast<long>(Combinations(st, skip).size());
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

StudyResult RunStudy(const Study& study, const RunFunction& run,
                     const StudyOptions& options) {
  study.Check();
  if (!run) throw ArgumentError("RunStudy needs a run function");
  Engine eng(study, run, options);
  if (study.search.method == SearchMethod::kGrid ||
      study.search.method == SearchMethod::kRefine) {
    return RunGrid(study, &eng);
  }
  return RunSearch(study, &eng);
}

}  // namespace furrow
