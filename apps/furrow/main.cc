// furrow: the command-line simulator. A thin layer over the library:
//   furrow run SCENARIO.yaml [--out DIR] [--duration S] [--seed N] [--lcm [URL]]
//              [--realtime [FACTOR]] [--controller in-process|lcm]
//              [--controller-timeout S] [--controller-wait S] [--lcm-log FILE]
//   furrow validate SCENARIO.yaml
//   furrow study STUDY.yaml --out DIR [--jobs N] [--max-runs N] [--resume]
//   mpirun -n N furrow study STUDY.yaml --out DIR [--jobs J]  (MPI builds)
//   furrow plot DIR [--out PLOTDIR] [--metric NAME]...
//   furrow report DIR [--out FILE]
//   furrow spy [URL] [--channels REGEX] [--duration S] [--refresh S] [--once]
//   furrow replay LOG SCENARIO.yaml [--tolerance X] [--watchdog S]
// Exit codes: 0 success, 1 the simulation failed, 2 bad input, 3 internal.

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <iostream>
#include <memory>
#include <limits>
#include <optional>
#include <string>

#include "furrow/core/blas_threads.h"
#include "furrow/core/error.h"
#include "furrow/deploy/replay.h"
#include "furrow/dse/task_pool.h"
#include "furrow/deploy/software_in_the_loop.h"
#include "furrow/lcm/event_log.h"
#include "furrow/io/outputs.h"
#include "furrow/io/scenario_loader.h"
#include "furrow/lcm/lcm_bridge.h"
#include "furrow/sim/scenario_runner.h"
#include "integer_option.h"
#include "plot_command.h"
#include "spy_command.h"
#include "furrow/dse/mpi_runner.h"
#include "furrow/io/study_loader.h"
#include "study_command.h"

namespace {

using furrow_cli::kExitBadInput;
using furrow_cli::kExitOk;
using furrow_cli::kExitSimFailed;

// Publishes the true vehicle state and the commands on LCM.
class LcmStateObserver final : public furrow::ObserverTask {
 public:
  LcmStateObserver(furrow::ContractOutlet outlet, std::string channel,
                   const furrow::Polyline* route)
      : outlet_(outlet), channel_(std::move(channel)) {
    if (route != nullptr) xte_.emplace(*route);
  }
  void Observe(const furrow::Snapshot& s) override {
    const furrow::PlantOutputs& y = *s.truth;
    std::size_t seg = 0;
    msg_.utime = s.t_ns / 1000;
    msg_.x_m = y.x_m;
    msg_.y_m = y.y_m;
    msg_.yaw_rad = y.yaw_rad;
    msg_.speed_mps = y.speed_mps;
    msg_.steer_rad = y.steer_rad;
    msg_.xte_m = xte_ ? xte_->Update(furrow::Vec2(y.x_m, y.y_m), &seg)
                      : std::numeric_limits<double>::quiet_NaN();
    msg_.speed_cmd_mps = s.controlled->speed_cmd_mps;
    msg_.steer_cmd_rad = s.controlled->steer_cmd_rad;
    msg_.segment = static_cast<int32_t>(seg);
    outlet_.Send(channel_, msg_);
  }

 private:
  furrow::ContractOutlet outlet_;
  std::string channel_;
  std::optional<furrow::CrossTrackTracker> xte_;
  furrow_lcm::vehicle_state_t msg_{};
};

// The overrides of `--set PATH=VALUE` options (PATH a dotted scenario field
// path, VALUE YAML text). Returns false, having printed what is wrong.
bool ParseSets(const std::vector<std::string>& sets,
               std::vector<furrow::ScenarioOverride>* out) {
  for (const auto& s : sets) {
    const auto eq = s.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == s.size()) {
      std::fprintf(stderr,
                   "error: --set '%s': expected PATH=VALUE, a dotted scenario field and "
                   "its YAML value (e.g. --set controller.cruise_speed_mps=1.2)\n",
                   s.c_str());
      return false;
    }
    out->push_back({s.substr(0, eq), s.substr(eq + 1), "--set " + s});
  }
  return true;
}

