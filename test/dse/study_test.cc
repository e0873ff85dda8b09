// The study runner on synthetic run functions (no scenario files): each run
// computes its metrics from the request's design values and its test
// instance's settings. Pins the grid (order, run ids, statistics, viability,
// ranks), coarse-to-fine refinement at a known border, golden-section and
// NLopt searches, independence from the thread count, failed runs, the
// resume cache and the seeds.
#include "furrow/dse/study.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "furrow/core/error.h"
#include "furrow/core/random.h"
#include "../argument_error_message.h"

namespace furrow {
namespace {

using ::testing::ContainsRegex;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

constexpr double kInf = std::numeric_limits<double>::infinity();

// ---- helpers ----------------------------------------------------------------

DesignParameter Range(const std::string& name, double min, double max,
                      double step) {
  return MakeRangeParameter(name, {"design." + name},
                            ParameterRange{min, max, step}, "test");
}

DesignParameter Values(const std::string& name,
                       const std::vector<std::string>& texts) {
  return MakeValuesParameter(name, {"design." + name}, texts, "test");
}

TestParameter TestParam(const std::string& name, const std::string& path,
                        const std::vector<std::string>& texts) {
  const DesignParameter p = MakeValuesParameter(name, {path}, texts, "test");
  return TestParameter{p.name, p.paths, p.values};
}

std::shared_ptr<const CostFunction> MetricCost(const std::string& metric,
                                               double weight = 1.0) {
  return std::make_shared<WeightedSumCost>(
      std::vector<WeightedSumCost::Term>{{metric, weight}});
}

// The number a request writes to `path` (the last setting wins).
double SettingNumber(const RunRequest& r, const std::string& path) {
  double v = std::numeric_limits<double>::quiet_NaN();
  for (const auto& s : r.settings) {
    if (s.path == path) v = std::stod(s.yaml);
  }
  return v;
}

RunOutcome Ok(MetricMap m) {
  RunOutcome o;
  o.metrics = std::move(m);
  return o;
}

// Sleeps a few random microseconds, so that runs finish in a different
// order from one study to the next.
void RandomSleep() {
  thread_local std::minstd_rand rng(std::random_device{}());
  std::this_thread::sleep_for(std::chrono::microseconds(rng() % 80));
}

RunFunction Sleepy(RunFunction f) {
  return [f = std::move(f)](const RunRequest& r) {
    RandomSleep();
    return f(r);
  };
}

// Counts the executions of a run function and the keys it was called for.
struct CallLog {
  std::atomic<int> calls{0};
  std::mutex mutex;
  std::multiset<std::string> keys;
};

RunFunction Logged(RunFunction f, CallLog* log) {
  return [f = std::move(f), log](const RunRequest& r) {
    ++log->calls;
    {
      std::lock_guard<std::mutex> g(log->mutex);
      log->keys.insert(r.key);
    }
    return f(r);
  };
}

StudyOptions Jobs(int jobs) {
  StudyOptions o;
  o.jobs = jobs;
  return o;
}

std::vector<std::string> DesignLabels(const std::vector<ParameterValue>& d) {
  std::vector<std::string> out;
  for (const auto& v : d) out.push_back(v.label);
  return out;
}

bool SameNumber(double a, double b) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
  return a == b && std::signbit(a) == std::signbit(b);
}

// The first differences between two results ("" if none). Compares every
// field except run wall times, and the cache flags and counters only when
// `cache_flags`.
std::string Diff(const StudyResult& a, const StudyResult& b, bool cache_flags) {
  std::ostringstream d;
  int lines = 0;
  auto note = [&](const std::string& what) {
    if (lines++ < 20) d << what << "\n";
  };
  auto num = [&](const std::string& what, double x, double y) {
    if (!SameNumber(x, y))
      note(what + ": " + FormatExact(x) + " vs " + FormatExact(y));
  };
  auto stats = [&](const std::string& what, const Stats& x, const Stats& y) {
    if (x.count != y.count) note(what + ".count");
    num(what + ".min", x.min, y.min);
    num(what + ".mean", x.mean, y.mean);
    num(what + ".max", x.max, y.max);
    num(what + ".q1", x.q1, y.q1);
    num(what + ".median", x.median, y.median);
    num(what + ".q3", x.q3, y.q3);
  };
  auto values = [&](const std::string& what,
                    const std::vector<ParameterValue>& x,
                    const std::vector<ParameterValue>& y) {
    if (x.size() != y.size()) return note(what + ".size");
    for (std::size_t k = 0; k < x.size(); ++k) {
      const std::string w = what + "[" + std::to_string(k) + "]";
      if (x[k].label != y[k].label)
        note(w + ".label: " + x[k].label + " vs " + y[k].label);
      num(w + ".number", x[k].number, y[k].number);
      if (x[k].numeric != y[k].numeric) note(w + ".numeric");
      if (x[k].settings.size() != y[k].settings.size()) note(w + ".settings");
    }
  };
  auto settings = [&](const std::string& what,
                      const std::vector<ParameterSetting>& x,
                      const std::vector<ParameterSetting>& y) {
    if (x.size() != y.size()) return note(what + ".size");
    for (std::size_t k = 0; k < x.size(); ++k) {
      if (x[k].path != y[k].path || x[k].yaml != y[k].yaml ||
          x[k].origin != y[k].origin) {
        note(what + "[" + std::to_string(k) + "]: " + x[k].path + "=" +
             x[k].yaml + " vs " + y[k].path + "=" + y[k].yaml);
      }
    }
  };

  if (a.runs.size() != b.runs.size()) {
    note("runs.size: " + std::to_string(a.runs.size()) + " vs " +
         std::to_string(b.runs.size()));
  } else {
    for (std::size_t k = 0; k < a.runs.size(); ++k) {
      const RunRecord &x = a.runs[k], &y = b.runs[k];
      const std::string w = "runs[" + std::to_string(k) + "]";
      const RunRequest &p = x.request, &q = y.request;
      if (p.run_id != q.run_id) note(w + ".run_id");
      if (p.candidate != q.candidate) note(w + ".candidate");
      if (p.instance != q.instance) note(w + ".instance");
      if (p.evaluation != q.evaluation) note(w + ".evaluation");
      if (p.seed != q.seed) note(w + ".seed");
      if (p.key != q.key) note(w + ".key");
      values(w + ".design", p.design, q.design);
      settings(w + ".settings", p.settings, q.settings);
      if (x.outcome.status != y.outcome.status) note(w + ".status");
      if (x.outcome.message != y.outcome.message) note(w + ".message");
      if (x.outcome.metrics.size() != y.outcome.metrics.size()) {
        note(w + ".metrics.size");
      } else {
        for (const auto& [name, v] : x.outcome.metrics) {
          const auto it = y.outcome.metrics.find(name);
          if (it == y.outcome.metrics.end()) {
            note(w + ".metrics missing " + name);
          } else {
            num(w + ".metrics." + name, v, it->second);
          }
        }
      }
      if (x.outcome.path != y.outcome.path) note(w + ".path");
      num(w + ".cost", x.cost, y.cost);
      if (x.viable != y.viable) note(w + ".viable");
      if (cache_flags && x.cached != y.cached) note(w + ".cached");
    }
  }
  if (a.candidates.size() != b.candidates.size()) {
    note("candidates.size");
  } else {
    for (std::size_t k = 0; k < a.candidates.size(); ++k) {
      const CandidateSummary &x = a.candidates[k], &y = b.candidates[k];
      const std::string w = "candidates[" + std::to_string(k) + "]";
      if (x.index != y.index) note(w + ".index");
      values(w + ".design", x.design, y.design);
      if (x.runs != y.runs) note(w + ".runs");
      if (x.failed != y.failed) note(w + ".failed");
      if (x.viable != y.viable) note(w + ".viable");
      if (x.rank != y.rank) note(w + ".rank");
      num(w + ".cost", x.cost, y.cost);
      stats(w + ".cost_stats", x.cost_stats, y.cost_stats);
      if (x.run_ids != y.run_ids) note(w + ".run_ids");
      if (x.metrics.size() != y.metrics.size()) note(w + ".metrics.size");
      for (const auto& [name, s] : x.metrics) {
        const auto it = y.metrics.find(name);
        if (it == y.metrics.end()) {
          note(w + ".metrics missing " + name);
        } else {
          stats(w + ".metrics." + name, s, it->second);
        }
      }
      if (x.best.size() != y.best.size()) note(w + ".best.size");
      for (const auto& [name, s] : x.best) {
        const auto it = y.best.find(name);
        if (it == y.best.end()) {
          note(w + ".best missing " + name);
        } else {
          stats(w + ".best." + name, s, it->second);
        }
      }
    }
  }
  if (a.searches.size() != b.searches.size()) {
    note("searches.size");
  } else {
    for (std::size_t k = 0; k < a.searches.size(); ++k) {
      const SearchOutcome &x = a.searches[k], &y = b.searches[k];
      const std::string w = "searches[" + std::to_string(k) + "]";
      if (x.candidate != y.candidate) note(w + ".candidate");
      if (x.instance != y.instance) note(w + ".instance");
      if (x.x_best.size() != y.x_best.size()) {
        note(w + ".x_best.size");
      } else {
        for (std::size_t j = 0; j < x.x_best.size(); ++j) {
          num(w + ".x_best", x.x_best[j], y.x_best[j]);
        }
      }
      num(w + ".f_best", x.f_best, y.f_best);
      if (x.evaluations != y.evaluations) note(w + ".evaluations");
      if (x.converged != y.converged) note(w + ".converged");
      if (x.message != y.message)
        note(w + ".message: " + x.message + " vs " + y.message);
    }
  }
  if (a.failed != b.failed) note("failed");
  if (a.viable != b.viable) note("viable");
  if (a.best != b.best) note("best");
  if (cache_flags && (a.executed != b.executed || a.cached != b.cached)) {
    note("executed/cached: " + std::to_string(a.executed) + "/" +
         std::to_string(a.cached) + " vs " + std::to_string(b.executed) + "/" +
         std::to_string(b.cached));
  }
  return d.str();
}

// ---- the grid study ---------------------------------------------------------
//
// a in {1, 2, 3} (range), b in {10, 20} (values), over loads {0, 4, 8} kg:
//   xte_max_m = 0.05 a + 0.01 load              (constraint <= 0.2)
//   margin    = 5 - a b / 10 - load / 10        (constraint >= 0)
//   energy    = a b / 10 + (b == 10 ? load / 2 : 0)   (the cost)
// Candidates, last parameter fastest:
//   c  a  b   energy by load  mean max min  viable
//   0  1  10  1 3 5           3    5   1    yes
//   1  1  20  2 2 2           2    2   2    yes
//   2  2  10  2 4 6           4    6   2    yes
//   3  2  20  4 4 4           4    4   4    yes (margin 1, 0.6, 0.2)
//   4  3  10  3 5 7           5    7   3    no: xte 0.23 at 8 kg
//   5  3  20  6 6 6           6    6   6    no: margin -1 ... -1.8

const char* const kLoadPath = "vehicle.payload_kg";

Study GridStudy() {
  Study s;
  s.name = "grid";
  s.seed = 42;
  s.design = {Range("a", 1.0, 3.0, 1.0), Values("b", {"10", "20"})};
  s.test_set =
      TestSet::Product({TestParam("load_kg", kLoadPath, {"0", "4", "8"})});
  s.criterion.constraints = {{"xte_max_m", Constraint::Op::kLe, 0.2},
                             {"margin", Constraint::Op::kGe, 0.0}};
  s.criterion.cost = MetricCost("energy");
  s.criterion.over_test_set = Aggregate::kMean;
  s.metrics = {"xte_max_m", "energy"};
  return s;
}

RunOutcome GridRun(const RunRequest& r) {
  const double a = r.design.at(0).number;
  const double b = r.design.at(1).number;
  const double load = SettingNumber(r, kLoadPath);
  return Ok({{"xte_max_m", 0.05 * a + 0.01 * load},
             {"margin", 5.0 - a * b / 10.0 - load / 10.0},
             {"energy", a * b / 10.0 + (b == 10.0 ? load / 2.0 : 0.0)}});
}

std::vector<int> Ranks(const StudyResult& r) {
  std::vector<int> out;
  for (const auto& c : r.candidates) out.push_back(c.rank);
  return out;
}

std::vector<double> Costs(const StudyResult& r) {
  std::vector<double> out;
  for (const auto& c : r.candidates) out.push_back(c.cost);
  return out;
}

TEST(StudyGridTest, CandidatesInOrderWithTheirRuns) {
  const Study st = GridStudy();
  EXPECT_EQ(EstimateRuns(st), 18);
  const StudyResult r = RunStudy(st, GridRun, Jobs(2));

  ASSERT_EQ(r.candidates.size(), 6u);  // 3 x 2
  const std::vector<std::vector<std::string>> labels = {
      {"1", "10"}, {"1", "20"}, {"2", "10"},
      {"2", "20"}, {"3", "10"}, {"3", "20"}};
  for (std::size_t c = 0; c < 6; ++c) {
    SCOPED_TRACE(c);
    const CandidateSummary& s = r.candidates[c];
    EXPECT_EQ(s.index, c);
    EXPECT_EQ(DesignLabels(s.design), labels[c]);
    EXPECT_EQ(s.runs, 3);
    EXPECT_EQ(s.failed, 0);
    const long id0 = 3 * static_cast<long>(c);
    EXPECT_THAT(s.run_ids, ElementsAre(id0, id0 + 1, id0 + 2));
  }

  ASSERT_EQ(r.runs.size(), 18u);
  const std::vector<std::string> loads = {"0", "4", "8"};
  for (std::size_t k = 0; k < 18; ++k) {
    SCOPED_TRACE(k);
    const RunRequest& q = r.runs[k].request;
    EXPECT_EQ(q.run_id, static_cast<long>(k));
    EXPECT_EQ(q.candidate, k / 3);
    EXPECT_EQ(q.instance, k % 3);
    EXPECT_EQ(q.evaluation, 0);
    EXPECT_EQ(DesignLabels(q.design), labels[k / 3]);
    // Design settings, then the test instance's, then the seed.
    ASSERT_EQ(q.settings.size(), 4u);
    EXPECT_EQ(q.settings[0].path, "design.a");
    EXPECT_EQ(q.settings[0].yaml, labels[k / 3][0]);
    EXPECT_EQ(q.settings[1].path, "design.b");
    EXPECT_EQ(q.settings[1].yaml, labels[k / 3][1]);
    EXPECT_EQ(q.settings[2].path, kLoadPath);
    EXPECT_EQ(q.settings[2].yaml, loads[k % 3]);
    EXPECT_EQ(q.settings[3].path, "simulation.seed");
    EXPECT_EQ(q.settings[3].yaml, std::to_string(q.seed));
    EXPECT_EQ(q.key, RunKey(labels[k / 3], {loads[k % 3]}, q.seed));
    EXPECT_EQ(r.runs[k].outcome.status, "ok");
    EXPECT_FALSE(r.runs[k].cached);
  }
  EXPECT_EQ(r.executed, 18);
  EXPECT_EQ(r.cached, 0);
  EXPECT_EQ(r.failed, 0);
  EXPECT_TRUE(r.searches.empty());
}

TEST(StudyGridTest, StatisticsOverTheTestSet) {
  const StudyResult r = RunStudy(GridStudy(), GridRun, Jobs(1));
  ASSERT_EQ(r.candidates.size(), 6u);
  // Candidate 4 (a 3, b 10): xte 0.15, 0.19, 0.23; energy 3, 5, 7.
  const CandidateSummary& c4 = r.candidates[4];
  ASSERT_EQ(c4.metrics.count("xte_max_m"), 1u);
  const Stats& xte = c4.metrics.at("xte_max_m");
  EXPECT_EQ(xte.count, 3);
  EXPECT_NEAR(xte.min, 0.15, 1e-12);
  EXPECT_NEAR(xte.mean, 0.19, 1e-12);
  EXPECT_NEAR(xte.max, 0.23, 1e-12);
  const Stats& e = c4.metrics.at("energy");
  EXPECT_EQ(e.min, 3.0);
  EXPECT_EQ(e.mean, 5.0);
  EXPECT_EQ(e.max, 7.0);
  EXPECT_EQ(e.median, 5.0);
  // Only the listed metrics are summarised.
  EXPECT_EQ(c4.metrics.count("margin"), 0u);
  // The cost's statistics.
  const CandidateSummary& c0 = r.candidates[0];
  EXPECT_EQ(c0.cost_stats.count, 3);
  EXPECT_EQ(c0.cost_stats.min, 1.0);
  EXPECT_EQ(c0.cost_stats.mean, 3.0);
  EXPECT_EQ(c0.cost_stats.max, 5.0);
  EXPECT_EQ(r.candidates[3].cost_stats.min, 4.0);
  EXPECT_EQ(r.candidates[3].cost_stats.max, 4.0);
}

TEST(StudyGridTest, ViabilityFromEveryRunsConstraints) {
  const StudyResult r = RunStudy(GridStudy(), GridRun, Jobs(2));
  std::vector<bool> viable;
  for (const auto& c : r.candidates) viable.push_back(c.viable);
  EXPECT_THAT(viable, ElementsAre(true, true, true, true, false, false));
  EXPECT_EQ(r.viable, 4);
  // Candidate 4 fails the xte bound only at 8 kg; candidate 5 fails the
  // margin everywhere; candidate 3's margin is 0.2 at 8 kg (>= holds).
  std::vector<bool> runs4, runs5, runs3;
  for (const auto& rec : r.runs) {
    if (rec.request.candidate == 3) runs3.push_back(rec.viable);
    if (rec.request.candidate == 4) runs4.push_back(rec.viable);
    if (rec.request.candidate == 5) runs5.push_back(rec.viable);
  }
  EXPECT_THAT(runs3, ElementsAre(true, true, true));
  EXPECT_THAT(runs4, ElementsAre(true, true, false));
  EXPECT_THAT(runs5, ElementsAre(false, false, false));
}

TEST(StudyGridTest, RanksByTheAggregatedCost) {
  Study st = GridStudy();
  {
    const StudyResult r = RunStudy(st, GridRun, Jobs(2));
    EXPECT_THAT(Costs(r), ElementsAre(3.0, 2.0, 4.0, 4.0, 5.0, 6.0));
    // 1 (2) < 0 (3) < 2 (4) = 3 (4, later index); 4 and 5 are not viable.
    EXPECT_THAT(Ranks(r), ElementsAre(2, 1, 3, 4, 0, 0));
    ASSERT_TRUE(r.best.has_value());
    EXPECT_EQ(*r.best, 1u);
  }
  st.criterion.over_test_set = Aggregate::kMax;
  {
    const StudyResult r = RunStudy(st, GridRun, Jobs(2));
    EXPECT_THAT(Costs(r), ElementsAre(5.0, 2.0, 6.0, 4.0, 7.0, 6.0));
    EXPECT_THAT(Ranks(r), ElementsAre(3, 1, 4, 2, 0, 0));
    ASSERT_TRUE(r.best.has_value());
    EXPECT_EQ(*r.best, 1u);
  }
  st.criterion.over_test_set = Aggregate::kMin;
  {
    const StudyResult r = RunStudy(st, GridRun, Jobs(2));
    EXPECT_THAT(Costs(r), ElementsAre(1.0, 2.0, 2.0, 4.0, 3.0, 6.0));
    // 1 and 2 tie at 2: the lower index ranks first.
    EXPECT_THAT(Ranks(r), ElementsAre(1, 2, 3, 4, 0, 0));
    ASSERT_TRUE(r.best.has_value());
    EXPECT_EQ(*r.best, 0u);
  }
}

TEST(StudyGridTest, NoViableCandidateHasNoBest) {
  Study st = GridStudy();
  st.criterion.constraints = {{"xte_max_m", Constraint::Op::kLt, 0.0}};
  const StudyResult r = RunStudy(st, GridRun, Jobs(2));
  EXPECT_EQ(r.viable, 0);
  EXPECT_FALSE(r.best.has_value());
  EXPECT_THAT(Ranks(r), ElementsAre(0, 0, 0, 0, 0, 0));
}

// ---- coarse-to-fine refinement ---------------------------------------------
//
// x (CG shift) in [0, 0.4] step 0.1, y (speed) in [1, 2] step 0.2; a run is
// viable iff y <= 1.75 - x. The metric is x + y rounded to 1e-3 so that the
// border itself (reached at level 2) is decided exactly.

Study RefineStudy(int levels, std::vector<std::string> refined) {
  Study s;
  s.name = "refine";
  s.design = {Range("x", 0.0, 0.4, 0.1), Range("y", 1.0, 2.0, 0.2)};
  s.test_set = TestSet::Product({});
  s.criterion.constraints = {{"x_plus_y", Constraint::Op::kLe, 1.75}};
  s.criterion.cost = MetricCost("speed_mps", -1.0);  // faster is better
  s.search.method = SearchMethod::kRefine;
  s.search.refine_parameters = std::move(refined);
  s.search.refine_levels = levels;
  return s;
}

RunOutcome RefineRun(const RunRequest& r) {
  const double x = r.design.at(0).number, y = r.design.at(1).number;
  return Ok(
      {{"x_plus_y", std::round(1000.0 * (x + y)) / 1000.0}, {"speed_mps", y}});
}

using LabelPair = std::pair<std::string, std::string>;

// The (x, y) labels of candidates [from, to), as a sorted set.
std::set<LabelPair> AddedPoints(const StudyResult& r, std::size_t from,
                                std::size_t to) {
  std::set<LabelPair> out;
  for (std::size_t c = from; c < std::min(to, r.candidates.size()); ++c) {
    out.emplace(r.candidates[c].design.at(0).label,
                r.candidates[c].design.at(1).label);
  }
  return out;
}

// The largest viable y for each grid x (by label), NaN if none.
std::map<std::string, double> LargestViableY(const StudyResult& r) {
  std::map<std::string, double> out;
  for (const auto& c : r.candidates) {
    const std::string& x = c.design.at(0).label;
    if (!out.count(x)) out[x] = std::numeric_limits<double>::quiet_NaN();
    if (c.viable && !(c.design.at(1).number <= out[x]))
      out[x] = c.design.at(1).number;
  }
  return out;
}

TEST(StudyRefineTest, OneLevelAddsTheMidpointsAcrossTheBorder) {
  const Study st = RefineStudy(1, {"y"});
  CallLog log;
  const StudyResult r = RunStudy(st, Logged(RefineRun, &log), Jobs(2));
  ASSERT_EQ(r.candidates.size(), 35u);  // 5 x 6 grid + 5 midpoints
  EXPECT_EQ(log.calls.load(), 35);
  EXPECT_EQ(r.runs.size(), 35u);
  // The grid first, in order.
  EXPECT_EQ(DesignLabels(r.candidates[0].design),
            (std::vector<std::string>{"0", "1"}));
  EXPECT_EQ(DesignLabels(r.candidates[9].design),
            (std::vector<std::string>{"0.1", "1.6"}));
  EXPECT_EQ(DesignLabels(r.candidates[29].design),
            (std::vector<std::string>{"0.4", "2"}));
  // Per x, the border y = 1.75 - x lies between the last viable and the
  // first non-viable grid speed: 1.6|1.8, 1.6|1.8, 1.4|1.6, 1.4|1.6, 1.2|1.4.
  const std::set<LabelPair> expected = {{"0", "1.7"},
                                        {"0.1", "1.7"},
                                        {"0.2", "1.5"},
                                        {"0.3", "1.5"},
                                        {"0.4", "1.3"}};
  EXPECT_EQ(AddedPoints(r, 30, 35), expected);
  for (std::size_t c = 30; c < 35; ++c) {
    EXPECT_EQ(r.candidates[c].index, c);
    EXPECT_THAT(r.candidates[c].run_ids, ElementsAre(static_cast<long>(c)));
    // Exact grid values: the label is the number's shortest text.
    EXPECT_EQ(r.candidates[c].design[1].label,
              FormatExact(r.candidates[c].design[1].number));
  }
  // The viable speed per CG shift within step / 2 = 0.1 below the border.
  const std::map<std::string, double> top = LargestViableY(r);
  const std::map<std::string, double> border = {
      {"0", 1.75}, {"0.1", 1.65}, {"0.2", 1.55}, {"0.3", 1.45}, {"0.4", 1.35}};
  const std::map<std::string, double> want = {
      {"0", 1.7}, {"0.1", 1.6}, {"0.2", 1.5}, {"0.3", 1.4}, {"0.4", 1.3}};
  for (const auto& [x, b] : border) {
    SCOPED_TRACE(x);
    EXPECT_DOUBLE_EQ(top.at(x), want.at(x));
    EXPECT_LE(top.at(x), b + 1e-12);
    EXPECT_LE(b - top.at(x), 0.1 + 1e-12);
  }
  ASSERT_TRUE(r.best.has_value());
  EXPECT_EQ(DesignLabels(r.candidates[*r.best].design),
            (std::vector<std::string>{"0", "1.7"}));
}

TEST(StudyRefineTest, TwoLevelsHalveTheStepAgain) {
  const StudyResult r = RunStudy(RefineStudy(2, {"y"}), RefineRun, Jobs(2));
  ASSERT_EQ(r.candidates.size(), 40u);
  const std::set<LabelPair> level2 = {{"0", "1.75"},
                                      {"0.1", "1.65"},
                                      {"0.2", "1.55"},
                                      {"0.3", "1.45"},
                                      {"0.4", "1.35"}};
  EXPECT_EQ(AddedPoints(r, 35, 40), level2);
  const std::map<std::string, double> top = LargestViableY(r);
  for (const auto& [x, b] : std::map<std::string, double>{{"0", 1.75},
                                                          {"0.1", 1.65},
                                                          {"0.2", 1.55},
                                                          {"0.3", 1.45},
                                                          {"0.4", 1.35}}) {
    SCOPED_TRACE(x);
    // Within step / 4 = 0.05 of the border (here on it: it is a grid point).
    EXPECT_LE(top.at(x), b + 1e-12);
    EXPECT_LE(b - top.at(x), 0.05 + 1e-12);
  }
  ASSERT_TRUE(r.best.has_value());
  EXPECT_EQ(DesignLabels(r.candidates[*r.best].design),
            (std::vector<std::string>{"0", "1.75"}));
  EXPECT_EQ(r.candidates[*r.best].cost, -1.75);
  EXPECT_EQ(r.candidates[*r.best].rank, 1);
}

TEST(StudyRefineTest, RefiningBothAxes) {
  const StudyResult r =
      RunStudy(RefineStudy(1, {"x", "y"}), RefineRun, Jobs(2));
  // Along y as before, and along x where a speed row crosses the border:
  // y 1.4 between x 0.3 and 0.4, y 1.6 between x 0.1 and 0.2.
  const std::set<LabelPair> expected = {
      {"0", "1.7"},   {"0.1", "1.7"},  {"0.2", "1.5"}, {"0.3", "1.5"},
      {"0.4", "1.3"}, {"0.35", "1.4"}, {"0.15", "1.6"}};
  ASSERT_EQ(r.candidates.size(), 37u);
  EXPECT_EQ(AddedPoints(r, 30, 37), expected);
}

// ---- golden-section search --------------------------------------------------
//
// cost = (d_t - c_i)^2 (+ 1 for mode b), with c_i the test instance's target.

const char* const kTargetPath = "world.target_m";
const double kTargets[] = {0.21, 0.47, 0.83};

Study GoldenStudy(bool per_instance) {
  Study s;
  s.name = "golden";
  s.design = {Range("d_t", 0.0, 1.0, 0.25), Values("mode", {"a", "b"})};
  s.test_set = TestSet::Product(
      {TestParam("target", kTargetPath, {"0.21", "0.47", "0.83"})});
  s.criterion.cost = MetricCost("f");
  s.search.method = SearchMethod::kGoldenSection;
  s.search.parameters = {"d_t"};
  s.search.per_instance = per_instance;
  s.search.tolerance = 1e-3;
  s.metrics = {"f"};
  return s;
}

RunOutcome GoldenRun(const RunRequest& r) {
  const double x = r.design.at(0).number;
  const double c = SettingNumber(r, kTargetPath);
  return Ok(
      {{"f", (x - c) * (x - c) + (r.design.at(1).label == "b" ? 1.0 : 0.0)}});
}

// Smallest n with r^(n-1) <= 1e-3 over [0, 1], r = 0.618...: r^15 = 7.3e-4.
constexpr int kGoldenEvals = 16;

TEST(StudyGoldenTest, PerInstanceFindsEachTarget) {
  const Study st = GoldenStudy(true);
  EXPECT_EQ(EstimateRuns(st), 2 * 3 * kGoldenEvals);
  const StudyResult r = RunStudy(st, GoldenRun, Jobs(2));

  ASSERT_EQ(r.searches.size(), 6u);  // 2 modes x 3 targets
  for (std::size_t k = 0; k < 6; ++k) {
    SCOPED_TRACE(k);
    const SearchOutcome& s = r.searches[k];
    EXPECT_EQ(s.candidate, k / 3);
    EXPECT_EQ(s.instance, static_cast<long>(k % 3));
    ASSERT_EQ(s.x_best.size(), 1u);
    EXPECT_NEAR(s.x_best[0], kTargets[k % 3], 1e-3);
    const double off = k / 3 == 1 ? 1.0 : 0.0;
    EXPECT_NEAR(
        s.f_best,
        off + (s.x_best[0] - kTargets[k % 3]) * (s.x_best[0] - kTargets[k % 3]),
        1e-12);
    EXPECT_EQ(s.evaluations, kGoldenEvals);
    EXPECT_TRUE(s.converged) << s.message;
  }

  // Every evaluation is one run: ids ((c * E) + e) * I + i, all interior.
  ASSERT_EQ(r.runs.size(), static_cast<std::size_t>(2 * 3 * kGoldenEvals));
  for (std::size_t k = 0; k < r.runs.size(); ++k) {
    const RunRequest& q = r.runs[k].request;
    ASSERT_EQ(q.run_id, static_cast<long>(k));
    EXPECT_EQ(q.instance, k % 3);
    EXPECT_EQ(q.evaluation, static_cast<int>((k / 3) % kGoldenEvals));
    EXPECT_EQ(q.candidate, k / (3 * kGoldenEvals));
    EXPECT_GT(q.design[0].number, 0.0);
    EXPECT_LT(q.design[0].number, 1.0);
    EXPECT_EQ(q.design[1].label, k < 3 * kGoldenEvals ? "a" : "b");
  }

  ASSERT_EQ(r.candidates.size(), 2u);
  for (std::size_t c = 0; c < 2; ++c) {
    SCOPED_TRACE(c);
    const CandidateSummary& s = r.candidates[c];
    // The searched parameter has no single value per candidate.
    EXPECT_EQ(s.design[0].label, "");
    EXPECT_EQ(s.design[1].label, c == 0 ? "a" : "b");
    // The best run of each instance's search.
    EXPECT_EQ(s.runs, 3);
    ASSERT_EQ(s.run_ids.size(), 3u);
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_EQ(s.run_ids[i] % 3, static_cast<long>(i));
      EXPECT_EQ(s.run_ids[i] / (3 * kGoldenEvals), static_cast<long>(c));
    }
    ASSERT_EQ(s.best.count("d_t"), 1u);
    const Stats& b = s.best.at("d_t");
    EXPECT_EQ(b.count, 3);
    EXPECT_NEAR(b.min, 0.21, 1e-3);
    EXPECT_NEAR(b.median, 0.47, 1e-3);
    EXPECT_NEAR(b.max, 0.83, 1e-3);
    EXPECT_NEAR(b.mean, (0.21 + 0.47 + 0.83) / 3.0, 1e-3);
    EXPECT_NEAR(s.cost, c == 0 ? 0.0 : 1.0, 1e-6);
    EXPECT_TRUE(s.viable);
  }
  EXPECT_THAT(Ranks(r), ElementsAre(1, 2));
}

