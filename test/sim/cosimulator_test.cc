// Pins the co-simulator's step semantics (DESIGN.md section 2): order within
// an instant, zero-order hold with re-initialisation, state events located by
// root finding, failure as a status, early stop, determinism, and no heap
// allocation in the step loop.
#include "furrow/sim/cosimulator.h"

#include <gtest/gtest.h>

#include <tuple>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <string>
#include <vector>

#include "furrow/core/angles.h"
#include "furrow/core/error.h"
#include "furrow/plant/dynamic_bicycle.h"
#include "furrow/sim/scenario_runner.h"
#include "../integrator_methods.h"

#include "counting_allocator.h"  // counts every allocation in g_allocs

namespace furrow {
namespace {

constexpr TimeNs kMs = 1'000'000;

// x' = u (speed_cmd), a single integrator with optional root x - threshold.
class Integrator1 final : public Plant {
 public:
  explicit Integrator1(double threshold = -1.0) : threshold_(threshold) {}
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
  int num_roots() const override { return threshold_ > 0 ? 1 : 0; }
  void Roots(double, const double* x, double* g) const override {
    g[0] = x[0] - threshold_;
  }

 private:
  double threshold_;
  double u_ = 0.0;
};

struct Log {
  std::vector<std::string> entries;
};

class CopySensor final : public SensorTask {
 public:
  CopySensor(Log* log) : log_(log) {}
  void Sample(TimeNs t, const PlantOutputs& y, Monitored* m) override {
    m->pose.valid = true;
    m->pose.stamp_ns = t;
    m->pose.x_m = y.x_m;
    log_->entries.push_back("sensor@" + std::to_string(t / kMs));
  }
  Log* log_;
};

// Commands speed 1 until 1 s, then 0.5; records what it saw.
class StepController final : public ControllerTask {
 public:
  StepController(Log* log) : log_(log) {}
  void Step(TimeNs t, const Monitored& m, Controlled* c) override {
    seen_stamp = m.pose.stamp_ns;
    c->speed_cmd_mps = t < kNsPerSec ? 1.0 : 0.5;
    log_->entries.push_back("controller@" + std::to_string(t / kMs));
  }
  TimeNs seen_stamp = -1;
  Log* log_;
};

class RecordingObserver final : public ObserverTask {
 public:
  RecordingObserver(Log* log) : log_(log) {}
  void Observe(const Snapshot& s) override {
    xs.push_back(s.truth->x_m);
    ys.push_back(s.truth->y_m);
    cmds.push_back(s.controlled->speed_cmd_mps);
    if (log_ != nullptr) {
      log_->entries.push_back("observer@" + std::to_string(s.t_ns / kMs));
    }
  }
  std::vector<double> xs, ys, cmds;
  Log* log_;
};

CoSimOptions Options(double duration_s) {
  CoSimOptions o;
  o.duration_ns = FromSeconds(duration_s);
  o.integrator.rel_tol = 1e-10;
  o.integrator.abs_tol = 1e-12;
  o.stop_when_controllers_done = false;
  return o;
}

// Within one instant: sensor, then controller (which sees that sample), then
// observer (which sees the command written at the same instant), whatever
// the declaration order.
TEST(CoSimulatorTest, OrderWithinAnInstant) {
  Log log;
  CoSimulator sim(std::make_unique<Integrator1>(), Options(0.2));
  auto* obs = static_cast<RecordingObserver*>(sim.AddObserver(
      "obs", std::make_unique<RecordingObserver>(&log), 100 * kMs));
  auto* ctl = static_cast<StepController*>(sim.AddController(
      "ctl", std::make_unique<StepController>(&log), 100 * kMs));
  sim.AddSensor("sen", std::make_unique<CopySensor>(&log), 100 * kMs);
  const RunSummary s = sim.Run();
  ASSERT_TRUE(s.ok()) << s.message;
  const std::vector<std::string> expected = {
      "sensor@0",   "controller@0",   "observer@0",
      "sensor@100", "controller@100", "observer@100",
      "sensor@200", "controller@200", "observer@200"};
  EXPECT_EQ(log.entries, expected);
  EXPECT_EQ(ctl->seen_stamp, 200 * kMs);
  EXPECT_DOUBLE_EQ(obs->cmds.front(), 1.0);
}

// Zero-order hold: x' = u with u = 1 until 1 s, 0.5 after, so x(t) is exact
// piecewise linear; CVODE is re-initialised once, where u changed.
TEST(CoSimulatorTest, ZeroOrderHoldAndReinitialisation) {
  CoSimulator sim(std::make_unique<Integrator1>(), Options(2.0));
  Log log;
  sim.AddController("ctl", std::make_unique<StepController>(&log), 100 * kMs);
  auto* obs = static_cast<RecordingObserver*>(sim.AddObserver(
      "obs", std::make_unique<RecordingObserver>(nullptr), 250 * kMs));
  const RunSummary s = sim.Run();
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(s.end_time_ns, 2 * kNsPerSec);
  ASSERT_EQ(obs->xs.size(), 9u);  // 0, 0.25, ..., 2.0
  for (std::size_t i = 0; i < obs->xs.size(); ++i) {
    const double t = 0.25 * static_cast<double>(i);
    const double exact = t <= 1.0 ? t : 1.0 + 0.5 * (t - 1.0);
    EXPECT_NEAR(obs->xs[i], exact, 1e-9) << "t = " << t;
  }
  EXPECT_EQ(s.input_changes, 2);  // 0 -> 1 at t = 0, 1 -> 0.5 at t = 1 s
  EXPECT_EQ(s.integrator.reinits, 2);
}

// A state event: x' = 1 crosses 0.35 at t = 0.35 s, between the 100 ms
// controller instants; the handler runs there with the located state.
class EventRecorder final : public StateEventHandler {
 public:
  void OnStateEvent(TimeNs t, int root, int dir, const PlantOutputs& y,
                    Monitored*) override {
    times.push_back(t);
    roots.push_back(root);
    dirs.push_back(dir);
    xs.push_back(y.x_m);
  }
  std::vector<TimeNs> times;
  std::vector<int> roots, dirs;
  std::vector<double> xs;
};

class ConstantSpeed final : public ControllerTask {
 public:
  void Step(TimeNs, const Monitored&, Controlled* c) override {
    c->speed_cmd_mps = 1.0;
  }
};

TEST(CoSimulatorTest, StateEventsAreLocatedByRootFinding) {
  CoSimulator sim(std::make_unique<Integrator1>(0.35), Options(1.0));
  sim.AddController("ctl", std::make_unique<ConstantSpeed>(), 100 * kMs);
  auto* ev = static_cast<EventRecorder*>(
      sim.AddStateEventHandler(std::make_unique<EventRecorder>()));
  const RunSummary s = sim.Run();
  ASSERT_TRUE(s.ok()) << s.message;
  ASSERT_EQ(ev->times.size(), 1u);
  EXPECT_NEAR(static_cast<double>(ev->times[0]), 350.0 * kMs, 2.0);
  EXPECT_EQ(ev->roots[0], 0);
  EXPECT_EQ(ev->dirs[0], 1);
  EXPECT_NEAR(ev->xs[0], 0.35, 1e-9);
  EXPECT_EQ(s.state_events, 1);
}

// A plant whose state blows up (x' = x^2): the run ends with status failed,
// the time and CVODE's message, and what was recorded is kept.
class BlowUpPlant final : public Plant {
 public:
  int num_states() const override { return 1; }
  void InitialState(double* x) const override { x[0] = 1.0; }
  void SetInputs(const Controlled&) override {}
  void Derivatives(double, const double* x, double* xd) const override {
    xd[0] = x[0] * x[0];
  }
  void Outputs(double t, const double* x, PlantOutputs* y) const override {
    y->t_s = t;
    y->x_m = x[0];
  }
};

TEST(CoSimulatorTest, SolverFailureIsARunStatus) {
  CoSimOptions o = Options(5.0);
  o.integrator.max_num_steps = 2000;
  CoSimulator sim(std::make_unique<BlowUpPlant>(), o);
  auto* obs = static_cast<RecordingObserver*>(sim.AddObserver(
      "obs", std::make_unique<RecordingObserver>(nullptr), 100 * kMs));
  const RunSummary s = sim.Run();
  EXPECT_EQ(s.status, RunStatus::kFailed);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message.find("integrator failed at t = "), std::string::npos)
      << s.message;
  EXPECT_LE(s.end_time_ns, kNsPerSec);  // the blow-up is at t = 1 s
  EXPECT_EQ(obs->xs.size(), 10u);  // samples at 0 .. 0.9 s are kept
}

class FinishesAt final : public ControllerTask {
 public:
  explicit FinishesAt(TimeNs t) : t_(t) {}
  void Step(TimeNs t, const Monitored&, Controlled*) override {
    done_ = t >= t_;
  }
  bool done() const override { return done_; }

