// Benchmarks: the default scenario end to end (reported as a real-time
// factor), and the hot pieces of the step loop. Run with repetitions and
// read medians:  build/bench/furrow_bench --benchmark_repetitions=5
//                --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <vector>

#include "furrow/io/scenario_loader.h"
#include "furrow/plant/kinematic_bicycle.h"
#include "furrow/sim/scenario_runner.h"
#include "furrow/sim/scheduler.h"

namespace furrow {
namespace {

// The whole default scenario: 355.75 simulated seconds per iteration.
void BM_DefaultScenario(benchmark::State& state) {
  const LoadedScenario loaded =
      LoadScenario(FURROW_SOURCE_DIR "/config/scenarios/lego_tractor.yaml");
  double sim_s = 0.0;
  long steps = 0;
  for (auto _ : state) {
    ScenarioResult r = RunScenario(loaded.scenario);
    sim_s += ToSeconds(r.run.end_time_ns);
    steps += r.run.integrator.steps;
    benchmark::DoNotOptimize(r.xte.max_abs_m);
  }
  // Simulated seconds per wall second.
  state.counters["realtime_factor"] =
      benchmark::Counter(sim_s, benchmark::Counter::kIsRate);
  state.counters["cvode_steps"] = benchmark::Counter(
      static_cast<double>(steps), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_DefaultScenario)->Unit(benchmark::kMillisecond);

// One right-hand-side evaluation of the kinematic bicycle.
void BM_KinematicBicycleRhs(benchmark::State& state) {
  KinematicBicycle bike{KinematicBicycleParams{}};
  bike.SetInputs(Controlled{0.2, 0.1});
  double x[KinematicBicycle::kNumStates] = {1.0, 2.0, 0.3, 0.05, 0.19, 4.0};
  double xd[KinematicBicycle::kNumStates];
  for (auto _ : state) {
    bike.Derivatives(0.0, x, xd);
    benchmark::DoNotOptimize(xd);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_KinematicBicycleRhs);

// Popping one instant of a scheduler holding the default scenario's three
// periodic tasks.
void BM_SchedulerPopDue(benchmark::State& state) {
  Scheduler s;
  s.AddPeriodic("pose", 50'000'000, 0, Stage::kSensor);
  s.AddPeriodic("tracker", 50'000'000, 0, Stage::kController);
  s.AddPeriodic("recorder", 50'000'000, 0, Stage::kPublisher);
  std::vector<Firing> due;
  due.reserve(4);
  for (auto _ : state) {
    benchmark::DoNotOptimize(s.PopDue(&due));
  }
}
BENCHMARK(BM_SchedulerPopDue);

}  // namespace
}  // namespace furrow

BENCHMARK_MAIN();