TEST(StudyGoldenTest, PerCandidateMinimisesTheMeanCost) {
  const Study st = GoldenStudy(false);
  const StudyResult r = RunStudy(st, GoldenRun, Jobs(2));
  // mean_i (x - c_i)^2 is least at the mean target 0.50333..., where it is
  // the targets' variance: (0.0441 + 0.2209 + 0.6889) / 3 - 0.503333^2.
  const double mean_target = 1.51 / 3.0;
  const double variance =
      0.9539 / 3.0 - mean_target * mean_target;  // 0.0646222
  ASSERT_EQ(r.searches.size(), 2u);
  ASSERT_EQ(r.candidates.size(), 2u);
  for (std::size_t c = 0; c < 2; ++c) {
    SCOPED_TRACE(c);
    const SearchOutcome& s = r.searches[c];
    EXPECT_EQ(s.candidate, c);
    EXPECT_EQ(s.instance, -1);
    ASSERT_EQ(s.x_best.size(), 1u);
    EXPECT_NEAR(s.x_best[0], mean_target, 1e-3);
    EXPECT_EQ(s.evaluations, kGoldenEvals);
    const CandidateSummary& cs = r.candidates[c];
    EXPECT_NEAR(cs.design[0].number, mean_target, 1e-3);
    EXPECT_EQ(cs.design[0].label, FormatExact(cs.design[0].number));
    EXPECT_EQ(cs.runs, 3);
    EXPECT_NEAR(cs.cost, variance + (c == 1 ? 1.0 : 0.0), 2e-6);
    EXPECT_NEAR(0.0646222, variance, 1e-7);
    EXPECT_NEAR(s.f_best, cs.cost, 1e-15);
  }
  // Each evaluation runs every instance: 2 x 16 x 3.
  EXPECT_EQ(r.runs.size(), static_cast<std::size_t>(2 * kGoldenEvals * 3));
  for (std::size_t k = 0; k < r.runs.size(); ++k) {
    ASSERT_EQ(r.runs[k].request.run_id, static_cast<long>(k));
  }
  EXPECT_THAT(Ranks(r), ElementsAre(1, 2));
}

