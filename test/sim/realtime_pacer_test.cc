// Pins real-time pacing (include/furrow/sim/realtime_pacer.h): absolute
// deadlines (a late instant does not shift later ones), lateness and missed
// deadlines, lateness percentiles within the histogram's resolution, the
// sliding-window real-time factor, the co-simulator's pacing hook, and that
// a paced step loop still allocates nothing. Exact tests drive a fake clock;
// the few real-clock checks are lower bounds (or bounds that hold whatever
// the machine's load).
#include "furrow/sim/realtime_pacer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>
#include <string>
#include <vector>

#include "furrow/core/error.h"
#include "furrow/sim/cosimulator.h"
#include "furrow/sim/scenario_runner.h"

#include "counting_allocator.h"  // counts every allocation in g_allocs

namespace furrow {
namespace {

using ::testing::ContainsRegex;
using ::testing::HasSubstr;

constexpr std::int64_t kMsNs = 1'000'000;
constexpr std::int64_t kUsNs = 1'000;
constexpr std::int64_t kEpoch = 123'456'789'000;  // the fake clock's start
constexpr double kInf = std::numeric_limits<double>::infinity();

// A wall clock that moves only when told to: by sleeping (to the deadline,
// plus a settable oversleep) or by Advance() (simulated work).
class FakeClock final : public PacerClock {
 public:
  std::int64_t NowNs() override { return now_; }
  void SleepUntilNs(std::int64_t wall_ns) override {
    ++sleeps;
    last_sleep_target = wall_ns;
    if (wall_ns > now_) now_ = wall_ns;
    now_ += oversleep_ns;
  }
  void Advance(std::int64_t ns) { now_ += ns; }

