// Study runs on scenarios, the run journal and the study directory's files.

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "furrow/core/error.h"
#include "furrow/io/study_io.h"
#include "json_text.h"

namespace furrow {
namespace {

namespace fs = std::filesystem;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string Num(double v) { return std::isfinite(v) ? FormatExact(v) : std::string(); }

std::string JsonNum(double v) { return std::isfinite(v) ? FormatExact(v) : "null"; }

std::string JsonStr(const std::string& s) { return io::JsonQuote(s); }

// A CSV cell: quoted when it holds a comma, quote or line break.
std::string Cell(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string o = "\"";
  for (char c : s) {
    if (c == '"') o += '"';
    o += c;
  }
  return o + "\"";
}

std::string Row(const std::vector<std::string>& cells) {
  std::string s;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (i > 0) s += ',';
    s += Cell(cells[i]);
  }
  return s + '\n';
}

// Parses CSV text into records. `complete` receives the byte offset after
// the last complete record (one ending in a line break outside quotes);
// `lines`, if given, the 1-based line on which each record starts.
std::vector<std::vector<std::string>> ParseCsv(const std::string& text,
                                               std::size_t* complete,
                                               std::vector<int>* lines = nullptr) {
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> row;
  std::string cell;
  bool quoted = false, in_quotes = false, any = false;
  int line = 1, row_line = 1;
  *complete = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_quotes) {
      if (c == '\n') ++line;
      if (c == '"') {
        if (i + 1 < text.size() && text[i + 1] == '"') {
          cell += '"';
          ++i;
        } else {
          in_quotes = false;
        }
      } else {
        cell += c;
      }
      continue;
    }
    if (c == '"' && cell.empty() && !quoted) {
      in_quotes = quoted = any = true;
    } else if (c == ',') {
      row.push_back(cell);
      cell.clear();
      quoted = false;
      any = true;
    } else if (c == '\n' || c == '\r') {
      if (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
      if (any || !cell.empty()) {
        row.push_back(cell);
        rows.push_back(row);
        if (lines != nullptr) lines->push_back(row_line);
      }
      row.clear();
      cell.clear();
      quoted = any = false;
      *complete = i + 1;
      row_line = ++line;
    } else {
      cell += c;
      any = true;
    }
  }
  return rows;
}

std::string ReadAll(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream os;
  os << f.rdbuf();
  return os.str();
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream is(text);
  for (std::string l; std::getline(is, l);) out.push_back(l);
  return out;
}

double ParseCellNumber(const std::string& s) {
  if (s.empty()) return kNaN;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  return end != nullptr && *end == '\0' ? v : kNaN;
}

std::vector<std::string> TestLabels(const Study& st, std::size_t instance) {
  std::vector<std::string> out;
  const auto& inst = st.test_set.instances.at(instance);
  for (std::size_t k = 0; k < st.test_set.parameters.size(); ++k) {
    out.push_back(st.test_set.parameters[k].values.at(inst.at(k)).label);
  }
  return out;
}

std::vector<std::string> RunRow(const LoadedStudy& study, const RunRecord& r) {
  const Study& st = study.study;
  std::vector<std::string> c = {std::to_string(r.request.run_id),
                                std::to_string(r.request.candidate),
                                std::to_string(r.request.instance),
                                std::to_string(r.request.evaluation)};
  for (const auto& v : r.request.design) c.push_back(v.label);
  for (const auto& l : TestLabels(st, r.request.instance)) c.push_back(l);
  c.push_back(std::to_string(r.request.seed));
  c.push_back(r.outcome.status);
  c.push_back(r.outcome.message);
  for (const auto& m : st.metrics) {
    const auto it = r.outcome.metrics.find(m);
    c.push_back(it == r.outcome.metrics.end() ? "" : Num(it->second));
  }
  c.push_back(Num(r.cost));
  c.push_back(r.viable ? "1" : "0");
  char wall[32];
  std::snprintf(wall, sizeof(wall), "%.6f", r.outcome.wall_time_s);
  c.push_back(wall);
  return c;
}

std::string PathRows(long run_id, const std::vector<std::pair<double, double>>& path) {
  std::string s;
  const std::string id = std::to_string(run_id);
  for (const auto& [x, y] : path) s += id + ',' + FormatExact(x) + ',' + FormatExact(y) + '\n';
  return s;
}

