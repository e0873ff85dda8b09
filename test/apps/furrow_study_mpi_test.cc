// Tests of `mpirun -n N furrow study` (FURROW_CLI under MPIRUN) on the
// ASuBot route: for every method the outputs equal those of one process on
// one thread; a worker or rank 0 killed mid-study ends the job (no hang)
// and `--resume` finishes it to the uninterrupted outputs; bad input
// (--jobs 0, more processes than runs, a DIR rank 0 cannot write, study
// files that differ between ranks) exits 2 with nothing written.
//
// mpirun flags: Open MPI refuses to start as root unless told
// (--allow-run-as-root: CI containers run as root), and refuses more
// processes than cores unless told (--oversubscribe: 3 processes on a
// 2-core machine). Each is passed only when that condition holds, so the
// tests run unchanged as a user on a bigger machine.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "../file_text.h"
#include "../temp_dir.h"

extern char** environ;

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;
using furrow_test::Lines;
using furrow_test::ReadFile;

const std::string kSourceDir = FURROW_SOURCE_DIR;

std::string WithoutWallTime(const std::string& csv) {
  std::string out;
  for (const auto& l : Lines(csv)) out += l.substr(0, l.rfind(',')) + "\n";
  return out;
}

std::string Quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// mpirun and the flags this machine and user need for `n` processes.
std::vector<std::string> MpirunPrefix(int n) {
  std::vector<std::string> a = {MPIRUN};
  if (geteuid() == 0) a.push_back("--allow-run-as-root");
  if (static_cast<unsigned>(n) > std::thread::hardware_concurrency()) {
    a.push_back("--oversubscribe");
  }
  return a;
}

struct Cli {
  int exit_code = -1;
  std::string out, err;
};

// The four methods' search sections, over speed_mps (a range).
const std::map<std::string, std::string> kSearch = {
    {"grid", ""},
    {"refine", "search: {method: refine, parameters: [speed_mps], levels: 2}\n"},
    {"golden_section",
     "search: {method: golden_section, parameters: [speed_mps], per: instance, "
     "tolerance: 0.3}\n"},
    {"nlopt",
     "search: {method: nlopt, parameters: [speed_mps], algorithm: bobyqa, "
     "max_evaluations: 6}\n"},
};

class FurrowStudyMpiTest : public ::testing::Test {
 protected:
  // A study over the ASuBot route shortened to `duration_s`: CG shift x
  // speed (a range 1..2.5 m/s), over two frictions, searched by `method`.
  fs::path WriteStudy(const std::string& name, const std::string& method, int n_cg,
                      double duration_s, const std::string& scenario = "",
                      double speed_step = 0.5) {
    std::ostringstream s;
    s << "name: " << name << "\n"
      << "scenario: "
      << (scenario.empty() ? kSourceDir + "/config/scenarios/asubot_route.yaml" : scenario)
      << "\nseed: 3\n"
      << "set: {simulation.duration_s: " << duration_s << "}\n"
      << "design:\n"
      << "  - name: cg_shift_back_m\n    path: cg_shift_back_m\n"
      << "    range: {min: 0.0, max: " << 0.2 * (n_cg - 1) << ", step: 0.2}\n"
      << "  - name: speed_mps\n    path: controller.cruise_speed_mps\n"
      << "    range: {min: 1.0, max: 2.5, step: " << speed_step << "}\n"
      << "test_set:\n  product:\n"
      << "    - {name: friction, path: terrain.default_friction, values: [0.55, 0.7]}\n"
      << "criterion:\n  constraints:\n    - {metric: xte_max_m, le: 0.12}\n"
      << "  cost: {metric: xte_max_m}\n  over_test_set: max\n"
      << kSearch.at(method);
    if (method == "grid" || method == "refine") {
      s << "tables:\n  - {x: cg_shift_back_m, y: speed_mps, file: speed_schedule.yaml}\n";
    }
    const fs::path p = dir_ / (name + ".yaml");
    std::ofstream(p) << s.str();
    return p;
  }

  Cli Shell(const std::vector<std::string>& args, const std::string& cwd = "") {
    const fs::path out = dir_ / "stdout.txt", err = dir_ / "stderr.txt";
    std::string cmd = cwd.empty() ? "" : "cd " + Quote(cwd) + " && ";
    cmd += "exec";
    for (const auto& a : args) cmd += " " + Quote(a);
    cmd += " </dev/null >" + Quote(out.string()) + " 2>" + Quote(err.string());
    const int status = std::system(cmd.c_str());
    Cli r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = ReadFile(out);
    r.err = ReadFile(err);
    return r;
  }

