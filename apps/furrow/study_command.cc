// `furrow study`: a thin layer over furrow::RunStudy.

#include "study_command.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <filesystem>
#include <string>
#include <new>
#include <system_error>
#include <vector>

#include "furrow/core/error.h"
#include "furrow/dse/mpi_runner.h"
#include "furrow/dse/task_pool.h"
#include "furrow/io/study_journal.h"
#include "furrow/io/study_loader.h"
#include "furrow/io/study_outputs.h"
#include "furrow/io/study_runner.h"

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
    const auto j0 = std::chrono::steady_clock::now();
    journal_->OnRun(r);
    journal_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - j0).count();
    ++done_;
    if (!r.outcome.ok()) ++failed_;
    if (r.cached) ++cached_;
    if (r.resumed) ++resumed_;
    if (quiet_) return;
    const auto now = std::chrono::steady_clock::now();
    const double since = std::chrono::duration<double>(now - last_).count();
    // At most once a second: a bar on a terminal, else a line per 5 % of
    // the runs (and at least every 10 s).
    const long step = std::max(1L, estimate_ / 20);
    const bool due = since >= 1.0 && (tty_ || done_ - printed_ >= step || since >= 10.0);
    if (due) {
      Print(now, false);
      last_ = now;
      printed_ = done_;
    }
  }

  /// The journal's own time (rows written and synced), and its rows.
  double journal_s() const { return journal_s_; }
  long journalled_runs() const { return done_; }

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
  long done_ = 0, failed_ = 0, cached_ = 0, resumed_ = 0, printed_ = 0;
  double journal_s_ = 0.0;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace

// Splits "a\nb\nc" at its first `n` newlines (the rest stays whole).
std::vector<std::string> SplitLines(const std::string& text, std::size_t n) {
  std::vector<std::string> out;
  std::size_t at = 0;
  while (out.size() < n) {
    const std::size_t nl = text.find('\n', at);
    if (nl == std::string::npos) break;
    out.push_back(text.substr(at, nl - at));
    at = nl + 1;
  }
  out.push_back(text.substr(std::min(at, text.size())));
  return out;
}

