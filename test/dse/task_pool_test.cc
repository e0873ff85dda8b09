// TaskPool: every index runs exactly once, nested ParallelFor from inside
// tasks completes without deadlock and within the thread budget, and the
// lowest-index exception is rethrown once the whole batch has finished;
// the thread count is bounded and a failing thread start is a clean error.
#include "furrow/dse/task_pool.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <functional>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "furrow/core/error.h"

namespace furrow {
namespace {

using ::testing::ContainsRegex;

// Tracks how many tasks run at once and on how many threads.
class Occupancy {
 public:
  void Enter() {
    const int now = ++active_;
    int seen = peak_.load();
    while (now > seen && !peak_.compare_exchange_weak(seen, now)) {
    }
    std::lock_guard<std::mutex> g(mutex_);
    ids_.insert(std::this_thread::get_id());
  }
  void Leave() { --active_; }
  int peak() const { return peak_.load(); }
  std::size_t thread_count() {
    std::lock_guard<std::mutex> g(mutex_);
    return ids_.size();
  }

 private:
  std::atomic<int> active_{0}, peak_{0};
  std::mutex mutex_;
  std::set<std::thread::id> ids_;
};

// A few microseconds of work that differs by index, so that the threads
// interleave.
void Jitter(std::size_t i) {
  std::this_thread::sleep_for(std::chrono::microseconds((i * 37) % 50));
}

TEST(TaskPoolTest, RejectsFewerThanOneThread) {
  try {
    TaskPool p(0);
    FAIL() << "did not throw";
  } catch (const ArgumentError& e) {
    EXPECT_THAT(e.what(), ContainsRegex("threads = 0; expected >= 1"));
  }
  EXPECT_GE(TaskPool::DefaultThreads(), 1);
  EXPECT_EQ(TaskPool(3).threads(), 3);
}

TEST(TaskPoolTest, RejectsMoreThanTheMaximum) {
  try {
    TaskPool p(TaskPool::kMaxThreads + 1);
    FAIL() << "did not throw";
  } catch (const ArgumentError& e) {
    EXPECT_THAT(e.what(), ContainsRegex("threads = 257; expected <= 256"));
  }
  EXPECT_EQ(TaskPool(TaskPool::kMaxThreads).threads(), TaskPool::kMaxThreads);
}

// Thread creation that fails part-way (as std::thread does at the process's
// thread limit) is a std::system_error naming the counts, after the pool has
// joined the workers it started: no std::terminate for joinable threads.
TEST(TaskPoolTest, ThreadStartFailureJoinsTheStartedWorkersAndThrows) {
  std::atomic<int> started{0}, finished{0};
  auto start = [&](std::function<void()> body) {
    if (started == 3) {
      throw std::system_error(std::make_error_code(std::errc::resource_unavailable_try_again),
                              "thread");
    }
    ++started;
    return std::thread([&finished, body = std::move(body)] {
      body();
      ++finished;
    });
  };
  try {
    TaskPool p(8, start);
    FAIL() << "did not throw";
  } catch (const std::system_error& e) {
    EXPECT_EQ(e.code(), std::errc::resource_unavailable_try_again);
    EXPECT_THAT(e.what(), ContainsRegex("starting 7 worker threads \\(8 jobs\\): thread 4 failed"));
  }
  EXPECT_EQ(started.load(), 3);
  EXPECT_EQ(finished.load(), 3) << "the started workers were not joined";
}

// The default starter is std::thread; an injected one that works gives a
// pool like any other.
TEST(TaskPoolTest, InjectedThreadStarterRunsTheWorkers) {
  std::atomic<int> started{0};
  TaskPool pool(3, [&](std::function<void()> body) {
    ++started;
    return std::thread(std::move(body));
  });
  EXPECT_EQ(started.load(), 2);
  std::vector<int> hits(50, 0);
  pool.ParallelFor(hits.size(), [&](std::size_t i) { ++hits[i]; });
  EXPECT_EQ(std::count(hits.begin(), hits.end(), 1), 50);
}

TEST(TaskPoolTest, EmptyBatchCallsNothing) {
  TaskPool pool(2);
  int calls = 0;
  pool.ParallelFor(0, [&](std::size_t) { ++calls; });
  EXPECT_EQ(calls, 0);
}

TEST(TaskPoolTest, OneThreadRunsInOrderOnTheCaller) {
  TaskPool pool(1);
  std::vector<std::size_t> order;
  const auto caller = std::this_thread::get_id();
  bool same_thread = true;
  pool.ParallelFor(10, [&](std::size_t i) {
    order.push_back(i);
    same_thread = same_thread && std::this_thread::get_id() == caller;
  });
  EXPECT_EQ(order, (std::vector<std::size_t>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9}));
  EXPECT_TRUE(same_thread);
}

TEST(TaskPoolTest, EveryIndexRunsExactlyOnce) {
  for (int threads : {1, 2, 4}) {
    SCOPED_TRACE(threads);
    TaskPool pool(threads);
    constexpr std::size_t kN = 500;
    std::vector<std::atomic<int>> count(kN);
    Occupancy occ;
    pool.ParallelFor(kN, [&](std::size_t i) {
      occ.Enter();
      Jitter(i);
      ++count[i];
      occ.Leave();
    });
    for (std::size_t i = 0; i < kN; ++i)
      ASSERT_EQ(count[i].load(), 1) << "index " << i;
    EXPECT_LE(occ.peak(), threads);
    EXPECT_LE(occ.thread_count(), static_cast<std::size_t>(threads));
  }
}

TEST(TaskPoolTest, TwoThreadsRunTwoTasksAtOnce) {
  TaskPool pool(2);
  std::atomic<int> started{0};
  std::atomic<bool> both{true};
  pool.ParallelFor(2, [&](std::size_t) {
    ++started;
    // Each task waits (bounded) until the other has started too.
    const auto deadline =
        std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (started.load() < 2 && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::yield();
    }
    if (started.load() < 2) both = false;
  });
  EXPECT_TRUE(both.load());
}

TEST(TaskPoolTest, NestedBatchesCompleteWithinTheThreadBudget) {
  for (int threads : {1, 2, 4}) {
    SCOPED_TRACE(threads);
    TaskPool pool(threads);
    constexpr std::size_t kOuter = 8, kMiddle = 6, kInner = 5;
    std::vector<std::atomic<int>> count(kOuter * kMiddle * kInner);
    std::vector<std::atomic<int>> middle_done(kOuter * kMiddle);
    Occupancy occ;
    pool.ParallelFor(kOuter, [&](std::size_t o) {
      pool.ParallelFor(kMiddle, [&](std::size_t m) {
        pool.ParallelFor(kInner, [&](std::size_t i) {
          occ.Enter();
          Jitter(o + m + i);
          ++count[(o * kMiddle + m) * kInner + i];
          occ.Leave();
        });
        // The inner batch is complete when ParallelFor returns.
        for (std::size_t i = 0; i < kInner; ++i) {
          EXPECT_EQ(count[(o * kMiddle + m) * kInner + i].load(), 1);
        }
        ++middle_done[o * kMiddle + m];
      });
      for (std::size_t m = 0; m < kMiddle; ++m) {
        EXPECT_EQ(middle_done[o * kMiddle + m].load(), 1);
      }
    });
    for (std::size_t k = 0; k < count.size(); ++k) {
      ASSERT_EQ(count[k].load(), 1) << "index " << k;
    }
    EXPECT_LE(occ.peak(), threads);
    EXPECT_LE(occ.thread_count(), static_cast<std::size_t>(threads));
  }
}

TEST(TaskPoolTest, LowestIndexExceptionIsRethrownAfterAllTasksFinish) {
  for (int threads : {1, 2, 4}) {
    SCOPED_TRACE(threads);
    TaskPool pool(threads);
    constexpr std::size_t kN = 40;
    std::atomic<int> finished{0};
    try {
      pool.ParallelFor(kN, [&](std::size_t i) {
        // Later indices fail sooner, so the lowest is not the first thrown.
        std::this_thread::sleep_for(std::chrono::microseconds(20 * (kN - i)));
        ++finished;
        if (i == 7 || i == 12 || i == 31)
          throw std::runtime_error("task " + std::to_string(i));
      });
      FAIL() << "did not rethrow";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "task 7");
      EXPECT_EQ(finished.load(), static_cast<int>(kN));
    }
    // The pool is usable afterwards.
    std::atomic<int> calls{0};
    pool.ParallelFor(10, [&](std::size_t) { ++calls; });
    EXPECT_EQ(calls.load(), 10);
  }
}

