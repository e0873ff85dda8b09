// `furrow study` and `furrow plot`: thin layers over furrow::RunStudy and the
// plotting script.

#include "study_command.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include "furrow/core/error.h"
#include "furrow/dse/task_pool.h"
#include "furrow/io/study_journal.h"
#include "furrow/io/study_loader.h"
#include "furrow/io/study_outputs.h"
#include "furrow/io/study_runner.h"

extern char** environ;

namespace furrow_cli {
namespace {

namespace fs = std::filesystem;

std::string Duration(double s) {
  if (!(s >= 0.0) || s > 1e7) return "?";
  char b[32];
  const long t = static_cast<long>(s + 0.5);
  if (t >= 3600) {
    std::snprintf(b, sizeof(b), "%ldh%02ldm", t / 3600, (t / 60) % 60);
  } else if (t >= 60) {
    std::snprintf(b, sizeof(b), "%ldm%02lds", t / 60, t % 60);
  } else {
    std::snprintf(b, sizeof(b), "%lds", t);
  }
  return b;
}

// Journal plus progress: a bar on a terminal, plain lines otherwise.
class ProgressJournal final : public furrow::RunObserver {
 public:
  ProgressJournal(furrow::StudyJournal* journal, long estimate, bool quiet)
      : journal_(journal),
        estimate_(std::max(1L, estimate)),
        quiet_(quiet),
        tty_(isatty(STDERR_FILENO) != 0),
        start_(std::chrono::steady_clock::now()),
        last_(start_) {}

  void OnRun(const furrow::RunRecord& r) override {
    journal_->OnRun(r);
    ++done_;
    if (!r.outcome.ok()) ++failed_;
    if (r.cached) ++cached_;
    if (r.resumed) ++resumed_;
    if (quiet_) return;
    const auto now = std::chrono::steady_clock::now();
    const double since = std::chrono::duration<double>(now - last_).count();
    const long step = std::max(1L, estimate_ / 20);
    const bool due = tty_ ? since >= 0.2 : (done_ % step == 0 || since >= 10.0);
    if (due) {
      Print(now, false);
      last_ = now;
    }
  }

  void Finish() {
    if (quiet_) return;
    Print(std::chrono::steady_clock::now(), true);
  }

  /// Ends a progress bar's line before an error message.
  void Abort() {
    if (!quiet_ && tty_ && done_ > 0) std::fputc('\n', stderr);
  }

 private:
  void Print(std::chrono::steady_clock::time_point now, bool final) {
    const double el = std::chrono::duration<double>(now - start_).count();
    const long executed = done_ - cached_;
    const double rate = el > 0.0 ? static_cast<double>(executed) / el : 0.0;
    const long total = std::max(estimate_, done_);
    const double left = rate > 0.0 ? static_cast<double>(total - done_) / rate : -1.0;
    char line[256];
    if (tty_) {
      const int width = 30;
      const int fill = static_cast<int>(width * static_cast<double>(done_) / static_cast<double>(total));
      std::string bar(static_cast<std::size_t>(fill), '#');
      bar.resize(width, '.');
      std::snprintf(line, sizeof(line),
                    "\r[%s] %ld/%ld%s runs  %.2f runs/s  %s %s  %ld failed   ",
                    bar.c_str(), done_, total, final ? "" : "~", rate,
                    final ? "took" : "left", final ? Duration(el).c_str() : Duration(left).c_str(),
                    failed_);
      std::fputs(line, stderr);
      if (final) std::fputc('\n', stderr);
    } else {
      std::snprintf(line, sizeof(line),
                    "study: %ld of ~%ld runs done (%ld resumed, %ld failed), %.2f runs/s, %s %s\n",
                    done_, total, resumed_, failed_, rate, final ? "took" : "about",
                    final ? Duration(el).c_str() : (Duration(left) + " left").c_str());
      std::fputs(line, stderr);
    }
    std::fflush(stderr);
  }