// ---- NLopt ------------------------------------------------------------------
//
// A bowl (x - cx)^2 + 2 (y - cy)^2 + 0.5 + offset over x in [0, 1], y in
// [1, 2]; centre (0.3, 1.4) for mode "inside", (1.3, 1.6) for "outside"
// (the box minimum is then on the bound x = 1). Two test instances add
// offsets 0 and 0.25.

Study NloptStudy(NloptAlgorithm algorithm, int max_evaluations,
                 bool per_instance = false) {
  Study s;
  s.name = "nlopt";
  s.design = {Range("x", 0.0, 1.0, 0.5), Values("mode", {"inside", "outside"}),
              Range("y", 1.0, 2.0, 0.5)};
  s.test_set =
      TestSet::Product({TestParam("offset", "world.offset", {"0", "0.25"})});
  s.criterion.cost = MetricCost("f");
  s.search.method = SearchMethod::kNlopt;
  s.search.parameters = {"x", "y"};
  s.search.algorithm = algorithm;
  s.search.max_evaluations = max_evaluations;
  s.search.xtol_rel = 1e-7;
  s.search.per_instance = per_instance;
  return s;
}

RunOutcome NloptRun(const RunRequest& r) {
  const double x = r.design.at(0).number, y = r.design.at(2).number;
  const bool inside = r.design.at(1).label == "inside";
  const double cx = inside ? 0.3 : 1.3, cy = inside ? 1.4 : 1.6;
  return Ok({{"f", (x - cx) * (x - cx) + 2.0 * (y - cy) * (y - cy) + 0.5 +
                       SettingNumber(r, "world.offset")},
             {"x", x},
             {"y", y}});
}