TEST(TaskPoolTest, NestedExceptionsReachTheOuterCaller) {
  for (int threads : {1, 2, 4}) {
    SCOPED_TRACE(threads);
    TaskPool pool(threads);
    std::atomic<int> inner_runs{0};
    try {
      pool.ParallelFor(6, [&](std::size_t o) {
        pool.ParallelFor(4, [&](std::size_t i) {
          ++inner_runs;
          Jitter(o * 4 + i);
          if (o >= 2 && i == 3) {
            throw std::logic_error("inner " + std::to_string(o) + "." +
                                   std::to_string(i));
          }
        });
      });
      FAIL() << "did not rethrow";
    } catch (const std::logic_error& e) {
      EXPECT_STREQ(e.what(), "inner 2.3");
    }
    EXPECT_EQ(inner_runs.load(), 24);
  }
}

// Pins the stop flag: once it is set, no index starts (a million-index
// batch ends after the few that had begun), ParallelFor returns, and the
// pool is usable afterwards; an unset flag changes nothing.
TEST(TaskPoolTest, AStopFlagSkipsTheIndicesNotYetStarted) {
  for (int threads : {1, 2, 4}) {
    SCOPED_TRACE(threads);
    TaskPool pool(threads);
    std::atomic<bool> stop{false};
    std::atomic<int> calls{0};
    constexpr std::size_t kN = 1000000;
    pool.ParallelFor(
        kN,
        [&](std::size_t i) {
          ++calls;
          if (i == 10) stop = true;
          Jitter(i);
        },
        &stop);
    EXPECT_GE(calls.load(), 11);
    // The indices other threads took before the flag was seen, not a million.
    EXPECT_LT(calls.load(), 1000);
    if (threads == 1) {
      EXPECT_EQ(calls.load(), 11);
    }
    std::atomic<bool> never{false};
    std::atomic<int> all{0};
    pool.ParallelFor(100, [&](std::size_t) { ++all; }, &never);
    EXPECT_EQ(all.load(), 100);
  }
}

}  // namespace
}  // namespace furrow
