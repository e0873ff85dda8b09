#include "furrow/dse/task_pool.h"

#include <algorithm>
#include <exception>

#include "furrow/core/error.h"

namespace furrow {

struct TaskPool::Batch {
  const std::function<void(std::size_t)>* fn = nullptr;
  std::size_t n = 0;
  std::size_t next = 0;      // next unclaimed index
  std::size_t finished = 0;  // indices done
  std::vector<std::exception_ptr> errors;
};

TaskPool::TaskPool(int threads) : threads_(threads) {
  if (threads < 1) {
    throw ArgumentError("task pool threads = " + std::to_string(threads) +
                        "; expected >= 1");
  }
  workers_.reserve(static_cast<std::size_t>(threads - 1));
  for (int i = 1; i < threads; ++i) workers_.emplace_back([this] { WorkerLoop(); });
}

TaskPool::~TaskPool() {
  {
    std::lock_guard<std::mutex> g(mutex_);
    stop_ = true;
  }
  work_cv_.notify_all();
  for (auto& t : workers_) t.join();
}

int TaskPool::DefaultThreads() {
  return std::max(1u, std::thread::hardware_concurrency());
}

bool TaskPool::RunOne(Batch* b, std::unique_lock<std::mutex>* lock) {
  if (b->next >= b->n) return false;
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
  if (err) b->errors[i] = err;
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

void TaskPool::ParallelFor(std::size_t n, const std::function<void(std::size_t)>& fn) {
  if (n == 0) return;
  Batch b;
  b.fn = &fn;
  b.n = n;
  b.errors.resize(n);
  std::unique_lock<std::mutex> lock(mutex_);
  open_.push_back(&b);
  work_cv_.notify_all();
  // Work through our own batch; then wait for the indices others took.
  while (RunOne(&b, &lock)) {
  }
  done_cv_.wait(lock, [&b] { return b.finished == b.n; });
  lock.unlock();
  for (auto& e : b.errors) {
    if (e) std::rethrow_exception(e);
  }
}

}  // namespace furrow
