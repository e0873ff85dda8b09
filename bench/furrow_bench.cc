// Benchmarks: every shipped scenario end to end with each integrator method
// (reported as a real-time factor, with solver work per control tick), the
// hot pieces of the step loop, and study throughput.
// Run with repetitions and read medians (scripts/bench.sh does):
//                build/bench/furrow_bench --benchmark_repetitions=5
//                --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "furrow/core/angles.h"
#include "furrow/core/blas_threads.h"
#include "furrow/deploy/controller_node.h"
#include "furrow/deploy/software_in_the_loop.h"
#include "furrow/dse/study.h"
#include "furrow/config/mission_loader.h"
#include "furrow/io/scenario_loader.h"
#include "furrow/lcm/event_log.h"
#include "furrow/plant/kinematic_bicycle.h"
#include "furrow/plant/vehicle.h"
#include "furrow/sim/cosimulator.h"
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

// ---- every shipped scenario, end to end ------------------------------------

// How a scenario benchmark sets the integrator.
enum class MethodChoice {
  kScenario,   ///< As the scenario file says (the shipped defaults).
  kReference,  ///< The reference: BDF stopped at every instant where a task
               ///< runs, restarted with CVODE's own initial step.
  kDopri5, kRos34pw2, kErk, kAdams,
  kBdf,  ///< That method, the scenario's tolerances.
};

const char* ChoiceName(MethodChoice c) {
  switch (c) {
    case MethodChoice::kScenario: return "default";
    case MethodChoice::kReference: return "reference_bdf";
    case MethodChoice::kDopri5: return "dopri5";
    case MethodChoice::kRos34pw2: return "ros34pw2";
    case MethodChoice::kErk: return "erk";
    case MethodChoice::kAdams: return "adams";
    case MethodChoice::kBdf: return "bdf";
  }
  return "?";
}

void ApplyChoice(MethodChoice c, Scenario* s) {
  IntegratorOptions& o = s->sim.integrator;
  switch (c) {
    case MethodChoice::kScenario: return;
    case MethodChoice::kReference:
      o.method = IntegratorOptions::Method::kBdf;
      o.warm_restart = false;
      s->sim.interpolate_samples = false;
      return;
    case MethodChoice::kDopri5: o.method = IntegratorOptions::Method::kDopri5; return;
    case MethodChoice::kRos34pw2: o.method = IntegratorOptions::Method::kRos34pw2; return;
    case MethodChoice::kErk: o.method = IntegratorOptions::Method::kErk; return;
    case MethodChoice::kAdams: o.method = IntegratorOptions::Method::kAdams; return;
    case MethodChoice::kBdf: o.method = IntegratorOptions::Method::kBdf; return;
  }
}

// One whole run of a shipped scenario per iteration (RunScenario: the
// co-simulation with its sensors, controller and metrics; loading is
// outside the timing). realtime_factor = simulated s per wall s; per
// control tick (controller and estimator firings): integrator steps,
// right-hand-side evaluations, stops (returns at a stop time) and
// re-initialisations.
void BM_Scenario(benchmark::State& state, const std::string& name,
                 MethodChoice choice) {
  Scenario sc = LoadScenario(FURROW_SOURCE_DIR "/config/scenarios/" + name +
                             ".yaml")
                    .scenario;
  ApplyChoice(choice, &sc);
  double sim_s = 0.0;
  RunSummary last;
  for (auto _ : state) {
    ScenarioResult r = RunScenario(sc);
    if (!r.run.ok()) {
      state.SkipWithError(r.run.message.c_str());
      break;
    }
    sim_s += ToSeconds(r.run.end_time_ns);
    last = r.run;
    benchmark::DoNotOptimize(r.xte.max_abs_m);
  }
  const double ticks =
      static_cast<double>(std::max<long>(last.control_firings, 1));
  state.counters["realtime_factor"] =
      benchmark::Counter(sim_s, benchmark::Counter::kIsRate);
  auto per_tick = [ticks](long n) { return static_cast<double>(n) / ticks; };
  state.counters["steps_per_tick"] = per_tick(last.integrator.steps);
  state.counters["rhs_per_tick"] = per_tick(last.integrator.rhs_evals);
  state.counters["stops_per_tick"] = per_tick(last.integrator.stops);
  state.counters["reinits_per_tick"] = per_tick(last.integrator.reinits);
  state.counters["ticks"] = ticks;
}