void ExpectBowlMinimum(const StudyResult& r, int max_evaluations, double tol) {
  ASSERT_EQ(r.searches.size(), 2u);
  ASSERT_EQ(r.candidates.size(), 2u);
  const double want_x[] = {0.3, 1.0}, want_y[] = {1.4, 1.6};
  const double want_f[] = {0.5 + 0.125,
                           0.09 + 0.5 + 0.125};  // mean offset 0.125
  long total = 0;
  for (std::size_t c = 0; c < 2; ++c) {
    SCOPED_TRACE(c);
    const SearchOutcome& s = r.searches[c];
    ASSERT_EQ(s.x_best.size(), 2u);
    EXPECT_NEAR(s.x_best[0], want_x[c], tol);
    EXPECT_NEAR(s.x_best[1], want_y[c], tol);
    EXPECT_NEAR(s.f_best, want_f[c], tol);
    EXPECT_GE(s.evaluations, 1);
    EXPECT_LE(s.evaluations, max_evaluations);
    total += s.evaluations;
    const CandidateSummary& cs = r.candidates[c];
    EXPECT_NEAR(cs.design[0].number, want_x[c], tol);
    EXPECT_NEAR(cs.design[2].number, want_y[c], tol);
    EXPECT_EQ(cs.design[1].label, c == 0 ? "inside" : "outside");
    EXPECT_EQ(cs.runs, 2);
  }
  // Every evaluation runs both instances, always inside the box.
  EXPECT_EQ(static_cast<long>(r.runs.size()), 2 * total);
  for (const auto& rec : r.runs) {
    const double x = rec.request.design[0].number,
                 y = rec.request.design[2].number;
    EXPECT_GE(x, 0.0);
    EXPECT_LE(x, 1.0);
    EXPECT_GE(y, 1.0);
    EXPECT_LE(y, 2.0);
    // Run ids: ((c * E) + e) * I + i with E = max evaluations, I = 2.
    EXPECT_EQ(rec.request.run_id,
              (static_cast<long>(rec.request.candidate) * max_evaluations +
               rec.request.evaluation) *
                      2 +
                  static_cast<long>(rec.request.instance));
  }
}