// `furrow validate STUDY.yaml`: every check `furrow study` makes before its
// first run, and the run count, without running anything.
int ValidateStudy(const std::string& path) {
  try {
    const furrow::LoadedStudy st = furrow::LoadStudy(path);
    st.study.Check();
    const furrow::RunCount count = furrow::CountRuns(st.study);
    std::printf("%s: ok (study '%s', %s over %s; %s)\n", path.c_str(),
                st.study.name.c_str(), furrow::SearchMethodName(st.study.search.method),
                st.study.scenario_path.c_str(), count.explanation.c_str());
    return kExitOk;
  } catch (const furrow::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
  } catch (const furrow::ArgumentError& e) {
    std::fprintf(stderr, "error: %s: %s\n", path.c_str(), e.what());
  }
  return kExitBadInput;
}

int Validate(const std::string& path, const std::vector<std::string>& sets) {
  if (furrow::IsStudyFile(path)) {
    if (!sets.empty()) {
      std::fprintf(stderr, "error: --set applies to a scenario; %s is a study (its 'set' "
                           "section sets fields for every run)\n", path.c_str());
      return kExitBadInput;
    }
    return ValidateStudy(path);
  }
  std::vector<furrow::ScenarioOverride> overrides;
  if (!ParseSets(sets, &overrides)) return kExitBadInput;
  try {
    // LoadScenario makes every check `run` makes before its first step.
    const furrow::LoadedScenario s = furrow::LoadScenario(path, overrides);
    const double length =
        s.scenario.mission.waypoints.size() >= 2
            ? furrow::Polyline(s.scenario.mission.waypoints).length_m()
            : 0.0;
    std::printf("%s: ok (scenario '%s', vehicle '%s' [%s], %zu waypoints, "
                "%.3f m)\n",
                path.c_str(), s.scenario.name.c_str(),
                s.scenario.vehicle.name.c_str(),
                furrow::VehicleModelName(s.scenario.vehicle.model),
                s.scenario.mission.waypoints.size(), length);
    if (s.coverage_field) {
      const furrow::GeoFieldSource& g = *s.coverage_field;
      std::printf("  field: %s (%s, %s, %zu holes), local ENU origin lon %.8f, lat %.8f deg (%s)\n",
                  g.file.c_str(), g.feature.c_str(), g.crs.c_str(),
                  s.scenario.coverage.holes.size(), g.origin.lon_deg, g.origin.lat_deg,
                  g.origin_given ? "from the scenario" : "the bounding box centre");
    }
    return kExitOk;
  } catch (const furrow::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitBadInput;
  } catch (const furrow::ArgumentError& e) {
    std::fprintf(stderr, "error: %s: %s\n", path.c_str(), e.what());
    return kExitBadInput;
  }
}

struct RunArgs {
  std::string scenario;
  std::string out_dir = "out";
  std::optional<double> duration_s;
  std::optional<unsigned long long> seed;
  std::optional<std::string> lcm_url;
  std::optional<double> lcm_rate_hz;
  /// --realtime's value as given ("" for the flag alone: factor 1).
  std::optional<std::string> realtime;
  std::string controller = "in-process";  ///< or "lcm"
  bool force = false;  ///< --force: a non-empty --out is fine.
  double controller_timeout_s = 5.0;
  double controller_wait_s = 30.0;
  std::optional<std::string> lcm_log;
  bool quiet = false;
  /// --report: also write DIR/report.html (furrow report DIR).
  bool report = false;
  /// --set PATH=VALUE, in order: the overrides a study applies.
  std::vector<std::string> sets;
};


