// furrow-controller: the deployable controller as an LCM process. It builds
// the controller of a scenario file (its `controller` section, route and
// map, read by furrow::config; the vehicle's files and the sensors it reads
// only for what the controller knows)
// and runs it as a ControllerNode (furrow/deploy/controller_node.h):
//   furrow-controller CONFIG.yaml [--lcm URL] [--lockstep] [--watchdog S]
//                     [--period S] [--prefix P] [--duration S]
//                     [--exit-when-done] [--lcm-log FILE] [--quiet]
// Free running (the robot): steps every control period of its own clock.
// --lockstep (software in the loop with `furrow run --controller lcm`):
// steps on the simulator's control ticks.
// Exit codes: 0 success (interrupted, --duration over, or mission done with
// --exit-when-done), 1 an LCM or log failure while running, 2 bad input.

#include <CLI/CLI.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <exception>
#include <memory>
#include <optional>
#include <string>

#include "furrow/core/blas_threads.h"
#include "furrow/core/error.h"
#include "furrow/deploy/controller_node.h"
#include "furrow/config/mission_loader.h"
#include "furrow/lcm/event_log.h"

namespace {

constexpr int kExitOk = 0;
constexpr int kExitFailed = 1;
constexpr int kExitBadInput = 2;

std::atomic<bool> g_stop{false};

extern "C" void OnSignal(int) { g_stop.store(true); }

}  // namespace

int main(int argc, char** argv) {
  // Simulations and study workers are single-threaded: no BLAS workers.
  furrow::LimitBlasThreads();
  CLI::App app{
      "furrow-controller: a scenario's controller as an LCM process (the "
      "same furrow::control code the simulator runs)"};
  app.set_version_flag("--version",
                       std::string("furrow-controller ") + FURROW_VERSION);
  std::string config;
  std::string url = furrow::kDefaultLcmUrl;
  bool lockstep = false;
  std::optional<double> watchdog_opt;
  std::optional<double> period_s;
  std::string prefix;
  double duration_s = 0.0;
  bool exit_when_done = false;
  std::string log_path;
  bool quiet = false;
  app.add_option("config", config,
                 "Scenario YAML file: the controller to run")
      ->required();
  app.add_option("--lcm", url, "LCM provider URL")->capture_default_str();
  app.add_flag("--lockstep", lockstep,
               "Step on the simulator's control ticks (software in the loop) "
               "instead of the own clock");
  app.add_option("--watchdog", watchdog_opt,
                 "Monitored input older than this many seconds commands a "
                 "safe stop (0: off; default 0.5 free running, off with "
                 "--lockstep, where a stop would make the run differ from "
                 "the in-process one)");
  app.add_option("--period", period_s,
                 "Control period, seconds (default: the scenario's "
                 "controller.period_s)");
  app.add_option("--prefix", prefix,
                 "Channel prefix (\"R1_\" gives R1_FURROW_POSE, ...)");
  app.add_option("--duration", duration_s,
                 "Stop after this many wall-clock seconds (0: run until "
                 "interrupted)");
  app.add_flag("--exit-when-done", exit_when_done,
               "Exit once the mission reports done");
  CLI::Option* log_opt = app.add_option(
      "--lcm-log", log_path,
      "Write what the controller receives and sends to this LCM event log");
  app.add_flag("--quiet", quiet, "Print nothing but errors");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? kExitOk : kExitBadInput;
  }

  furrow::LoadedMission loaded;
  try {
    loaded = furrow::LoadMissionConfig(config);
  } catch (const furrow::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitBadInput;
  }
  if (!(duration_s >= 0.0) || !std::isfinite(duration_s)) {
    std::fprintf(stderr, "error: --duration %g: expected seconds >= 0\n",
                 duration_s);
    return kExitBadInput;
  }
  const double watchdog_s = watchdog_opt.value_or(lockstep ? 0.0 : 0.5);
  furrow::ControllerNodeOptions options;
  options.channels = furrow::ContractChannels::WithPrefix(prefix);
  options.lockstep = lockstep;
  options.control_period_s =
      period_s.value_or(
          furrow::DurationSeconds(loaded.mission.control_period_ns));
  options.watchdog_max_age_s = watchdog_s;
  std::string why;
  if (!options.IsValid(&why)) {
    std::fprintf(stderr, "error: %s (--period, --watchdog)\n", why.c_str());
    return kExitBadInput;
  }

  std::unique_ptr<furrow::LcmBridge> bridge;
  std::unique_ptr<furrow::LcmLogWriter> log;
  std::unique_ptr<furrow::ControllerNode> node;
  try {
    bridge = std::make_unique<furrow::LcmBridge>(url);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: --lcm: %s\n", e.what());
    return kExitBadInput;
  }
  if (log_opt->count() > 0) {
    try {
      log = std::make_unique<furrow::LcmLogWriter>(log_path);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "error: --lcm-log: %s\n", e.what());
      return kExitBadInput;
    }
  }
  try {
    node = std::make_unique<furrow::ControllerNode>(
        bridge.get(), log.get(), loaded.mission,
        options);
  } catch (const furrow::ArgumentError& e) {
    std::fprintf(stderr, "error: %s: %s\n", config.c_str(), e.what());
    return kExitBadInput;
  }

  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  if (!quiet) {
    std::printf("furrow-controller: %s controller of '%s' on %s, %s, "
                "watchdog %s\n",
                furrow::ControllerKindName(loaded.mission.kind),
                loaded.name.c_str(), url.c_str(),
                lockstep ? "lockstep (steps on FURROW_TICK)"
                         : ("free running at " +
                            std::to_string(options.control_period_s) + " s")
                               .c_str(),
                watchdog_s > 0.0 ? (std::to_string(watchdog_s) + " s").c_str()
                                 : "off");
    std::fflush(stdout);
  }
  const auto start = std::chrono::steady_clock::now();
  auto keep_going = [&]() {
    if (g_stop.load()) return false;
    if (duration_s > 0.0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
                .count() >= duration_s) {
      return false;
    }
    return true;
  };
  int rc = kExitOk;
  try {
    node->Spin(keep_going, exit_when_done);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    rc = kExitFailed;
  }
  if (log) {
    try {
      log->Close();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "error: --lcm-log: %s\n", e.what());
      rc = kExitFailed;
    }
  }
  if (!quiet) {
    const furrow::ControllerNodeStats& st = node->stats();
    std::printf("furrow-controller: %ld steps (%ld ran the mission), %ld "
                "ticks (%ld repeated, %ld new runs), %ld monitored messages, "
                "%ld decode failures, watchdog %ld stops / %ld resumes, "
                "mission %s\n",
                st.steps, st.mission_steps, st.ticks, st.repeated_ticks, st.runs,
                st.monitored_messages, st.decode_failures, st.watchdog_stops,
                st.watchdog_resumes, node->mission().done() ? "done" : "not done");
  }
  return rc;
}