TEST(StudyNloptTest, BobyqaPerCandidateReachesTheMinimum) {
  const StudyResult r =
      RunStudy(NloptStudy(NloptAlgorithm::kBobyqa, 200), NloptRun, Jobs(2));
  ExpectBowlMinimum(r, 200, 1e-4);
}

TEST(StudyNloptTest, DirectPerCandidateReachesTheMinimum) {
  const StudyResult r =
      RunStudy(NloptStudy(NloptAlgorithm::kDirect, 400), NloptRun, Jobs(2));
  ExpectBowlMinimum(r, 400, 2e-3);
}

// ---- independence from the thread count ------------------------------------

void ExpectSameForAnyJobs(const Study& st, const RunFunction& run) {
  const RunFunction sleepy = Sleepy(run);
  const StudyResult one = RunStudy(st, sleepy, Jobs(1));
  EXPECT_FALSE(one.runs.empty());
  for (int jobs : {2, 4, 4}) {
    SCOPED_TRACE(jobs);
    const StudyResult many = RunStudy(st, sleepy, Jobs(jobs));
    EXPECT_EQ(Diff(one, many, true), "");
  }
}

TEST(StudyDeterminismTest, Grid) { ExpectSameForAnyJobs(GridStudy(), GridRun); }

TEST(StudyDeterminismTest, Refine) {
  ExpectSameForAnyJobs(RefineStudy(2, {"x", "y"}), RefineRun);
}

TEST(StudyDeterminismTest, GoldenSectionPerInstance) {
  ExpectSameForAnyJobs(GoldenStudy(true), GoldenRun);
}

TEST(StudyDeterminismTest, GoldenSectionPerCandidate) {
  ExpectSameForAnyJobs(GoldenStudy(false), GoldenRun);
}

TEST(StudyDeterminismTest, NloptPerCandidate) {
  ExpectSameForAnyJobs(NloptStudy(NloptAlgorithm::kBobyqa, 120), NloptRun);
}

TEST(StudyDeterminismTest, NloptPerInstance) {
  ExpectSameForAnyJobs(NloptStudy(NloptAlgorithm::kDirect, 80, true), NloptRun);
}

// The observer sees every run once, never two at a time.
class CountingObserver : public RunObserver {
 public:
  void OnRun(const RunRecord& record) override {
    if (busy_.exchange(true)) overlapped_ = true;
    RandomSleep();
    ids_.push_back(record.request.run_id);
    busy_ = false;
  }
  std::vector<long> ids_;
  std::atomic<bool> busy_{false}, overlapped_{false};
};

TEST(StudyDeterminismTest, ObserverIsSerialised) {
  CountingObserver obs;
  StudyOptions o = Jobs(4);
  o.observer = &obs;
  const StudyResult r = RunStudy(GoldenStudy(false), Sleepy(GoldenRun), o);
  EXPECT_FALSE(obs.overlapped_.load());
  std::sort(obs.ids_.begin(), obs.ids_.end());
  std::vector<long> ids;
  for (const auto& rec : r.runs) ids.push_back(rec.request.run_id);
  EXPECT_EQ(obs.ids_, ids);
}

// ---- failed runs ------------------------------------------------------------

// Grid x in {0, 0.25, 0.5, 0.75, 1} over two instances; cost x. At x = 0.5
// the run throws, at 0.75 instance 1 fails, at 1 the run throws something
// that is not a std::exception.
RunOutcome FailingRun(const RunRequest& r) {
  const std::string& x = r.design.at(0).label;
  if (x == "0.5") throw std::runtime_error("diverged at x = " + x);
  if (x == "0.75" && r.instance == 1) {
    RunOutcome o;
    o.status = "failed";
    o.message = "CVODE failed at t = 1.5 s";
    return o;
  }
  if (x == "1") throw 42;
  return Ok({{"f", r.design.at(0).number}});
}

