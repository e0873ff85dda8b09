#include "furrow/dse/task_pool.h"

#include <algorithm>
#include <exception>
#include <string>
#include <system_error>
#include <utility>

#include "furrow/core/error.h"

namespace furrow {

struct TaskPool::Batch {
  const std::function<void(std::size_t)>* fn = nullptr;
  std::size_t n = 0;
  std::size_t next = 0;      // next unclaimed index
  std::size_t finished = 0;  // indices done (or skipped after a stop)
  const std::atomic<bool>* stop = nullptr;
  // The exception of the lowest index that threw (one pointer, not one per
  // index: a batch may have millions of indices).
  std::size_t error_index = 0;
  std::exception_ptr error;
};

TaskPool::TaskPool(int threads, ThreadStarter start) : threads_(threads) {
  if (threads < 1) {
    throw ArgumentError("task pool threads = " + std::to_string(threads) +
                        "; expected >= 1");
  }
  if (threads > kMaxThreads) {
    throw ArgumentError("task pool threads = " + std::to_string(threads) +
                        "; expected <= " + std::to_string(kMaxThreads));
  }
  if (!start) {
    start = [](std::function<void()> body) { return std::thread(std::move(body)); };
  }
  workers_.reserve(static_cast<std::size_t>(threads - 1));
  try {
    for (int i = 1; i < threads; ++i) workers_.push_back(start([this] { WorkerLoop(); }));
  } catch (const std::system_error& e) {
    // The destructor does not run for a throwing constructor: join here, or
    // the joinable threads in workers_ would call std::terminate.
    const std::size_t started = workers_.size();
    StopWorkers();
    throw std::system_error(
        e.code(), "starting " + std::to_string(threads - 1) + " worker threads (" +
                      std::to_string(threads) + " jobs): thread " +
                      std::to_string(started + 1) + " failed");
  }
}

void TaskPool::StopWorkers() {
  {
    std::lock_guard<std::mutex> g(mutex_);
    stop_ = true;
  }
  work_cv_.notify_all();
  for (auto& t : workers_) {
    if (t.joinable()) t.join();
  }
  workers_.clear();
}

TaskPool::~TaskPool() { StopWorkers(); }

int TaskPool::DefaultThreads() {
  return std::clamp(static_cast<int>(std::thread::hardware_concurrency()), 1, kMaxThreads);
}

bool TaskPool::RunOne(Batch* b, std::unique_lock<std::mutex>* lock) {
  if (b->next >= b->n) return false;
  if (b->stop != nullptr && b->stop->load()) {
    // Stopped: skip every index not yet started.
    b->finished += b->n - b->next;
    b->next = b->n;
    open_.erase(std::find(open_.begin(), open_.end(), b));
    done_cv_.notify_all();
    return false;
  }
  const std::size_t i = b->next++;
  if (b->next >= b->n) {
    open_.erase(std::find(open_.begin(), open_.end(), b));
  }
  lock->unlock();
  std::exception_ptr err;
  try {
    (*b->fn)(i);
  } catch (...) {
    err = std::current_exception();
  }
  lock->lock();
  if (err && (!b->error || i < b->error_index)) {
    b->error = err;
    b->error_index = i;
  }
  ++b->finished;
  done_cv_.notify_all();
  return true;
}

void TaskPool::WorkerLoop() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    work_cv_.wait(lock, [this] { return stop_ || !open_.empty(); });
    if (stop_) return;
    RunOne(open_.front(), &lock);
  }
}

void TaskPool::ParallelFor(std::size_t n, const std::function<void(std::size_t)>& fn,
                           const std::atomic<bool>* stop) {
  if (n == 0) return;
  Batch b;
  b.fn = &fn;
  b.n = n;
  b.stop = stop;
  std::unique_lock<std::mutex> lock(mutex_);
  open_.push_back(&b);
  work_cv_.notify_all();
  // Work through our own batch; then wait for the indices others took.
  while (RunOne(&b, &lock)) {
  }
  done_cv_.wait(lock, [&b] { return b.finished == b.n; });
  lock.unlock();
  if (b.error) std::rethrow_exception(b.error);
}

}  // namespace furrow