void WriteText(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw std::runtime_error("cannot open '" + tmp + "' for writing");
    f << text;
    f.close();
    if (!f) throw std::runtime_error("failed writing '" + tmp + "'");
  }
  fs::rename(tmp, path);
}

// What a journal's runs depend on, beyond their keys: the scenario, the
// fixed settings and the settings behind every design and test label.
std::string FileHash(const std::string& path) {
  // FNV-1a 64 of the bytes: enough to notice an edited input file.
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : ReadAll(path)) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char b[24];
  std::snprintf(b, sizeof(b), "%016llx", static_cast<unsigned long long>(h));
  return b;
}

std::string Fingerprint(const Study& st) {
  std::string f = "scenario " + st.scenario_path + "\n";
  // The contents of the base scenario and every file it reads, so that a
  // resumed study notices an edited input.
  try {
    const LoadedScenario base = LoadScenario(st.scenario_path);
    for (const std::string& file :
         {base.scenario_path, base.vehicle_path, base.urdf_path, base.commands_path,
          base.recorded_path_file}) {
      if (!file.empty()) f += "file " + file + " " + FileHash(file) + "\n";
    }
  } catch (const std::exception&) {
    f += "file " + st.scenario_path + " unreadable\n";
  }
  auto settings = [&f](const std::vector<ParameterSetting>& v) {
    for (const auto& s : v) f += "  " + s.path + " = " + s.yaml + "\n";
  };
  f += "set\n";
  settings(st.fixed);
  for (const auto& p : st.design) {
    f += "design " + p.name + "\n";
    if (p.kind == ParameterKind::kRange && p.values.size() > 1000) {
      // A long range is its bounds and step (its values follow from them),
      // not up to 1e7 lines.
      f += " range " + FormatExact(p.range.min) + " " + FormatExact(p.range.max) + " " +
           FormatExact(p.range.step) + "\n";
    } else {
      for (const auto& v : p.values) {
        f += " " + v.label + "\n";
        settings(v.settings);
      }
    }
    for (const auto& path : p.paths) f += " path " + path + "\n";
  }
  for (const auto& p : st.test_set.parameters) {
    f += "test " + p.name + "\n";
    for (const auto& v : p.values) {
      f += " " + v.label + "\n";
      settings(v.settings);
    }
  }
  return f;
}

}  // namespace

const std::vector<std::string>& StudyMetricNames() {
  static const std::vector<std::string> kNames = {
      "route_complete", "end_time_s", "distance_m", "route_length_m",
      "xte_mean_m", "xte_rms_m", "xte_max_m",
      "loc_error_mean_m", "loc_error_rms_m", "loc_error_max_m",
      "b_tot", "b_suc", "success_rate", "feeding_cost", "landed_kg", "max_placement_error_m",
      "collisions", "tag_spacing_m", "row_length_m",
      "radius_rms_error_m", "radius_final_error_m",
      "coverage_worked_m2", "coverage_missed_m2", "coverage_overlapped_m2",
      "warnings", "final_payload_kg", "integrator_steps"};
  return kNames;
}

MetricMap ScenarioMetrics(const LoadedScenario& ls, const ScenarioResult& r) {
  MetricMap m;
  for (const auto& n : StudyMetricNames()) m[n] = kNaN;
  m["end_time_s"] = ToSeconds(r.run.end_time_ns);
  m["distance_m"] = r.distance_m;
  m["integrator_steps"] = static_cast<double>(r.run.integrator.steps);
  m["warnings"] = static_cast<double>(r.warnings.size());
  if (!r.trace.empty()) m["final_payload_kg"] = r.trace.back().payload_kg;
  if (r.has_route) {
    m["route_complete"] = r.route_complete ? 1.0 : 0.0;
    m["route_length_m"] = r.route_length_m;
    if (r.xte.samples > 0) {
      m["xte_mean_m"] = r.xte.mean_m();
      m["xte_rms_m"] = r.xte.rms_m();
      m["xte_max_m"] = r.xte.max_abs_m;
    }
  }
  if (r.has_localization) {
    m["loc_error_mean_m"] = r.localization.mean_m;
    m["loc_error_rms_m"] = r.localization.rms_m;
    m["loc_error_max_m"] = r.localization.max_m;
  }
  if (r.has_feeding) {
    const auto& f = r.feeding;
    m["b_tot"] = f.b_tot;
    m["b_suc"] = f.b_suc;
    if (f.b_tot > 0) m["success_rate"] = static_cast<double>(f.b_suc) / f.b_tot;
    m["feeding_cost"] = f.cost;
    m["landed_kg"] = f.landed_kg;
    m["max_placement_error_m"] = f.max_placement_error_m;
    m["collisions"] = f.collisions;
  }
  const World& w = ls.scenario.world;
  if (!w.cages.empty()) {
    m["row_length_m"] = w.cages.back().end_m - w.cages.front().start_m;
    if (w.tag_spacing_m > 0.0) m["tag_spacing_m"] = w.tag_spacing_m;
  }
  if (r.has_wheel_radius) {
    m["radius_rms_error_m"] = r.wheel_radius.rms_error_m;
    m["radius_final_error_m"] = r.wheel_radius.final_used_m - r.wheel_radius.final_true_m;
  }
  if (r.has_coverage) {
    m["coverage_worked_m2"] = r.coverage.worked_area_m2;
    m["coverage_missed_m2"] = r.coverage.missed_area_m2;
    m["coverage_overlapped_m2"] = r.coverage.overlapped_area_m2;
  }
  return m;
}