  Cli Run(const std::vector<std::string>& args) {
    std::vector<std::string> all = {FURROW_CLI};
    all.insert(all.end(), args.begin(), args.end());
    return Shell(all);
  }

  Cli Mpi(int n, const std::vector<std::string>& args) {
    std::vector<std::string> all = MpirunPrefix(n);
    all.insert(all.end(), {"-n", std::to_string(n), FURROW_CLI});
    all.insert(all.end(), args.begin(), args.end());
    return Shell(all);
  }

  void ExpectSameOutputs(const fs::path& a, const fs::path& b, bool tables) {
    std::vector<std::string> files = {"candidates.csv", "summary.json", "paths.csv",
                                      "route.csv"};
    if (tables) files.push_back("speed_schedule.yaml");
    // Searches write each search's outcome too.
    if (fs::exists(a / "searches.csv")) files.push_back("searches.csv");
    for (const auto& f : files) {
      EXPECT_FALSE(ReadFile(a / f).empty()) << f;
      EXPECT_EQ(ReadFile(a / f), ReadFile(b / f)) << f;
    }
    EXPECT_EQ(WithoutWallTime(ReadFile(a / "runs.csv")),
              WithoutWallTime(ReadFile(b / "runs.csv")));
  }

  furrow_test::TempDir tmp_;
  fs::path dir_ = tmp_.path();
};

// Pins that a study on three processes writes what one thread writes, for
// each method: the searches keep their own order of evaluations and every
// outcome crosses the wire bit for bit.
class MethodTest : public FurrowStudyMpiTest,
                   public ::testing::WithParamInterface<std::string> {};

TEST_P(MethodTest, ThreeProcessesWriteWhatOneThreadWrites) {
  const std::string method = GetParam();
  const fs::path study = WriteStudy("m_" + method, method, 2, 30.0);
  const fs::path one = dir_ / "one", three = dir_ / "three";
  const Cli r1 = Run({"study", study.string(), "--out", one.string(), "--jobs", "1"});
  ASSERT_EQ(r1.exit_code, 0) << r1.err;
  const Cli r3 = Mpi(3, {"study", study.string(), "--out", three.string()});
  ASSERT_EQ(r3.exit_code, 0) << r3.out << r3.err;
  ExpectSameOutputs(one, three, method == "grid" || method == "refine");
  EXPECT_EQ(fs::exists(one / "searches.csv"), method == "golden_section" || method == "nlopt");
  // Rank 0 says how the work was shared, rank by rank, and what the
  // journal cost.
  EXPECT_THAT(r3.err, HasSubstr("on 3 MPI processes"));
  for (const char* rank : {"rank 0 (", "rank 1 (", "rank 2 ("}) {
    EXPECT_THAT(r3.err, HasSubstr(rank)) << r3.err;
  }
  EXPECT_THAT(r3.err, HasSubstr("journal: "));
  // A refinement or a search makes more runs than the 16 of the grid.
  const std::size_t runs = Lines(ReadFile(one / "runs.csv")).size() - 1;
  if (method == "grid") {
    EXPECT_EQ(runs, 16u);
  } else {
    EXPECT_GT(runs, 16u) << method;
  }
}

INSTANTIATE_TEST_SUITE_P(AllMethods, MethodTest,
                         ::testing::Values("grid", "refine", "golden_section", "nlopt"));