 private:
  TimeNs t_;
  bool done_ = false;
};

TEST(CoSimulatorTest, StopsWhenControllersAreDone) {
  CoSimOptions o = Options(10.0);
  o.stop_when_controllers_done = true;
  CoSimulator sim(std::make_unique<Integrator1>(), o);
  sim.AddController("a", std::make_unique<FinishesAt>(3 * kNsPerSec), 500 * kMs);
  sim.AddController("b", std::make_unique<FinishesAt>(4 * kNsPerSec), 500 * kMs);
  const RunSummary s = sim.Run();
  EXPECT_EQ(s.status, RunStatus::kControllersDone);
  EXPECT_EQ(s.end_time_ns, 4 * kNsPerSec);
}

// x' = steer command: the plant integrates what it holds, so the actuator
// dead time shows as an exact shift of the ramp.
class SteerIntegrator final : public Plant {
 public:
  int num_states() const override { return 2; }
  void InitialState(double* x) const override { x[0] = x[1] = 0.0; }
  void SetInputs(const Controlled& u) override { u_ = u; }
  void Derivatives(double, const double*, double* xd) const override {
    xd[0] = u_.steer_cmd_rad;
    xd[1] = u_.speed_cmd_mps;
  }
  void Outputs(double t, const double* x, PlantOutputs* y) const override {
    y->t_s = t;
    y->x_m = x[0];
    y->y_m = x[1];
  }