RunOutcome RunStudyScenario(const LoadedStudy& study, const RunRequest& req) {
  RunOutcome out;
  std::vector<ScenarioOverride> ov;
  ov.reserve(req.settings.size());
  for (const auto& s : req.settings) ov.push_back({s.path, s.yaml, s.origin});
  LoadedScenario ls;
  try {
    ls = LoadScenario(study.study.scenario_path, ov);
    CheckScenario(ls.scenario);
  } catch (const std::exception& e) {
    out.status = "load_error";
    out.message = e.what();
    return out;
  }
  ScenarioResult r;
  try {
    r = RunScenario(ls.scenario);
  } catch (const std::exception& e) {
    out.status = "load_error";
    out.message = e.what();
    return out;
  }
  out.status = r.run.ok() ? "ok" : "failed";
  out.message = r.run.message;
  out.metrics = ScenarioMetrics(ls, r);
  if (study.path_spacing_m > 0.0 && !r.trace.empty()) {
    const double d2 = study.path_spacing_m * study.path_spacing_m;
    double lx = r.trace.front().x_m, ly = r.trace.front().y_m;
    out.path.emplace_back(lx, ly);
    for (std::size_t i = 1; i < r.trace.size(); ++i) {
      const auto& t = r.trace[i];
      const bool last = i + 1 == r.trace.size();
      if (last || (t.x_m - lx) * (t.x_m - lx) + (t.y_m - ly) * (t.y_m - ly) >= d2) {
        out.path.emplace_back(t.x_m, t.y_m);
        lx = t.x_m;
        ly = t.y_m;
      }
    }
  }
  return out;
}

std::vector<std::string> RunsCsvColumns(const LoadedStudy& study) {
  const Study& st = study.study;
  std::vector<std::string> c = {"run_id", "candidate", "instance", "evaluation"};
  for (const auto& p : st.design) c.push_back(p.name);
  for (const auto& p : st.test_set.parameters) c.push_back(p.name);
  c.insert(c.end(), {"seed", "status", "message"});
  for (const auto& m : st.metrics) c.push_back(m);
  c.insert(c.end(), {"cost", "viable", "wall_time_s"});
  return c;
}