Study FailingGridStudy() {
  Study s;
  s.design = {Range("x", 0.0, 1.0, 0.25)};
  s.test_set = TestSet::Product({TestParam("k", "world.k", {"1", "2"})});
  s.criterion.constraints = {{"f", Constraint::Op::kLe, 10.0}};
  s.criterion.cost = MetricCost("f");
  s.metrics = {"f"};
  return s;
}

TEST(StudyFailureTest, GridRecordsFailedRunsAndCarriesOn) {
  const StudyResult r = RunStudy(FailingGridStudy(), FailingRun, Jobs(2));
  ASSERT_EQ(r.runs.size(), 10u);
  ASSERT_EQ(r.candidates.size(), 5u);
  EXPECT_EQ(r.failed, 5);  // 2 at 0.5, 1 at 0.75, 2 at 1
  for (const auto& rec : r.runs) {
    SCOPED_TRACE(rec.request.run_id);
    const std::string& x = rec.request.design[0].label;
    if (x == "0.5") {
      EXPECT_EQ(rec.outcome.status, "failed");
      EXPECT_EQ(rec.outcome.message, "diverged at x = 0.5");
    } else if (x == "0.75" && rec.request.instance == 1) {
      EXPECT_EQ(rec.outcome.status, "failed");
      EXPECT_EQ(rec.outcome.message, "CVODE failed at t = 1.5 s");
    } else if (x == "1") {
      EXPECT_EQ(rec.outcome.status, "failed");
      EXPECT_EQ(rec.outcome.message,
                "unknown exception (not a std::exception)");
    } else {
      EXPECT_EQ(rec.outcome.status, "ok");
      EXPECT_TRUE(rec.viable);
      continue;
    }
    EXPECT_FALSE(rec.viable);
    EXPECT_TRUE(std::isnan(rec.cost));
  }
  const int failed[] = {0, 0, 2, 1, 2};
  for (std::size_t c = 0; c < 5; ++c) {
    SCOPED_TRACE(c);
    EXPECT_EQ(r.candidates[c].failed, failed[c]);
    EXPECT_EQ(r.candidates[c].runs, 2);
    if (failed[c] > 0) {
      EXPECT_FALSE(r.candidates[c].viable);
      EXPECT_TRUE(std::isnan(r.candidates[c].cost));
      EXPECT_EQ(r.candidates[c].rank, 0);
    }
  }
  // The 0.75 candidate's one good run still counts in its statistics.
  EXPECT_EQ(r.candidates[3].metrics.at("f").count, 1);
  EXPECT_EQ(r.candidates[3].metrics.at("f").max, 0.75);
  EXPECT_THAT(Ranks(r), ElementsAre(1, 2, 0, 0, 0));
  EXPECT_EQ(r.viable, 2);
  ASSERT_TRUE(r.best.has_value());
  EXPECT_EQ(*r.best, 0u);
}

// Golden section on (x - 0.4)^2 over [0, 1], failing away from the minimum:
// thrown above 0.6 (the first interior point 0.618 is one), reported below
// 0.25 (the third, 0.236). The failures are +inf to the search, which
// still converges on 0.4.
RunOutcome FailingGoldenRun(const RunRequest& r) {
  const double x = r.design.at(0).number;
  if (x > 0.6) throw std::runtime_error("tipped over");
  if (x < 0.25) {
    RunOutcome o;
    o.status = "failed";
    o.message = "integrator failed";
    return o;
  }
  return Ok({{"f", (x - 0.4) * (x - 0.4)}});
}

Study FailingSearchStudy(SearchMethod method, bool per_instance) {
  Study s;
  s.design = {Range("x", 0.0, 1.0, 0.5)};
  s.test_set = TestSet::Product({TestParam("k", "world.k", {"1", "2"})});
  s.criterion.cost = MetricCost("f");
  s.search.method = method;
  s.search.parameters = {"x"};
  s.search.per_instance = per_instance;
  s.search.tolerance = 1e-3;
  s.search.algorithm = NloptAlgorithm::kBobyqa;
  s.search.max_evaluations = 100;
  return s;
}

int FailedRuns(const StudyResult& r) {
  int n = 0;
  for (const auto& rec : r.runs) {
    if (!rec.outcome.ok()) {
      ++n;
      EXPECT_FALSE(rec.outcome.message.empty());
      EXPECT_TRUE(std::isnan(rec.cost));
      EXPECT_FALSE(rec.viable);
    }
  }
  return n;
}

TEST(StudyFailureTest, GoldenSectionTreatsFailuresAsInfinity) {
  for (bool per_instance : {true, false}) {
    SCOPED_TRACE(per_instance);
    const StudyResult r =
        RunStudy(FailingSearchStudy(SearchMethod::kGoldenSection, per_instance),
                 Sleepy(FailingGoldenRun), Jobs(2));
    ASSERT_EQ(r.searches.size(), per_instance ? 2u : 1u);
    for (const auto& s : r.searches) {
      EXPECT_NEAR(s.x_best[0], 0.4, 1e-3);
      EXPECT_TRUE(std::isfinite(s.f_best));
      EXPECT_EQ(s.evaluations, kGoldenEvals);
    }
    // 0.618 and 0.236 failed in each of the two instances.
    EXPECT_GE(FailedRuns(r), 4);
    EXPECT_EQ(r.failed, FailedRuns(r));
    ASSERT_EQ(r.candidates.size(), 1u);
    EXPECT_TRUE(r.candidates[0].viable);
  }
}

TEST(StudyFailureTest, SearchWhereEveryRunFailsStillFinishes) {
  const auto always_fails = [](const RunRequest& r) -> RunOutcome {
    throw std::runtime_error("no scenario at x = " + r.design.at(0).label);
  };
  for (SearchMethod m : {SearchMethod::kGoldenSection, SearchMethod::kNlopt}) {
    for (bool per_instance : {true, false}) {
      SCOPED_TRACE(std::string(SearchMethodName(m)) +
                   (per_instance ? " per instance" : ""));
      const StudyResult r =
          RunStudy(FailingSearchStudy(m, per_instance), always_fails, Jobs(2));
      EXPECT_FALSE(r.runs.empty());
      EXPECT_EQ(r.failed, static_cast<int>(r.runs.size()));
      EXPECT_EQ(FailedRuns(r), static_cast<int>(r.runs.size()));
      for (const auto& s : r.searches) {
        EXPECT_GE(s.evaluations, 1);
        EXPECT_FALSE(std::isnan(s.f_best));
      }
      ASSERT_EQ(r.candidates.size(), 1u);
      EXPECT_FALSE(r.candidates[0].viable);
      EXPECT_EQ(r.candidates[0].rank, 0);
      EXPECT_TRUE(std::isnan(r.candidates[0].cost));
      EXPECT_FALSE(r.best.has_value());
      EXPECT_EQ(r.viable, 0);
    }
  }
}

TEST(StudyFailureTest, NloptSteersAroundFailures) {
  // Bobyqa starts at the box centre 0.5 with step 0.1 and must cross the
  // failing region x > 0.7 or x < 0.1 only if it strays; the minimum 0.4 is
  // reached.
  const auto run = [](const RunRequest& r) -> RunOutcome {
    const double x = r.design.at(0).number;
    if (x > 0.55) throw std::runtime_error("tipped over");
    return Ok({{"f", (x - 0.4) * (x - 0.4)}});
  };
  const StudyResult r = RunStudy(
      FailingSearchStudy(SearchMethod::kNlopt, false), Sleepy(run), Jobs(2));
  ASSERT_EQ(r.searches.size(), 1u);
  EXPECT_NEAR(r.searches[0].x_best[0], 0.4, 1e-3);
  EXPECT_GT(FailedRuns(r), 0);  // the centre 0.5 + 0.1 was tried
  ASSERT_EQ(r.candidates.size(), 1u);
  EXPECT_TRUE(r.candidates[0].viable);
  EXPECT_NEAR(r.candidates[0].cost, 0.0, 1e-6);
}

// ---- resume cache -----------------------------------------------------------