// The real-time factor of `--realtime [FACTOR]`: a finite number > 0, 1 when
// omitted. Returns false, having printed the value and what was expected.
bool ParseRealtime(const std::string& text, double* factor) {
  if (text.empty()) {
    *factor = 1.0;
    return true;
  }
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || !std::isfinite(v) || !(v > 0.0) ||
      v > 1e9) {
    std::fprintf(stderr,
                 "error: --realtime %s: expected a real-time factor, a "
                 "number in (0, 1e9] of simulated seconds per wall-clock "
                 "second (1 = real time, 2 = twice as fast)\n",
                 text.c_str());
    return false;
  }
  *factor = v;
  return true;
}

int Run(const RunArgs& a) {
  furrow::LoadedScenario loaded;
  std::vector<furrow::ScenarioOverride> overrides;
  if (!ParseSets(a.sets, &overrides)) return kExitBadInput;
  try {
    loaded = furrow::LoadScenario(a.scenario, overrides);
    if (a.duration_s) {
      if (!(*a.duration_s > 0.0) || !std::isfinite(*a.duration_s) ||
          *a.duration_s > 1e7) {
        std::fprintf(stderr,
                     "error: --duration %g: expected a number of seconds in "
                     "(0, 1e7]\n",
                     *a.duration_s);
        return kExitBadInput;
      }
      loaded.scenario.sim.duration_ns = furrow::FromSeconds(*a.duration_s);
    }
    if (a.seed) loaded.scenario.seed = *a.seed;
    if (a.realtime) {
      double factor = 1.0;
      if (!ParseRealtime(*a.realtime, &factor)) return kExitBadInput;
      loaded.scenario.sim.realtime_factor = factor;
    }
    if (a.lcm_rate_hz && !a.lcm_url) {
      std::fprintf(stderr, "error: --lcm-rate needs --lcm\n");
      return kExitBadInput;
    }
    if (a.lcm_rate_hz && !(*a.lcm_rate_hz > 0.0 && *a.lcm_rate_hz <= 10000.0)) {
      std::fprintf(stderr, "error: --lcm-rate %g: expected a rate in (0, 10000] Hz\n",
                   *a.lcm_rate_hz);
      return kExitBadInput;
    }
  } catch (const furrow::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitBadInput;
  }

  std::error_code ec;
  // An earlier run's files are never overwritten by accident: a non-empty
  // --out needs --force, which then removes the files a run writes (so no
  // stale coverage.json or feeding.csv of another scenario stays beside
  // the new trace) and leaves everything else.
  if (std::filesystem::is_directory(a.out_dir, ec) &&
      !std::filesystem::is_empty(a.out_dir, ec)) {
    if (!a.force) {
      std::fprintf(stderr,
                   "error: --out %s: the directory is not empty; pass --force to replace "
                   "the run files in it, or choose another --out directory\n",
                   a.out_dir.c_str());
      return kExitBadInput;
    }
    // The figures of `furrow plot` were drawn from the earlier run.
    std::filesystem::remove_all(std::filesystem::path(a.out_dir) / "plots", ec);
    if (ec) {
      std::fprintf(stderr, "error: --out %s: cannot remove the earlier plots/: %s\n",
                   a.out_dir.c_str(), ec.message().c_str());
      return kExitBadInput;
    }
    for (const char* name : furrow::kRunFileNames) {
      std::filesystem::remove(std::filesystem::path(a.out_dir) / name, ec);
      if (ec) {
        std::fprintf(stderr, "error: --out %s: cannot remove the earlier %s: %s\n",
                     a.out_dir.c_str(), name, ec.message().c_str());
        return kExitBadInput;
      }
    }
  }
  std::filesystem::create_directories(a.out_dir, ec);
  if (ec) {
    std::fprintf(stderr, "error: --out %s: cannot create the directory: %s\n",
                 a.out_dir.c_str(), ec.message().c_str());
    return kExitBadInput;
  }

  const bool sil = a.controller == "lcm";
  if (a.controller != "in-process" && !sil) {
    std::fprintf(stderr,
                 "error: --controller %s: expected in-process (the default) or "
                 "lcm (software in the loop: furrow-controller answers over "
                 "LCM)\n",
                 a.controller.c_str());
    return kExitBadInput;
  }
  const bool playback =
      loaded.scenario.mission.kind == furrow::ControllerKind::kPlayback;
  if (sil && playback) {
    std::fprintf(stderr,
                 "error: --controller lcm: %s replays recorded commands "
                 "(controller type playback); there is no controller to run "
                 "elsewhere\n",
                 a.scenario.c_str());
    return kExitBadInput;
  }
  if (!(a.controller_wait_s > 0.0 && a.controller_wait_s <= 1e6)) {
    std::fprintf(stderr,
                 "error: --controller-wait %g: expected seconds in (0, 1e6]\n",
                 a.controller_wait_s);
    return kExitBadInput;
  }
  if (!(a.controller_timeout_s > 0.0 && a.controller_timeout_s <= 1e6)) {
    std::fprintf(stderr,
                 "error: --controller-timeout %g: expected seconds in (0, "
                 "1e6]\n",
                 a.controller_timeout_s);
    return kExitBadInput;
  }

  std::unique_ptr<furrow::LcmBridge> bridge;
  std::unique_ptr<furrow::LcmLogWriter> log;
  std::unique_ptr<furrow::Polyline> route;
  std::vector<furrow::ExtraObserver> extra;
  const std::string url =
      a.lcm_url.value_or(std::string(furrow::kDefaultLcmUrl));
  if (a.lcm_url || sil) {
    try {
      bridge = std::make_unique<furrow::LcmBridge>(url);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "error: --lcm: %s\n", e.what());
      return kExitBadInput;
    }
  }
  if (a.lcm_log) {
    try {
      log = std::make_unique<furrow::LcmLogWriter>(*a.lcm_log);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "error: --lcm-log: %s\n", e.what());
      return kExitBadInput;
    }
  }
  const furrow::ContractOutlet outlet(bridge.get(), log.get());
  if (bridge || log) {
    if (loaded.scenario.mission.waypoints.size() >= 2) {
      route = std::make_unique<furrow::Polyline>(loaded.scenario.mission.waypoints);
    }
    const double rate = a.lcm_rate_hz.value_or(loaded.lcm.rate_hz);
    extra.push_back({"lcm_state_publisher", furrow::FromSeconds(1.0 / rate),
                     std::make_unique<LcmStateObserver>(
                         outlet, loaded.lcm.channel, route.get())});
  }
  std::unique_ptr<furrow::MissionTask> mission;
  furrow::RemoteMission* remote = nullptr;
  try {
    if (sil) {
      furrow::RemoteMissionOptions ro;
      ro.lockstep = !a.realtime.has_value();
      ro.timeout_s = a.controller_timeout_s;
      ro.first_timeout_s = a.controller_wait_s;
      ro.expect_estimate = loaded.scenario.mission.kind ==
                           furrow::ControllerKind::kEkfHeadingError;
      auto r = std::make_unique<furrow::RemoteMission>(bridge.get(), log.get(),
                                                       ro);
      remote = r.get();
      mission = std::move(r);
    } else if ((bridge || log) && !playback) {
      // The in-process controller's contract stream, for monitoring and
      // for replay.
      mission = furrow::MakeInProcessMission(loaded.scenario);
      auto obs = std::make_unique<furrow::ContractStreamObserver>(
          bridge.get(), log.get(), mission.get());
      // First among the observers: the stream is logged in the order a
      // software-in-the-loop run logs it (monitored, tick, the controller's
      // answer, then the vehicle state).
      extra.insert(extra.begin(),
                   {"contract_stream",
                    loaded.scenario.mission.control_period_ns,
                    std::move(obs)});
    }
  } catch (const furrow::ArgumentError& e) {
    std::fprintf(stderr, "error: %s: %s\n", a.scenario.c_str(), e.what());
    return kExitBadInput;
  }
  if (sil && !a.quiet) {
    std::printf("controller    waiting for furrow-controller on %s (%s)\n",
                url.c_str(), a.realtime ? "real time" : "lockstep");
    std::fflush(stdout);
  }

  furrow::ScenarioResult result;
  try {
    result = furrow::RunScenario(loaded.scenario, std::move(extra),
                                 mission.get());
  } catch (const furrow::ArgumentError& e) {
    std::fprintf(stderr, "error: %s: %s\n", a.scenario.c_str(), e.what());
    return kExitBadInput;
  } catch (const std::runtime_error& e) {
    // A log that cannot be written: the run is stopped there.
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitSimFailed;
  }
  if (log) {
    try {
      log->Close();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "error: --lcm-log: %s\n", e.what());
      return kExitSimFailed;
    }
  }

  std::optional<furrow::PathComparison> validation;
  if (loaded.recorded_path && !result.trace.empty()) {
    validation = furrow::ComparePaths(result.trace, *loaded.recorded_path);
  }
  const furrow::PathComparison* val = validation ? &*validation : nullptr;
  std::vector<std::string> written;
  try {
    written = furrow::WriteRunFiles(a.out_dir, loaded, result, val);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitSimFailed;
  }
  if (!a.quiet) {
    std::fputs(furrow::HumanSummary(loaded, result, val).c_str(), stdout);
    if (bridge) {
      std::printf("lcm           %ld messages via %s (%ld send failures)\n",
                  bridge->published(), bridge->url().c_str(),
                  bridge->send_failures());
    }
    if (remote != nullptr) {
      const furrow::RemoteMissionStats& st = remote->stats();
      std::printf("controller    lcm %s: %ld ticks, %ld commands (%ld stale), "
                  "%ld resends, longest wait %.1f ms, %ld instants without a "
                  "command, %ld with a command older than %g s (safe stop)\n",
                  a.realtime ? "real time" : "lockstep", st.ticks, st.commands,
                  st.stale_commands, st.resends, 1e3 * st.max_wait_s,
                  st.instants_without_command, st.instants_stale,
                  a.controller_timeout_s);
      for (const furrow_lcm::event_t& e : remote->events()) {
        std::printf("controller    %.3f s %s: %s\n", furrow::ToSeconds(e.t_ns),
                    e.kind.c_str(), e.text.c_str());
      }
    }
    if (log) {
      std::printf("lcm log       %s: %lld events\n", a.lcm_log->c_str(),
                  static_cast<long long>(log->events_written()));
    }
    std::string files;
    for (const std::string& f : written) files += (files.empty() ? "" : ", ") + f;
    std::printf("outputs       %s\n", files.c_str());
  }
  // The report of a failed run too: it shows where it failed.
  const int report = a.report ? furrow_cli::ReportCommand({a.out_dir, "", a.quiet}) : kExitOk;
  if (!result.run.ok()) {
    std::fprintf(stderr, "error: simulation failed: %s\n",
                 result.run.message.c_str());
    return kExitSimFailed;
  }
  return report;
}