StudyJournal::StudyJournal(const LoadedStudy& study, const std::string& dir, bool resume)
    : study_(study), dir_(dir) {
  const Study& st = study.study;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) {
    throw InputError(SourceLocation{dir, 0, 0}, "",
                     "cannot create the study directory: " + ec.message());
  }
  const std::string runs_path = (fs::path(dir) / "runs.csv").string();
  const std::string paths_path = (fs::path(dir) / "paths.csv").string();
  const std::vector<std::string> header = RunsCsvColumns(study);
  const bool exists = fs::exists(runs_path);
  if (exists && !resume) {
    throw InputError(SourceLocation{runs_path, 0, 0}, "",
                     "a study has already run here; pass --resume to continue it, or "
                     "choose another --out directory (nothing is overwritten)");
  }
  const std::string fp_path = (fs::path(dir) / "study_fingerprint.txt").string();
  const std::string fp = Fingerprint(st);
  if (exists && fs::exists(fp_path)) {
    const std::string old = ReadAll(fp_path);
    if (old != fp) {
      const auto a = Lines(old), b = Lines(fp);
      std::size_t i = 0;
      while (i < a.size() && i < b.size() && a[i] == b[i]) ++i;
      throw InputError(
          SourceLocation{fp_path, static_cast<int>(i + 1), 1}, "",
          "the study's scenario, 'set' fields, parameters or test set changed since its "
          "runs were journalled (was '" + (i < a.size() ? a[i] : "") + "', now '" +
              (i < b.size() ? b[i] : "") + "'); resume only an unchanged study, or use "
              "another --out directory");
    }
  }
  if (!exists) WriteText(fp_path, fp);
  std::map<long, std::string> key_of_run;
  if (exists) {
    const std::string text = ReadAll(runs_path);
    std::size_t complete = 0;
    std::vector<int> row_lines;
    const auto rows = ParseCsv(text, &complete, &row_lines);
    if (rows.empty() || rows[0] != header) {
      std::string found = rows.empty() ? "no header" : "";
      if (!rows.empty()) {
        for (const auto& h : rows[0]) found += (found.empty() ? "" : ",") + h;
      }
      std::string want;
      for (const auto& h : header) want += (want.empty() ? "" : ",") + h;
      throw InputError(SourceLocation{runs_path, 1, 1}, "",
                       "was written by a different study: columns are '" + found +
                           "'; this study writes '" + want +
                           "' (use another --out directory)");
    }
    const std::size_t nd = st.design.size(), nt = st.test_set.parameters.size();
    // A journal row that is complete but unreadable was not written by a
    // study: name it rather than fail with a bare "stoull".
    auto integer = [&](const std::string& cell, std::size_t row, const char* column) {
      std::size_t used = 0;
      unsigned long long v = 0;
      try {
        if (!cell.empty() && cell[0] != '-') v = std::stoull(cell, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != cell.size()) {
        throw InputError(SourceLocation{runs_path, row_lines[row], 1}, column,
                         "value '" + cell + "' is not an integer >= 0; this runs.csv was "
                         "edited or damaged (use another --out directory, or remove the row)");
      }
      return v;
    };
    for (std::size_t i = 1; i < rows.size(); ++i) {
      const auto& r = rows[i];
      if (r.size() != header.size()) continue;  // a torn row: run it again
      std::vector<std::string> dl(r.begin() + 4, r.begin() + 4 + static_cast<long>(nd));
      std::vector<std::string> tl(r.begin() + 4 + static_cast<long>(nd),
                                  r.begin() + 4 + static_cast<long>(nd + nt));
      std::size_t k = 4 + nd + nt;
      const long run_id = static_cast<long>(integer(r[0], i, "run_id"));
      const std::uint64_t seed = integer(r[k++], i, "seed");
      RunOutcome o;
      o.status = r[k++];
      o.message = r[k++];
      for (const auto& m : st.metrics) {
        const double v = ParseCellNumber(r[k++]);
        o.metrics[m] = v;
      }
      k += 2;  // cost and viable are recomputed
      o.wall_time_s = ParseCellNumber(r[k]);
      const std::string key = RunKey(dl, tl, seed);
      key_of_run[run_id] = key;
      cache_[key] = std::move(o);
    }
    // Drop a torn last line so that appending continues cleanly.
    if (complete < text.size()) fs::resize_file(runs_path, complete);
    // Keep the paths of journalled runs only. A run's path is written before
    // its row, so a study killed in between leaves an orphan path; were it
    // kept, the run's re-run could append its path right after it and the
    // two would read back as one path with every point twice.
    const std::vector<std::string> path_header = {"run_id", "x_m", "y_m"};
    std::string kept = Row(path_header);
    bool rewrite = true;  // a missing file gets its header
    if (fs::exists(paths_path)) {
      const std::string ptext = ReadAll(paths_path);
      std::size_t pcomplete = 0;
      std::vector<int> plines;
      const auto prow = ParseCsv(ptext, &pcomplete, &plines);
      const bool has_header = !prow.empty() && prow[0] == path_header;
      rewrite = !has_header;
      long prev = -1;
      std::set<long> seen;
      std::map<long, std::vector<std::pair<double, double>>> paths;
      for (std::size_t i = has_header ? 1 : 0; i < prow.size(); ++i) {
        const auto& pr = prow[i];
        char* end = nullptr;
        const long id = pr.size() == 3 && !pr[0].empty() ? std::strtol(pr[0].c_str(), &end, 10) : -1;
        if (end == nullptr || *end != '\0' || id < 0) {
          throw InputError(SourceLocation{paths_path, plines[i], 1}, "run_id",
                           "expected run_id,x_m,y_m with an integer run_id; this paths.csv "
                           "was edited or damaged (use another --out directory, or remove "
                           "the row)");
        }
        if (key_of_run.count(id) == 0) {  // an orphan: its run is not journalled
          rewrite = true;
          continue;
        }
        if (id != prev && seen.count(id)) paths[id].clear();  // a re-run: keep the last
        seen.insert(id);
        prev = id;
        paths[id].emplace_back(ParseCellNumber(pr[1]), ParseCellNumber(pr[2]));
        kept += Row(pr);
      }
      for (auto& [id, p] : paths) cache_[key_of_run.at(id)].path = std::move(p);
      if (!rewrite && pcomplete < ptext.size()) fs::resize_file(paths_path, pcomplete);
    }
    if (rewrite) WriteText(paths_path, kept);
  }
  runs_ = std::fopen(runs_path.c_str(), "ab");
  paths_ = std::fopen(paths_path.c_str(), "ab");
  if (runs_ == nullptr || paths_ == nullptr) {
    throw InputError(SourceLocation{runs_path, 0, 0}, "",
                     std::string("cannot open for appending: ") + std::strerror(errno));
  }
  if (!exists) {
    const std::string h = Row(header);
    std::fwrite(h.data(), 1, h.size(), runs_);
    const std::string ph = "run_id,x_m,y_m\n";
    std::fwrite(ph.data(), 1, ph.size(), paths_);
    std::fflush(runs_);
    std::fflush(paths_);
  }
}