std::map<std::string, RunOutcome> CacheOf(const StudyResult& r) {
  std::map<std::string, RunOutcome> c;
  for (const auto& rec : r.runs) c[rec.request.key] = rec.outcome;
  return c;
}

TEST(StudyResumeTest, FullCacheRunsNothing) {
  const std::vector<std::pair<Study, RunFunction>> cases = {
      {GridStudy(), GridRun},
      {GoldenStudy(true), GoldenRun},
      {RefineStudy(2, {"y"}), RefineRun}};
  for (const auto& [st, run] : cases) {
    SCOPED_TRACE(st.name);
    CallLog first;
    const StudyResult r1 = RunStudy(st, Logged(Sleepy(run), &first), Jobs(2));
    EXPECT_EQ(first.calls.load(), static_cast<int>(r1.runs.size()));
    const std::map<std::string, RunOutcome> cache = CacheOf(r1);
    EXPECT_EQ(cache.size(), r1.runs.size());  // keys are unique

    CallLog second;
    StudyOptions o = Jobs(4);
    o.cache = &cache;
    const RunFunction never = [](const RunRequest&) -> RunOutcome {
      throw std::logic_error("a cached run was executed");
    };
    const StudyResult r2 = RunStudy(st, Logged(never, &second), o);
    EXPECT_EQ(second.calls.load(), 0);
    EXPECT_EQ(r2.executed, 0);
    EXPECT_EQ(r2.cached, static_cast<int>(r2.runs.size()));
    for (const auto& rec : r2.runs) EXPECT_TRUE(rec.cached);
    EXPECT_EQ(Diff(r1, r2, false), "");
    // Wall times come from the cache too.
    for (std::size_t k = 0; k < r1.runs.size() && k < r2.runs.size(); ++k) {
      EXPECT_EQ(r1.runs[k].outcome.wall_time_s, r2.runs[k].outcome.wall_time_s);
    }
  }
}

TEST(StudyResumeTest, PartialCacheRunsTheRest) {
  const Study st = GridStudy();
  const StudyResult r1 = RunStudy(st, GridRun, Jobs(2));
  std::map<std::string, RunOutcome> half;
  std::multiset<std::string> rest;
  for (const auto& rec : r1.runs) {
    if (rec.request.run_id % 2 == 0) {
      half[rec.request.key] = rec.outcome;
    } else {
      rest.insert(rec.request.key);
    }
  }
  ASSERT_EQ(half.size(), 9u);
  CallLog log;
  StudyOptions o = Jobs(2);
  o.cache = &half;
  const StudyResult r2 = RunStudy(st, Logged(Sleepy(GridRun), &log), o);
  EXPECT_EQ(log.calls.load(), 9);
  EXPECT_EQ(log.keys, rest);
  EXPECT_EQ(r2.executed, 9);
  EXPECT_EQ(r2.cached, 9);
  EXPECT_EQ(r2.resumed, 9);
  for (const auto& rec : r2.runs) {
    EXPECT_EQ(rec.cached, rec.request.run_id % 2 == 0);
    EXPECT_EQ(rec.resumed, rec.cached);
  }
  EXPECT_EQ(Diff(r1, r2, false), "");
}

TEST(StudyResumeTest, RepeatedRunsAreNotCountedAsResumed) {
  // Two identical test instances: the second of each pair repeats the first
  // (cached), which a fresh study must not report as resumed.
  Study st = GridStudy();
  st.test_set = TestSet::Product({TestParam("load_kg", kLoadPath, {"0"})});
  st.test_set.instances.push_back(st.test_set.instances[0]);
  st.test_set.parameters.push_back(TestParam("seed", "simulation.seed", {"7"}));
  for (auto& inst : st.test_set.instances) inst.push_back(0);
  const StudyResult r = RunStudy(st, GridRun, Jobs(1));
  EXPECT_EQ(r.executed, 6);
  EXPECT_EQ(r.cached, 6);
  EXPECT_EQ(r.resumed, 0);
  for (const auto& rec : r.runs) EXPECT_FALSE(rec.resumed);
}

TEST(StudyResumeTest, CachedFailuresStayFailures) {
  const Study st = FailingGridStudy();
  const StudyResult r1 = RunStudy(st, FailingRun, Jobs(2));
  const std::map<std::string, RunOutcome> cache = CacheOf(r1);
  CallLog log;
  StudyOptions o = Jobs(2);
  o.cache = &cache;
  const StudyResult r2 = RunStudy(st, Logged(FailingRun, &log), o);
  EXPECT_EQ(log.calls.load(), 0);
  EXPECT_EQ(r2.failed, 5);
  EXPECT_EQ(Diff(r1, r2, false), "");
}

// ---- seeds ------------------------------------------------------------------

TEST(StudySeedTest, DerivedSeedsAreCommonRandomNumbers) {
  Study st = GridStudy();
  st.seed = 2024;
  const StudyResult r = RunStudy(st, GridRun, Jobs(2));
  std::map<std::size_t, std::set<std::uint64_t>> by_instance;
  for (const auto& rec : r.runs) {
    const RunRequest& q = rec.request;
    by_instance[q.instance].insert(q.seed);
    // 63 bits: a non-negative int64 for the scenario.
    EXPECT_LE(q.seed, static_cast<std::uint64_t>(
                          std::numeric_limits<std::int64_t>::max()));
    EXPECT_GE(static_cast<std::int64_t>(q.seed), 0);
    EXPECT_EQ(q.seed, DeriveSeed(2024, q.instance) >> 1);
    int seed_settings = 0;
    for (const auto& s : q.settings) {
      if (s.path == "simulation.seed") {
        ++seed_settings;
        EXPECT_EQ(s.yaml, std::to_string(q.seed));
      }
    }
    EXPECT_EQ(seed_settings, 1);
    EXPECT_THAT(q.key, HasSubstr(std::to_string(q.seed)));
  }
  // The same seed for every candidate in one condition, another per condition.
  ASSERT_EQ(by_instance.size(), 3u);
  std::set<std::uint64_t> all;
  for (const auto& [i, seeds] : by_instance) {
    EXPECT_EQ(seeds.size(), 1u) << "instance " << i;
    all.insert(*seeds.begin());
  }
  EXPECT_EQ(all.size(), 3u);

  // Another study seed, other run seeds (and keys).
  st.seed = 2025;
  const StudyResult r2 = RunStudy(st, GridRun, Jobs(2));
  for (std::size_t k = 0; k < r.runs.size(); ++k) {
    EXPECT_NE(r.runs[k].request.seed, r2.runs[k].request.seed);
    EXPECT_NE(r.runs[k].request.key, r2.runs[k].request.key);
  }
}

TEST(StudySeedTest, TestSetSeedOverridesTheDerivedOne) {
  Study st = GridStudy();
  st.test_set =
      TestSet::Product({TestParam("load_kg", kLoadPath, {"0", "8"}),
                        TestParam("seed", "simulation.seed", {"7", "11"})});
  const StudyResult r = RunStudy(st, GridRun, Jobs(2));
  ASSERT_EQ(r.runs.size(), 6u * 4u);
  const std::uint64_t want[] = {7, 11, 7, 11};
  for (const auto& rec : r.runs) {
    const RunRequest& q = rec.request;
    SCOPED_TRACE(q.run_id);
    EXPECT_EQ(q.seed, want[q.instance]);
    int seed_settings = 0;
    for (const auto& s : q.settings) {
      if (s.path == "simulation.seed") {
        ++seed_settings;
        EXPECT_EQ(s.yaml, std::to_string(want[q.instance]));
      }
    }
    EXPECT_EQ(seed_settings, 1);  // the test set's, no derived one added
  }
}

// ---- consistency checks -----------------------------------------------------

std::string StudyError(const Study& st) {
  return ArgumentErrorMessage([&] { RunStudy(st, GridRun, Jobs(1)); });
}