// Every scenario in config/scenarios, in name order.
std::vector<std::string> ShippedScenarios() {
  std::vector<std::string> names;
  for (const auto& e :
       std::filesystem::directory_iterator(FURROW_SOURCE_DIR "/config/scenarios")) {
    if (e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace
void RegisterScenarioBenchmarks();
namespace {
}  // namespace
// Reading a scenario file: the simulator's LoadScenario (vehicle, URDF,
// sensors, world, controller against the plant's facts, route), and the
// controller process's LoadMissionConfig (the same file without the
// simulator). A study loads the scenario once per run, so this is its
// per-run set-up cost.
void BM_LoadScenario(benchmark::State& state, const std::string& name,
                     bool controller_process) {
  const std::string path = FURROW_SOURCE_DIR "/config/scenarios/" + name + ".yaml";
  for (auto _ : state) {
    if (controller_process) {
      benchmark::DoNotOptimize(LoadMissionConfig(path).mission.control_period_ns);
    } else {
      benchmark::DoNotOptimize(LoadScenario(path).scenario.mission.control_period_ns);
    }
  }
}

void RegisterScenarioBenchmarks() {
  for (const char* name : {"lego_tractor", "asubot_route", "mink_feeding"}) {
    for (bool ctl : {false, true}) {
      benchmark::RegisterBenchmark(
          (std::string(ctl ? "BM_LoadMissionConfig/" : "BM_LoadScenario/") + name)
              .c_str(),
          [name, ctl](benchmark::State& st) { BM_LoadScenario(st, name, ctl); })
          ->Unit(benchmark::kMicrosecond);
    }
  }
  for (const std::string& name : ShippedScenarios()) {
    for (MethodChoice c :
         {MethodChoice::kScenario, MethodChoice::kReference,
          MethodChoice::kDopri5, MethodChoice::kRos34pw2, MethodChoice::kErk,
          MethodChoice::kAdams, MethodChoice::kBdf}) {
      benchmark::RegisterBenchmark(
          (std::string("BM_Scenario/") + name + "/" + ChoiceName(c)).c_str(),
          [name, c](benchmark::State& st) { BM_Scenario(st, name, c); })
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
    }
  }
}
namespace {

// One right-hand-side evaluation of the kinematic bicycle.
void BM_KinematicBicycleRhs(benchmark::State& state) {
  KinematicBicycle bike{KinematicBicycleParams{}};
  bike.SetInputs(Controlled{0.2, 0.1});
  double x[KinematicBicycle::kNumStates] = {1.0, 2.0, 0.3, 0.05, 0.19, 4.0};
  double xd[KinematicBicycle::kNumStates];
  for (auto _ : state) {
    benchmark::DoNotOptimize(x);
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

// ---- per-model costs: one right-hand side, and a 300 s open-loop run ------

// Speed (m/s) and steer amplitude (rad) representative of each model's
// vehicle: the LEGO tractor, the ASuBot garden tractor, the mink feeder and a
// small skid-steer robot (whose amplitude is a side-speed difference, m/s).
struct ModelDrive {
  double speed_mps;
  double steer_amplitude;
};
ModelDrive DriveFor(VehicleModel m) {
  switch (m) {
    case VehicleModel::kKinematicBicycle: return {0.3, 0.3};
    case VehicleModel::kDynamicBicycle: return {1.5, 0.1};
    case VehicleModel::kFourWheel: return {0.25, 0.2};
    case VehicleModel::kDifferentialDrive: return {0.5, 0.1};
  }
  return {0.0, 0.0};
}

// The model with its default parameters, already moving at its speed.
VehicleSpec SpecFor(VehicleModel m) {
  VehicleSpec spec;
  spec.model = m;
  spec.SetInitial(Pose2{}, DriveFor(m).speed_mps);
  return spec;
}

// Commands for a steer (or side-speed offset) `steer` at the model's speed.
Controlled CommandFor(VehicleModel m, double steer) {
  const ModelDrive d = DriveFor(m);
  Controlled c;
  c.speed_cmd_mps = d.speed_mps;
  c.steer_cmd_rad = steer;
  c.left_speed_cmd_mps = d.speed_mps - steer;
  c.right_speed_cmd_mps = d.speed_mps + steer;
  return c;
}

// A moving, turning state: the initial state at speed with a steer (or side
// speed difference), a yaw rate and a side slip set.
std::vector<double> MovingState(VehicleModel m, const Plant& plant) {
  std::vector<double> x(static_cast<std::size_t>(plant.num_states()));
  plant.InitialState(x.data());
  const double a = DriveFor(m).steer_amplitude;
  switch (m) {
    case VehicleModel::kKinematicBicycle:
      x[KinematicBicycle::kYaw] = 0.3;
      x[KinematicBicycle::kSteer] = 0.5 * a;
      break;
    case VehicleModel::kDynamicBicycle:
      x[DynamicBicycle::kYaw] = 0.3;
      x[DynamicBicycle::kSteer] = 0.5 * a;
      x[DynamicBicycle::kV] = -0.02;
      x[DynamicBicycle::kR] = 0.06;
      break;
    case VehicleModel::kFourWheel:
      x[FourWheelVehicle::kYaw] = 0.3;
      x[FourWheelVehicle::kSteer] = 0.5 * a;
      x[FourWheelVehicle::kV] = -0.002;
      x[FourWheelVehicle::kR] = 0.02;
      x[FourWheelVehicle::kRoll] = 0.001;
      x[FourWheelVehicle::kPayload] = 300.0;
      break;
    case VehicleModel::kDifferentialDrive:
      x[DifferentialDrive::kYaw] = 0.3;
      x[DifferentialDrive::kSpeedL] -= 0.5 * a;
      x[DifferentialDrive::kSpeedR] += 0.5 * a;
      x[DifferentialDrive::kV] = -0.01;
      x[DifferentialDrive::kR] = 0.15;
      break;
  }
  return x;
}

// One Derivatives() call of the model at a moving state (what CVODE pays per
// right-hand-side evaluation).
void BM_Rhs(benchmark::State& state, VehicleModel m) {
  const std::unique_ptr<Plant> plant = MakePlant(SpecFor(m));
  plant->SetInputs(CommandFor(m, 0.5 * DriveFor(m).steer_amplitude));
  const std::vector<double> x = MovingState(m, *plant);
  std::vector<double> xd(x.size());
  for (auto _ : state) {
    plant->Derivatives(0.0, x.data(), xd.data());
    benchmark::DoNotOptimize(xd.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK_CAPTURE(BM_Rhs, kinematic_bicycle, VehicleModel::kKinematicBicycle);
BENCHMARK_CAPTURE(BM_Rhs, dynamic_bicycle, VehicleModel::kDynamicBicycle);
BENCHMARK_CAPTURE(BM_Rhs, four_wheel, VehicleModel::kFourWheel);
BENCHMARK_CAPTURE(BM_Rhs, differential_drive,
                  VehicleModel::kDifferentialDrive);

// One Jacobian() call (df/dx by forward-mode automatic differentiation,
// n x n) of the model at the same moving state: what an exact Jacobian
// costs the integrator, against n + 1 right-hand sides for differences.
void BM_Jacobian(benchmark::State& state, VehicleModel m) {
  const std::unique_ptr<Plant> plant = MakePlant(SpecFor(m));
  plant->SetInputs(CommandFor(m, 0.5 * DriveFor(m).steer_amplitude));
  const std::vector<double> x = MovingState(m, *plant);
  std::vector<double> jac(x.size() * x.size());
  for (auto _ : state) {
    benchmark::DoNotOptimize(plant->Jacobian(0.0, x.data(), jac.data()));
    benchmark::ClobberMemory();
  }
  state.counters["states"] = static_cast<double>(x.size());
}
BENCHMARK_CAPTURE(BM_Jacobian, kinematic_bicycle,
                  VehicleModel::kKinematicBicycle);
BENCHMARK_CAPTURE(BM_Jacobian, dynamic_bicycle, VehicleModel::kDynamicBicycle);
BENCHMARK_CAPTURE(BM_Jacobian, four_wheel, VehicleModel::kFourWheel);
BENCHMARK_CAPTURE(BM_Jacobian, differential_drive,
                  VehicleModel::kDifferentialDrive);

// Open loop: the model's speed and a slow sinusoidal steer (side-speed
// difference for the differential drive), period 60 s, from a 50 ms task.
class SinusoidSteer final : public ControllerTask {
 public:
  explicit SinusoidSteer(VehicleModel m) : m_(m) {}
  void Step(TimeNs t, const Monitored&, Controlled* c) override {
    const double a = DriveFor(m_).steer_amplitude;
    *c = CommandFor(m_, a * std::sin(2.0 * kPi * ToSeconds(t) / 60.0));
  }

 private:
  VehicleModel m_;
};

// A 300 s open-loop co-simulation of the model (default integrator
// settings); realtime_factor = simulated s per wall s, us_per_sim_s = wall
// microseconds (inside Run()) per simulated second.
void BM_OpenLoop300s(benchmark::State& state, VehicleModel m) {
  double sim_s = 0.0, wall_s = 0.0;
  long steps = 0, rhs = 0;
  for (auto _ : state) {
    CoSimOptions o;
    o.duration_ns = 300 * kNsPerSec;
    o.stop_when_controllers_done = false;
    CoSimulator sim(MakePlant(SpecFor(m)), o);
    sim.AddController("steer", std::make_unique<SinusoidSteer>(m),
                      50'000'000);
    const RunSummary r = sim.Run();
    if (!r.ok()) {
      state.SkipWithError(r.message.c_str());
      break;
    }
    sim_s += ToSeconds(r.end_time_ns);
    wall_s += r.wall_time_s;
    steps += r.integrator.steps;
    rhs += r.integrator.rhs_evals;
  }
  state.counters["realtime_factor"] =
      benchmark::Counter(sim_s, benchmark::Counter::kIsRate);
  state.counters["us_per_sim_s"] =
      benchmark::Counter(sim_s > 0.0 ? 1e6 * wall_s / sim_s : 0.0);
  state.counters["cvode_steps"] = benchmark::Counter(
      static_cast<double>(steps), benchmark::Counter::kAvgIterations);
  state.counters["rhs_evals"] = benchmark::Counter(
      static_cast<double>(rhs), benchmark::Counter::kAvgIterations);
}
BENCHMARK_CAPTURE(BM_OpenLoop300s, kinematic_bicycle,
                  VehicleModel::kKinematicBicycle)
    ->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_OpenLoop300s, dynamic_bicycle,
                  VehicleModel::kDynamicBicycle)
    ->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_OpenLoop300s, four_wheel, VehicleModel::kFourWheel)
    ->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_OpenLoop300s, differential_drive,
                  VehicleModel::kDifferentialDrive)
    ->Unit(benchmark::kMillisecond)->UseRealTime();

// ---- a study: runs per second with 1 and 2 jobs ---------------------------

// A 4 x 4 grid (heading gain 1-2.5, cruise speed 0.1-0.25 m/s) over 3
// initial lateral offsets: 48 runs of the LEGO tractor's scenario, each cut
// to its first 20 simulated seconds, per iteration. runs_per_s = runs per
// wall second (compare the two job counts for the parallel speed-up).
void BM_StudyThroughput(benchmark::State& state) {
  const LoadedScenario loaded =
      LoadScenario(FURROW_SOURCE_DIR "/config/scenarios/lego_tractor.yaml");
  Study study;
  study.name = "bench";
  study.design = {
      MakeRangeParameter("heading_gain", {"controller.heading_gain"},
                         ParameterRange{1.0, 2.5, 0.5}),
      MakeRangeParameter("cruise_speed_mps", {"controller.cruise_speed_mps"},
                         ParameterRange{0.1, 0.25, 0.05})};
  const DesignParameter y0 =
      MakeValuesParameter("y0_m", {"initial_pose.y_m"}, {"-0.05", "0", "0.05"});
  study.test_set =
      TestSet::Product({TestParameter{y0.name, y0.paths, y0.values}});
  study.criterion.constraints = {{"xte_max_m", Constraint::Op::kLe, 0.1}};
  study.criterion.cost = std::make_shared<WeightedSumCost>(
      std::vector<WeightedSumCost::Term>{{"xte_mean_m", 1.0}});
  study.metrics = {"xte_max_m", "xte_mean_m"};

  const RunFunction run = [&loaded](const RunRequest& r) {
    Scenario s = loaded.scenario;
    s.mission.tracker.heading_gain = r.design.at(0).number;
    s.mission.tracker.cruise_speed_mps = r.design.at(1).number;
    double y0_m = 0.0;
    for (const auto& setting : r.settings) {
      if (setting.path == "initial_pose.y_m") y0_m = std::stod(setting.yaml);
    }
    s.vehicle.SetInitial(Pose2{0.0, y0_m, 0.0}, 0.0);
    s.sim.duration_ns = 20 * kNsPerSec;
    s.seed = r.seed;
    const ScenarioResult res = RunScenario(s);
    RunOutcome o;
    if (!res.run.ok()) {
      o.status = "failed";
      o.message = res.run.message;
    }
    o.metrics = {{"xte_max_m", res.xte.max_abs_m},
                 {"xte_mean_m", res.xte.mean_m()}};
    return o;
  };

  StudyOptions options;
  options.jobs = static_cast<int>(state.range(0));
  double runs = 0.0;
  for (auto _ : state) {
    const StudyResult r = RunStudy(study, run, options);
    if (r.failed > 0) {
      state.SkipWithError("a benchmark run failed");
      break;
    }
    runs += static_cast<double>(r.runs.size());
    benchmark::DoNotOptimize(r.best);
  }
  state.counters["runs_per_s"] =
      benchmark::Counter(runs, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_StudyThroughput)
    ->Arg(1)
    ->Arg(2)
    ->ArgName("jobs")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The mink-feeding scenario's first 30 simulated seconds (EKF, tag
// readers, vision, feeding; 601 control ticks) with its controller in
// process (arg 0), behind LCM in lockstep over memq:// (arg 1: the
// monitored parts, tick, estimate and command of every tick encoded,
// queued and decoded; the controller node steps in the same thread), or in
// process with the contract stream logged to an LCM event log (arg 2).
// Compare the times: what lockstep software in the loop and --lcm-log cost
// over the in-process run.
void BM_ControllerTransport(benchmark::State& state) {
  Scenario sc =
      LoadScenario(FURROW_SOURCE_DIR "/config/scenarios/mink_feeding.yaml")
          .scenario;
  sc.sim.duration_ns = 30 * kNsPerSec;
  const std::string log_path =
      (std::filesystem::temp_directory_path() / "furrow_bench_stream.lcmlog")
          .string();
  long ticks = 0;
  for (auto _ : state) {
    ScenarioResult r;
    if (state.range(0) == 0) {
      r = RunScenario(sc);
    } else if (state.range(0) == 1) {
      LcmBridge bridge("memq://");
      ControllerNodeOptions no;
      no.lockstep = true;
      ControllerNode node(&bridge, nullptr, sc.mission, no);
      RemoteMissionOptions ro;
      ro.expect_estimate = true;
      RemoteMission remote(&bridge, nullptr, ro);
      r = RunScenario(sc, {}, &remote);
      ticks += remote.stats().ticks;
    } else {
      LcmLogWriter log(log_path);
      std::unique_ptr<MissionTask> m = MakeInProcessMission(sc);
      std::vector<ExtraObserver> extra;
      extra.push_back({"contract_stream", sc.mission.control_period_ns,
                       std::make_unique<ContractStreamObserver>(
                           nullptr, &log, m.get())});
      r = RunScenario(sc, std::move(extra), m.get());
      log.Close();
    }
    benchmark::DoNotOptimize(r.trace.data());
  }
  std::filesystem::remove(log_path);
  if (ticks > 0) {
    state.counters["ticks_per_s"] =
        benchmark::Counter(static_cast<double>(ticks),
                           benchmark::Counter::kIsRate);
  }
}
BENCHMARK(BM_ControllerTransport)
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->ArgName("mode")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace furrow

int main(int argc, char** argv) {
  furrow::LimitBlasThreads();
  furrow::RegisterScenarioBenchmarks();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