 private:
  Controlled u_;
};

class StepAt1s final : public ControllerTask {
 public:
  void Step(TimeNs t, const Monitored&, Controlled* c) override {
    c->steer_cmd_rad = t >= kNsPerSec ? 1.0 : 0.0;
    c->speed_cmd_mps = t >= kNsPerSec ? 2.0 : 0.0;
  }
};

// Dead times: a steer command written at 1 s reaches the plant at 1.25 s,
// a drive command at 1.4 s; the plant integrates them from exactly then.
TEST(CoSimulatorTest, ActuatorDeadTimesDelayCommandsExactly) {
  CoSimOptions o = Options(2.0);
  o.steer_dead_time_ns = 250 * kMs;
  o.drive_dead_time_ns = 400 * kMs;
  CoSimulator sim(std::make_unique<SteerIntegrator>(), o);
  sim.AddController("step", std::make_unique<StepAt1s>(), 100 * kMs);
  auto* obs = static_cast<RecordingObserver*>(sim.AddObserver(
      "obs", std::make_unique<RecordingObserver>(nullptr), 1000 * kMs));
  const RunSummary s = sim.Run();
  ASSERT_TRUE(s.ok()) << s.message;
  ASSERT_EQ(obs->xs.size(), 3u);
  EXPECT_NEAR(obs->xs[2], 1.0 * (2.0 - 1.25), 1e-9);
  EXPECT_NEAR(sim.applied().speed_cmd_mps, 2.0, 0.0);
  // y integrates the drive command from 1.4 s at 2: 1.2 at t = 2 s.
  EXPECT_NEAR(obs->ys[2], 2.0 * (2.0 - 1.4), 1e-9);
}

// Deliveries of the two groups interleave in time order: a steer change at
// 0 s through a 0.2 s dead time and a speed change at 0.1 s through a
// 0.05 s one reach the plant at 0.2 s and 0.15 s.
class SteerThenSpeed final : public ControllerTask {
 public:
  void Step(TimeNs t, const Monitored&, Controlled* c) override {
    c->steer_cmd_rad = 1.0;
    c->speed_cmd_mps = t >= 100 * kMs ? 1.0 : 0.0;
  }
};

TEST(CoSimulatorTest, DeadTimeDeliveriesInterleaveInTimeOrder) {
  CoSimOptions o = Options(1.0);
  o.steer_dead_time_ns = 200 * kMs;
  o.drive_dead_time_ns = 50 * kMs;
  CoSimulator sim(std::make_unique<SteerIntegrator>(), o);
  sim.AddController("c", std::make_unique<SteerThenSpeed>(), 100 * kMs);
  auto* obs = static_cast<RecordingObserver*>(sim.AddObserver(
      "obs", std::make_unique<RecordingObserver>(nullptr), 1000 * kMs));
  ASSERT_TRUE(sim.Run().ok());
  EXPECT_NEAR(obs->xs.back(), 1.0 - 0.2, 1e-9);   // steer from 0.2 s
  EXPECT_NEAR(obs->ys.back(), 1.0 - 0.15, 1e-9);  // speed from 0.15 s
}

// Recorded commands replayed at their own instants (a time list), held in
// between: x' = steer integrates a staircase exactly.
class Replay final : public ControllerTask {
 public:
  void Step(TimeNs t, const Monitored&, Controlled* c) override {
    c->steer_cmd_rad = static_cast<double>(t) / static_cast<double>(kNsPerSec);
  }
};

TEST(CoSimulatorTest, TimedControllerFiresAtItsInstants) {
  CoSimulator sim(std::make_unique<SteerIntegrator>(), Options(2.0));
  // Commands 0.3 from 0.3 s, 0.7 from 0.7 s, 1.5 from 1.5 s.
  sim.AddTimedController("replay", std::make_unique<Replay>(),
                         {300 * kMs, 700 * kMs, 1500 * kMs});
  auto* obs = static_cast<RecordingObserver*>(sim.AddObserver(
      "obs", std::make_unique<RecordingObserver>(nullptr), 2000 * kMs));
  const RunSummary s = sim.Run();
  ASSERT_TRUE(s.ok()) << s.message;
  // 0.3 * 0.4 + 0.7 * 0.8 + 1.5 * 0.5 = 0.12 + 0.56 + 0.75 = 1.43
  EXPECT_NEAR(obs->xs.back(), 1.43, 1e-9);
}

TEST(CoSimulatorTest, RejectsBadOptions) {
  CoSimOptions o;
  o.duration_ns = 0;
  EXPECT_THROW(CoSimulator(std::make_unique<Integrator1>(), o), ArgumentError);
}

Scenario SmallScenario(double duration_s) {
  Scenario sc;
  sc.mission.waypoints = {Vec2(0, 0), Vec2(3, 0), Vec2(3.5, 0.5), Vec2(3, 1),
                  Vec2(0, 1)};
  sc.sensors.pose.position_noise_m = 0.005;  // exercise the random stream
  sc.sensors.pose.yaw_noise_rad = 0.01;
  sc.sim.duration_ns = FromSeconds(duration_s);
  sc.sim.stop_when_controllers_done = false;
  sc.sim.integrator.max_step_s = 0.05;
  return sc;
}

// After initialisation the step loop allocates nothing: a 30 s run makes
// exactly as many allocations as a 10 s run (set-up only), for every vehicle
// model and every integration method, with friction regions (state events)
// and actuator dead times.
class StepLoopAllocationTest
    : public testing::TestWithParam<
          std::tuple<VehicleModel, IntegratorOptions::Method>> {};

TEST_P(StepLoopAllocationTest, StepLoopDoesNotAllocate) {
  FURROW_SKIP_WITHOUT_ALLOCATION_COUNTING();
  auto count = [](double duration) {
    Scenario sc = SmallScenario(duration);
    sc.vehicle.model = std::get<0>(GetParam());
    sc.sim.integrator.method = std::get<1>(GetParam());
    FrictionMap map(0.8);
    map.AddRegion({"wet", {Vec2(1, -5), Vec2(2, -5), Vec2(2, 5), Vec2(1, 5)}, 0.3});
    sc.vehicle.dynamic.terrain = map;
    sc.vehicle.four_wheel.terrain = map;
    sc.vehicle.differential.terrain = map;
    sc.vehicle.differential.speed_steer_commands = true;
    sc.vehicle.steer_dead_time_ns = 120 * kMs;
    sc.vehicle.drive_dead_time_ns = 70 * kMs;
    const long before = g_allocs.load();
    const ScenarioResult r = RunScenario(sc);
    const long after = g_allocs.load();
    EXPECT_TRUE(r.run.ok()) << r.run.message;
    EXPECT_GT(r.run.instants, 100);
    return after - before;
  };
  const long short_run = count(10.0);
  const long long_run = count(30.0);
  EXPECT_GT(short_run, 0);  // the counter does count
  EXPECT_EQ(long_run, short_run);
}

INSTANTIATE_TEST_SUITE_P(
    AllModelsAndMethods, StepLoopAllocationTest,
    testing::Combine(
        testing::Values(VehicleModel::kKinematicBicycle,
                        VehicleModel::kDynamicBicycle, VehicleModel::kFourWheel,
                        VehicleModel::kDifferentialDrive),
        testing::ValuesIn(kAllIntegratorMethods)),
    [](const testing::TestParamInfo<
        std::tuple<VehicleModel, IntegratorOptions::Method>>& param) {
      return std::string(VehicleModelName(std::get<0>(param.param))) + "_" +
             IntegratorMethodName(std::get<1>(param.param));
    });

// Same scenario and seed: bit-identical traces; another seed differs.
TEST(CoSimulatorTest, SameSeedSameTrace) {
  auto run = [](std::uint64_t seed) {
    Scenario sc = SmallScenario(20.0);
    sc.seed = seed;
    return RunScenario(sc).trace;
  };
  const auto a = run(7), b = run(7), c = run(8);
  ASSERT_EQ(a.size(), b.size());
  bool same = true, differs = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    same = same && a[i].x_m == b[i].x_m && a[i].y_m == b[i].y_m &&
           a[i].yaw_rad == b[i].yaw_rad && a[i].steer_cmd_rad == b[i].steer_cmd_rad;
    differs = differs || (i < c.size() && a[i].steer_cmd_rad != c[i].steer_cmd_rad);
  }
  EXPECT_TRUE(same);
  EXPECT_TRUE(differs);
}

}  // namespace
}  // namespace furrow