TEST_F(FurrowStudyMpiTest, EveryRankRunsItsShareOfAGrid) {
  const fs::path study = WriteStudy("share", "grid", 3, 30.0);
  const Cli r = Mpi(3, {"study", study.string(), "--out", (dir_ / "out").string(), "--jobs",
                        "1"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // 24 runs on three one-thread ranks handed out as they ask: each makes
  // some (none is starved) and all of them sum to 24.
  long total = 0;
  for (int k = 0; k < 3; ++k) {
    const std::string tag = "rank " + std::to_string(k) + " (";
    const auto at = r.err.find(tag);
    ASSERT_NE(at, std::string::npos) << r.err;
    long runs = -1;
    double busy = -1;
    const auto colon = r.err.find("): ", at);
    ASSERT_EQ(std::sscanf(r.err.c_str() + colon, "): %ld runs, busy %lf%%", &runs, &busy), 2)
        << r.err;
    EXPECT_GT(runs, 0) << tag;
    EXPECT_GT(busy, 0.0) << tag;
    EXPECT_LE(busy, 100.0) << tag;
    total += runs;
  }
  EXPECT_EQ(total, 24);
}

TEST_F(FurrowStudyMpiTest, QuietPrintsNothing) {
  const fs::path study = WriteStudy("quiet", "grid", 2, 10.0);
  const Cli r = Mpi(3, {"study", study.string(), "--out", (dir_ / "out").string(), "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err, "");
  EXPECT_TRUE(fs::exists(dir_ / "out" / "summary.json"));
}

// The children of `parent` and their MPI ranks (from their environment).
std::map<int, pid_t> RanksOf(pid_t parent) {
  std::map<int, pid_t> out;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(e.path() / "stat");
    std::string line;
    std::getline(stat, line);
    const auto close = line.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(line.substr(close + 2));
    char state = 0;
    long ppid = 0;
    rest >> state >> ppid;
    if (ppid != parent) continue;
    const std::string env = ReadFile(e.path() / "environ");
    const std::string key = std::string("OMPI_COMM_WORLD_RANK=");
    std::size_t at = 0;
    while (at < env.size()) {
      const std::size_t end = env.find('\0', at);
      const std::string var = env.substr(at, end - at);
      if (var.rfind(key, 0) == 0) out[std::stoi(var.substr(key.size()))] = std::stoi(name);
      if (end == std::string::npos) break;
      at = end + 1;
    }
  }
  return out;
}

// The "K resumed" count of a study's brief report, or -1.
long ResumedCount(const std::string& out) {
  const auto at = out.find(" resumed)");
  if (at == std::string::npos) return -1;
  const auto comma = out.rfind(", ", at);
  return comma == std::string::npos ? -1 : std::atol(out.c_str() + comma + 2);
}

// Starts `mpirun -n 3 furrow study` and SIGKILLs rank `victim` once the
// journal holds a few runs; the job must end on its own, without success.
void KillMidStudy(const fs::path& study, const fs::path& out, int victim) {
  std::vector<std::string> args = MpirunPrefix(3);
  args.insert(args.end(), {"-n", "3", FURROW_CLI, "study", study.string(), "--out",
                           out.string(), "--jobs", "1", "--quiet"});
  std::vector<char*> argv;
  for (auto& s : args) argv.push_back(s.data());
  argv.push_back(nullptr);
  pid_t mpirun = 0;
  ASSERT_EQ(posix_spawn(&mpirun, args[0].c_str(), nullptr, nullptr, argv.data(), environ), 0);
  auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  std::map<int, pid_t> ranks;
  while (std::chrono::steady_clock::now() < deadline) {
    if (Lines(ReadFile(out / "runs.csv")).size() >= 4) {
      ranks = RanksOf(mpirun);
      if (ranks.count(victim)) break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ASSERT_TRUE(ranks.count(victim)) << "no rank " << victim << " found while the study ran";
  ASSERT_EQ(kill(ranks.at(victim), SIGKILL), 0);
  // No hang: the job ends within a minute.
  deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  int status = 0;
  pid_t done = 0;
  while (std::chrono::steady_clock::now() < deadline) {
    done = waitpid(mpirun, &status, WNOHANG);
    if (done == mpirun) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (done != mpirun) {
    kill(mpirun, SIGKILL);
    for (const auto& [r, pid] : RanksOf(mpirun)) kill(pid, SIGKILL);
    waitpid(mpirun, &status, 0);
    FAIL() << "the job did not end within 60 s of rank " << victim << "'s death";
  }
  EXPECT_FALSE(WIFEXITED(status) && WEXITSTATUS(status) == 0)
      << "the killed study reported success";
  EXPECT_FALSE(fs::exists(out / "summary.json"));
}

TEST_F(FurrowStudyMpiTest, AKilledWorkerEndsTheJobAndResumeFinishesIt) {
  const fs::path study = WriteStudy("kill_worker", "grid", 3, 79.0, "", 0.25);
  const fs::path full = dir_ / "full", part = dir_ / "part";
  ASSERT_EQ(Run({"study", study.string(), "--out", full.string(), "--jobs", "1"}).exit_code, 0);
  KillMidStudy(study, part, 1);
  if (HasFatalFailure()) return;
  const std::size_t kept = Lines(ReadFile(part / "runs.csv")).size() - 1;
  EXPECT_GE(kept, 3u);
  EXPECT_LT(kept, 42u) << "the study was done before the kill";
  const Cli resumed = Mpi(3, {"study", study.string(), "--out", part.string(), "--resume"});
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  // Every run journalled before the kill is taken, not run again.
  EXPECT_GE(ResumedCount(resumed.out), 3) << resumed.out;
  ExpectSameOutputs(full, part, true);
}

TEST_F(FurrowStudyMpiTest, AKilledRankZeroEndsTheJobAndResumeFinishesIt) {
  const fs::path study = WriteStudy("kill_root", "grid", 3, 79.0, "", 0.25);
  const fs::path full = dir_ / "full", part = dir_ / "part";
  ASSERT_EQ(Run({"study", study.string(), "--out", full.string(), "--jobs", "1"}).exit_code, 0);
  KillMidStudy(study, part, 0);
  if (HasFatalFailure()) return;
  EXPECT_LT(Lines(ReadFile(part / "runs.csv")).size() - 1, 42u)
      << "the study was done before the kill";
  const Cli resumed = Mpi(3, {"study", study.string(), "--out", part.string(), "--resume"});
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_GE(ResumedCount(resumed.out), 3) << resumed.out;
  ExpectSameOutputs(full, part, true);
}

TEST_F(FurrowStudyMpiTest, JobsZeroIsRefusedNamingTheProblem) {
  const fs::path study = WriteStudy("jobs0", "grid", 2, 10.0);
  const Cli r = Mpi(3, {"study", study.string(), "--out", (dir_ / "out").string(), "--jobs",
                        "0"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("--jobs 0 (all cores) under mpirun"));
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

TEST_F(FurrowStudyMpiTest, MoreProcessesThanRunsIsRefused) {
  // One candidate (cg 0, speed fixed by a one-value range) x 2 frictions.
  std::string text = ReadFile(WriteStudy("small", "grid", 1, 10.0));
  const std::string from = "range: {min: 1.0, max: 2.5, step: 0.5}";
  text.replace(text.find(from), from.size(), "range: {min: 1.0, max: 1.0, step: 0.5}");
  std::ofstream(dir_ / "small.yaml") << text;
  const Cli r = Mpi(3, {"study", (dir_ / "small.yaml").string(), "--out",
                        (dir_ / "out").string()});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("3 MPI processes (mpirun -n 3) for a study of at most 2 runs"));
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

TEST_F(FurrowStudyMpiTest, ADirectoryRankZeroCannotWriteIsRefused) {
  const fs::path study = WriteStudy("nodir", "grid", 2, 10.0);
  std::ofstream(dir_ / "a_file") << "not a directory\n";
  const fs::path out = dir_ / "a_file" / "out";
  const Cli r = Mpi(3, {"study", study.string(), "--out", out.string()});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr(out.string()));
  EXPECT_THAT(r.err, HasSubstr("cannot create the study directory"));
  // A read-only file system: /proc/self is not writable even by root.
  const Cli ro = Mpi(3, {"study", study.string(), "--out", "/proc/self"});
  EXPECT_EQ(ro.exit_code, 2) << ro.err;
  EXPECT_THAT(ro.err, HasSubstr("/proc/self"));
}

// Two "hosts" with separate file systems, made on one host: ranks started
// in two directories (mpirun's MPMD form, -wdir each) read the same
// relative file names, one of them edited.
TEST_F(FurrowStudyMpiTest, StudyFilesThatDifferBetweenRanksAreNamed) {
  std::string scen = ReadFile(kSourceDir + "/config/scenarios/asubot_route.yaml");
  const std::string from = "../vehicles/";
  scen.replace(scen.find(from), from.size(), kSourceDir + "/config/vehicles/");
  for (const char* host : {"host_a", "host_b"}) {
    fs::create_directories(dir_ / host);
    std::ofstream(dir_ / host / "scenario.yaml")
        << scen << (std::string(host) == "host_b" ? "# edited on host b\n" : "");
  }
  WriteStudy("same", "grid", 2, 10.0, "scenario.yaml");
  for (const char* host : {"host_a", "host_b"}) fs::copy(dir_ / "same.yaml", dir_ / host / "s.yaml");
  const std::string out = (dir_ / "out").string();
  std::vector<std::string> args = MpirunPrefix(3);
  args.insert(args.end(), {"-n", "1", "-wdir", (dir_ / "host_a").string(), FURROW_CLI, "study",
                           "s.yaml", "--out", out, ":", "-n", "2", "-wdir",
                           (dir_ / "host_b").string(), FURROW_CLI, "study", "s.yaml", "--out",
                           out});
  const Cli r = Shell(args);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("rank 1 on host "));
  EXPECT_THAT(r.err, HasSubstr("rank 2 on host "));
  EXPECT_THAT(r.err, HasSubstr("scenario.yaml' has content hash"));
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(FurrowStudyMpiTest, OtherCommandsRefuseToRunOnSeveralProcesses) {
  const Cli r = Mpi(2, {"run", kSourceDir + "/config/scenarios/asubot_route.yaml", "--out",
                        (dir_ / "run").string()});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("only `furrow study` runs across processes"));
  EXPECT_FALSE(fs::exists(dir_ / "run"));
}

TEST_F(FurrowStudyMpiTest, VersionSaysMpiIsBuiltIn) {
  const Cli r = Run({"--version"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_THAT(r.out, HasSubstr("MPI studies: yes (Open MPI "));
}

}  // namespace