struct ReplayArgs {
  std::string log;
  std::string scenario;
  double tolerance = 0.0;
  double watchdog_s = 0.0;
  std::string prefix;
};

// Exit 0 when every command agrees, 1 when some differ, 2 for bad input
// (including a log with nothing to compare, and a damaged log whose part
// before the damage agrees).
int Replay(const ReplayArgs& a) {
  furrow::LoadedScenario loaded;
  try {
    loaded = furrow::LoadScenario(a.scenario);
  } catch (const furrow::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitBadInput;
  }
  if (!(a.tolerance >= 0.0) || !std::isfinite(a.tolerance)) {
    std::fprintf(stderr, "error: --tolerance %g: expected a finite number >= 0\n",
                 a.tolerance);
    return kExitBadInput;
  }
  if (!(a.watchdog_s >= 0.0) || !std::isfinite(a.watchdog_s)) {
    std::fprintf(stderr, "error: --watchdog %g: expected seconds >= 0\n",
                 a.watchdog_s);
    return kExitBadInput;
  }
  furrow::ReplayOptions o;
  o.channels = furrow::ContractChannels::WithPrefix(a.prefix);
  o.tolerance = a.tolerance;
  o.watchdog_max_age_s = a.watchdog_s;
  furrow::ReplayReport r;
  try {
    r = furrow::ReplayLog(a.log, loaded.scenario.mission, o);
  } catch (const furrow::ArgumentError& e) {
    std::fprintf(stderr, "error: %s: %s\n", a.scenario.c_str(), e.what());
    return kExitBadInput;
  } catch (const std::runtime_error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitBadInput;
  }
  std::fputs(r.BriefReport().c_str(), stdout);
  if (r.compared == 0) {
    std::fprintf(stderr,
                 "error: %s: no command to compare (no %s messages%s)\n",
                 a.log.c_str(), o.channels.command.c_str(),
                 r.log_complete ? "" : " before the damage");
    return kExitBadInput;
  }
  if (!r.log_complete) {
    std::fprintf(stderr, "error: %s\n", r.log_error.c_str());
  }
  if (r.damaged_without_difference() && r.log_complete) {
    // Records that did not decode: what they held was not compared.
    std::fprintf(stderr,
                 "error: %s: damaged log: %ld contract records did not decode "
                 "and were not compared; the %ld commands compared agree\n",
                 a.log.c_str(), r.undecodable, r.compared);
    return kExitBadInput;
  }
  if (r.damaged_without_difference()) {
    // Not "commands differ": what could be read agrees, the rest is unread.
    std::fprintf(stderr,
                 "error: %s: damaged log: the %ld commands compared in the "
                 "%ld events before byte %lld agree; the rest was not "
                 "compared\n",
                 a.log.c_str(), r.compared, r.records,
                 static_cast<long long>(r.damage_offset_bytes));
    return kExitBadInput;
  }
  if (r.same()) {
    std::printf("same decisions: all %ld commands agree\n", r.compared);
    return kExitOk;
  }
  return kExitSimFailed;
}

}  // namespace

