// The study directory's outputs (candidates, searches, summary, route,
// tables) and the terminal report.

#include "furrow/io/study_outputs.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <sstream>

#include "furrow/io/csv_table.h"
#include "furrow/io/outputs.h"
#include "furrow/io/scenario_loader.h"
#include "furrow/io/study_journal.h"
#include "json_text.h"
#include "study_files.h"

namespace furrow {
namespace {

namespace fs = std::filesystem;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string Num(double v) { return io::StudyNumber(v); }

// A number, or null for NaN and infinities (which JSON cannot hold).
io::Json JsonNum(double v) { return std::isfinite(v) ? io::Json(v) : io::Json(nullptr); }


std::string StatsCells(const Stats& s) {
  return Num(s.min) + ',' + Num(s.mean) + ',' + Num(s.max);
}

// The table of largest viable y per x (see StudyTable).
std::vector<std::pair<double, double>> ViableTable(const Study& st, const StudyResult& res,
                                                   const StudyTable& t) {
  const std::size_t xi = static_cast<std::size_t>(st.DesignIndex(t.x));
  const std::size_t yi = static_cast<std::size_t>(st.DesignIndex(t.y));
  std::map<double, std::vector<std::pair<double, bool>>> by_x;
  for (const auto& c : res.candidates) {
    if (!c.design[xi].numeric || !c.design[yi].numeric) continue;
    by_x[c.design[xi].number].emplace_back(c.design[yi].number, c.viable);
  }
  std::vector<std::pair<double, double>> out;
  for (auto& [x, ys] : by_x) {
    std::sort(ys.begin(), ys.end());
    double best = kNaN;
    // Walk up y; a y counts when every candidate at it and below is viable.
    std::size_t i = 0;
    while (i < ys.size()) {
      const double y = ys[i].first;
      bool all = true;
      for (; i < ys.size() && ys[i].first == y; ++i) all = all && ys[i].second;
      if (!all) break;
      best = y;
    }
    if (std::isfinite(best)) out.emplace_back(x, best);
  }
  return out;
}

}  // namespace

std::vector<std::string> WriteStudyOutputs(const LoadedStudy& study, const StudyResult& res,
                                           const std::string& dir) {
  const Study& st = study.study;
  std::vector<std::string> written;
  auto path_of = [&dir](const std::string& f) { return (fs::path(dir) / f).string(); };

  // runs.csv and paths.csv, in run-id order.
  {
    std::string runs = FormatCsvRecord(RunsCsvColumns(study));
    std::string paths = "run_id,x_m,y_m\n";
    for (const auto& r : res.runs) {
      runs += RunsCsvRow(study, r);
      paths += PathsCsvRows(r.request.run_id, r.outcome.path);
    }
    io::WriteFileText(path_of("runs.csv"), runs);
    io::WriteFileText(path_of("paths.csv"), paths);
    written.push_back(path_of("runs.csv"));
    written.push_back(path_of("paths.csv"));
  }
  // scenes/candidate_<k>.json: each candidate at its first feeding stop,
  // from its first instance's run (when that run was made now, not
  // resumed).
  for (const auto& r : res.runs) {
    if (r.outcome.scene.empty() || r.resumed) continue;
    fs::create_directories(path_of("scenes"));
    const std::string f = path_of("scenes/candidate_" + std::to_string(r.request.candidate) + ".json");
    io::WriteFileText(f, r.outcome.scene);
    written.push_back(f);
  }

  const bool search = st.search.method == SearchMethod::kGoldenSection ||
                      st.search.method == SearchMethod::kNlopt;
  // candidates.csv
  {
    std::vector<std::string> h = {"candidate"};
    for (const auto& p : st.design) h.push_back(p.name);
    h.insert(h.end(), {"runs", "failed", "viable", "rank", "cost", "cost_min", "cost_mean",
                       "cost_max"});
    for (const auto& m : st.metrics) {
      for (const char* s : {"_min", "_mean", "_max"}) h.push_back(m + s);
    }
    if (search && st.search.per_instance) {
      for (const auto& n : st.search.parameters) {
        for (const char* s : {"_viable", "_min", "_q1", "_median", "_q3", "_max"}) {
          h.push_back("best_" + n + s);
        }
      }
    }
    std::string text = FormatCsvRecord(h);
    for (const auto& c : res.candidates) {
      std::vector<std::string> row = {std::to_string(c.index)};
      for (const auto& v : c.design) row.push_back(v.label);
      row.push_back(std::to_string(c.runs));
      row.push_back(std::to_string(c.failed));
      row.push_back(c.viable ? "1" : "0");
      row.push_back(c.rank > 0 ? std::to_string(c.rank) : "");
      row.push_back(Num(c.cost));
      std::string line = FormatCsvRecord(row);
      line.pop_back();
      line += ',' + StatsCells(c.cost_stats);
      for (const auto& m : st.metrics) line += ',' + StatsCells(c.metrics.at(m));
      if (search && st.search.per_instance) {
        for (const auto& n : st.search.parameters) {
          const auto it = c.best.find(n);
          const Stats s = it == c.best.end() ? ComputeStats({}) : it->second;
          line += ',' + std::to_string(s.count) + ',' + Num(s.min) + ',' + Num(s.q1) + ',' + Num(s.median) + ',' +
                  Num(s.q3) + ',' + Num(s.max);
        }
      }
      text += line + '\n';
    }
    io::WriteFileText(path_of("candidates.csv"), text);
    written.push_back(path_of("candidates.csv"));
  }

  // searches.csv
  if (search) {
    std::vector<std::string> h = {"candidate", "instance"};
    for (const auto& p : st.design) h.push_back(p.name);
    h.insert(h.end(), {"best_cost", "viable", "evaluations", "converged", "message"});
    std::string text = FormatCsvRecord(h);
    for (const auto& s : res.searches) {
      std::vector<std::string> row = {std::to_string(s.candidate),
                                      s.instance < 0 ? "" : std::to_string(s.instance)};
      const auto& design = res.candidates.at(s.candidate).design;
      for (std::size_t k = 0; k < st.design.size(); ++k) {
        const auto it = std::find(st.search.parameters.begin(), st.search.parameters.end(),
                                  st.design[k].name);
        if (it != st.search.parameters.end()) {
          const std::size_t j = static_cast<std::size_t>(it - st.search.parameters.begin());
          row.push_back(j < s.x_best.size() ? FormatExact(s.x_best[j]) : "");
        } else {
          row.push_back(design[k].label);
        }
      }
      row.push_back(Num(s.f_best));
      row.push_back(s.viable ? "1" : "0");
      row.push_back(std::to_string(s.evaluations));
      row.push_back(s.converged ? "1" : "0");
      row.push_back(s.message);
      text += FormatCsvRecord(row);
    }
    io::WriteFileText(path_of("searches.csv"), text);
    written.push_back(path_of("searches.csv"));
  }

  // route.csv
  std::optional<LoadedScenario> base;
  try {
    base = LoadScenario(st.scenario_path);
  } catch (const std::exception&) {
    // The base scenario loaded when the study did; nothing to add here.
  }
  if (base && (base->scenario.mission.waypoints.size() >= 2 ||
               !base->scenario.mission.route_elements.empty())) {
    // The same file as a run's: arcs drawn, not just their waypoints. A
    // write that fails is an error, as for every other output.
    WriteRouteCsv(path_of("route.csv"), ScenarioRoute(base->scenario));
    written.push_back(path_of("route.csv"));
  }

  // Tables.
  std::vector<std::string> table_files;
  for (const auto& t : study.tables) {
    const auto rows = ViableTable(st, res, t);
    std::string text;
    if (t.speed_schedule) {
      text = "# The largest viable " + t.y + " for each " + t.x + " from study " + st.name +
             ":\n# the value at which it and every smaller one is viable";
      std::string cons;
      for (const auto& c : st.criterion.constraints) cons += (cons.empty() ? "" : ", ") + c.Describe();
      text += cons.empty() ? ".\n" : " (" + cons + " in every test condition).\n";
      text += "# Use it as controller.speed_schedule of the scenario.\n";
      text += "parameter: " + t.x + "\ntable:\n";
      if (rows.empty()) text += "  []\n";
      for (const auto& [x, y] : rows) {
        text += "  - [" + FormatExact(x) + ", " + FormatExact(y) + "]\n";
      }
    } else {
      text = t.x + "," + t.y + "\n";
      for (const auto& [x, y] : rows) text += FormatExact(x) + "," + FormatExact(y) + "\n";
    }
    io::WriteFileText(path_of(t.file), text);
    written.push_back(path_of(t.file));
    table_files.push_back(t.file);
  }

  // summary.json
  {
    io::Json j = io::Json::object();
    j["study"] = st.name;
    j["study_file"] = study.study_path;
    j["scenario"] = st.scenario_path;
    j["seed"] = st.seed;
    j["method"] = SearchMethodName(st.search.method);
    io::Json design = io::Json::array();
    for (const auto& p : st.design) {
      io::Json e = io::Json::object();
      e["name"] = p.name;
      e["kind"] = p.kind == ParameterKind::kRange    ? "range"
                  : p.kind == ParameterKind::kValues ? "values"
                                                     : "alternatives";
      e["numeric"] = p.IsNumeric();
      design.push_back(std::move(e));
    }
    j["design_parameters"] = std::move(design);
    io::Json tests = io::Json::array();
    for (const auto& p : st.test_set.parameters) tests.push_back(p.name);
    j["test_parameters"] = std::move(tests);
    j["test_instances"] = st.test_set.size();
    j["metrics"] = st.metrics;
    io::Json criterion = io::Json::object();
    criterion["cost"] = st.criterion.cost->Describe();
    criterion["over_test_set"] = AggregateName(st.criterion.over_test_set);
    io::Json constraints = io::Json::array();
    for (const auto& c : st.criterion.constraints) constraints.push_back(c.Describe());
    criterion["constraints"] = std::move(constraints);
    j["criterion"] = std::move(criterion);
    j["runs"] = res.runs.size();
    j["failed"] = res.failed;
    j["candidates"] = res.candidates.size();
    j["viable"] = res.viable;
    j["best_candidate"] = res.best ? io::Json(*res.best) : io::Json(nullptr);
    if (res.best) {
      const auto& c = res.candidates.at(*res.best);
      io::Json best = io::Json::object();
      best["cost"] = JsonNum(c.cost);
      // A numeric design value is a number; a word or an alternative, its
      // label.
      io::Json values = io::Json::object();
      for (std::size_t k = 0; k < st.design.size(); ++k) {
        const ParameterValue& v = c.design[k];
        values[st.design[k].name] = v.numeric ? JsonNum(v.number) : io::Json(v.label);
      }
      best["design"] = std::move(values);
      j["best"] = std::move(best);
    }
    j["search_parameter"] = search ? io::Json(st.search.parameters[0]) : io::Json(nullptr);
    if (search) {
      io::Json e = io::Json::object();
      e["per"] = st.search.per_instance ? "instance" : "candidate";
      e["searches"] = res.searches.size();
      j["search"] = std::move(e);
    }
    std::vector<std::string> map = study.map_parameters;
    if (map.empty()) {
      for (const auto& p : st.design) {
        if (p.IsNumeric() && map.size() < 2) map.push_back(p.name);
      }
      if (map.size() < 2) map.clear();
    }
    if (!map.empty()) j["map_parameters"] = io::Json::array({map[0], map[1]});
    j["plot_metrics"] = study.plot_metrics;
    j["tables"] = table_files;
    io::WriteFileText(path_of("summary.json"), io::DumpJson(j));
    written.push_back(path_of("summary.json"));
  }
  return written;
}

std::string StudyBriefReport(const LoadedStudy& study, const StudyResult& res) {
  const Study& st = study.study;
  std::ostringstream o;
  o << "study " << st.name << " (" << SearchMethodName(st.search.method) << "): "
    << res.runs.size() << " runs (" << res.executed << " run now, " << res.resumed
    << " resumed"
    << (res.cached > res.resumed
            ? ", " + std::to_string(res.cached - res.resumed) + " repeated"
            : std::string())
    << "), " << res.failed << " failed; " << res.candidates.size() << " candidates, "
    << res.viable << " viable\n";
  if (res.best) {
    const auto& c = res.candidates.at(*res.best);
    o << "best: candidate " << c.index;
    for (std::size_t k = 0; k < st.design.size(); ++k) {
      o << (k ? ", " : " (") << st.design[k].name << " = "
        << (c.design[k].label.empty() ? "per instance" : c.design[k].label);
    }
    o << ") cost " << Num(c.cost) << "\n";
  } else {
    o << "no viable candidate\n";
  }
  for (const auto& t : study.tables) {
    const auto rows = ViableTable(st, res, t);
    o << t.file << ": largest viable " << t.y << " per " << t.x << ":";
    if (rows.empty()) o << " none";
    for (const auto& [x, y] : rows) o << " " << FormatExact(x) << "->" << FormatExact(y);
    o << "\n";
  }
  return o.str();
}

}  // namespace furrow
