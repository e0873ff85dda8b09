// Tests of the deployment executables as real processes on this host:
// furrow-controller (FURROW_CONTROLLER_CLI) and `furrow run --controller
// lcm`, `furrow replay` and `furrow spy` (FURROW_CLI), talking LCM over
// udpm:// on the loopback.
//
// Every test uses a multicast port of its own (DeployCliTest::Url), so that
// tests running in parallel, and anything on Furrow's default URL, never see
// each other's traffic. Background processes are started with posix_spawn
// (stdin /dev/null, stdout and stderr to files in the test's directory) and
// killed in TearDown, so nothing is left running when a test fails; every
// wait is bounded.

#include <fcntl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <functional>
#include <furrow_lcm/command_t.hpp>
#include <furrow_lcm/event_t.hpp>
#include <furrow_lcm/pose_t.hpp>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "furrow/lcm/contract_messages.h"
#include "furrow/lcm/event_log.h"
#include "furrow/lcm/lcm_bridge.h"
#include "../file_text.h"
#include "../json_file.h"
#include "../temp_dir.h"

extern char** environ;

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using ::testing::ContainsRegex;
using ::testing::HasSubstr;
using ::testing::Not;

const std::string kSourceDir = FURROW_SOURCE_DIR;
const std::string kFurrow = FURROW_CLI;
const std::string kController = FURROW_CONTROLLER_CLI;

std::string Scenario(const std::string& file) {
  return kSourceDir + "/config/scenarios/" + file;
}

using furrow_test::ReadFile;
using furrow_test::ReadJson;
using furrow_test::Lines;
// The summary.json at `path` without the keys that measure the run rather
// than the simulation: wall time, real-time factor and task firings (a
// software-in-the-loop run fires its mission task differently). Each must
// be there, at the top level; a missing one is a test failure.
nlohmann::json WithoutTimingKeys(const std::string& path) {
  nlohmann::json s = ReadJson(path);
  for (const char* key : {"wall_time_s", "realtime_factor", "task_firings"}) {
    EXPECT_EQ(s.is_object() ? s.erase(key) : 0u, 1u)
        << path << ": no top-level \"" << key << '"';
  }
  return s;
}

// The first line where two texts differ, for a readable failure message
// (the files themselves are too large to print).
std::string FirstDifference(const std::string& a, const std::string& b) {
  const auto la = Lines(a), lb = Lines(b);
  for (std::size_t k = 0; k < la.size() || k < lb.size(); ++k) {
    const std::string x = k < la.size() ? la[k] : "<end>";
    const std::string y = k < lb.size() ? lb[k] : "<end>";
    if (x != y) {
      return "line " + std::to_string(k + 1) + ":\n  " + x + "\n  " + y;
    }
  }
  return "(no line differs)";
}

// The integer captured by the first group of `re` in `text`, or -1.
long Captured(const std::string& text, const std::string& re) {
  std::smatch m;
  if (!std::regex_search(text, m, std::regex(re))) return -1;
  return std::stol(m[1].str());
}