StudyJournal::~StudyJournal() { Close(); }

void StudyJournal::Close() {
  if (runs_ != nullptr) std::fclose(runs_);
  if (paths_ != nullptr) std::fclose(paths_);
  runs_ = paths_ = nullptr;
}

void StudyJournal::OnRun(const RunRecord& r) {
  if (r.cached || runs_ == nullptr) return;  // already in the journal
  // The path first: a run whose row is in runs.csv has its whole path.
  const std::string p = PathRows(r.request.run_id, r.outcome.path);
  std::fwrite(p.data(), 1, p.size(), paths_);
  std::fflush(paths_);
  const std::string row = Row(RunRow(study_, r));
  std::fwrite(row.data(), 1, row.size(), runs_);
  std::fflush(runs_);
}

namespace {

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
    std::string runs = Row(RunsCsvColumns(study));
    std::string paths = "run_id,x_m,y_m\n";
    for (const auto& r : res.runs) {
      runs += Row(RunRow(study, r));
      paths += PathRows(r.request.run_id, r.outcome.path);
    }
    WriteText(path_of("runs.csv"), runs);
    WriteText(path_of("paths.csv"), paths);
    written.push_back(path_of("runs.csv"));
    written.push_back(path_of("paths.csv"));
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
    std::string text = Row(h);
    for (const auto& c : res.candidates) {
      std::vector<std::string> row = {std::to_string(c.index)};
      for (const auto& v : c.design) row.push_back(v.label);
      row.push_back(std::to_string(c.runs));
      row.push_back(std::to_string(c.failed));
      row.push_back(c.viable ? "1" : "0");
      row.push_back(c.rank > 0 ? std::to_string(c.rank) : "");
      row.push_back(Num(c.cost));
      std::string line = Row(row);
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
    WriteText(path_of("candidates.csv"), text);
    written.push_back(path_of("candidates.csv"));
  }