  std::int64_t now_ = kEpoch;
  std::int64_t oversleep_ns = 0;
  long sleeps = 0;
  std::int64_t last_sleep_target = 0;
};

PacerOptions Factor(double f) {
  PacerOptions o;
  o.realtime_factor = f;
  return o;
}

// ---- options ----------------------------------------------------------------

TEST(RealtimePacerTest, RejectsBadOptionsNamingFieldAndValue) {
  struct Case {
    PacerOptions o;
    const char* regex;
  };
  std::vector<Case> cases;
  for (double f : {0.0, -1.0, std::nan(""), kInf, 2e9}) {
    PacerOptions o;
    o.realtime_factor = f;
    cases.push_back(
        {o,
         "realtime_factor = .*, expected a finite number in \\(0, 1e\\+09\\]"});
  }
  for (double t : {0.0, -1e-3, std::nan("")}) {
    PacerOptions o;
    o.deadline_tolerance_s = t;
    cases.push_back(
        {o, "deadline_tolerance_s = .*, expected a finite number in \\(0, "});
  }
  PacerOptions w;
  w.window_s = 1e-4;
  cases.push_back({w, "window_s = 0.0001, expected at least 0.001 s"});
  for (const Case& c : cases) {
    std::string why;
    EXPECT_FALSE(c.o.IsValid(&why));
    EXPECT_THAT(why, ContainsRegex(c.regex));
    EXPECT_FALSE(c.o.IsValid(nullptr));
    try {
      RealtimePacer p(c.o);
      ADD_FAILURE() << "no throw for " << why;
    } catch (const ArgumentError& e) {
      EXPECT_THAT(e.what(),
                  ContainsRegex(std::string("^realtime pacer: ") + c.regex));
    }
  }
  EXPECT_TRUE(PacerOptions{}.IsValid(nullptr));
}

TEST(RealtimePacerTest, WaitUntilBeforeStartThrows) {
  FakeClock clock;
  RealtimePacer p(Factor(1.0), &clock);
  EXPECT_FALSE(p.started());
  EXPECT_THROW(p.WaitUntil(0), ArgumentError);
}

// ---- deadlines and lateness -------------------------------------------------

// deadline(t) = wall_start + (t - t0) / factor, whatever happened before: a
// late instant runs late (no skipping) and the next one keeps its deadline.
TEST(RealtimePacerTest, DeadlinesAreAbsolute) {
  FakeClock clock;
  RealtimePacer p(Factor(2.0), &clock);
  p.Start(1000 * kMsNs);  // simulated t0 = 1 s
  EXPECT_EQ(p.DeadlineNs(1000 * kMsNs), kEpoch);
  EXPECT_EQ(p.DeadlineNs(1100 * kMsNs), kEpoch + 50 * kMsNs);
  EXPECT_EQ(p.DeadlineNs(3000 * kMsNs), kEpoch + 1000 * kMsNs);

  EXPECT_EQ(p.WaitUntil(1000 * kMsNs), 0);  // due at once: no sleep
  EXPECT_EQ(clock.sleeps, 0);
  EXPECT_EQ(p.WaitUntil(1100 * kMsNs), 0);  // sleeps to its deadline
  EXPECT_EQ(clock.sleeps, 1);
  EXPECT_EQ(clock.last_sleep_target, kEpoch + 50 * kMsNs);
  EXPECT_EQ(clock.now_, kEpoch + 50 * kMsNs);

  clock.Advance(80 * kMsNs);  // work overruns: now = start + 130 ms
  // Due at start + 100 ms: 30 ms late, runs at once.
  EXPECT_EQ(p.WaitUntil(1200 * kMsNs), 30 * kMsNs);
  EXPECT_EQ(clock.sleeps, 1);
  // Due at start + 150 ms, not 130 + 50 ms: the lateness did not shift it.
  EXPECT_EQ(p.WaitUntil(1300 * kMsNs), 0);
  EXPECT_EQ(clock.last_sleep_target, kEpoch + 150 * kMsNs);
  EXPECT_EQ(clock.now_, kEpoch + 150 * kMsNs);

  const PacingStats s = p.Stats();
  EXPECT_EQ(s.instants, 4);
  EXPECT_EQ(s.missed_deadlines, 1);
  EXPECT_DOUBLE_EQ(s.lateness_max_s, 0.030);
  EXPECT_DOUBLE_EQ(s.lateness_mean_s, 0.030 / 4);
  EXPECT_DOUBLE_EQ(s.paced_wall_s, 0.150);
  EXPECT_DOUBLE_EQ(s.achieved_factor, 2.0);
}

// After a stall the instants run back to back, each as late as the work
// before it left it, until the run is back on its original timeline; none
// is skipped.
TEST(RealtimePacerTest, LateRunResynchronisesOnItsOriginalTimeline) {
  FakeClock clock;
  RealtimePacer p(Factor(1.0), &clock);
  p.Start(0);
  const std::int64_t period = 100 * kMsNs, work = 10 * kMsNs,
                     stall = 1000 * kMsNs;
  std::int64_t finish = kEpoch;  // when the previous instant's work ended
  long expected_missed = 0;
  for (int k = 0; k < 40; ++k) {
    const std::int64_t deadline = kEpoch + k * period;
    const std::int64_t expected = std::max<std::int64_t>(0, finish - deadline);
    EXPECT_EQ(p.WaitUntil(k * period), expected) << "instant " << k;
    EXPECT_EQ(clock.now_, std::max(deadline, finish)) << "instant " << k;
    if (expected > kMsNs) ++expected_missed;
    clock.Advance(k == 5 ? stall : work);
    finish = clock.now_;
  }
  // The stall at instant 5 makes 6 ... 15 late (0.9 s, then 0.09 s less at
  // each); from 16 on every instant is exactly on time again.
  EXPECT_EQ(expected_missed, 10);
  const PacingStats s = p.Stats();
  EXPECT_EQ(s.instants, 40);
  EXPECT_EQ(s.missed_deadlines, expected_missed);
  EXPECT_DOUBLE_EQ(s.lateness_max_s, 0.900);
  EXPECT_EQ(clock.last_sleep_target, kEpoch + 39 * period);
}

// Lateness above the tolerance is a miss; at the tolerance it is not.
TEST(RealtimePacerTest, CountsMissedDeadlinesAboveTheTolerance) {
  FakeClock clock;
  PacerOptions o = Factor(1.0);
  o.deadline_tolerance_s = 2e-3;
  RealtimePacer p(o, &clock);
  p.Start(0);
  const std::int64_t oversleep[] = {
      0, 500 * kUsNs, 2 * kMsNs, 2 * kMsNs + 1, 5 * kMsNs, 1 * kMsNs};
  int k = 1;
  for (std::int64_t late : oversleep) {
    clock.oversleep_ns = late;
    EXPECT_EQ(p.WaitUntil(k++ * 100 * kMsNs), late);
  }
  const PacingStats s = p.Stats();
  EXPECT_EQ(s.instants, 6);
  EXPECT_EQ(s.missed_deadlines, 2);  // 2 ms + 1 ns and 5 ms
  EXPECT_DOUBLE_EQ(s.deadline_tolerance_s, 2e-3);
  EXPECT_DOUBLE_EQ(s.target_factor, 1.0);
}

// ---- lateness percentiles ---------------------------------------------------

TEST(LatenessHistogramTest, BinEdges) {
  using H = LatenessHistogram;
  EXPECT_EQ(H::BinOf(-5), 0);
  EXPECT_EQ(H::BinOf(0), 0);
  EXPECT_EQ(H::BinOf(999), 0);
  EXPECT_EQ(H::BinOf(1000), 1);
  EXPECT_EQ(H::BinOf(1047), 1);  // 1 us * 10^(1/50) = 1.0471 us
  EXPECT_EQ(H::BinOf(1048), 2);
  EXPECT_EQ(H::BinOf(9999), 50);
  EXPECT_EQ(H::BinOf(10'000), 51);
  EXPECT_EQ(H::BinOf(99'999'999'999), H::kLogBins);
  EXPECT_EQ(H::BinOf(100'000'000'000), H::kLogBins + 1);  // 100 s: overflow
  EXPECT_EQ(H::BinOf(1'000'000'000'000'000), H::kLogBins + 1);
  EXPECT_EQ(H::BinLowerNs(0), 0.0);
  EXPECT_EQ(H::BinLowerNs(1), 1000.0);
  EXPECT_EQ(H::BinLowerNs(51), 10'000.0);
  EXPECT_EQ(H::BinLowerNs(H::kLogBins + 1), 1e11);
  // Every value lands in the bin whose edges hold it.
  for (std::int64_t v = 1; v < 1'000'000'000'000; v = v * 3 / 2 + 1) {
    const int b = H::BinOf(v);
    EXPECT_LE(H::BinLowerNs(b), static_cast<double>(v)) << v;
    if (b + 1 < H::kNumBins) {
      EXPECT_LT(static_cast<double>(v), H::BinLowerNs(b + 1)) << v;
    }
  }
}

// The exact nearest-rank quantile of a sorted list.
double NearestRank(const std::vector<std::int64_t>& sorted, double p) {
  const auto n = static_cast<double>(sorted.size());
  auto k = static_cast<std::size_t>(std::ceil(p * n - 1e-9));
  k = std::clamp<std::size_t>(k, 1, sorted.size());
  return static_cast<double>(sorted[k - 1]) * 1e-9;
}

// p50 and p99 of a known lateness list, fed through the pacer, are within
// the documented resolution (10^(1/50) - 1 = 4.71 %) of the exact
// nearest-rank values; the maximum and the mean are exact.
TEST(RealtimePacerTest, PercentilesOfAKnownLatenessList) {
  // 1000 latenesses: a spread over 2 us ... 20 ms and ten outliers of 0.3 s.
  std::vector<std::int64_t> late;
  std::uint64_t state = 12345;
  for (int i = 0; i < 990; ++i) {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    const double u = static_cast<double>(state >> 11) / 9007199254740992.0;
    late.push_back(static_cast<std::int64_t>(2000.0 * std::pow(1e4, u)));
  }
  for (int i = 0; i < 10; ++i) late.push_back(300 * kMsNs + i);
  FakeClock clock;
  RealtimePacer p(Factor(1.0), &clock);
  p.Start(0);
  double sum = 0.0;
  for (std::size_t i = 0; i < late.size(); ++i) {
    clock.oversleep_ns = late[i];
    // One instant a second: every lateness is less than the period.
    ASSERT_EQ(p.WaitUntil(static_cast<TimeNs>(i + 1) * kNsPerSec), late[i]);
    sum += static_cast<double>(late[i]);
  }
  std::vector<std::int64_t> sorted = late;
  std::sort(sorted.begin(), sorted.end());
  const PacingStats s = p.Stats();
  const double resolution = std::pow(10.0, 1.0 / 50.0) - 1.0;
  EXPECT_LT(resolution, 0.0472);
  for (const auto& [p_, got] :
       {std::pair{0.50, s.lateness_p50_s}, std::pair{0.99, s.lateness_p99_s}}) {
    const double exact = NearestRank(sorted, p_);
    EXPECT_NEAR(got, exact, resolution * exact) << "p = " << p_;
  }
  EXPECT_DOUBLE_EQ(s.lateness_max_s, ToSeconds(sorted.back()));
  EXPECT_NEAR(s.lateness_mean_s, sum / 1000.0 * 1e-9, 1e-15);
  EXPECT_EQ(s.instants, 1000);
  EXPECT_EQ(s.missed_deadlines,
            std::count_if(late.begin(), late.end(),
                          [](std::int64_t l) { return l > kMsNs; }));
  // Quantiles on a histogram directly: p = 1 is the maximum, p = 0 the
  // smallest bin's estimate, all within the resolution.
  LatenessHistogram h;
  EXPECT_EQ(h.QuantileS(0.5), 0.0);  // empty
  for (std::int64_t v : late) h.Add(v);
  EXPECT_DOUBLE_EQ(h.QuantileS(1.0), ToSeconds(sorted.back()));
  EXPECT_NEAR(h.QuantileS(0.0), ToSeconds(sorted.front()),
              resolution * ToSeconds(sorted.front()));
  for (double q : {0.1, 0.25, 0.75, 0.9, 0.95, 0.999}) {
    const double exact = NearestRank(sorted, q);
    EXPECT_NEAR(h.QuantileS(q), exact, resolution * exact) << "q = " << q;
  }
}

TEST(LatenessHistogramTest, OnTimeRunHasZeroPercentiles) {
  LatenessHistogram h;
  for (int i = 0; i < 100; ++i) h.Add(0);
  EXPECT_EQ(h.QuantileS(0.5), 0.0);
  EXPECT_EQ(h.QuantileS(0.99), 0.0);
  h.Add(400);  // sub-microsecond: within 1 us, never above the maximum
  EXPECT_DOUBLE_EQ(h.QuantileS(1.0), 400e-9);
  EXPECT_LE(h.QuantileS(0.5), 400e-9 * (1.0 + 1e-12));
  EXPECT_EQ(h.count(), 101);
}

// ---- sliding-window factor --------------------------------------------------

// A synthetic timeline at target factor 1, instants every 10 ms: 10 s on
// time; 10 s where each instant's work takes 20 ms of wall time (achieved
// 0.5); then no work, so the run catches up (instants back to back) and
// stays on time for 10 s. The minimum window is the slow phase's 0.5; the
// last window and the overall factor are back at 1.
TEST(RealtimePacerTest, SlidingWindowFactorOnASyntheticTimeline) {
  FakeClock clock;
  RealtimePacer p(Factor(1.0), &clock);  // window 5 s
  p.Start(0);
  const TimeNs dt = 10 * kMsNs;
  TimeNs t = 0;
  // On time for 10 s.
  for (; t < 10 * kNsPerSec; t += dt) p.WaitUntil(t);
  PacingStats s = p.Stats();
  EXPECT_DOUBLE_EQ(s.window_factor, 1.0);
  EXPECT_DOUBLE_EQ(s.window_factor_min, 1.0);
  // Slow: 20 ms of work per 10 ms instant for 10 s of wall time.
  const std::int64_t slow_end = clock.now_ + 10 * kNsPerSec;
  while (clock.now_ < slow_end) {
    p.WaitUntil(t);
    clock.Advance(2 * dt);
    t += dt;
  }
  s = p.Stats();
  EXPECT_DOUBLE_EQ(s.window_factor, 0.5);
  EXPECT_DOUBLE_EQ(s.window_factor_min, 0.5);
  EXPECT_NEAR(s.achieved_factor, 15.0 / 20.0, 1e-3);
  EXPECT_GT(s.missed_deadlines, 400);
  // Fast again: catch up, then on time for more than a window.
  const TimeNs t_end = t + 20 * kNsPerSec;
  for (; t <= t_end; t += dt) p.WaitUntil(t);
  s = p.Stats();
  EXPECT_DOUBLE_EQ(s.window_factor, 1.0);
  EXPECT_DOUBLE_EQ(s.window_factor_min, 0.5);
  EXPECT_DOUBLE_EQ(s.achieved_factor, 1.0);  // back on the timeline
  EXPECT_EQ(clock.now_, p.DeadlineNs(t_end));
  EXPECT_DOUBLE_EQ(s.window_s, 5.0);
}

// A run shorter than one window has one window: the whole run. At factor
// 2 on time every factor is 2.
TEST(RealtimePacerTest, ShortRunIsOneWindow) {
  FakeClock clock;
  RealtimePacer p(Factor(2.0), &clock);
  p.Start(0);
  for (TimeNs t = 0; t <= 4 * kNsPerSec; t += 50 * kMsNs) {
    p.WaitUntil(t);
    clock.Advance(5 * kMsNs);  // 5 ms of work in each 25 ms slot
  }
  const PacingStats s = p.Stats();
  EXPECT_DOUBLE_EQ(s.paced_wall_s, 2.0);
  EXPECT_DOUBLE_EQ(s.window_factor, 2.0);
  EXPECT_DOUBLE_EQ(s.window_factor_min, 2.0);
  EXPECT_DOUBLE_EQ(s.achieved_factor, 2.0);
  EXPECT_EQ(s.missed_deadlines, 0);
  EXPECT_THAT(s.BriefReport(),
              HasSubstr("target x2: 81 instants, 0 missed deadlines"));
}

// ---- the co-simulator's pacing hook -----------------------------------------

// x' = u: the smallest plant.
class Integrator1 final : public Plant {
 public:
  int num_states() const override { return 1; }
  void InitialState(double* x) const override { x[0] = 0.0; }
  void SetInputs(const Controlled& u) override { u_ = u.speed_cmd_mps; }
  void Derivatives(double, const double*, double* xd) const override {
    xd[0] = u_;
  }
  void Outputs(double t, const double* x, PlantOutputs* y) const override {
    y->t_s = t;
    y->x_m = x[0];
  }

 private:
  double u_ = 0.0;
};

// Records the wall time at which each instant's first task ran.
class WakeRecorder final : public SensorTask {
 public:
  explicit WakeRecorder(FakeClock* clock) : clock_(clock) {}
  void Sample(TimeNs t, const PlantOutputs&, Monitored*) override {
    times.push_back(t);
    walls.push_back(clock_->NowNs());
  }
  FakeClock* clock_;
  std::vector<TimeNs> times;
  std::vector<std::int64_t> walls;
};

// Takes 10 ms of (fake) wall time per step, 400 ms at t = 0.5 s.
class SlowController final : public ControllerTask {
 public:
  explicit SlowController(FakeClock* clock) : clock_(clock) {}
  void Step(TimeNs t, const Monitored&, Controlled* c) override {
    c->speed_cmd_mps = 1.0;
    clock_->Advance(t == 500 * kMsNs ? 400 * kMsNs : 10 * kMsNs);
  }
  FakeClock* clock_;
};

// Each instant's tasks start at max(its absolute deadline, the end of the
// previous instant's work); the summary reports the pacing.
TEST(RealtimePacerTest, CoSimulatorPacesEachInstantToItsAbsoluteDeadline) {
  FakeClock clock;
  CoSimOptions o;
  o.duration_ns = 2 * kNsPerSec;
  o.stop_when_controllers_done = false;
  o.realtime_factor = 2.0;
  CoSimulator sim(std::make_unique<Integrator1>(), o);
  sim.set_pacer_clock(&clock);
  auto* rec = static_cast<WakeRecorder*>(sim.AddSensor(
      "wake", std::make_unique<WakeRecorder>(&clock), 100 * kMsNs));
  sim.AddController("slow", std::make_unique<SlowController>(&clock),
                    100 * kMsNs);
  const RunSummary s = sim.Run();
  ASSERT_TRUE(s.ok()) << s.message;
  ASSERT_EQ(rec->times.size(), 21u);
  std::int64_t finish = kEpoch;
  long late = 0;
  for (std::size_t k = 0; k < rec->times.size(); ++k) {
    const std::int64_t deadline = kEpoch + rec->times[k] / 2;
    EXPECT_EQ(rec->walls[k], std::max(deadline, finish)) << "instant " << k;
    if (finish - deadline > kMsNs) ++late;
    finish = rec->walls[k] + (rec->times[k] == 500 * kMsNs ? 400 : 10) * kMsNs;
  }
  // The stall at 0.5 s: the instant at 0.6 s is 350 ms late, each later one
  // 40 ms less (the 50 ms slot less 10 ms of work), to 30 ms at 1.4 s; from
  // 1.5 s on every instant is on time again.
  EXPECT_EQ(late, 9);
  ASSERT_TRUE(s.pacing.has_value());
  EXPECT_EQ(s.pacing->instants, s.instants);
  EXPECT_EQ(s.pacing->missed_deadlines, late);
  EXPECT_DOUBLE_EQ(s.pacing->lateness_max_s, 0.350);
  EXPECT_DOUBLE_EQ(s.pacing->target_factor, 2.0);
  EXPECT_DOUBLE_EQ(s.pacing->achieved_factor, 2.0);  // last instant on time
  EXPECT_THAT(s.BriefReport(),
              HasSubstr("; pacing target x2: 21 instants, 9 missed"));
}

TEST(RealtimePacerTest, UnpacedRunHasNoPacingStats) {
  CoSimOptions o;
  o.duration_ns = kNsPerSec;
  CoSimulator sim(std::make_unique<Integrator1>(), o);
  FakeClock clock;
  sim.set_pacer_clock(&clock);
  sim.AddSensor("wake", std::make_unique<WakeRecorder>(&clock), 100 * kMsNs);
  const RunSummary s = sim.Run();
  EXPECT_FALSE(s.pacing.has_value());
  EXPECT_EQ(clock.sleeps, 0);
  EXPECT_THAT(s.BriefReport(), ::testing::Not(HasSubstr("pacing")));
}

TEST(RealtimePacerTest, CoSimOptionsRejectBadPacing) {
  for (double f : {-1.0, std::nan(""), kInf}) {
    CoSimOptions o;
    o.realtime_factor = f;
    std::string why;
    EXPECT_FALSE(o.IsValid(&why));
    EXPECT_THAT(why, ContainsRegex("^realtime_factor = .*, expected a finite "
                                   "number >= 0 \\(0: as fast as possible\\)"));
    EXPECT_THROW(CoSimulator(std::make_unique<Integrator1>(), o),
                 ArgumentError);
  }
  for (double tol : {0.0, -1.0, std::nan(""), 1e7}) {
    CoSimOptions o;
    o.realtime_factor = 1.0;
    o.deadline_tolerance_s = tol;
    std::string why;
    EXPECT_FALSE(o.IsValid(&why));
    EXPECT_THAT(why, ContainsRegex("^deadline_tolerance_s = .*, expected a "
                                   "finite number of seconds in \\(0, 1e6\\]"));
  }
  CoSimOptions ok;
  ok.realtime_factor = 0.0;
  EXPECT_TRUE(ok.IsValid(nullptr));
  ok.realtime_factor = 3.5;
  EXPECT_TRUE(ok.IsValid(nullptr));
}

// ---- scenario runs on the real clock ----------------------------------------

Scenario SmallScenario(double duration_s) {
  Scenario sc;
  sc.mission.waypoints = {Vec2(0, 0), Vec2(3, 0), Vec2(3.5, 0.5), Vec2(3, 1),
                  Vec2(0, 1)};
  sc.sensors.pose.position_noise_m = 0.005;
  sc.sensors.pose.yaw_noise_rad = 0.01;
  sc.sim.duration_ns = FromSeconds(duration_s);
  sc.sim.stop_when_controllers_done = false;
  sc.sim.integrator.max_step_s = 0.05;
  return sc;
}

// A 2 s scenario at factor 4 cannot take less than 0.5 s of wall time (its
// last instant is at 2 s), and no window or overall factor can exceed the
// target as long as no instant is early. Pacing changes nothing else: the
// trace is bit-identical to an unpaced run's.
TEST(RealtimePacerTest, PacedScenarioTakesAtLeastItsWallTimeAndSameResults) {
  Scenario sc = SmallScenario(2.0);
  const ScenarioResult fast = RunScenario(sc);
  ASSERT_TRUE(fast.run.ok()) << fast.run.message;
  EXPECT_FALSE(fast.run.pacing.has_value());
  sc.sim.realtime_factor = 4.0;
  const ScenarioResult paced = RunScenario(sc);
  ASSERT_TRUE(paced.run.ok()) << paced.run.message;
  ASSERT_TRUE(paced.run.pacing.has_value());
  const PacingStats& p = *paced.run.pacing;
  EXPECT_GE(paced.run.wall_time_s, 0.5);
  EXPECT_GE(p.paced_wall_s, 0.5);
  EXPECT_LE(p.achieved_factor, 4.0 * (1.0 + 1e-9));
  EXPECT_GT(p.achieved_factor, 0.0);
  EXPECT_EQ(p.instants, paced.run.instants);
  EXPECT_LE(p.lateness_p50_s, p.lateness_p99_s);
  EXPECT_LE(p.lateness_p99_s, p.lateness_max_s * (1.0 + 1e-12));
  EXPECT_LE(p.lateness_max_s, 60.0);  // generous: a shared, loaded machine
  ASSERT_EQ(fast.trace.size(), paced.trace.size());
  for (std::size_t i = 0; i < fast.trace.size(); ++i) {
    ASSERT_EQ(fast.trace[i].x_m, paced.trace[i].x_m) << i;
    ASSERT_EQ(fast.trace[i].y_m, paced.trace[i].y_m) << i;
    ASSERT_EQ(fast.trace[i].steer_cmd_rad, paced.trace[i].steer_cmd_rad) << i;
  }
  EXPECT_EQ(fast.run.integrator.steps, paced.run.integrator.steps);
}

// The paced step loop allocates nothing either: at factor 1000 a 30 s run
// makes exactly as many allocations as a 10 s run, for every vehicle model,
// with friction regions (state events) and actuator dead times.
class PacedStepLoopAllocationTest
    : public testing::TestWithParam<VehicleModel> {};

TEST_P(PacedStepLoopAllocationTest, PacedStepLoopDoesNotAllocate) {
  FURROW_SKIP_WITHOUT_ALLOCATION_COUNTING();
  auto count = [](double duration) {
    Scenario sc = SmallScenario(duration);
    sc.sim.realtime_factor = 1000.0;
    sc.vehicle.model = GetParam();
    FrictionMap map(0.8);
    map.AddRegion(
        {"wet", {Vec2(1, -5), Vec2(2, -5), Vec2(2, 5), Vec2(1, 5)}, 0.3});
    sc.vehicle.dynamic.terrain = map;
    sc.vehicle.four_wheel.terrain = map;
    sc.vehicle.differential.terrain = map;
    sc.vehicle.differential.speed_steer_commands = true;
    sc.vehicle.steer_dead_time_ns = 120 * kMsNs;
    sc.vehicle.drive_dead_time_ns = 70 * kMsNs;
    const long before = g_allocs.load();
    const ScenarioResult r = RunScenario(sc);
    const long after = g_allocs.load();
    EXPECT_TRUE(r.run.ok()) << r.run.message;
    EXPECT_GT(r.run.instants, 100);
    EXPECT_TRUE(r.run.pacing.has_value());
    EXPECT_GE(r.run.wall_time_s, duration / 1000.0);
    return after - before;
  };
  const long short_run = count(10.0);
  const long long_run = count(30.0);
  EXPECT_GT(short_run, 0);  // the counter does count
  EXPECT_EQ(long_run, short_run);
}

INSTANTIATE_TEST_SUITE_P(AllModels, PacedStepLoopAllocationTest,
                         testing::Values(VehicleModel::kKinematicBicycle,
                                         VehicleModel::kDynamicBicycle,
                                         VehicleModel::kFourWheel,
                                         VehicleModel::kDifferentialDrive),
                         [](const testing::TestParamInfo<VehicleModel>& param) {
                           return std::string(VehicleModelName(param.param));
                         });

}  // namespace
}  // namespace furrow