int StudyCommand(const StudyArgs& a, furrow::MpiSession* mpi) {
  if (mpi != nullptr && mpi->size() == 1) mpi = nullptr;  // one process: as without MPI
  const bool root = mpi == nullptr || mpi->rank() == 0;
  // Every check below is made on every rank (each loads the study from its
  // own file system); rank 0's verdict decides, and only rank 0 speaks.
  int code = kExitOk;
  std::string error;
  furrow::LoadedStudy study;
  try {
    furrow::StudyLoadOptions load;
    load.max_runs = a.max_runs;
    study = furrow::LoadStudy(a.study, load);
  } catch (const furrow::InputError& e) {
    code = kExitBadInput;
    error = std::string("error: ") + e.what() + "\n";
  }
  if (code == kExitOk && a.jobs < 0) {
    code = kExitBadInput;
    error = "error: --jobs " + std::to_string(a.jobs) + ": expected >= 1 (or 0 for all cores)\n";
  }
  if (code == kExitOk && a.jobs > furrow::TaskPool::kMaxThreads) {
    code = kExitBadInput;
    error = "error: --jobs " + std::to_string(a.jobs) + ": expected 1.." +
            std::to_string(furrow::TaskPool::kMaxThreads) + " (or 0 for all cores)\n";
  }
  int jobs = a.jobs > 0 ? a.jobs : furrow::TaskPool::DefaultThreads();
  if (mpi != nullptr) {
    // Several processes may share a host: by default they share its cores.
    if (!a.jobs_given) {
      jobs = std::max(1, furrow::TaskPool::DefaultThreads() / std::max(1, mpi->local_size()));
    }
    if (code == kExitOk && a.jobs_given && a.jobs == 0) {
      code = kExitBadInput;
      error = "error: --jobs 0 (all cores) under mpirun would give every one of the " +
              std::to_string(mpi->local_size()) +
              " processes on this host all its cores: give the threads per process "
              "(--jobs J >= 1), or leave --jobs out for this host's cores shared among "
              "its processes\n";
    }
    if (root && code == kExitOk) {
      const furrow::RunCount count = furrow::CountRuns(study.study);
      if (static_cast<std::uint64_t>(mpi->size()) > count.runs) {
        code = kExitBadInput;
        error = "error: " + std::to_string(mpi->size()) + " MPI processes (mpirun -n " +
                std::to_string(mpi->size()) + ") for a study of at most " +
                std::to_string(count.runs) + " runs (" + count.explanation +
                "): start at most " + std::to_string(count.runs) + " processes\n";
      }
    }
  }
  // A worker's own refusal, told to rank 0 (without "error: " and '\n').
  const std::string own_error =
      error.size() > 8 ? error.substr(7, error.size() - 8) : error;
  if (!root) error.clear();
  auto fail = [&](int c) {
    if (root && !error.empty()) std::fputs(error.c_str(), stderr);
    return c;
  };

  std::vector<furrow::RankLoad> ranks;
  if (mpi != nullptr) {
    // 1. Rank 0's verdict and the fingerprint of its study files.
    std::string verdict;
    if (root) {
      verdict = std::to_string(code) + "\n";
      if (code == kExitOk) verdict += furrow::StudyFingerprint(study.study);
    }
    verdict = mpi->Broadcast(verdict);
    const std::vector<std::string> v = SplitLines(verdict, 1);
    const int code0 = std::atoi(v[0].c_str());
    if (code0 != kExitOk) return fail(code0);
    // 2. Every worker checks, before its first run, that it loads the same
    // study with the same file contents.
    std::string problem;
    if (!root) {
      problem = code != kExitOk ? own_error
                                : furrow::DescribeFingerprintDifference(
                                      v.size() > 1 ? v[1] : "", furrow::StudyFingerprint(study.study));
    }
    const std::vector<std::string> hellos =
        mpi->Gather(std::to_string(jobs) + "\n" + mpi->host() + "\n" + problem);
    if (root) {
      for (std::size_t r = 0; r < hellos.size(); ++r) {
        const std::vector<std::string> h = SplitLines(hellos[r], 2);
        furrow::RankLoad load;
        load.rank = static_cast<int>(r);
        load.jobs = std::atoi(h[0].c_str());
        load.host = h.size() > 1 ? h[1] : "?";
        ranks.push_back(load);
        if (h.size() > 2 && !h[2].empty()) {
          code = kExitBadInput;
          error += "error: rank " + std::to_string(r) + " on host " + load.host +
                   " does not see the study rank 0 (host " + mpi->host() + ") sees: " + h[2] +
                   "; every host must read identical study, scenario and vehicle files "
                   "(copy them, or share the directory)\n";
        }
      }
    }
  } else if (code != kExitOk) {
    return fail(code);
  }

  const std::string resume_command = std::string(mpi != nullptr ? "mpirun -n " +
                                         std::to_string(mpi->size()) + " " : "") +
                                     "furrow study " + a.study + " --out " + a.out_dir +
                                     " --resume";
  std::unique_ptr<furrow::StudyJournal> journal;
  if (root && code == kExitOk) {
    try {
      journal = std::make_unique<furrow::StudyJournal>(study, a.out_dir, a.resume);
    } catch (const furrow::InputError& e) {
      code = kExitBadInput;
      error = std::string("error: ") + e.what() + "\n";
    } catch (const std::exception& e) {
      // Nothing has run: what is in DIR is what was there (or a journal
      // without runs), and the same command works once the cause is gone.
      code = kExitSimFailed;
      error = std::string("error: starting the study's journal: ") + e.what() +
              "; no run was made (free space or choose another --out, then run the same "
              "command)\n";
    }
  }
  if (mpi != nullptr) {
    // 3. Go, or every rank stops with rank 0's code.
    code = std::atoi(mpi->Broadcast(std::to_string(code)).c_str());
  }
  if (code != kExitOk) return fail(code);

  const auto local_run = [&study](const furrow::RunRequest& r) {
    return furrow::RunStudyScenario(study, r);
  };
  if (!root) {
    try {
      furrow::ServeMpiWorker(mpi, jobs, local_run);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "error: rank %d on host %s: MPI: %s; ending the job\n", mpi->rank(),
                   mpi->host().c_str(), e.what());
      mpi->Abort(kExitInternal);
    }
    return kExitOk;
  }

  std::unique_ptr<furrow::MpiDispatcher> dispatcher;
  int slots = jobs;
  if (mpi != nullptr) {
    dispatcher = std::make_unique<furrow::MpiDispatcher>(mpi, ranks, local_run);
    slots = dispatcher->slots();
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
                 why.c_str(), a.out_dir.c_str(), journal->journalled(), slots,
                 resume_command.c_str(), a.out_dir.c_str());
    return kExitSimFailed;
  };
  const long estimate = furrow::EstimateRuns(study.study);
  if (!a.quiet) {
    std::string where = std::to_string(jobs) + " thread" + (jobs == 1 ? "" : "s");
    if (mpi != nullptr) {
      where = std::to_string(mpi->size()) + " MPI processes, " + std::to_string(slots) +
              " run slots (";
      for (const auto& r : ranks) {
        where += (r.rank ? ", " : "") + std::string("rank ") + std::to_string(r.rank) + " " +
                 std::to_string(r.jobs) + " on " + r.host;
      }
      where += ")";
    }
    std::fprintf(stderr, "study %s: ~%ld runs on %s into %s%s\n", study.study.name.c_str(),
                 estimate, where.c_str(), a.out_dir.c_str(),
                 journal->cache().empty()
                     ? ""
                     : (" (resuming: " + std::to_string(journal->cache().size()) +
                        " runs already done)")
                           .c_str());
  }
  if (slots > furrow::TaskPool::kMaxThreads) {
    std::fprintf(stderr,
                 "note: %d run slots over the ranks, but rank 0 keeps at most %d runs in "
                 "flight (one waiting thread each): %d slots stay idle\n",
                 slots, furrow::TaskPool::kMaxThreads, slots - furrow::TaskPool::kMaxThreads);
  }
  ProgressJournal progress(journal.get(), estimate, a.quiet);
  furrow::StudyOptions opt;
  // Every slot, on any rank, is a thread of RunStudy waiting for its run.
  opt.jobs = std::min(slots, furrow::TaskPool::kMaxThreads);
  opt.cache = &journal->cache();
  opt.observer = &progress;
  opt.max_runs = a.max_runs;
  furrow::StudyResult result;
  try {
    if (dispatcher) {
      furrow::MpiDispatcher* d = dispatcher.get();
      result = furrow::RunStudy(
          study.study, [d](const furrow::RunRequest& r) { return d->Run(r); }, opt);
    } else {
      result = furrow::RunStudy(study.study, local_run, opt);
    }
  } catch (const furrow::JournalError& e) {
    progress.Abort();
    return stopped(e.what());
  } catch (const furrow::ArgumentError& e) {
    std::fprintf(stderr, "error: %s: %s\n", a.study.c_str(), e.what());
    return kExitBadInput;
  } catch (const std::system_error& e) {
    // The pool could not start its threads (the process's thread limit):
    // nothing ran; fewer jobs may work.
    progress.Abort();
    std::fprintf(stderr,
                 "error: %s (try a smaller --jobs)\n"
                 "  on disk: %s holds the study's journal with %zu runs\n"
                 "  to go on: `%s` with a smaller --jobs\n",
                 e.what(), a.out_dir.c_str(), journal->journalled(), resume_command.c_str());
    return kExitSimFailed;
  } catch (const std::bad_alloc&) {
    // Each run's record stays in memory until the outputs are written
    // (docs: --max-runs); the journal holds every run finished so far.
    progress.Abort();
    std::fprintf(stderr,
                 "error: out of memory after %zu runs: a study keeps every run's record "
                 "in memory until it writes its outputs\n"
                 "  on disk: %s/runs.csv keeps the %zu runs journalled\n"
                 "  to go on: `%s` on a machine with more memory, or split the study "
                 "(fewer values per parameter)\n",
                 journal->journalled(), a.out_dir.c_str(), journal->journalled(),
                 resume_command.c_str());
    return kExitSimFailed;
  }
  progress.Finish();
  if (dispatcher) {
    dispatcher->Stop();
    if (!a.quiet) {
      double elapsed = 0.0;
      const std::vector<furrow::RankLoad> loads = dispatcher->Loads(&elapsed);
      for (const auto& r : loads) {
        const double capacity = elapsed * r.jobs;
        std::fprintf(stderr, "  rank %d (%s, %d thread%s): %ld runs, busy %.0f%%\n", r.rank,
                     r.host.c_str(), r.jobs, r.jobs == 1 ? "" : "s", r.runs,
                     capacity > 0.0 ? 100.0 * r.busy_s / capacity : 0.0);
      }
      std::fprintf(stderr, "  dispatch: %.3f ms per run made on another rank\n",
                   1e3 * dispatcher->DispatchSecondsPerRun());
    }
  }
  if (!a.quiet && progress.journalled_runs() > 0) {
    std::fprintf(stderr, "  journal: %ld runs written in %.3f s, %.3f ms per run\n",
                 progress.journalled_runs(), progress.journal_s(),
                 1e3 * progress.journal_s() / static_cast<double>(progress.journalled_runs()));
  }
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

}  // namespace furrow_cli
