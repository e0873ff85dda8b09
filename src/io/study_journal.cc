// The study journal: runs.csv, paths.csv and study_fingerprint.txt written
// as runs finish, and read back to resume.

#include "furrow/io/study_journal.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <set>
#include <sstream>

#include "furrow/core/error.h"
#include "furrow/io/csv_table.h"
#include "furrow/io/scenario_loader.h"
#include "study_files.h"

namespace furrow {
namespace {

namespace fs = std::filesystem;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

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
    c.push_back(it == r.outcome.metrics.end() ? "" : io::StudyNumber(it->second));
  }
  c.push_back(io::StudyNumber(r.cost));
  c.push_back(r.viable ? "1" : "0");
  char wall[32];
  std::snprintf(wall, sizeof(wall), "%.6f", r.outcome.wall_time_s);
  c.push_back(wall);
  return c;
}

// What a journal's runs depend on, beyond their keys: the scenario, the
// fixed settings and the settings behind every design and test label.
std::string FileHash(const std::string& path) {
  // FNV-1a 64 of the bytes: enough to notice an edited input file.
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : io::ReadFileText(path)) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char b[24];
  std::snprintf(b, sizeof(b), "%016llx", static_cast<unsigned long long>(h));
  return b;
}

}  // namespace

std::string StudyFingerprint(const Study& st) {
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
    if (p.kind == ParameterKind::kRange && p.GridSize() > 1000) {
      // A long range is its bounds and step (its values follow from them),
      // not millions of lines.
      f += " range " + FormatExact(p.range.min) + " " + FormatExact(p.range.max) + " " +
           FormatExact(p.range.step) + "\n";
    } else {
      for (std::size_t i = 0; i < p.GridSize(); ++i) {
        const ParameterValue v = p.GridValue(i);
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

std::string DescribeFingerprintDifference(const std::string& reference,
                                          const std::string& here) {
  if (reference == here) return "";
  const auto a = Lines(reference), b = Lines(here);
  std::size_t i = 0;
  while (i < a.size() && i < b.size() && a[i] == b[i]) ++i;
  const std::string ref = i < a.size() ? a[i] : "", own = i < b.size() ? b[i] : "";
  // "file PATH HASH" on both sides: the same file with other contents.
  auto split = [](const std::string& line, std::string* path, std::string* hash) {
    if (line.rfind("file ", 0) != 0) return false;
    const auto sp = line.rfind(' ');
    if (sp <= 5) return false;
    *path = line.substr(5, sp - 5);
    *hash = line.substr(sp + 1);
    return true;
  };
  std::string pa, ha, pb, hb;
  if (split(ref, &pa, &ha) && split(own, &pb, &hb) && pa == pb) {
    return "file '" + pa + "' has content hash " + hb + " here but " + ha + " on rank 0";
  }
  return "line " + std::to_string(i + 1) + " of the study's fingerprint is '" + own +
         "' here but '" + ref + "' on rank 0";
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
  // A directory this process cannot write in (a read-only mount, another
  // user's): bad input, named before any file is made.
  if (::access(dir.c_str(), W_OK | X_OK) != 0) {
    const int err = errno;
    throw InputError(SourceLocation{dir, 0, 0}, "",
                     std::string("the study directory is not writable: ") + std::strerror(err));
  }
  runs_path_ = (fs::path(dir) / "runs.csv").string();
  paths_path_ = (fs::path(dir) / "paths.csv").string();
  const std::string& runs_path = runs_path_;
  const std::string& paths_path = paths_path_;
  const std::vector<std::string> header = RunsCsvColumns(study);
  const bool exists = fs::exists(runs_path);
  if (exists && !resume) {
    throw InputError(SourceLocation{runs_path, 0, 0}, "",
                     "a study has already run here; pass --resume to continue it, or "
                     "choose another --out directory (nothing is overwritten)");
  }
  const std::string fp_path = (fs::path(dir) / "study_fingerprint.txt").string();
  const std::string fp = StudyFingerprint(st);
  if (exists && fs::exists(fp_path)) {
    const std::string old = io::ReadFileText(fp_path);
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
  // Rewrites a file whole; a failure is the journal's (nothing has run).
  auto write_whole = [](const std::string& path, const std::string& text) {
    try {
      io::WriteFileText(path, text);
    } catch (const std::exception& e) {
      throw JournalError(e.what());
    }
  };
  auto cut = [](const std::string& path, std::size_t size) {
    std::error_code cut_ec;
    fs::resize_file(path, size, cut_ec);
    if (cut_ec) {
      throw JournalError("cannot cut the torn last line of '" + path + "': " + cut_ec.message());
    }
  };
  const std::string path_header_text = "run_id,x_m,y_m\n";
  if (!exists) {
    // Fingerprint, then paths.csv, then runs.csv, each whole: runs.csv (what
    // makes DIR "a study that has run") appears last, with its header.
    write_whole(fp_path, fp);
    write_whole(paths_path, path_header_text);
    write_whole(runs_path, FormatCsvRecord(header));
  }
  std::map<long, std::string> key_of_run;
  if (exists) {
    const std::string text = io::ReadFileText(runs_path);
    const CsvRecords records = ParseCsvRecords(text);
    const std::size_t complete = records.complete_bytes;
    const std::vector<int>& row_lines = records.lines;
    const auto& rows = records.rows;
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
    if (complete < text.size()) cut(runs_path, complete);
    // Keep the paths of journalled runs only. A run's path is written before
    // its row, so a study killed in between leaves an orphan path; were it
    // kept, the run's re-run could append its path right after it and the
    // two would read back as one path with every point twice.
    const std::vector<std::string> path_header = {"run_id", "x_m", "y_m"};
    std::string kept = FormatCsvRecord(path_header);
    bool rewrite = true;  // a missing file gets its header
    if (fs::exists(paths_path)) {
      const std::string ptext = io::ReadFileText(paths_path);
      const CsvRecords precords = ParseCsvRecords(ptext);
      const std::size_t pcomplete = precords.complete_bytes;
      const std::vector<int>& plines = precords.lines;
      const auto& prow = precords.rows;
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
        kept += FormatCsvRecord(pr);
      }
      for (auto& [id, p] : paths) cache_[key_of_run.at(id)].path = std::move(p);
      if (!rewrite && pcomplete < ptext.size()) cut(paths_path, pcomplete);
    }
    if (rewrite) write_whole(paths_path, kept);
  }
  auto open_append = [](const std::string& path, long long* size) {
    const int fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
    struct stat sb {};
    if (fd < 0 || ::fstat(fd, &sb) != 0) {
      const std::string why = std::string("cannot open '") + path + "' for appending: " +
                              std::strerror(errno);
      if (fd >= 0) ::close(fd);
      throw JournalError(why);
    }
    *size = static_cast<long long>(sb.st_size);
    return fd;
  };
  paths_fd_ = open_append(paths_path, &paths_bytes_);
  try {
    runs_fd_ = open_append(runs_path, &runs_bytes_);
  } catch (...) {
    ::close(paths_fd_);
    paths_fd_ = -1;
    throw;
  }
  last_sync_ = std::chrono::steady_clock::now();
}

StudyJournal::~StudyJournal() {
  try {
    Close();
  } catch (const JournalError&) {
    // The caller that wants to know calls Close itself.
  }
}

void StudyJournal::Sync() {
  for (const auto& [fd, path] : {std::pair<int, const std::string*>{paths_fd_, &paths_path_},
                                 std::pair<int, const std::string*>{runs_fd_, &runs_path_}}) {
    if (fd >= 0 && ::fsync(fd) != 0) {
      throw JournalError("cannot sync '" + *path + "' to disk: " + std::strerror(errno));
    }
  }
  last_sync_ = std::chrono::steady_clock::now();
}

void StudyJournal::Close() {
  if (runs_fd_ < 0 && paths_fd_ < 0) return;
  std::string why;
  try {
    Sync();
  } catch (const JournalError& e) {
    why = e.what();
  }
  for (auto [fd, path] : {std::pair<int*, const std::string*>{&paths_fd_, &paths_path_},
                          std::pair<int*, const std::string*>{&runs_fd_, &runs_path_}}) {
    if (*fd >= 0 && ::close(*fd) != 0 && why.empty()) {
      why = "cannot close '" + *path + "': " + std::strerror(errno);
    }
    *fd = -1;
  }
  if (!why.empty()) {
    failed_ = true;
    throw JournalError(why);
  }
}

void StudyJournal::Abandon() {
  // Shrinking needs no space and no file-size allowance: whatever part of
  // the failed run reached the files goes, so they end at a complete run.
  if (paths_fd_ >= 0) {
    if (::ftruncate(paths_fd_, paths_bytes_) == 0) ::fsync(paths_fd_);
    ::close(paths_fd_);
  }
  if (runs_fd_ >= 0) {
    if (::ftruncate(runs_fd_, runs_bytes_) == 0) ::fsync(runs_fd_);
    ::close(runs_fd_);
  }
  paths_fd_ = runs_fd_ = -1;
  failed_ = true;
}

void StudyJournal::OnRun(const RunRecord& r) {
  if (r.cached || runs_fd_ < 0) return;  // already in the journal, or closed
  // The path first: a run whose row is in runs.csv has its whole path.
  const std::string p = PathsCsvRows(r.request.run_id, r.outcome.path);
  if (!io::WriteAll(paths_fd_, p.data(), p.size())) {
    const std::string why = io::CannotWrite(paths_path_);
    Abandon();
    throw JournalError(why);
  }
  const std::string row = RunsCsvRow(study_, r);
  if (!io::WriteAll(runs_fd_, row.data(), row.size())) {
    const std::string why = io::CannotWrite(runs_path_);
    Abandon();
    throw JournalError(why);
  }
  paths_bytes_ += static_cast<long long>(p.size());
  runs_bytes_ += static_cast<long long>(row.size());
  ++appended_;
  const auto now = std::chrono::steady_clock::now();
  if (std::chrono::duration<double>(now - last_sync_).count() >= kJournalSyncInterval_s) {
    try {
      Sync();
    } catch (const JournalError&) {
      Abandon();
      throw;
    }
  }
}

std::string RunsCsvRow(const LoadedStudy& study, const RunRecord& record) {
  return FormatCsvRecord(RunRow(study, record));
}

std::string PathsCsvRows(long run_id, const std::vector<std::pair<double, double>>& path) {
  std::string s;
  const std::string id = std::to_string(run_id);
  for (const auto& [x, y] : path) s += id + ',' + FormatExact(x) + ',' + FormatExact(y) + '\n';
  return s;
}


}  // namespace furrow