double SecondsSince(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// A child process (posix_spawn) with stdin from /dev/null and stdout and
// stderr in files. The destructor kills it (SIGKILL, which also ends a
// stopped process) and reaps it if it is still running.
class Child {
 public:
  Child(const std::string& program, const std::vector<std::string>& args,
        fs::path out, fs::path err)
      : out_(std::move(out)), err_(std::move(err)) {
    std::vector<std::string> words;
    words.push_back(program);
    words.insert(words.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& w : words) argv.push_back(w.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 1, out_.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&actions, 2, err_.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    pid_t pid = -1;
    const int rc = posix_spawn(&pid, program.c_str(), &actions, nullptr,
                               argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (rc == 0) pid_ = pid;
  }
  ~Child() { Kill(); }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  bool started() const { return pid_ > 0; }
  pid_t pid() const { return pid_; }

  // True once the process has exited (reaped); polls for at most
  // timeout_s seconds.
  bool WaitFor(double timeout_s) {
    if (pid_ <= 0) return false;
    const Clock::time_point end =
        Clock::now() + std::chrono::duration_cast<Clock::duration>(
                           std::chrono::duration<double>(timeout_s));
    while (!reaped_) {
      int status = 0;
      const pid_t r = waitpid(pid_, &status, WNOHANG);
      if (r == pid_) {
        reaped_ = true;
        status_ = status;
        break;
      }
      if (r < 0 || Clock::now() >= end) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return reaped_;
  }
  bool running() { return pid_ > 0 && !WaitFor(0.0); }

  void Signal(int sig) const {
    if (pid_ > 0 && !reaped_) kill(pid_, sig);
  }
  void Kill() {
    if (pid_ <= 0 || reaped_) return;
    kill(pid_, SIGKILL);
    int status = 0;
    if (waitpid(pid_, &status, 0) == pid_) status_ = status;
    reaped_ = true;
  }

  // The exit status, or -1 if it has not exited normally (still running,
  // or killed by a signal).
  int exit_code() const {
    return reaped_ && WIFEXITED(status_) ? WEXITSTATUS(status_) : -1;
  }
  // What ended it, for failure messages.
  std::string How() const {
    if (!reaped_) return "still running";
    if (WIFEXITED(status_))
      return "exit " + std::to_string(WEXITSTATUS(status_));
    if (WIFSIGNALED(status_))
      return "signal " + std::to_string(WTERMSIG(status_));
    return "status " + std::to_string(status_);
  }
  std::string out() const { return ReadFile(out_); }
  std::string err() const { return ReadFile(err_); }

 private:
  fs::path out_, err_;
  pid_t pid_ = -1;
  bool reaped_ = false;
  int status_ = 0;
};

// A finished run of a program.
struct CliResult {
  int exit_code = -1;
  std::string out, err;
  double wall_s = 0.0;
};

// Number of sockets process `pid` has open (LCM's udpm provider has two
// once it has subscribed: sending and receiving).
int OpenSockets(pid_t pid) {
  int n = 0;
  std::error_code ec;
  const fs::path fd_dir = "/proc/" + std::to_string(pid) + "/fd";
  for (fs::directory_iterator it(fd_dir, ec), end; !ec && it != end;
       it.increment(ec)) {
    std::error_code ec2;
    const fs::path target = fs::read_symlink(it->path(), ec2);
    if (!ec2 && target.string().rfind("socket:", 0) == 0) ++n;
  }
  return n;
}

class DeployCliTest : public ::testing::Test {
 protected:
  void TearDown() override {
    children_.clear();  // kills what is still running
  }

  // The LCM URL of a test: the multicast group of Furrow's default URL on a
  // port of this process (ctest runs each test in a process of its own) and
  // this test (`offset` in [0, kPortsPerProcess), distinct per test), never
  // the default 7667. Each process has a block of kPortsPerProcess ports,
  // so that processes with neighbouring ids (ctest starts them one after
  // the other) never share one: ports 20000 to 59999.
  static constexpr int kPortsPerProcess = 10;
  static std::string Url(int offset) {
    EXPECT_TRUE(offset >= 0 && offset < kPortsPerProcess) << offset;
    const int port =
        20000 + static_cast<int>(getpid() % 4000) * kPortsPerProcess + offset;
    return "udpm://239.255.76.67:" + std::to_string(port) + "?ttl=0";
  }

  // Starts `program args...` in the background; the fixture kills it in
  // TearDown if it is still running.
  Child* Start(const std::string& program,
               const std::vector<std::string>& args) {
    const std::string base = "p" + std::to_string(++spawned_);
    children_.push_back(std::make_unique<Child>(
        program, args, dir_ / (base + ".out"), dir_ / (base + ".err")));
    Child* c = children_.back().get();
    EXPECT_TRUE(c->started()) << "could not start " << program;
    return c;
  }

  // Runs `program args...` to its end, waiting at most timeout_s (then it
  // is killed and the test fails).
  CliResult Run(const std::string& program,
                const std::vector<std::string>& args, double timeout_s) {
    const Clock::time_point t0 = Clock::now();
    Child* c = Start(program, args);
    CliResult r;
    if (!c->WaitFor(timeout_s)) {
      ADD_FAILURE() << program << " did not finish within " << timeout_s
                    << " s; killed";
      c->Kill();
    }
    r.wall_s = SecondsSince(t0);
    r.exit_code = c->exit_code();
    if (r.exit_code < 0) ADD_FAILURE() << program << ": " << c->How();
    r.out = c->out();
    r.err = c->err();
    return r;
  }
  CliResult Furrow(const std::vector<std::string>& args,
                   double timeout_s = 120.0) {
    return Run(kFurrow, args, timeout_s);
  }
  CliResult Controller(const std::vector<std::string>& args,
                       double timeout_s = 30.0) {
    return Run(kController, args, timeout_s);
  }

  // Waits (at most timeout_s) until `c` has LCM's sockets open, then a
  // little longer: it has subscribed and its kernel buffers hold what is
  // sent from now on.
  static bool WaitUntilListening(Child* c, double timeout_s) {
    const Clock::time_point t0 = Clock::now();
    while (SecondsSince(t0) < timeout_s) {
      if (OpenSockets(c->pid()) >= 2) {
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
        return true;
      }
      if (!c->running()) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  }

  std::string Path(const std::string& name) const {
    return (dir_ / name).string();
  }

  // Expects the outputs of two runs (directories with trace.csv and
  // summary.json) to be the same simulation: trace.csv byte for byte,
  // summary.json apart from its timing keys.
  void ExpectSameRun(const std::string& a, const std::string& b,
                     std::size_t min_trace_lines) {
    const std::string trace_a = ReadFile(fs::path(a) / "trace.csv");
    const std::string trace_b = ReadFile(fs::path(b) / "trace.csv");
    EXPECT_GE(Lines(trace_a).size(), min_trace_lines);
    EXPECT_TRUE(trace_a == trace_b)
        << "trace.csv differs, first at " << FirstDifference(trace_a, trace_b);
    const nlohmann::json sum_a = WithoutTimingKeys(a + "/summary.json");
    const nlohmann::json sum_b = WithoutTimingKeys(b + "/summary.json");
    EXPECT_EQ(sum_a.at("status"), "ok");
    // Compared as the text of the parsed documents, so that 0.0 and -0.0,
    // or 1 and 1.0, differ too.
    EXPECT_TRUE(sum_a.dump() == sum_b.dump())
        << "summary.json differs: " << nlohmann::json::diff(sum_a, sum_b).dump();
  }

  furrow_test::TempDir tmp_;
  fs::path dir_ = tmp_.path();
  std::vector<std::unique_ptr<Child>> children_;
  int spawned_ = 0;
};

// Pins software in the loop between two processes: furrow-controller
// --lockstep answering `furrow run --controller lcm` over udpm gives the
// in-process run's trace.csv byte for byte and its summary.json (timing
// keys aside) for the whole LEGO coverage mission, and the controller,
// with --exit-when-done and --quiet, exits 0 by itself once the mission is
// done, having printed nothing.
TEST_F(DeployCliTest, LockstepSilOfTheLegoMissionMatchesTheInProcessRun) {
  const std::string url = Url(1);
  const std::string scenario = Scenario("lego_tractor.yaml");
  Child* controller = Start(
      kController,
      {scenario, "--lockstep", "--exit-when-done", "--lcm", url, "--quiet"});
  ASSERT_TRUE(WaitUntilListening(controller, 20.0)) << controller->How() << "\n"
                                                    << controller->err();

  const CliResult sil = Furrow({"run", scenario, "--controller", "lcm", "--lcm",
                                url, "--out", Path("sil")});
  ASSERT_EQ(sil.exit_code, 0) << sil.out << sil.err;
  // Every tick answered: as many commands as ticks, none stale, nothing
  // missing.
  const long ticks = Captured(sil.out, "lcm lockstep: ([0-9]+) ticks");
  EXPECT_GT(ticks, 5000) << sil.out;
  EXPECT_EQ(Captured(sil.out, "ticks, ([0-9]+) commands"), ticks) << sil.out;
  EXPECT_THAT(sil.out, HasSubstr("(0 stale)"));
  EXPECT_THAT(sil.out, HasSubstr(" 0 instants without a command"));
  EXPECT_THAT(sil.out, HasSubstr("status        ok (controllers_done)"));

  const CliResult in_process =
      Furrow({"run", scenario, "--out", Path("in_process"), "--quiet"});
  ASSERT_EQ(in_process.exit_code, 0) << in_process.err;
  ExpectSameRun(Path("sil"), Path("in_process"),
                static_cast<std::size_t>(ticks));
  EXPECT_EQ(ReadJson(Path("sil") + "/summary.json").at("route_complete"), true);

  ASSERT_TRUE(controller->WaitFor(20.0))
      << "furrow-controller --exit-when-done still runs after the mission "
         "was done";
  EXPECT_EQ(controller->exit_code(), 0) << controller->How() << "\n"
                                        << controller->err();
  EXPECT_EQ(controller->out(), "");
  EXPECT_EQ(controller->err(), "");
}

// Pins the same for an EKF controller (mink_feeding, 20 s): the estimate
// travels too (estimator_state_t), and the trace and summary still match
// the in-process run. The mission is not done at 20 s: the controller keeps
// running until SIGINT, then exits 0 and reports one step per tick, each
// running the mission. The run's --lcm-log (the stream both processes
// exchanged) replays to the same decisions.
TEST_F(DeployCliTest, LockstepSilOfAnEkfControllerMatchesTheInProcessRun) {
  const std::string url = Url(2);
  const std::string scenario = Scenario("mink_feeding.yaml");
  Child* controller = Start(
      kController, {scenario, "--lockstep", "--exit-when-done", "--lcm", url});
  ASSERT_TRUE(WaitUntilListening(controller, 20.0)) << controller->How() << "\n"
                                                    << controller->err();

  const std::string log = Path("sil.lcmlog");
  const CliResult sil =
      Furrow({"run", scenario, "--duration", "20", "--controller", "lcm",
              "--lcm", url, "--out", Path("sil"), "--lcm-log", log});
  ASSERT_EQ(sil.exit_code, 0) << sil.out << sil.err;
  EXPECT_EQ(Captured(sil.out, "lcm lockstep: ([0-9]+) ticks"), 401) << sil.out;
  const CliResult in_process = Furrow({"run", scenario, "--duration", "20",
                                       "--out", Path("in_process"), "--quiet"});
  ASSERT_EQ(in_process.exit_code, 0) << in_process.err;
  ExpectSameRun(Path("sil"), Path("in_process"), 201);
  EXPECT_EQ(ReadJson(Path("sil") + "/summary.json").at("controller"), "ekf_heading_error");

  // Not done at 20 s: still running; SIGINT ends it cleanly.
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  ASSERT_TRUE(controller->running()) << controller->How();
  controller->Signal(SIGINT);
  ASSERT_TRUE(controller->WaitFor(10.0)) << "SIGINT did not stop it";
  EXPECT_EQ(controller->exit_code(), 0) << controller->How() << "\n"
                                        << controller->err();
  const std::string out = controller->out();
  EXPECT_THAT(out, HasSubstr("ekf_heading_error controller of 'mink_feeding'"));
  EXPECT_THAT(out, HasSubstr("401 steps (401 ran the mission)"));
  EXPECT_THAT(out, HasSubstr("0 decode failures, watchdog 0 stops / 0 resumes, "
                             "mission not done"));

  const CliResult replay = Furrow({"replay", log, scenario});
  EXPECT_EQ(replay.exit_code, 0) << replay.out << replay.err;
  EXPECT_THAT(replay.out, HasSubstr("same decisions: all 401 commands agree"));
}

// Pins the free-running controller's watchdog across processes: fed pose_t
// every 50 ms it commands the cruise speed; when the input stops for 1.5 s
// it commands speed 0 (from 0.3 s after the last pose on, with margin) and
// announces "watchdog_stop" with the input's age and the limit; when the
// input is back it announces "watchdog_resume" and drives again. Commands
// are placed on the test's timeline by their t_ns: a free-running node
// stamps them on the sender's time base (the newest pose's utime plus the
// wall time since), here the test's steady clock.
TEST_F(DeployCliTest, WatchdogStopsAndResumesTheControllerAcrossProcesses) {
  const std::string url = Url(3);
  furrow::LcmBridge bridge(url);
  struct Received {
    long order;
    std::int64_t t_ns;
    double speed_mps;
  };
  struct Event {
    long order;
    furrow_lcm::event_t report;
  };
  std::vector<Received> commands;
  std::vector<Event> events;
  long order = 0;
  bridge.Subscribe<furrow_lcm::command_t>(
      "FURROW_COMMAND", [&](const furrow_lcm::command_t& m) {
        commands.push_back({++order, m.t_ns, m.speed_cmd_mps});
      });
  bridge.Subscribe<furrow_lcm::event_t>(
      "FURROW_EVENT", [&](const furrow_lcm::event_t& m) {
        events.push_back(Event{++order, m});
      });

  // The test's time base: nanoseconds of the steady clock since `epoch`,
  // starting at 1 s (so no instant is 0).
  const Clock::time_point epoch = Clock::now() - std::chrono::seconds(1);
  const auto now_ns = [&] {
    return static_cast<furrow::TimeNs>(
        std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() -
                                                             epoch)
            .count());
  };
  Child* controller = Start(
      kController, {Scenario("lego_tractor.yaml"), "--lcm", url, "--watchdog",
                    "0.3", "--period", "0.05", "--duration", "60"});
  // Before any input it commands a stop, from its first step on.
  const Clock::time_point t0 = Clock::now();
  while (commands.empty() && SecondsSince(t0) < 20.0 && controller->running()) {
    bridge.HandleFor(50);
  }
  ASSERT_FALSE(commands.empty())
      << "no command from furrow-controller: " << controller->How() << "\n"
      << controller->err();
  for (const Received& c : commands) EXPECT_EQ(c.speed_mps, 0.0);

  furrow::TimeNs last_pose_ns = 0;  // the newest pose's utime, in ns
  const auto publish_for = [&](double seconds) {
    const Clock::time_point start = Clock::now();
    while (SecondsSince(start) < seconds) {
      furrow::PoseMeasurement pose;
      pose.stamp_ns = now_ns();
      pose.valid = true;  // at the route's start, heading along it
      const furrow_lcm::pose_t msg = furrow::ToMessage(pose, pose.stamp_ns);
      ASSERT_TRUE(bridge.Publish("FURROW_POSE", msg));
      last_pose_ns = msg.utime * 1000;
      bridge.HandleFor(50);
    }
  };
  const auto listen_for = [&](double seconds) {
    const Clock::time_point start = Clock::now();
    while (SecondsSince(start) < seconds) bridge.HandleFor(50);
  };
  const long order_before_input = order;
  const furrow::TimeNs flow1_ns = now_ns();
  publish_for(1.5);
  const furrow::TimeNs gap_ns = last_pose_ns;  // the input stops here
  listen_for(1.5);
  const furrow::TimeNs flow2_ns = now_ns();
  publish_for(1.5);
  const furrow::TimeNs end_ns = now_ns();
  listen_for(0.2);
  ASSERT_TRUE(controller->running()) << controller->How() << "\n"
                                     << controller->err();
  controller->Signal(SIGINT);
  ASSERT_TRUE(controller->WaitFor(10.0)) << "SIGINT did not stop it";
  EXPECT_EQ(controller->exit_code(), 0) << controller->err();
  const std::string out = controller->out();
  EXPECT_THAT(out,
              HasSubstr("free running at 0.050000 s, watchdog 0.300000 s"));
  EXPECT_THAT(
      out, ContainsRegex("watchdog [1-9][0-9]* stops / [1-9][0-9]* resumes"));

  constexpr furrow::TimeNs kMs = 1'000'000;
  const auto count = [&](furrow::TimeNs from, furrow::TimeNs to, auto pred) {
    long n = 0;
    for (const Received& c : commands) {
      if (c.t_ns >= from && c.t_ns < to && pred(c.speed_mps)) ++n;
    }
    return n;
  };
  const auto moving = [](double v) { return v > 0.0 && v <= 0.2 + 1e-12; };
  const auto stopped = [](double v) { return v == 0.0; };
  const auto any = [](double) { return true; };
  // Input flowing: it drives (20 Hz over ~1.3 s: about 26 commands).
  EXPECT_GE(count(flow1_ns + 200 * kMs, gap_ns, moving), 10);
  // The gap, from 0.6 s (twice the limit) after the last pose: stopped,
  // every command.
  const long in_gap = count(gap_ns + 600 * kMs, flow2_ns, any);
  EXPECT_GE(in_gap, 5);
  EXPECT_EQ(count(gap_ns + 600 * kMs, flow2_ns, stopped), in_gap);
  // Input back: it drives again.
  EXPECT_GE(count(flow2_ns + 200 * kMs, end_ns, moving), 10);

  // Events after the input began: resume, then the gap's stop naming the
  // age and the limit, then resume again.
  const std::regex stop_text(
      "no monitored input for ([0-9.]+) s \\(limit 0\\.300 s\\): safe stop");
  const Event* gap_stop = nullptr;
  for (const Event& e : events) {
    if (e.report.kind == "watchdog_stop" && e.report.t_ns >= gap_ns &&
        e.report.t_ns < flow2_ns) {
      gap_stop = &e;
      break;
    }
  }
  ASSERT_NE(gap_stop, nullptr)
      << "no watchdog_stop during the gap; " << events.size() << " events";
  std::smatch m;
  ASSERT_TRUE(std::regex_search(gap_stop->report.text, m, stop_text))
      << gap_stop->report.text;
  // The text prints the age to the millisecond: an age just above the
  // limit reads "0.300" (the exact age, report.value, is checked > 0.3).
  const double age_s = std::stod(m[1].str());
  EXPECT_GE(age_s, 0.3);
  EXPECT_LT(age_s, 1.5);
  EXPECT_GT(gap_stop->report.value, 0.3);
  EXPECT_NEAR(gap_stop->report.value, age_s, 0.0005 + 1e-9);
  EXPECT_GE(gap_stop->report.t_ns, gap_ns + 300 * kMs);
  // Free running, the instant is the newest input's utime plus its age.
  EXPECT_NEAR(static_cast<double>(gap_stop->report.t_ns - gap_ns) * 1e-9,
              gap_stop->report.value, 0.001);
  // Announced before the first stopped command of the gap (the event
  // precedes the step's command).
  for (const Received& c : commands) {
    if (c.t_ns >= gap_ns + 300 * kMs && c.t_ns < flow2_ns &&
        c.speed_mps == 0.0) {
      EXPECT_LT(gap_stop->order, c.order);
      break;
    }
  }
  bool resumed_before = false, resumed_after = false;
  for (const Event& e : events) {
    if (e.report.kind != "watchdog_resume") continue;
    EXPECT_THAT(e.report.text, HasSubstr("monitored input is back"));
    if (e.order > order_before_input && e.order < gap_stop->order) {
      resumed_before = true;
    }
    if (e.order > gap_stop->order && e.report.t_ns >= flow2_ns) {
      resumed_after = true;
    }
  }
  EXPECT_TRUE(resumed_before) << "no watchdog_resume when the input began";
  EXPECT_TRUE(resumed_after) << "no watchdog_resume after the gap";
}

// Pins --controller-timeout between processes: a lockstep run whose
// controller stops answering mid-run (SIGSTOP once it has answered tick 1)
// fails with exit 1 about half a second later, naming the tick it waited
// for, the timeout and the command channel.
TEST_F(DeployCliTest, LockstepRunFailsWhenTheControllerStopsAnswering) {
  const std::string url = Url(4);
  const std::string scenario = Scenario("lego_tractor.yaml");
  furrow::LcmBridge bridge(url);
  long commands = 0;  // answers to ticks after tick 0
  bridge.Subscribe<furrow_lcm::command_t>("FURROW_COMMAND",
                                          [&](const furrow_lcm::command_t& m) {
                                            if (m.tick >= 1) ++commands;
                                          });
  Child* controller =
      Start(kController, {scenario, "--lockstep", "--lcm", url, "--quiet"});
  ASSERT_TRUE(WaitUntilListening(controller, 20.0)) << controller->How() << "\n"
                                                    << controller->err();
  Child* run = Start(kFurrow, {"run", scenario, "--controller", "lcm", "--lcm",
                               url, "--controller-timeout", "0.5", "--out",
                               Path("run"), "--quiet"});
  const Clock::time_point t0 = Clock::now();
  while (commands == 0 && SecondsSince(t0) < 40.0 && run->running()) {
    bridge.HandleFor(5);
  }
  ASSERT_GT(commands, 0) << run->How() << "\n" << run->err();
  controller->Signal(SIGSTOP);
  const Clock::time_point stopped_at = Clock::now();
  ASSERT_TRUE(run->WaitFor(30.0)) << "the run did not give up";
  const double waited_s = SecondsSince(stopped_at);
  EXPECT_EQ(run->exit_code(), 1) << run->How() << "\n" << run->err();
  EXPECT_LT(waited_s, 15.0);
  const std::string err = run->err();
  EXPECT_THAT(err, ContainsRegex("error: simulation failed: the controller did "
                                 "not answer control tick [1-9][0-9]* \\(t = "
                                 "[0-9.]+ s\\) within 0\\.500 s"));
  EXPECT_THAT(err, HasSubstr("FURROW_COMMAND"));
  EXPECT_EQ(ReadJson(Path("run") + "/summary.json").at("status"), "failed");
}

// Pins the first tick's wait: with no controller at all, a lockstep run
// waits --controller-wait (default 30 s: a controller may still be
// starting; --controller-timeout applies from tick 1 on) for the answer to
// tick 0, then fails with exit 1 naming tick 0, the wait and the command
// channel.
TEST_F(DeployCliTest, LockstepRunWithoutAControllerFailsAfterTheFirstTickWait) {
  const CliResult r = Furrow(
      {"run", Scenario("lego_tractor.yaml"), "--controller", "lcm", "--lcm",
       Url(5), "--controller-timeout", "0.5", "--controller-wait", "2",
       "--out", Path("run"), "--quiet"},
      60.0);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_GE(r.wall_s, 1.9);
  EXPECT_LT(r.wall_s, 30.0);
  EXPECT_THAT(r.err, HasSubstr("error: simulation failed: the controller did "
                               "not answer control tick 0 (t = 0.000 s) "
                               "within 2.000 s"));
  EXPECT_THAT(r.err, HasSubstr("FURROW_COMMAND"));
}

// Pins `furrow replay` on an in-process run's --lcm-log: the scenario's own
// controller makes the same decisions (exit 0, "same decisions"); the
// dual-tag configuration (its feeding adds a bulk discharge once the robot
// is at the cages, after ~32 s) differs, exit 1, naming the tick and the
// field.
TEST_F(DeployCliTest, ReplayOfALogComparesTheDecisionsOfAConfiguration) {
  const std::string log = Path("run.lcmlog");
  const CliResult run =
      Furrow({"run", Scenario("mink_feeding.yaml"), "--duration", "40",
              "--lcm-log", log, "--out", Path("run"), "--quiet"});
  ASSERT_EQ(run.exit_code, 0) << run.err;

  const CliResult same = Furrow({"replay", log, Scenario("mink_feeding.yaml")});
  EXPECT_EQ(same.exit_code, 0) << same.out << same.err;
  EXPECT_THAT(same.out, HasSubstr("lockstep log: "));
  EXPECT_THAT(same.out, HasSubstr("801 ticks, 801 logged commands; 801 "
                                  "compared, 0 differ\n"));
  EXPECT_THAT(same.out, HasSubstr("same decisions: all 801 commands agree"));

  const CliResult other =
      Furrow({"replay", log, Scenario("mink_dual_tag.yaml")});
  EXPECT_EQ(other.exit_code, 1) << other.out << other.err;
  EXPECT_THAT(other.out, ContainsRegex("801 compared, [1-9][0-9]* differ"));
  EXPECT_THAT(other.out, ContainsRegex("tick [0-9]+ \\(t = [0-9.]+ s\\): "
                                       "dispense_rate_kgps logged 0, "
                                       "replayed 6\\.5"));
  EXPECT_THAT(other.out, Not(HasSubstr("same decisions")));
}

// Pins `furrow replay` on a damaged log: cut short, or with a garbage
// tail, the part before the damage agrees, so the replay is incomplete
// (exit 2, bad input), not "commands differ" (exit 1); the message says how
// much was compared and at which byte the damage is. With another
// configuration the part read differs: exit 1.
TEST_F(DeployCliTest, ReplayOfADamagedLogIsBadInputUnlessThePartReadDiffers) {
  const std::string log = Path("run.lcmlog");
  const CliResult run =
      Furrow({"run", Scenario("mink_feeding.yaml"), "--duration", "40",
              "--lcm-log", log, "--out", Path("run"), "--quiet"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::string cut = Path("cut.lcmlog");
  fs::copy_file(log, cut);
  fs::resize_file(cut, fs::file_size(log) * 3 / 4 + 5);
  const std::string tail = Path("tail.lcmlog");
  fs::copy_file(log, tail);
  std::ofstream(tail, std::ios::app | std::ios::binary) << "garbage tail bytes";
  for (const std::string& damaged : {cut, tail}) {
    SCOPED_TRACE(damaged);
    const CliResult r =
        Furrow({"replay", damaged, Scenario("mink_feeding.yaml")});
    EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
    EXPECT_THAT(r.err, ContainsRegex(damaged + ": damaged log: the [1-9][0-9]* "
                                     "commands compared in the [1-9][0-9]* "
                                     "events before byte [1-9][0-9]* agree"));
    EXPECT_THAT(r.out, HasSubstr("compared only the part before the damage"));
    EXPECT_THAT(r.out, Not(HasSubstr("same decisions")));
  }
  {
    // Flipped bytes inside a record: the framing holds, but the first
    // logged command past the middle no longer decodes (its type
    // fingerprint, the first 8 bytes of its data, is changed). The rest
    // agrees, yet the comparison is incomplete: exit 2, not a pass.
    std::ifstream in(log, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string channel = "FURROW_COMMAND";
    std::size_t at = bytes.find(channel, bytes.size() / 2);
    ASSERT_NE(at, std::string::npos);
    // Event header: sync, event number (8), timestamp (8), channel length
    // (4), data length (4), then the channel and the data.
    ASSERT_EQ(bytes.compare(at - 28, 4, "\xED\xA1\xDA\x01"), 0);
    bytes[at + channel.size()] ^= 0x5A;
    bytes[at + channel.size() + 1] ^= 0x5A;
    const std::string flipped = Path("flipped.lcmlog");
    std::ofstream(flipped, std::ios::binary) << bytes;
    const CliResult r = Furrow({"replay", flipped, Scenario("mink_feeding.yaml")});
    EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
    EXPECT_THAT(r.err, ContainsRegex(flipped + ": damaged log: 1 contract records did not "
                                     "decode and were not compared; the [1-9][0-9]* "
                                     "commands compared agree"));
    EXPECT_THAT(r.out, HasSubstr("1 undecodable records ignored"));
    EXPECT_THAT(r.out, Not(HasSubstr("same decisions")));
  }
  // The garbage-tailed log holds the whole run, past the dual-tag
  // configuration's first difference (~32 s).
  const CliResult other =
      Furrow({"replay", tail, Scenario("mink_dual_tag.yaml")});
  EXPECT_EQ(other.exit_code, 1) << other.out << other.err;
  EXPECT_THAT(other.out, HasSubstr("log damaged: "));
}

// Pins `furrow replay`'s bad input (exit 2): a log that does not exist
// (named), and a log without any command (a playback scenario's run has
// no controller, so its log holds the vehicle state only).
TEST_F(DeployCliTest, ReplayRejectsAMissingLogAndALogWithoutCommands) {
  const std::string missing = Path("no_such.lcmlog");
  const CliResult r1 =
      Furrow({"replay", missing, Scenario("mink_feeding.yaml")});
  EXPECT_EQ(r1.exit_code, 2) << r1.out << r1.err;
  EXPECT_THAT(r1.err, HasSubstr(missing));

  const std::string log = Path("open_loop.lcmlog");
  const CliResult run =
      Furrow({"run", Scenario("lego_open_loop.yaml"), "--lcm-log", log, "--out",
              Path("run"), "--quiet"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  ASSERT_GT(fs::file_size(log), 0u);
  const CliResult r2 = Furrow({"replay", log, Scenario("lego_tractor.yaml")});
  EXPECT_EQ(r2.exit_code, 2) << r2.out << r2.err;
  EXPECT_THAT(r2.err, HasSubstr(log + ": no command to compare (no "
                                      "FURROW_COMMAND messages)"));
  EXPECT_THAT(r2.out, HasSubstr("0 logged commands; 0 compared"));
}

// Pins `furrow spy file://LOG?speed=0 --once` on a run's log: one table at
// the end of the log listing every channel with its message type and
// exactly as many messages as the log holds (counted here with
// LcmLogReader), none failing to decode.
TEST_F(DeployCliTest, SpyOnALogListsEveryChannelWithTypeAndCount) {
  const std::string log = Path("run.lcmlog");
  const CliResult run =
      Furrow({"run", Scenario("mink_feeding.yaml"), "--duration", "15",
              "--lcm-log", log, "--out", Path("run"), "--quiet"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  std::map<std::string, long> counts;
  long total = 0;
  {
    furrow::LcmLogReader reader(log);
    furrow::LogRecord record;
    while (reader.Next(&record)) {
      ++counts[record.channel];
      ++total;
    }
    ASSERT_FALSE(reader.failed()) << reader.error();
  }
  ASSERT_EQ(counts["FURROW_COMMAND"], 301);  // 15 s at 20 Hz, both ends
  ASSERT_GE(counts["FURROW_TICK"], 301);

  const CliResult spy =
      Furrow({"spy", "file://" + log + "?speed=0", "--once"}, 60.0);
  ASSERT_EQ(spy.exit_code, 0) << spy.out << spy.err;
  EXPECT_THAT(spy.out, HasSubstr(std::to_string(total) + " messages on " +
                                 std::to_string(counts.size()) + " channels"));
  EXPECT_THAT(spy.out, HasSubstr("(end of log)"));
  const std::map<std::string, std::string> types = {
      {"FURROW_POSE", "furrow_lcm.pose_t"},
      {"FURROW_COMMAND", "furrow_lcm.command_t"},
      {"FURROW_TICK", "furrow_lcm.control_tick_t"},
      {"FURROW_ESTIMATE", "furrow_lcm.estimator_state_t"},
      {"FURROW_STATE", "furrow_lcm.vehicle_state_t"},
  };
  for (const auto& [channel, type] : types) {
    // CHANNEL  TYPE  COUNT  HZ  FAIL(0)  LATEST
    EXPECT_THAT(spy.out, ContainsRegex("\n" + channel + " +" + type + " +" +
                                       std::to_string(counts[channel]) +
                                       " +[0-9.]+ +0 "))
        << channel;
  }
  EXPECT_THAT(spy.out,
              ContainsRegex("\nFURROW_COMMAND .*tick=300 t_ns=15000000000"));
}

// Pins `furrow spy URL --duration 2 --once` on live udpm traffic from
// another process: the channels the test published, pose_t with its count
// and latest values, and an undecodable 3-byte message as type "?" with one
// failure.
TEST_F(DeployCliTest, SpyOnLiveTrafficCountsEachChannel) {
  const std::string url = Url(6);
  Child* spy = Start(kFurrow, {"spy", url, "--duration", "2", "--once"});
  ASSERT_TRUE(WaitUntilListening(spy, 20.0)) << spy->How() << "\n"
                                             << spy->err();
  furrow::LcmBridge bridge(url);
  for (int k = 1; k <= 5; ++k) {
    furrow::PoseMeasurement pose;
    pose.stamp_ns = k * 50'000'000L;
    pose.valid = true;
    pose.x_m = 0.5 * k;
    ASSERT_TRUE(
        bridge.Publish("FURROW_POSE", furrow::ToMessage(pose, pose.stamp_ns)));
  }
  const char junk[3] = {'x', 'y', 'z'};
  ASSERT_TRUE(bridge.PublishRaw("TEST_JUNK", junk, 3));
  ASSERT_TRUE(spy->WaitFor(20.0)) << "spy --duration 2 did not end";
  EXPECT_EQ(spy->exit_code(), 0) << spy->How() << "\n" << spy->err();
  const std::string out = spy->out();
  EXPECT_THAT(out, HasSubstr("6 messages on 2 channels"));
  EXPECT_THAT(out,
              ContainsRegex("\nFURROW_POSE +furrow_lcm\\.pose_t +5 +[0-9.]+ "
                            "+0 +utime=250000 stamp_ns=250000000 "
                            "valid=true x_m=2\\.5 "));
  EXPECT_THAT(out, ContainsRegex("\nTEST_JUNK +\\? +1 +[0-9.]+ +1 "));
}

// Pins furrow-controller's bad input (exit 2, a message naming the
// culprit): a missing scenario, a negative --watchdog, a playback scenario
// (no controller to run); and `furrow run --controller` with an unknown
// place.
TEST_F(DeployCliTest, BadInputExitsTwoWithAMessage) {
  const std::string missing = Path("no_such.yaml");
  const CliResult r1 = Controller({missing});
  EXPECT_EQ(r1.exit_code, 2);
  EXPECT_THAT(r1.err, HasSubstr(missing));

  const CliResult r2 =
      Controller({Scenario("lego_tractor.yaml"), "--watchdog", "-1"});
  EXPECT_EQ(r2.exit_code, 2);
  EXPECT_THAT(r2.err, HasSubstr("watchdog"));
  EXPECT_THAT(r2.err, HasSubstr("-1"));

  const CliResult r3 = Controller({Scenario("lego_open_loop.yaml")});
  EXPECT_EQ(r3.exit_code, 2);
  EXPECT_THAT(r3.err, HasSubstr("lego_open_loop.yaml"));
  EXPECT_THAT(r3.err, HasSubstr("playback"));

  const CliResult r4 = Furrow({"run", Scenario("lego_tractor.yaml"),
                               "--controller", "bogus", "--out", Path("out")});
  EXPECT_EQ(r4.exit_code, 2);
  EXPECT_THAT(r4.err, HasSubstr("--controller bogus"));
}

}  // namespace
