// Pins the scheduler's step semantics: exact integer firing times
// offset + k * period, and the order at equal instants (stage, then priority,
// then declaration order).
#include "furrow/sim/scheduler.h"

#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "furrow/core/error.h"

namespace furrow {
namespace {

constexpr TimeNs kMs = 1'000'000;

// Tasks of 10 ms, 15 ms (offset 5 ms) and 20 ms over one simulated hour fire
// exactly the expected number of times, each at exactly offset + k*period.
TEST(SchedulerTest, OneHourOfThreePeriodicTasksIsExact) {
  Scheduler s;
  const int a = s.AddPeriodic("a", 10 * kMs, 0, Stage::kController);
  const int b = s.AddPeriodic("b", 15 * kMs, 5 * kMs, Stage::kController);
  const int c = s.AddPeriodic("c", 20 * kMs, 0, Stage::kController);
  const TimeNs hour = 3600 * kNsPerSec;
  std::vector<long> count(3, 0);
  std::vector<Firing> due;
  TimeNs last = -1;
  while (s.NextTime() <= hour) {
    const TimeNs t = s.PopDue(&due);
    ASSERT_GT(t, last);
    last = t;
    for (const Firing& f : due) {
      const TimeNs period = f.id == a ? 10 * kMs : f.id == b ? 15 * kMs : 20 * kMs;
      const TimeNs offset = f.id == b ? 5 * kMs : 0;
      ASSERT_EQ(f.time_ns, offset + f.k * period);
      ASSERT_EQ(f.k, count[f.id]);
      ++count[f.id];
    }
    // Within an instant, declaration order (all share stage and priority).
    for (std::size_t i = 1; i < due.size(); ++i) {
      ASSERT_LT(due[i - 1].id, due[i].id);
    }
  }
  // t = 0 .. 3600 s inclusive: 360001 and 180001 firings; b fires at
  // 5 + 15k ms <= 3600000 ms, k = 0 .. 239999.
  EXPECT_EQ(count[a], 360001);
  EXPECT_EQ(count[b], 240000);
  EXPECT_EQ(count[c], 180001);
  EXPECT_EQ(last, hour);
}

// A golden sequence pins the first 20 firings (computed independently).
TEST(SchedulerTest, GoldenFirstTwentyFirings) {
  Scheduler s;
  s.AddPeriodic("A", 10 * kMs, 0, Stage::kController);
  s.AddPeriodic("B", 15 * kMs, 5 * kMs, Stage::kController);
  s.AddPeriodic("C", 20 * kMs, 0, Stage::kController);
  const std::vector<std::pair<int, std::string>> golden = {
      {0, "A"},  {0, "C"},  {5, "B"},  {10, "A"}, {20, "A"},
      {20, "B"}, {20, "C"}, {30, "A"}, {35, "B"}, {40, "A"},
      {40, "C"}, {50, "A"}, {50, "B"}, {60, "A"}, {60, "C"},
      {65, "B"}, {70, "A"}, {80, "A"}, {80, "B"}, {80, "C"}};
  std::vector<std::pair<int, std::string>> got;
  std::vector<Firing> due;
  while (got.size() < golden.size()) {
    s.PopDue(&due);
    for (const Firing& f : due) {
      got.emplace_back(static_cast<int>(f.time_ns / kMs), s.name(f.id));
    }
  }
  got.resize(golden.size());
  EXPECT_EQ(got, golden);
}

// Periods that are not representable in binary floating point (0.1 s) still
// land on exact instants after a million firings.
TEST(SchedulerTest, NoFloatingPointDrift) {
  Scheduler s;
  s.AddPeriodic("p", 100 * kMs, 0, Stage::kSensor);
  std::vector<Firing> due;
  TimeNs t = 0;
  for (int i = 0; i <= 1'000'000; ++i) t = s.PopDue(&due);
  EXPECT_EQ(t, 100'000 * kNsPerSec);
}

// At one instant: stage order first, then higher priority, then declaration.
TEST(SchedulerTest, OrderAtEqualTimes) {
  Scheduler s;
  const int pub = s.AddPeriodic("pub", kMs, 0, Stage::kPublisher, 5);
  const int ctl_lo = s.AddPeriodic("ctl_lo", kMs, 0, Stage::kController, 0);
  const int ctl_hi = s.AddPeriodic("ctl_hi", kMs, 0, Stage::kController, 3);
  const int est = s.AddPeriodic("est", kMs, 0, Stage::kEstimator, 0);
  const int sen2 = s.AddPeriodic("sen2", kMs, 0, Stage::kSensor, 1);
  const int sen1 = s.AddPeriodic("sen1", kMs, 0, Stage::kSensor, 1);
  const int ctl_lo2 = s.AddPeriodic("ctl_lo2", kMs, 0, Stage::kController, 0);
  std::vector<Firing> due;
  s.PopDue(&due);
  std::vector<int> ids;
  for (const Firing& f : due) ids.push_back(f.id);
  EXPECT_EQ(ids, (std::vector<int>{sen2, sen1, est, ctl_hi, ctl_lo, ctl_lo2,
                                   pub}));
}

// One-shot events fire once, interleaved with periodic tasks in order.
TEST(SchedulerTest, OneShotEvents) {
  Scheduler s;
  const int p = s.AddPeriodic("p", 10 * kMs, 0, Stage::kController);
  const int e = s.AddOneShot("e", 20 * kMs, Stage::kSensor);
  const int late = s.AddOneShot("late", 25 * kMs, Stage::kController);
  std::vector<Firing> due;
  EXPECT_EQ(s.PopDue(&due), 0);
  EXPECT_EQ(s.PopDue(&due), 10 * kMs);
  EXPECT_EQ(s.PopDue(&due), 20 * kMs);
  ASSERT_EQ(due.size(), 2u);
  EXPECT_EQ(due[0].id, e);  // sensor stage before controller stage
  EXPECT_EQ(due[1].id, p);
  EXPECT_EQ(s.PopDue(&due), 25 * kMs);
  ASSERT_EQ(due.size(), 1u);
  EXPECT_EQ(due[0].id, late);
  EXPECT_EQ(s.PopDue(&due), 30 * kMs);
  EXPECT_EQ(due.size(), 1u);
  // An event in the past is rejected, naming the event.
  try {
    s.AddOneShot("past", 5 * kMs, Stage::kSensor);
    FAIL() << "expected ArgumentError";
  } catch (const ArgumentError& err) {
    EXPECT_NE(std::string(err.what()).find("'past'"), std::string::npos);
  }
}

TEST(SchedulerTest, RejectsBadPeriods) {
  Scheduler s;
  EXPECT_THROW(s.AddPeriodic("zero", 0, 0, Stage::kSensor), ArgumentError);
  EXPECT_THROW(s.AddPeriodic("neg", -5, 0, Stage::kSensor), ArgumentError);
  EXPECT_THROW(s.AddPeriodic("off", 5, -1, Stage::kSensor), ArgumentError);
  EXPECT_EQ(s.NextTime(), kNever);
  std::vector<Firing> due;
  EXPECT_EQ(s.PopDue(&due), kNever);
  EXPECT_TRUE(due.empty());
}

// A task added mid-run starts at its first firing not before the current time.
TEST(SchedulerTest, TaskAddedLaterStartsOnItsGrid) {
  Scheduler s;
  s.AddPeriodic("p", 7 * kMs, 0, Stage::kController);
  std::vector<Firing> due;
  for (int i = 0; i < 4; ++i) s.PopDue(&due);  // now = 21 ms
  const int q = s.AddPeriodic("q", 10 * kMs, 3 * kMs, Stage::kController);
  TimeNs t = 0;
  do {
    t = s.PopDue(&due);
  } while (due.back().id != q);
  EXPECT_EQ(t, 23 * kMs);
  EXPECT_EQ(due.back().k, 2);
}

}  // namespace
}  // namespace furrow