  furrow::StudyJournal* journal_;
  long estimate_;
  bool quiet_;
  bool tty_;
  long done_ = 0, failed_ = 0, cached_ = 0, resumed_ = 0;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace

int StudyCommand(const StudyArgs& a) {
  furrow::LoadedStudy study;
  try {
    furrow::StudyLoadOptions load;
    load.max_runs = a.max_runs;
    study = furrow::LoadStudy(a.study, load);
  } catch (const furrow::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitBadInput;
  }
  if (a.jobs < 0) {
    std::fprintf(stderr, "error: --jobs %d: expected >= 1 (or 0 for all cores)\n", a.jobs);
    return kExitBadInput;
  }
  if (a.jobs > furrow::TaskPool::kMaxThreads) {
    std::fprintf(stderr, "error: --jobs %d: expected 1..%d (or 0 for all cores)\n", a.jobs,
                 furrow::TaskPool::kMaxThreads);
    return kExitBadInput;
  }
  const int jobs = a.jobs > 0 ? a.jobs : furrow::TaskPool::DefaultThreads();
  const std::string resume_command =
      "furrow study " + a.study + " --out " + a.out_dir + " --resume";
  std::unique_ptr<furrow::StudyJournal> journal;
  try {
    journal = std::make_unique<furrow::StudyJournal>(study, a.out_dir, a.resume);
  } catch (const furrow::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    // Nothing has run: what is in DIR is what was there (or a journal
    // without runs), and the same command works once the cause is gone.
    std::fprintf(stderr, "error: starting the study's journal: %s; no run was made (free "
                 "space or choose another --out, then run the same command)\n", e.what());
    return kExitSimFailed;
  }
  // What a stopped study says: what is on disk, what is lost, how to go on.
  auto stopped = [&](const std::string& why) {
    std::fprintf(stderr,
                 "error: the study stopped: %s\n"
                 "  on disk: %s/runs.csv holds the %zu runs finished so far, each with its "
                 "path in paths.csv: every run reported done is kept\n"
                 "  lost: only the runs that were in progress (at most %d); they run again "
                 "on resume\n"
                 "  to go on: free space (or lift the limit), then `%s`; or copy %s to a disk "
                 "with space and resume there\n",
                 why.c_str(), a.out_dir.c_str(), journal->journalled(), jobs,
                 resume_command.c_str(), a.out_dir.c_str());
    return kExitSimFailed;
  };
  const long estimate = furrow::EstimateRuns(study.study);
  if (!a.quiet) {
    std::fprintf(stderr, "study %s: ~%ld runs on %d thread%s into %s%s\n",
                 study.study.name.c_str(), estimate, jobs, jobs == 1 ? "" : "s",
                 a.out_dir.c_str(),
                 journal->cache().empty()
                     ? ""
                     : (" (resuming: " + std::to_string(journal->cache().size()) +
                        " runs already done)")
                           .c_str());
  }
  ProgressJournal progress(journal.get(), estimate, a.quiet);
  furrow::StudyOptions opt;
  opt.jobs = jobs;
  opt.cache = &journal->cache();
  opt.observer = &progress;
  opt.max_runs = a.max_runs;
  furrow::StudyResult result;
  try {
    result = furrow::RunStudy(
        study.study,
        [&study](const furrow::RunRequest& r) { return furrow::RunStudyScenario(study, r); },
        opt);
  } catch (const furrow::JournalError& e) {
    progress.Abort();
    return stopped(e.what());
  } catch (const furrow::ArgumentError& e) {
    std::fprintf(stderr, "error: %s: %s\n", a.study.c_str(), e.what());
    return kExitBadInput;
  } catch (const std::system_error& e) {
    // The pool could not start its threads (the process's thread limit):
    // nothing ran; fewer jobs may work.
    std::fprintf(stderr, "error: %s (try a smaller --jobs)\n", e.what());
    return kExitSimFailed;
  }
  progress.Finish();
  try {
    journal->Close();
  } catch (const furrow::JournalError& e) {
    return stopped(e.what());
  }
  std::vector<std::string> files;
  try {
    files = furrow::WriteStudyOutputs(study, result, a.out_dir);
  } catch (const std::exception& e) {
    // Each output is written beside and renamed: a file is whole (old or
    // new) or absent, and runs.csv (journalled, synced) holds every run.
    std::fprintf(stderr,
                 "error: writing the study's outputs: %s\n"
                 "  on disk: all %zu runs are in %s/runs.csv; the outputs written before "
                 "this one are complete, the others are missing\n"
                 "  to go on: free space, then `%s`: it writes the outputs again without "
                 "running anything\n",
                 e.what(), result.runs.size(), a.out_dir.c_str(), resume_command.c_str());
    return kExitSimFailed;
  }
  if (!a.quiet) {
    std::fputs(furrow::StudyBriefReport(study, result).c_str(), stdout);
    std::printf("outputs: %s\n", a.out_dir.c_str());
  }
  return kExitOk;
}

int PlotCommand(const PlotArgs& a) {
  if (!fs::is_directory(a.dir) || !fs::exists(fs::path(a.dir) / "summary.json")) {
    std::fprintf(stderr, "error: %s: not a finished study directory (no summary.json); "
                 "run `furrow study STUDY.yaml --out %s` first\n",
                 a.dir.c_str(), a.dir.c_str());
    return kExitBadInput;
  }
  const char* env_python = std::getenv("FURROW_PLOT_PYTHON");
  const char* env_venv = std::getenv("FURROW_VENV");
  std::string python;
  if (env_python != nullptr && *env_python) {
    python = env_python;
  } else {
    const fs::path venv = env_venv != nullptr && *env_venv
                              ? fs::path(env_venv)
                              : fs::path(FURROW_SOURCE_DIR) / ".venv-plot";
    python = (venv / "bin" / "python").string();
  }
  const std::string script = (fs::path(FURROW_SOURCE_DIR) / "scripts" / "plot_study.py").string();
  if (!fs::exists(python)) {
    std::fprintf(stderr, "error: no plotting environment at %s; create it with "
                 "`bash %s/scripts/setup_plot_env.sh` (or set FURROW_PLOT_PYTHON)\n",
                 python.c_str(), FURROW_SOURCE_DIR);
    return kExitBadInput;
  }
  std::vector<std::string> args = {python, script, a.dir};
  if (!a.out_dir.empty()) {
    args.push_back("--out");
    args.push_back(a.out_dir);
  }
  for (const auto& m : a.metrics) {
    args.push_back("--metric");
    args.push_back(m);
  }
  std::vector<char*> argv;
  for (auto& s : args) argv.push_back(s.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, python.c_str(), nullptr, nullptr, argv.data(), environ) != 0) {
    std::fprintf(stderr, "error: cannot start %s\n", python.c_str());
    return kExitSimFailed;
  }
  int status = 0;
  if (waitpid(pid, &status, 0) < 0 || !WIFEXITED(status)) return kExitSimFailed;
  const int rc = WEXITSTATUS(status);
  return rc == 0 ? kExitOk : rc == 2 ? kExitBadInput : kExitSimFailed;
}

}  // namespace furrow_cli