  // searches.csv
  if (search) {
    std::vector<std::string> h = {"candidate", "instance"};
    for (const auto& p : st.design) h.push_back(p.name);
    h.insert(h.end(), {"best_cost", "viable", "evaluations", "converged", "message"});
    std::string text = Row(h);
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
      text += Row(row);
    }
    WriteText(path_of("searches.csv"), text);
    written.push_back(path_of("searches.csv"));
  }

  // route.csv
  try {
    const LoadedScenario base = LoadScenario(st.scenario_path);
    if (base.scenario.mission.waypoints.size() >= 2) {
      std::string text = "x_m,y_m\n";
      for (const auto& p : base.scenario.mission.waypoints) {
        text += FormatExact(p.x()) + ',' + FormatExact(p.y()) + '\n';
      }
      WriteText(path_of("route.csv"), text);
      written.push_back(path_of("route.csv"));
    }
  } catch (const std::exception&) {
    // The base scenario loaded when the study did; nothing to add here.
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
    WriteText(path_of(t.file), text);
    written.push_back(path_of(t.file));
    table_files.push_back(t.file);
  }

  // summary.json
  {
    std::ostringstream j;
    j << "{\n";
    j << "  \"study\": " << JsonStr(st.name) << ",\n";
    j << "  \"study_file\": " << JsonStr(study.study_path) << ",\n";
    j << "  \"scenario\": " << JsonStr(st.scenario_path) << ",\n";
    j << "  \"seed\": " << st.seed << ",\n";
    j << "  \"method\": " << JsonStr(SearchMethodName(st.search.method)) << ",\n";
    j << "  \"design_parameters\": [";
    for (std::size_t i = 0; i < st.design.size(); ++i) {
      const auto& p = st.design[i];
      const char* kind = p.kind == ParameterKind::kRange    ? "range"
                         : p.kind == ParameterKind::kValues ? "values"
                                                            : "alternatives";
      j << (i ? ", " : "") << "{\"name\": " << JsonStr(p.name) << ", \"kind\": \"" << kind
        << "\", \"numeric\": " << (p.IsNumeric() ? "true" : "false") << "}";
    }
    j << "],\n  \"test_parameters\": [";
    for (std::size_t i = 0; i < st.test_set.parameters.size(); ++i) {
      j << (i ? ", " : "") << JsonStr(st.test_set.parameters[i].name);
    }
    j << "],\n  \"test_instances\": " << st.test_set.size() << ",\n";
    j << "  \"metrics\": [";
    for (std::size_t i = 0; i < st.metrics.size(); ++i) j << (i ? ", " : "") << JsonStr(st.metrics[i]);
    j << "],\n  \"criterion\": {\"cost\": " << JsonStr(st.criterion.cost->Describe())
      << ", \"over_test_set\": " << JsonStr(AggregateName(st.criterion.over_test_set))
      << ", \"constraints\": [";
    for (std::size_t i = 0; i < st.criterion.constraints.size(); ++i) {
      j << (i ? ", " : "") << JsonStr(st.criterion.constraints[i].Describe());
    }
    j << "]},\n";
    j << "  \"runs\": " << res.runs.size() << ",\n";
    j << "  \"failed\": " << res.failed << ",\n";
    j << "  \"candidates\": " << res.candidates.size() << ",\n";
    j << "  \"viable\": " << res.viable << ",\n";
    j << "  \"best_candidate\": " << (res.best ? std::to_string(*res.best) : "null") << ",\n";
    if (res.best) {
      const auto& c = res.candidates.at(*res.best);
      j << "  \"best\": {\"cost\": " << JsonNum(c.cost) << ", \"design\": {";
      for (std::size_t k = 0; k < st.design.size(); ++k) {
        j << (k ? ", " : "") << JsonStr(st.design[k].name) << ": " << JsonStr(c.design[k].label);
      }
      j << "}},\n";
    }
    j << "  \"search_parameter\": "
      << (search ? JsonStr(st.search.parameters[0]) : std::string("null")) << ",\n";
    if (search) {
      j << "  \"search\": {\"per\": \"" << (st.search.per_instance ? "instance" : "candidate")
        << "\", \"searches\": " << res.searches.size() << "},\n";
    }
    std::vector<std::string> map = study.map_parameters;
    if (map.empty()) {
      for (const auto& p : st.design) {
        if (p.IsNumeric() && map.size() < 2) map.push_back(p.name);
      }
      if (map.size() < 2) map.clear();
    }
    if (!map.empty()) {
      j << "  \"map_parameters\": [" << JsonStr(map[0]) << ", " << JsonStr(map[1]) << "],\n";
    }
    j << "  \"plot_metrics\": [";
    for (std::size_t i = 0; i < study.plot_metrics.size(); ++i) {
      j << (i ? ", " : "") << JsonStr(study.plot_metrics[i]);
    }
    j << "],\n  \"tables\": [";
    for (std::size_t i = 0; i < table_files.size(); ++i) j << (i ? ", " : "") << JsonStr(table_files[i]);
    j << "]\n}\n";
    WriteText(path_of("summary.json"), j.str());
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