TEST(StudyCheckTest, InconsistentStudiesAreRejected) {
  Study st = GridStudy();
  st.criterion.cost = nullptr;
  EXPECT_THAT(StudyError(st), ContainsRegex("no cost"));

  st = GridStudy();
  st.search.method = SearchMethod::kGoldenSection;
  st.search.parameters = {"speed"};
  EXPECT_THAT(StudyError(st),
              ContainsRegex("searched parameter 'speed' is not a design"));

  st.search.parameters = {"b"};  // a value set
  EXPECT_THAT(StudyError(st), ContainsRegex("'b' must be a range"));

  st.search.parameters = {"a", "a"};
  EXPECT_THAT(StudyError(st), ContainsRegex("exactly one parameter, got 2"));

  st = GridStudy();
  st.search.method = SearchMethod::kRefine;
  EXPECT_THAT(StudyError(st),
              ContainsRegex("at least one parameter to refine"));
  st.search.refine_parameters = {"a"};
  st.search.refine_levels = 0;
  EXPECT_THAT(StudyError(st), ContainsRegex("refine levels = 0"));

  st = GridStudy();
  st.design.push_back(Values("a", {"1"}));
  EXPECT_THAT(StudyError(st), ContainsRegex("'a' is defined twice"));

  st = GridStudy();
  st.test_set.parameters[0].name = "b";
  EXPECT_THAT(StudyError(st), ContainsRegex("test parameter 'b'"));

  // NLopt over a parameter listed twice would search two copies of it and
  // report the first while running the second.
  st = GridStudy();
  st.search.method = SearchMethod::kNlopt;
  st.search.parameters = {"a", "a"};
  EXPECT_THAT(StudyError(st), ContainsRegex("'a' is listed twice"));

  // A searched range needs an interval: min = max used to throw from the
  // golden-section planner only once the study was running.
  for (SearchMethod m : {SearchMethod::kGoldenSection, SearchMethod::kNlopt}) {
    st = GridStudy();
    st.design[0] = Range("a", 2.0, 2.0, 1.0);
    st.search.method = m;
    st.search.parameters = {"a"};
    EXPECT_THAT(StudyError(st), ContainsRegex("'a' has min = max = 2; expected max > min"));
  }
  // Refining a one-value range is harmless.
  st = GridStudy();
  st.design[0] = Range("a", 2.0, 2.0, 1.0);
  st.search.method = SearchMethod::kRefine;
  st.search.refine_parameters = {"a"};
  EXPECT_NO_THROW(st.Check());

  EXPECT_THROW(RunStudy(GridStudy(), RunFunction{}, Jobs(1)), ArgumentError);
}

// ---- counting the runs before making any -----------------------------------

// Pins the count of every method from the parameters' sizes, and that it
// names each parameter with its size: grid = candidates x instances;
// refine = what its levels can reach; searches = configurations x the
// evaluation budget x instances. Each bound holds for the runs made.
TEST(StudyCountTest, CountsEveryMethodFromTheSizes) {
  const RunCount grid = CountRuns(GridStudy());
  EXPECT_EQ(grid.runs, 18u);
  EXPECT_FALSE(grid.overflow);
  EXPECT_EQ(grid.explanation,
            "study has a 3 x b 2 = 6 candidates x 3 test instances (load_kg 3) = 18 runs");

  // x 5 x y 6 = 30, one level on y: at most 5 x (5 * 2 + 1) = 55.
  const RunCount one = CountRuns(RefineStudy(1, {"y"}));
  EXPECT_EQ(one.runs, 55u);
  EXPECT_THAT(one.explanation, HasSubstr("refined 1 level to at most 55"));
  // Two levels on both: min(30 x 3^2, 17 x 21) = 270.
  const Study two_st = RefineStudy(2, {"x", "y"});
  const RunCount two = CountRuns(two_st);
  EXPECT_EQ(two.runs, 270u);
  EXPECT_LE(RunStudy(two_st, RefineRun, Jobs(2)).runs.size(), two.runs);

  const Study golden = GoldenStudy(true);
  const RunCount g = CountRuns(golden);
  EXPECT_EQ(g.runs, static_cast<std::uint64_t>(2 * kGoldenEvals * 3));
  EXPECT_THAT(g.explanation,
              HasSubstr("mode 2 configurations x 16 evaluations per golden_section search "
                        "(over d_t) x 3 test instances (target 3) = at most 96 runs"));
  EXPECT_EQ(RunStudy(golden, GoldenRun, Jobs(2)).runs.size(), g.runs);

  const RunCount n = CountRuns(NloptStudy(NloptAlgorithm::kBobyqa, 200));
  EXPECT_EQ(n.runs, 2u * 200u * 2u);
  EXPECT_THAT(n.explanation, HasSubstr("200 evaluations per nlopt search (over x, y)"));
}

// Pins overflow-safe counting: a product beyond 64 bits is "more than"
// the largest count, never a wrapped small number; and the instance count
// given (the loader's, before it makes the test set) is the one used.
TEST(StudyCountTest, AProductBeyond64BitsSaturates) {
  Study st = GridStudy();
  // Steps of 2^-30 divide [0, 1] exactly: 2^30 + 1 values each.
  st.design = {Range("a", 0.0, 1.0, std::ldexp(1.0, -30)),
               Range("b", 0.0, 1.0, std::ldexp(1.0, -30))};
  const RunCount small = CountRuns(st, 1);
  EXPECT_FALSE(small.overflow);
  EXPECT_EQ(small.runs, 1073741825ull * 1073741825ull);
  const RunCount c = CountRuns(st, 1000u);
  EXPECT_TRUE(c.overflow);
  EXPECT_EQ(c.runs, std::numeric_limits<std::uint64_t>::max());
  EXPECT_THAT(c.explanation, HasSubstr("a 1073741825 x b 1073741825 = 1152921506754330625"));
  EXPECT_THAT(c.explanation, HasSubstr("= more than 18446744073709551614 runs"));
}

// Pins that RunStudy refuses a study above max_runs before running
// anything, with the count in the message; at the limit it runs.
TEST(StudyCountTest, RunStudyRefusesAboveMaxRuns) {
  CallLog log;
  StudyOptions o = Jobs(2);
  o.max_runs = 17;
  try {
    RunStudy(GridStudy(), Logged(GridRun, &log), o);
    ADD_FAILURE() << "a study of 18 runs ran with max_runs 17";
  } catch (const ArgumentError& e) {
    EXPECT_THAT(e.what(), HasSubstr("= 18 runs, above the limit of 17 runs"));
  }
  EXPECT_EQ(log.calls.load(), 0);
  o.max_runs = 18;
  EXPECT_EQ(RunStudy(GridStudy(), Logged(GridRun, &log), o).runs.size(), 18u);
  Study huge = GridStudy();
  huge.design = {Range("a", 0.0, 1.0, 1e-12), Range("b", 0.0, 1.0, 1e-12)};
  EXPECT_THROW(RunStudy(huge, GridRun, Jobs(1)), ArgumentError);
}

// ---- an observer that fails stops the study ---------------------------------

struct ObserverFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Accepts `accept` runs, then throws on every later call.
class FailingObserver : public RunObserver {
 public:
  explicit FailingObserver(int accept) : accept_(accept) {}
  void OnRun(const RunRecord&) override {
    if (calls_++ >= accept_) throw ObserverFailure("disk full");
  }
  int accept_;
  int calls_ = 0;
};

// Pins that an observer's exception (a journal that cannot write) stops
// the study: no run starts after it, the observer is not called again, and
// RunStudy rethrows it; for a grid batch and for searches whose runs are
// nested batches.
TEST(StudyStopTest, AnObserverThatThrowsStopsTheStudy) {
  for (int jobs : {1, 3}) {
    SCOPED_TRACE(jobs);
    struct Case {
      const char* name;
      Study study;
      RunFunction run;
    };
    Study big_grid = GridStudy();
    big_grid.design = {Range("a", 1.0, 3.0, 0.001), Values("b", {"10", "20"})};
    for (const Case& c : {Case{"grid", big_grid, GridRun},
                          Case{"golden per candidate", GoldenStudy(false), GoldenRun},
                          Case{"golden per instance", GoldenStudy(true), GoldenRun},
                          Case{"nlopt", NloptStudy(NloptAlgorithm::kBobyqa, 200), NloptRun}}) {
      SCOPED_TRACE(c.name);
      CallLog log;
      FailingObserver obs(5);
      StudyOptions o = Jobs(jobs);
      o.observer = &obs;
      try {
        RunStudy(c.study, Logged(c.run, &log), o);
        ADD_FAILURE() << "the study went on";
      } catch (const ObserverFailure& e) {
        EXPECT_STREQ(e.what(), "disk full");
      }
      EXPECT_EQ(obs.calls_, 6);  // five accepted, the sixth threw, no more
      // The runs that had started may finish; none starts afterwards.
      EXPECT_LE(log.calls.load(), 6 + jobs);
    }
  }
}

}  // namespace
}  // namespace furrow
