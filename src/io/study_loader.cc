// Loading a study file (schema: config/studies/README.md).

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <set>

#include "furrow/core/error.h"
#include "furrow/io/study_loader.h"
#include "furrow/io/study_runner.h"
#include "config/yaml_reader.h"
#include <yaml-cpp/yaml.h>

namespace furrow {
namespace {

using io::MapReader;
using io::Range;
using io::Value;
namespace fs = std::filesystem;

std::string Origin(const Value& v, const std::string& what) {
  return v.location().ToString() + " " + what;
}

// The YAML text of a node, for an override.
std::string YamlText(const Value& v) {
  if (v.node().IsScalar()) return v.node().Scalar();
  YAML::Emitter e;
  e << YAML::Flow << v.node();
  return e.c_str();
}

// A value-list override: quoted scalars stay strings.
std::string ValueText(const Value& v) {
  if (v.node().IsScalar() && v.node().Tag() == "!") {
    return "\"" + v.node().Scalar() + "\"";
  }
  return YamlText(v);
}

std::vector<std::string> ReadPaths(MapReader& m, const Value& item) {
  std::optional<Value> p = m.Optional("path");
  std::optional<Value> ps = m.Optional("paths");
  if (p && ps) p->Fail("give either 'path' or 'paths', not both");
  std::vector<std::string> out;
  if (p) out.push_back(p->AsString());
  if (ps) {
    for (const Value& x : ps->AsSequence(1)) out.push_back(x.AsString());
  }
  for (const auto& s : out) {
    if (s.empty()) item.Fail("an empty field path");
  }
  return out;
}

std::string Suggest(const std::vector<std::string>& known) {
  std::string list;
  for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
  return list;
}

void NeedMetric(const Value& v, const std::string& metric) {
  const auto& names = StudyMetricNames();
  if (std::find(names.begin(), names.end(), metric) == names.end()) {
    v.Fail("unknown metric '" + metric + "'; expected one of: " + Suggest(names));
  }
}

DesignParameter ReadDesignParameter(const Value& item) {
  MapReader m(item, {"name", "path", "paths", "range", "values", "alternatives"});
  const Value name_v = m.Required("name");
  const std::string name = name_v.AsString();
  if (name.empty() || name.find_first_of(",\"\n") != std::string::npos) {
    name_v.Fail("a parameter name must be non-empty without commas or quotes");
  }
  const std::string origin = item.location().ToString();
  std::optional<Value> range = m.Optional("range");
  std::optional<Value> values = m.Optional("values");
  std::optional<Value> alts = m.Optional("alternatives");
  if ((range ? 1 : 0) + (values ? 1 : 0) + (alts ? 1 : 0) != 1) {
    item.Fail("a design parameter has exactly one of: range, values, alternatives");
  }
  if (alts) {
    for (const char* k : {"path", "paths"}) {
      if (auto x = m.Optional(k)) {
        x->Fail("alternatives name their own fields under 'set'; remove '" +
                std::string(k) + "'");
      }
    }
    DesignParameter p;
    p.name = name;
    p.kind = ParameterKind::kAlternatives;
    p.origin = origin;
    std::set<std::string> seen;
    for (const Value& a : alts->AsSequence(1)) {
      MapReader am(a, {"name", "set"});
      const Value an = am.Required("name");
      ParameterValue v;
      v.label = an.AsString();
      if (v.label.empty() || v.label.find_first_of(",\"\n") != std::string::npos) {
        an.Fail("an alternative's name must be non-empty without commas or quotes");
      }
      if (!seen.insert(v.label).second) an.Fail("alternative '" + v.label + "' is listed twice");
      v.number = std::nan("");
      const Value set = am.Required("set");
      if (!set.IsMap() || set.node().size() == 0) {
        set.Fail("expected a mapping of field paths to values");
      }
      for (const auto& kv : set.node()) {
        const Value val(kv.second, set.file(), set.path() + "." + kv.first.Scalar());
        v.settings.push_back({kv.first.Scalar(), ValueText(val),
                              Origin(val, "design parameter '" + name + "' alternative '" +
                                              v.label + "'")});
      }
      p.values.push_back(std::move(v));
    }
    return p;
  }
  const std::vector<std::string> paths = ReadPaths(m, item);
  if (paths.empty()) item.Fail("missing key 'path' (the scenario field it sets)");
  try {
    if (range) {
      MapReader rm(*range, {"min", "max", "step"});
      ParameterRange r;
      r.min = rm.Double("min", Range::Any());
      r.max = rm.Double("max", Range::Any());
      r.step = rm.Double("step", Range::Positive());
      std::string why;
      if (!r.IsValid(&why)) range->Fail(why);
      return MakeRangeParameter(name, paths, r, origin);
    }
    std::vector<std::string> texts;
    for (const Value& x : values->AsSequence(1)) texts.push_back(ValueText(x));
    return MakeValuesParameter(name, paths, texts, origin);
  } catch (const ArgumentError& e) {
    item.Fail(e.what());
  }
}

TestParameter ToTest(const DesignParameter& d) {
  TestParameter t;
  t.name = d.name;
  t.paths = d.paths;
  t.values = d.values;
  for (auto& v : t.values) {
    for (auto& s : v.settings) s.origin = d.origin + " test parameter '" + d.name + "'";
  }
  return t;
}

// A product test set comes back with its parameters only: its instances
// are made (TestSet::Product) once the study's run count is checked.
TestSet ReadTestSet(const Value& v, bool* product) {
  MapReader m(v, {"product", "list"});
  std::optional<Value> prod = m.Optional("product");
  std::optional<Value> list = m.Optional("list");
  if ((prod ? 1 : 0) + (list ? 1 : 0) != 1) {
    v.Fail("a test set has one of: product (all combinations), list (given instances)");
  }
  std::set<std::string> names;
  auto need_name = [&names](const Value& item, const std::string& name) {
    if (name.empty()) item.Fail("a test parameter needs a non-empty name");
    if (!names.insert(name).second) item.Fail("test parameter '" + name + "' is defined twice");
  };
  if (prod) {
    std::vector<TestParameter> params;
    for (const Value& item : prod->AsSequence(1)) {
      MapReader im(item, {"name", "path", "paths", "values", "tuples"});
      const std::string name = im.Required("name").AsString();
      need_name(item, name);
      const std::vector<std::string> paths = ReadPaths(im, item);
      if (paths.empty()) item.Fail("missing key 'path' (the scenario field it sets)");
      if (auto tv = im.Optional("tuples")) {
        // One element per path: a joint factor such as an initial pose.
        if (auto vv = im.Optional("values")) vv->Fail("give either 'values' or 'tuples'");
        TestParameter p;
        p.name = name;
        p.paths = paths;
        std::set<std::string> seen;
        for (const Value& tuple : tv->AsSequence(1)) {
          const std::vector<Value> cells = tuple.AsSequence(paths.size(), paths.size());
          ParameterValue pv;
          pv.number = std::nan("");
          for (std::size_t k = 0; k < paths.size(); ++k) {
            const std::string text = ValueText(cells[k]);
            pv.label += (k ? "/" : "") + text;
            pv.settings.push_back({paths[k], text,
                                  Origin(cells[k], "test parameter '" + name + "'")});
          }
          if (!seen.insert(pv.label).second) tuple.Fail("tuple " + pv.label + " is listed twice");
          p.values.push_back(std::move(pv));
        }
        params.push_back(std::move(p));
        continue;
      }
      std::vector<std::string> texts;
      for (const Value& x : im.Required("values").AsSequence(1)) texts.push_back(ValueText(x));
      try {
        params.push_back(ToTest(MakeValuesParameter(name, paths, texts,
                                                    item.location().ToString())));
      } catch (const ArgumentError& e) {
        item.Fail(e.what());
      }
    }
    *product = true;
    TestSet t;
    t.parameters = std::move(params);
    return t;
  }
  *product = false;
  MapReader lm(*list, {"parameters", "instances"});
  TestSet t;
  std::vector<std::string> origins;
  for (const Value& item : lm.Required("parameters").AsSequence(1)) {
    MapReader im(item, {"name", "path", "paths"});
    TestParameter p;
    p.name = im.Required("name").AsString();
    need_name(item, p.name);
    p.paths = ReadPaths(im, item);
    if (p.paths.empty()) item.Fail("missing key 'path' (the scenario field it sets)");
    origins.push_back(item.location().ToString());
    t.parameters.push_back(std::move(p));
  }
  const std::size_t n = t.parameters.size();
  for (const Value& row : lm.Required("instances").AsSequence(1)) {
    const std::vector<Value> cells = row.AsSequence(n, n);
    std::vector<std::size_t> inst;
    for (std::size_t k = 0; k < n; ++k) {
      TestParameter& p = t.parameters[k];
      const std::string text = ValueText(cells[k]);
      DesignParameter one;
      try {
        one = MakeValuesParameter(p.name, p.paths, {text}, cells[k].location().ToString());
      } catch (const ArgumentError& e) {
        cells[k].Fail(e.what());
      }
      ParameterValue val = ToTest(one).values[0];
      auto it = std::find_if(p.values.begin(), p.values.end(),
                             [&](const ParameterValue& x) { return x.label == val.label; });
      if (it == p.values.end()) {
        p.values.push_back(val);
        it = p.values.end() - 1;
      }
      inst.push_back(static_cast<std::size_t>(it - p.values.begin()));
    }
    t.instances.push_back(std::move(inst));
  }
  return t;
}

Constraint ReadConstraint(const Value& v) {
  MapReader m(v, {"metric", "le", "lt", "ge", "gt"});
  Constraint c;
  const Value mv = m.Required("metric");
  c.metric = mv.AsString();
  NeedMetric(mv, c.metric);
  int n = 0;
  const std::pair<const char*, Constraint::Op> ops[] = {
      {"le", Constraint::Op::kLe}, {"lt", Constraint::Op::kLt},
      {"ge", Constraint::Op::kGe}, {"gt", Constraint::Op::kGt}};
  for (const auto& [k, op] : ops) {
    if (auto b = m.Optional(k)) {
      c.op = op;
      c.bound = b->AsDouble();
      ++n;
    }
  }
  if (n != 1) v.Fail("a constraint has exactly one bound: le, lt, ge or gt");
  return c;
}

std::shared_ptr<const CostFunction> ReadCost(const Value& v) {
  MapReader m(v, {"metric", "weight", "weighted_sum", "feeding_success"});
  std::optional<Value> metric = m.Optional("metric");
  std::optional<Value> sum = m.Optional("weighted_sum");
  std::optional<Value> feed = m.Optional("feeding_success");
  if ((metric ? 1 : 0) + (sum ? 1 : 0) + (feed ? 1 : 0) != 1) {
    v.Fail("a cost is one of: metric (with an optional weight), weighted_sum, "
           "feeding_success");
  }
  if (metric) {
    NeedMetric(*metric, metric->AsString());
    return std::make_shared<WeightedSumCost>(std::vector<WeightedSumCost::Term>{
        {metric->AsString(), m.Double("weight", Range::Any(), 1.0)}});
  }
  if (auto w = m.Optional("weight")) w->Fail("'weight' goes with 'metric'");
  if (sum) {
    std::vector<WeightedSumCost::Term> terms;
    for (const Value& t : sum->AsSequence(1)) {
      MapReader tm(t, {"metric", "weight"});
      const Value mv = tm.Required("metric");
      NeedMetric(mv, mv.AsString());
      terms.push_back({mv.AsString(), tm.Double("weight", Range::Any())});
    }
    return std::make_shared<WeightedSumCost>(terms);
  }
  bool per_interval = false;
  if (feed->IsMap()) {
    MapReader fm(*feed, {"per_tag_interval"});
    per_interval = fm.Bool("per_tag_interval", false);
  } else if (!feed->node().IsNull()) {
    feed->Fail("expected a mapping (per_tag_interval: true|false) or nothing");
  }
  return std::make_shared<FeedingSuccessCost>(per_interval);
}

void ReadSearch(const Value& v, Study* st) {
  MapReader m(v, {"method", "parameters", "levels", "per", "tolerance", "ties",
                  "max_evaluations", "algorithm", "xtol_rel"});
  SearchSpec& s = st->search;
  const std::string method =
      m.Required("method").AsEnum({"grid", "refine", "golden_section", "nlopt"});
  s.method = method == "grid"             ? SearchMethod::kGrid
             : method == "refine"         ? SearchMethod::kRefine
             : method == "golden_section" ? SearchMethod::kGoldenSection
                                          : SearchMethod::kNlopt;
  std::vector<std::string> params;
  std::optional<Value> pv = m.Optional("parameters");
  if (pv) {
    for (const Value& x : pv->AsSequence(1)) {
      const std::string n = x.AsString();
      const int i = st->DesignIndex(n);
      if (i < 0) {
        std::vector<std::string> names;
        for (const auto& d : st->design) names.push_back(d.name);
        x.Fail("'" + n + "' is not a design parameter; expected one of: " +
               Suggest(names));
      }
      const DesignParameter& d = st->design[static_cast<std::size_t>(i)];
      if (d.kind != ParameterKind::kRange) {
        x.Fail("'" + n + "' must be a range parameter (min, max, step) to be " +
               (method == "refine" ? "refined" : "searched"));
      }
      if (std::find(params.begin(), params.end(), n) != params.end()) {
        x.Fail("'" + n + "' is listed twice");
      }
      if (method != "refine" && !(d.range.max > d.range.min)) {
        x.Fail("'" + n + "' has min = max = " + FormatExact(d.range.min) +
               "; a searched range needs max > min");
      }
      params.push_back(n);
    }
  }
  auto forbid = [&](const char* key, const char* why) {
    if (auto x = m.Optional(key)) x->Fail(std::string("'") + key + "' " + why);
  };
  if (s.method == SearchMethod::kGrid) {
    for (const char* k : {"parameters", "levels", "per", "tolerance", "ties",
                          "max_evaluations", "algorithm", "xtol_rel"}) {
      forbid(k, "does not apply to method grid");
    }
    return;
  }
  if (!pv) v.Fail("missing key 'parameters' (the range parameters to " +
                  std::string(method == "refine" ? "refine)" : "search)"));
  if (s.method == SearchMethod::kRefine) {
    s.refine_parameters = params;
    if (auto l = m.Optional("levels")) s.refine_levels = static_cast<int>(l->AsInt(1, 10));
    for (const char* k : {"per", "tolerance", "ties", "max_evaluations", "algorithm",
                          "xtol_rel"}) {
      forbid(k, "does not apply to method refine");
    }
    return;
  }
  forbid("levels", "applies to method refine only");
  s.parameters = params;
  if (auto p = m.Optional("per")) s.per_instance = p->AsEnum({"instance", "candidate"}) == "instance";
  if (s.method == SearchMethod::kGoldenSection) {
    if (params.size() != 1) pv->Fail("golden-section search takes exactly one parameter");
    s.tolerance = m.Double("tolerance", Range::Positive(), s.tolerance);
    if (auto t = m.Optional("ties")) s.ties_prefer_larger = t->AsEnum({"larger", "smaller"}) == "larger";
    if (auto e = m.Optional("max_evaluations")) s.max_evaluations = static_cast<int>(e->AsInt(3, 100000));
    forbid("algorithm", "applies to method nlopt only");
    forbid("xtol_rel", "applies to method nlopt only");
    return;
  }
  forbid("tolerance", "applies to method golden_section (use xtol_rel for nlopt)");
  forbid("ties", "applies to method golden_section");
  if (auto a = m.Optional("algorithm")) {
    const auto alg = ParseNloptAlgorithm(a->AsString());
    if (!alg) {
      a->Fail("unknown NLopt algorithm '" + a->AsString() +
              "'; expected bobyqa, sbplx, neldermead, cobyla, direct or direct_l");
    }
    if (*alg == NloptAlgorithm::kCrs2) {
      a->Fail("crs2 draws from NLopt's process-wide random generator, so searches running "
              "in parallel would not be reproducible; use direct or direct_l for a global "
              "search");
    }
    s.algorithm = *alg;
  }
  if (auto e = m.Optional("max_evaluations")) s.max_evaluations = static_cast<int>(e->AsInt(1, 100000));
  s.xtol_rel = m.Double("xtol_rel", Range::Positive(), s.xtol_rel);
}

// Loads the scenario with one parameter value's settings, so that a bad
// path or value is reported against the study file now.
void CheckValue(const std::string& scenario, const std::vector<ParameterSetting>& fixed,
                const ParameterValue& v) {
  std::vector<ScenarioOverride> ov;
  for (const auto& s : fixed) ov.push_back({s.path, s.yaml, s.origin});
  for (const auto& s : v.settings) ov.push_back({s.path, s.yaml, s.origin});
  LoadScenario(scenario, ov);
}

}  // namespace

LoadedStudy LoadStudy(const std::string& path, const StudyLoadOptions& options) {
  LoadedStudy out;
  out.study_path = path;
  const Value root = io::LoadYamlFile(path);
  MapReader m(root, {"name", "description", "scenario", "seed", "set", "design", "test_set",
                     "criterion", "search", "tables", "plots", "path_spacing_m"});
  Study& st = out.study;
  st.name = m.String("name");
  out.description = m.String("description", "");
  const Value sv = m.Required("scenario");
  {
    fs::path p(sv.AsString());
    st.scenario_path = p.is_absolute()
                           ? p.string()
                           : (fs::path(path).parent_path() / p).lexically_normal().string();
  }
  try {
    LoadScenario(st.scenario_path);
  } catch (const InputError& e) {
    if (e.where().line == 0) sv.Fail(e.what());
    throw;
  }
  if (auto s = m.Optional("seed")) {
    st.seed = static_cast<std::uint64_t>(s->AsInt(0, std::numeric_limits<long long>::max()));
  }
  st.metrics = StudyMetricNames();
  if (auto fv = m.Optional("set")) {
    if (!fv->IsMap() || fv->node().size() == 0) {
      fv->Fail("expected a mapping of field paths to values");
    }
    ParameterValue all;
    for (const auto& kv : fv->node()) {
      const Value val(kv.second, fv->file(), fv->path() + "." + kv.first.Scalar());
      if (kv.first.Scalar() == "simulation.seed") {
        val.Fail("every run's simulation.seed comes from the study's 'seed' (or from a test "
                 "parameter that sets simulation.seed), which would replace this value");
      }
      all.settings.push_back({kv.first.Scalar(), ValueText(val), Origin(val, "study 'set'")});
    }
    CheckValue(st.scenario_path, {}, all);
    st.fixed = all.settings;
  }

  const Value dv = m.Required("design");
  const auto& metric_names = StudyMetricNames();
  auto not_a_metric = [&metric_names](const Value& item, const std::string& name) {
    for (const char* c : {"run_id", "candidate", "instance", "evaluation", "seed", "status",
                          "message", "cost", "viable", "wall_time_s", "runs", "failed",
                          "rank"}) {
      if (name == c) item.Fail("parameter name '" + name + "' is a column of the study's files; choose another");
    }
    if (std::find(metric_names.begin(), metric_names.end(), name) != metric_names.end()) {
      // Suggest the name with "_set" before its unit suffix ("xte_max_m"
      // -> "xte_max_set_m"), or after it when it has none ("collisions").
      const std::size_t u = name.rfind('_');
      const std::string suggestion = u == std::string::npos
                                         ? name + "_set"
                                         : name.substr(0, u) + "_set" + name.substr(u);
      item.Fail("parameter name '" + name + "' is also a metric column; choose another name "
                "(e.g. '" + suggestion + "')");
    }
  };
  std::vector<Value> design_items;
  for (const Value& item : dv.AsSequence(1)) {
    DesignParameter p = ReadDesignParameter(item);
    not_a_metric(item, p.name);
    if (st.DesignIndex(p.name) >= 0) {
      item.Fail("design parameter '" + p.name + "' is defined twice");
    }
    st.design.push_back(std::move(p));
    design_items.push_back(item);
  }
  bool product_test_set = true;  // no test set: the product of no parameters
  if (auto tv = m.Optional("test_set")) {
    st.test_set = ReadTestSet(*tv, &product_test_set);
    for (const auto& p : st.test_set.parameters) {
      not_a_metric(*tv, p.name);
      if (st.DesignIndex(p.name) >= 0) {
        tv->Fail("test parameter '" + p.name + "' has the name of a design parameter");
      }
    }
  }
  {
    // A run applies 'set', then the design parameters in order, then the
    // test set, then its seed. A later setting of the same field, or of a
    // mapping that holds it, replaces an earlier one in every run, so the
    // earlier parameter would silently do nothing.
    auto replaces = [](const std::string& later, const std::string& earlier) {
      return earlier == later || (earlier.size() > later.size() &&
                                  earlier.compare(0, later.size(), later) == 0 &&
                                  earlier[later.size()] == '.');
    };
    auto fields = [](const std::vector<std::string>& paths,
                     const std::vector<ParameterValue>& values) {
      std::set<std::string> f(paths.begin(), paths.end());
      for (const auto& v : values) {
        for (const auto& s : v.settings) f.insert(s.path);
      }
      return f;
    };
    for (std::size_t i = 0; i < st.design.size(); ++i) {
      const DesignParameter& d = st.design[i];
      const std::set<std::string> mine = fields(d.paths, d.values);
      if (mine.count("simulation.seed") != 0) {
        design_items[i].Fail("every run's simulation.seed comes from the study's 'seed' (or "
                             "from a test parameter that sets simulation.seed), which would "
                             "replace this parameter's value; vary the seed in the test set");
      }
      auto clash = [&](const std::set<std::string>& later, const std::string& who) {
        for (const auto& l : later) {
          for (const auto& e : mine) {
            if (replaces(l, e)) {
              design_items[i].Fail(who + " sets '" + l + "', which replaces this parameter's '" +
                                   e + "' in every run; a field is set by one parameter");
            }
          }
        }
      };
      for (std::size_t j = i + 1; j < st.design.size(); ++j) {
        clash(fields(st.design[j].paths, st.design[j].values),
              "design parameter '" + st.design[j].name + "' (" + st.design[j].origin + ")");
      }
      for (const auto& t : st.test_set.parameters) {
        clash(fields(t.paths, t.values), "test parameter '" + t.name + "'");
      }
    }
  }

  {
    const Value cv = m.Required("criterion");
    MapReader cm(cv, {"constraints", "cost", "over_test_set"});
    if (auto c = cm.Optional("constraints")) {
      for (const Value& x : c->AsSequence()) st.criterion.constraints.push_back(ReadConstraint(x));
    }
    st.criterion.cost = ReadCost(cm.Required("cost"));
    if (auto a = cm.Optional("over_test_set")) {
      ParseAggregate(a->AsEnum({"mean", "max", "min", "sum"}), &st.criterion.over_test_set);
    }
  }
  if (auto s = m.Optional("search")) {
    ReadSearch(*s, &st);
  }
  {
    // The run count from the parameters' sizes, before any candidate or
    // test instance is made.
    const std::uint64_t instances = product_test_set
                                        ? TestSet::ProductSize(st.test_set.parameters)
                                        : st.test_set.instances.size();
    const RunCount count = CountRuns(st, instances);
    if (count.runs > options.max_runs) {
      dv.Fail(count.explanation + ", above --max-runs " + std::to_string(options.max_runs) +
              "; use a coarser step or fewer values, or raise --max-runs");
    }
    if (product_test_set) st.test_set = TestSet::Product(std::move(st.test_set.parameters));
  }

  auto need_design = [&st](const Value& v, bool numeric) {
    const std::string n = v.AsString();
    const int i = st.DesignIndex(n);
    if (i < 0) v.Fail("'" + n + "' is not a design parameter");
    if (numeric && !st.design[static_cast<std::size_t>(i)].IsNumeric()) {
      v.Fail("'" + n + "' must be a numeric design parameter");
    }
    return n;
  };
  if (auto tv = m.Optional("tables")) {
    for (const Value& t : tv->AsSequence(1)) {
      MapReader tm(t, {"x", "y", "file", "format"});
      StudyTable table;
      table.x = need_design(tm.Required("x"), true);
      table.y = need_design(tm.Required("y"), true);
      const Value f = tm.Required("file");
      table.file = f.AsString();
      if (table.file.empty() || table.file.find('/') != std::string::npos) {
        f.Fail("expected a plain file name (written into the study directory)");
      }
      if (auto fm = tm.Optional("format")) {
        table.speed_schedule = fm->AsEnum({"speed_schedule", "csv"}) == "speed_schedule";
      }
      out.tables.push_back(table);
    }
  }
  if (auto pv = m.Optional("plots")) {
    MapReader pm(*pv, {"map", "metrics"});
    if (auto mp = pm.Optional("map")) {
      for (const Value& x : mp->AsSequence(2, 2)) out.map_parameters.push_back(need_design(x, true));
    }
    if (auto ms = pm.Optional("metrics")) {
      for (const Value& x : ms->AsSequence(1)) {
        const std::string n = x.AsString();
        if (n != "cost") NeedMetric(x, n);
        out.plot_metrics.push_back(n);
      }
    }
  }
  out.path_spacing_m = m.Double("path_spacing_m", Range::NonNegative(), out.path_spacing_m);

  try {
    st.Check();
  } catch (const ArgumentError& e) {
    root.Fail(e.what());
  }
  // Every value on its own against the base scenario. A range may have
  // millions of grid values (and a searched one uses none of them): a
  // scenario load each would take hours, so a long range is checked at its
  // first two and last grid values and at min and max (the scenario's bounds
  // on a field are intervals; the second value catches a step an integer
  // field rejects).
  constexpr std::size_t kCheckEveryValueUpTo = 1000;
  for (const auto& p : st.design) {
    const std::size_t n = p.GridSize();
    for (std::size_t i = 0; i < n; ++i) {
      if (p.kind == ParameterKind::kRange && n > kCheckEveryValueUpTo && i >= 2 && i + 1 < n) {
        i = n - 2;  // on to the last value
        continue;
      }
      CheckValue(st.scenario_path, st.fixed, p.GridValue(i));
    }
    if (p.kind == ParameterKind::kRange) {
      CheckValue(st.scenario_path, st.fixed, p.Numeric(p.range.min));
      CheckValue(st.scenario_path, st.fixed, p.Numeric(p.range.max));
    }
  }
  for (const auto& p : st.test_set.parameters) {
    for (const auto& v : p.values) CheckValue(st.scenario_path, st.fixed, v);
  }
  return out;
}

bool IsStudyFile(const std::string& path) {
  try {
    const YAML::Node root = YAML::LoadFile(path);
    if (!root.IsMap()) return false;
    for (const char* key : {"design", "test_set", "criterion", "search"}) {
      if (root[key].IsDefined()) return true;
    }
  } catch (const std::exception&) {
    // Not YAML, or not readable: the scenario reader says why.
  }
  return false;
}

}  // namespace furrow