int main(int argc, char** argv) {
  // Simulations and study workers are single-threaded: no BLAS workers.
  furrow::LimitBlasThreads();
  CLI::App app{"furrow: co-simulation of agricultural robot vehicles"};
  app.set_version_flag("--version",
                       std::string("furrow ") + FURROW_VERSION + "\nMPI studies: " +
                           (furrow::MpiBuiltIn()
                                ? "yes (" + furrow::MpiLibraryName() + ")"
                                : std::string("no (built without FURROW_WITH_MPI)")));
  app.require_subcommand(1);

  RunArgs run_args;
  CLI::App* run = app.add_subcommand("run", "Run a scenario");
  run->add_option("scenario", run_args.scenario, "Scenario YAML file")
      ->required();
  run->add_option("--out", run_args.out_dir,
                  "Output directory for trace.csv and summary.json")
      ->capture_default_str();
  run->add_option("--duration", run_args.duration_s,
                  "Override the simulated duration, seconds");
  run->add_option("--seed", run_args.seed,
                  "Override the random seed (0..2^63-1, as simulation.seed)")
      ->check(furrow_cli::IntegerIn(0, furrow_cli::kMaxSeed));
  std::string lcm_url;
  CLI::Option* lcm_opt =
      run->add_option("--lcm", lcm_url,
                      std::string("Publish the vehicle state on LCM; the "
                                  "provider URL defaults to ") +
                          furrow::kDefaultLcmUrl)
          ->expected(0, 1);
  run->add_option("--lcm-rate", run_args.lcm_rate_hz,
                  "LCM publishing rate, Hz (default from the scenario)");
  std::string realtime_text;
  CLI::Option* realtime_opt =
      run->add_option("--realtime", realtime_text,
                      "Pace simulated time to the wall clock: FACTOR "
                      "simulated seconds per wall second (default 1, real "
                      "time); put it after the scenario path")
          ->expected(0, 1);
  run->add_option("--controller", run_args.controller,
                  "Where the controller runs: in-process (default) or lcm "
                  "(software in the loop: furrow-controller answers on LCM; "
                  "lockstep, or real time with --realtime)")
      ->capture_default_str();
  run->add_option("--controller-timeout", run_args.controller_timeout_s,
                  "Lockstep: seconds to wait for the controller's answer to "
                  "a tick before the run fails (from the second tick on)")
      ->capture_default_str();
  run->add_option("--controller-wait", run_args.controller_wait_s,
                  "Lockstep: seconds to wait for the controller's answer to "
                  "the first tick (a controller still starting)")
      ->capture_default_str();
  std::string lcm_log_path;
  CLI::Option* lcm_log_opt = run->add_option(
      "--lcm-log", lcm_log_path,
      "Write the run's LCM messages (contract stream and vehicle state) to "
      "this LCM event log, stamped with simulated time");
  run->add_flag("--quiet", run_args.quiet, "Print nothing on success");
  run->add_flag("--report", run_args.report,
                "Also write DIR/report.html, as `furrow report DIR` (its path on stdout)");
  run->add_flag("--force", run_args.force,
                "Write into a non-empty --out, replacing an earlier run's files there");
  run->add_option("--set", run_args.sets,
                  "Replace a scenario field, PATH=VALUE (repeatable; the overrides a study "
                  "applies, e.g. --set controller.cruise_speed_mps=1.2); recorded in "
                  "summary.json")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);

  std::string validate_path;
  std::vector<std::string> validate_sets;
  CLI::App* validate =
      app.add_subcommand("validate", "Check a scenario or a study file without running it");
  validate->add_option("file", validate_path, "Scenario or study YAML file")
      ->required();
  validate->add_option("--set", validate_sets,
                       "Replace a scenario field, PATH=VALUE (repeatable), as `run --set`")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);

  furrow_cli::StudyArgs study_args;
  CLI::App* study = app.add_subcommand(
      "study", "Explore a design space: run a study over its test set");
  study->add_option("study", study_args.study, "Study YAML file")->required();
  study->add_option("--out", study_args.out_dir,
                    "Study directory (runs.csv, candidates.csv, summary.json, ...)")
      ->required();
  study->add_option("--jobs,-j", study_args.jobs,
                    "Parallel runs, at most " + std::to_string(furrow::TaskPool::kMaxThreads) +
                        " (runs are single-threaded: more than the cores only cost "
                        "memory); 0 or default: all cores; under mpirun: threads per "
                        "process, default this host's cores shared among its processes; "
                        "results do not depend on it")
      ->check(furrow_cli::IntegerIn(0, static_cast<std::uint64_t>(furrow::TaskPool::kMaxThreads)));
  study->add_option("--max-runs", study_args.max_runs,
                    "Refuse a study of more runs than this, counted from its parameters' "
                    "sizes before anything is written (default " +
                        std::to_string(furrow::kDefaultMaxRuns) + ")")
      ->check(furrow_cli::IntegerIn(1, furrow_cli::kMaxStudyRuns));
  study->add_flag("--resume", study_args.resume,
                  "Continue a study in --out, skipping the runs already in runs.csv");
  study->add_flag("--quiet", study_args.quiet, "No progress and no report");

  furrow_cli::PlotArgs plot_args;
  CLI::App* plot =
      app.add_subcommand("plot", "Render a run's or a study directory's figures (PNG)");
  plot->add_option("dir", plot_args.dir, "Run directory (furrow run --out) or study directory")
      ->required();
  plot->add_option("--out", plot_args.out_dir, "Figure directory (default DIR/plots)");
  plot->add_option("--metric", plot_args.metrics,
                   "Metric for a study's box plots (repeatable)");

  furrow_cli::ReportArgs report_args;
  CLI::App* report = app.add_subcommand(
      "report", "Write one self-contained HTML report of a run or a study directory");
  report->add_option("dir", report_args.dir, "Run directory (furrow run --out) or study directory")
      ->required();
  report->add_option("--out", report_args.out_file, "Report file (default DIR/report.html)");

  furrow_cli::SpyArgs spy_args;
  CLI::App* spy = furrow_cli::AddSpyCommand(&app, &spy_args);

  ReplayArgs replay_args;
  CLI::App* replay = app.add_subcommand(
      "replay",
      "Feed a logged monitored stream to a scenario's controller and report "
      "where its commands differ from the logged ones");
  replay->add_option("log", replay_args.log, "LCM event log")->required();
  replay->add_option("scenario", replay_args.scenario,
                     "Scenario YAML file whose controller is replayed")
      ->required();
  replay->add_option("--tolerance", replay_args.tolerance,
                     "Largest accepted |logged - replayed| per command field "
                     "(default 0: bit for bit)");
  replay->add_option("--watchdog", replay_args.watchdog_s,
                     "The logged controller's watchdog age, seconds (0: off)");
  replay->add_option("--prefix", replay_args.prefix,
                     "Channel prefix of the logged stream");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? kExitOk : kExitBadInput;
  }

  if (realtime_opt->count() > 0) run_args.realtime = realtime_text;
  if (lcm_log_opt->count() > 0) run_args.lcm_log = lcm_log_path;
  if (lcm_opt->count() > 0) {
    run_args.lcm_url = lcm_url.empty() ? std::string(furrow::kDefaultLcmUrl)
                                       : lcm_url;
  }
  study_args.jobs_given = study->count("--jobs") > 0;
  // Started by an MPI launcher: only `furrow study` runs across processes;
  // any other command (or a build without MPI) would have N processes do
  // the same work into the same files.
  const furrow::MpiLaunch launch = furrow::DetectMpiLaunch();
  if (launch.launched && launch.size != 1) {
    const std::string procs = launch.size > 0 ? std::to_string(launch.size) : "several";
    const bool say = launch.rank == 0;  // one message, not one per process
    if (!*study) {
      if (say) {
        std::fprintf(stderr,
                     "error: started as %s processes by an MPI launcher (%s); only `furrow "
                     "study` runs across processes: start this command without mpirun\n",
                     procs.c_str(), launch.variable.c_str());
      }
      return kExitBadInput;
    }
    if (!furrow::MpiBuiltIn()) {
      if (say) {
        std::fprintf(stderr,
                     "error: started as %s processes by an MPI launcher (%s), but this furrow "
                     "was built without MPI: each process would run the whole study into %s. "
                     "Rebuild with MPI (install libopenmpi-dev; cmake -DFURROW_WITH_MPI=ON), or "
                     "run `furrow study` without mpirun\n",
                     procs.c_str(), launch.variable.c_str(), study_args.out_dir.c_str());
      }
      return kExitBadInput;
    }
    try {
      furrow::MpiSession session;
      return furrow_cli::StudyCommand(study_args, &session);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "error: MPI: %s\n", e.what());
      return furrow_cli::kExitInternal;
    }
  }
  try {
    if (*run) return Run(run_args);
    if (*validate) return Validate(validate_path, validate_sets);
    if (*study) return furrow_cli::StudyCommand(study_args);
    if (*plot) return furrow_cli::PlotCommand(plot_args);
    if (*report) return furrow_cli::ReportCommand(report_args);
    if (*spy) return furrow_cli::SpyCommand(spy_args);
    if (*replay) return Replay(replay_args);
  } catch (const furrow::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    // Every input error is an InputError (or is reported where it is
    // caught above): anything else is a defect, not the user's input.
    std::fprintf(stderr,
                 "internal error: %s\n(this is a defect in furrow; please "
                 "report it with the command and its input files)\n",
                 e.what());
    return furrow_cli::kExitInternal;
  }
  return kExitBadInput;
}
