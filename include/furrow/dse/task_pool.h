#pragma once
/// @file
/// A fixed pool of threads for independent study runs.
///
/// ParallelFor(n, fn) calls fn(0..n-1) on the pool and returns when all
/// have finished. It may be called from inside a task (a search that runs
/// its test set in parallel): the calling thread then works through its own
/// batch while it waits, so nested batches never deadlock and never use
/// more than `threads` threads in all. Exceptions thrown by tasks are kept
/// and the one of the lowest index is rethrown once the batch is done.
/// With threads == 1 everything runs on the calling thread, in order.
/// A batch can be stopped: once its stop flag is set, the indices not yet
/// started are skipped (fn is not called for them), the ones running
/// finish, and ParallelFor returns.
///
/// If a worker thread cannot be started (std::thread throws
/// std::system_error, e.g. at the process's thread limit), the constructor
/// stops and joins the workers it did start and rethrows the system_error
/// with a message naming the thread count: never std::terminate.

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace furrow {

class TaskPool {
 public:
  /// The largest thread count: study runs are single-threaded and CPU-bound,
  /// so more threads than cores only cost memory (a stack each) and risk the
  /// process's thread limit; 256 covers today's largest two-socket servers.
  static constexpr int kMaxThreads = 256;

  /// Starts one worker thread running `body`; std::thread by default. Tests
  /// inject one that fails to check the pool's clean-up.
  using ThreadStarter = std::function<std::thread(std::function<void()> body)>;

  /// 1 <= threads <= kMaxThreads (else ArgumentError): the caller plus
  /// threads - 1 workers, each started by `start` (empty: std::thread).
  explicit TaskPool(int threads, ThreadStarter start = {});
  ~TaskPool();
  TaskPool(const TaskPool&) = delete;
  TaskPool& operator=(const TaskPool&) = delete;

  /// Runs fn(i) for i in [0, n) and waits for all of them. If `stop` is
  /// not null, an index is started only while *stop is false; the indices
  /// skipped after it is set are not run (the caller tells a stopped batch
  /// by *stop). Rethrows the exception of the lowest index that threw.
  void ParallelFor(std::size_t n, const std::function<void(std::size_t)>& fn,
                   const std::atomic<bool>* stop = nullptr);

  /// Threads in use, including the caller.
  int threads() const { return threads_; }

  /// The default job count: the hardware's threads, in [1, kMaxThreads].
  static int DefaultThreads();

 private:
  struct Batch;
  void WorkerLoop();
  // Tells the workers to stop and joins them (the destructor, and a
  // constructor whose thread start failed).
  void StopWorkers();
  // Runs the next unclaimed index of `b`; false if none is left.
  bool RunOne(Batch* b, std::unique_lock<std::mutex>* lock);

  int threads_;
  std::mutex mutex_;
  std::condition_variable work_cv_;   // new work or shutdown
  std::condition_variable done_cv_;   // some task finished
  std::deque<Batch*> open_;           // batches with unclaimed indices
  bool stop_ = false;
  std::vector<std::thread> workers_;
};

}  // namespace furrow