namespace furrow {
namespace {

// Records every sample a sensor takes: its instant and the true state.
class TruthSensor final : public SensorTask {
 public:
  void Sample(TimeNs t, const PlantOutputs& y, Monitored*) override {
    t_ns.push_back(t);
    x.push_back(y.x_m);
    yaw.push_back(y.yaw_rad);
    v.push_back(y.lateral_speed_mps);
  }
  std::vector<TimeNs> t_ns;
  std::vector<double> x, yaw, v;
};

// A steer that changes every control tick (a new command at every 50 ms).
class WeaveController final : public ControllerTask {
 public:
  void Step(TimeNs t, const Monitored&, Controlled* c) override {
    c->speed_cmd_mps = 1.5;
    c->steer_cmd_rad = 0.15 * std::sin(2.0 * kPi * ToSeconds(t) / 7.0);
  }
};

struct SampledRun {
  RunSummary summary;
  TruthSensor* sensor = nullptr;
  std::unique_ptr<CoSimulator> sim;
};

SampledRun RunSampled(IntegratorOptions::Method m, bool interpolate) {
  DynamicBicycleParams p;
  p.initial_speed_mps = 1.5;
  CoSimOptions o;
  o.duration_ns = 30 * kNsPerSec;
  o.stop_when_controllers_done = false;
  o.integrator.method = m;
  o.integrator.rel_tol = 1e-8;
  o.integrator.abs_tol = 1e-10;
  o.interpolate_samples = interpolate;
  SampledRun r;
  r.sim = std::make_unique<CoSimulator>(std::make_unique<DynamicBicycle>(p), o);
  // A 100 Hz sensor offset by 3 ms from the 20 Hz controller: most of its
  // instants fall between two controller instants.
  r.sensor = static_cast<TruthSensor*>(r.sim->AddSensor(
      "truth", std::make_unique<TruthSensor>(), 10 * kMs, 3 * kMs));
  r.sim->AddController("weave", std::make_unique<WeaveController>(),
                       50 * kMs);
  r.summary = r.sim->Run();
  return r;
}

class DenseSamplingTest
    : public testing::TestWithParam<IntegratorOptions::Method> {};

// Sensor instants between controller instants read the integrator's dense
// output: taken at exactly offset + k * period, within the integration
// tolerance of the values of an integrator stopped at each of them, and the
// integrator is stopped only at the controller instants.
TEST_P(DenseSamplingTest, SamplesMatchAStoppedIntegrator) {
  const SampledRun dense = RunSampled(GetParam(), true);
  const SampledRun stopped = RunSampled(GetParam(), false);
  ASSERT_TRUE(dense.summary.ok()) << dense.summary.message;
  ASSERT_TRUE(stopped.summary.ok()) << stopped.summary.message;
  const TruthSensor& a = *dense.sensor;
  const TruthSensor& b = *stopped.sensor;
  ASSERT_EQ(a.t_ns.size(), 3000u);
  ASSERT_EQ(a.t_ns.size(), b.t_ns.size());
  double worst_x = 0.0, worst_yaw = 0.0, worst_v = 0.0;
  for (std::size_t k = 0; k < a.t_ns.size(); ++k) {
    EXPECT_EQ(a.t_ns[k], 3 * kMs + static_cast<TimeNs>(k) * 10 * kMs);
    EXPECT_EQ(a.t_ns[k], b.t_ns[k]);
    worst_x = std::max(worst_x, std::fabs(a.x[k] - b.x[k]));
    worst_yaw = std::max(worst_yaw, std::fabs(a.yaw[k] - b.yaw[k]));
    worst_v = std::max(worst_v, std::fabs(a.v[k] - b.v[k]));
  }
  // 45 m driven at rel_tol 1e-8: both runs are within a few 1e-7 m of the
  // exact path, so of each other.
  EXPECT_LT(worst_x, 1e-6);
  EXPECT_LT(worst_yaw, 1e-7);
  EXPECT_LT(worst_v, 1e-7);
  // Stops: one per controller instant (600) with interpolation; one per
  // instant where any task runs (600 + 3000) without.
  EXPECT_EQ(dense.summary.integrator.stops, 600);
  EXPECT_EQ(dense.summary.integrator.interpolations, 3000);
  EXPECT_EQ(stopped.summary.integrator.stops, 3600);
  EXPECT_EQ(stopped.summary.integrator.interpolations, 0);
}

INSTANTIATE_TEST_SUITE_P(
    AllMethods, DenseSamplingTest,
    testing::ValuesIn(kAllIntegratorMethods), MethodTestName);

}  // namespace
}  // namespace furrow
