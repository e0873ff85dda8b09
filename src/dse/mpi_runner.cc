#include "furrow/dse/mpi_runner.h"

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <exception>
#include <list>
#include <map>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "furrow/core/error.h"
#include "furrow/dse/run_codec.h"

#if FURROW_HAVE_MPI
#include <mpi.h>
#endif

namespace furrow {
namespace {

// A non-negative integer environment variable, or -1.
long EnvCount(const char* name) {
  const char* v = std::getenv(name);
  if (v == nullptr || *v == '\0') return -1;
  char* end = nullptr;
  const long n = std::strtol(v, &end, 10);
  return (*end == '\0' && n >= 0) ? n : -1;
}

}  // namespace

MpiLaunch DetectMpiLaunch() {
  MpiLaunch out;
  const struct {
    const char* size;
    const char* rank;
  } kinds[] = {{"OMPI_COMM_WORLD_SIZE", "OMPI_COMM_WORLD_RANK"}, {"PMI_SIZE", "PMI_RANK"}};
  for (const auto& k : kinds) {
    const long n = EnvCount(k.size);
    if (n < 0) continue;
    out.launched = true;
    out.size = static_cast<int>(n);
    out.rank = static_cast<int>(std::max(0L, EnvCount(k.rank)));
    out.variable = k.size;
    return out;
  }
  if (std::getenv("PMIX_RANK") != nullptr) {
    out.launched = true;
    out.rank = static_cast<int>(std::max(0L, EnvCount("PMIX_RANK")));
    const long n = EnvCount("SLURM_STEP_NUM_TASKS");
    out.size = n > 0 ? static_cast<int>(n) : 0;
    out.variable = n > 0 ? "SLURM_STEP_NUM_TASKS" : "PMIX_RANK";
  }
  return out;
}

#if !FURROW_HAVE_MPI

bool MpiBuiltIn() { return false; }
std::string MpiLibraryName() { return ""; }

namespace {
[[noreturn]] void NoMpi() {
  throw std::runtime_error("this furrow was built without MPI (FURROW_WITH_MPI=OFF)");
}
}  // namespace

MpiSession::MpiSession() { NoMpi(); }
MpiSession::~MpiSession() = default;
std::string MpiSession::Broadcast(const std::string&) { NoMpi(); }
std::vector<std::string> MpiSession::Gather(const std::string&) { NoMpi(); }
void MpiSession::Abort(int code) { std::_Exit(code); }

struct MpiDispatcher::State {};
MpiDispatcher::MpiDispatcher(MpiSession*, std::vector<RankLoad>, RunFunction) { NoMpi(); }
MpiDispatcher::~MpiDispatcher() = default;
int MpiDispatcher::slots() const { return 0; }
RunOutcome MpiDispatcher::Run(const RunRequest&) { NoMpi(); }
void MpiDispatcher::Stop() {}
std::vector<RankLoad> MpiDispatcher::Loads(double*) const { return {}; }
double MpiDispatcher::DispatchSecondsPerRun() const { return 0.0; }
void ServeMpiWorker(MpiSession*, int, const RunFunction&) { NoMpi(); }

#else  // FURROW_HAVE_MPI

bool MpiBuiltIn() { return true; }

std::string MpiLibraryName() {
#ifdef OMPI_MAJOR_VERSION
  return "Open MPI " + std::to_string(OMPI_MAJOR_VERSION) + "." +
         std::to_string(OMPI_MINOR_VERSION) + "." + std::to_string(OMPI_RELEASE_VERSION);
#else
  return "MPI " + std::to_string(MPI_VERSION) + "." + std::to_string(MPI_SUBVERSION);
#endif
}

namespace {

// Message tags on the study's own communicator.
constexpr int kTagRequest = 11;  // rank 0 -> worker: ticket + request
constexpr int kTagResult = 12;   // worker -> rank 0: ticket + wall time + outcome
constexpr int kTagStop = 13;     // rank 0 -> worker: no more requests
constexpr int kTagBye = 14;      // worker -> rank 0: all results sent

// The idle wait between two polls of MPI: short against a run (tens of
// milliseconds and more), long enough not to take a core from the runs.
constexpr auto kPollWait = std::chrono::microseconds(300);

MPI_Comm Comm(void* c) { return *static_cast<MPI_Comm*>(c); }

void Check(int rc, const char* what) {
  if (rc != MPI_SUCCESS) {
    char text[MPI_MAX_ERROR_STRING];
    int n = 0;
    MPI_Error_string(rc, text, &n);
    throw std::runtime_error(std::string(what) + ": " + std::string(text, static_cast<std::size_t>(n)));
  }
}

void PutU64(std::string* s, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) s->push_back(static_cast<char>((v >> (8 * i)) & 0xffu));
}
std::uint64_t GetU64(const std::string& s, std::size_t at) {
  if (s.size() < at + 8) throw std::runtime_error("truncated study message");
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) {
    v |= static_cast<std::uint64_t>(static_cast<unsigned char>(s[at + i])) << (8 * i);
  }
  return v;
}

// Non-blocking sends whose buffers live until they complete.
class Sends {
 public:
  explicit Sends(MPI_Comm comm) : comm_(comm) {}
  void Post(std::string bytes, int dest, int tag) {
    items_.push_back(Item{std::move(bytes), MPI_REQUEST_NULL});
    Item& it = items_.back();
    Check(MPI_Isend(it.bytes.data(), static_cast<int>(it.bytes.size()), MPI_BYTE, dest, tag,
                    comm_, &it.request),
          "MPI_Isend");
  }
  // Drops the completed sends; true if any completed.
  bool Progress() {
    bool any = false;
    for (auto it = items_.begin(); it != items_.end();) {
      int done = 0;
      Check(MPI_Test(&it->request, &done, MPI_STATUS_IGNORE), "MPI_Test");
      if (done) {
        it = items_.erase(it);
        any = true;
      } else {
        ++it;
      }
    }
    return any;
  }
  bool empty() const { return items_.empty(); }

 private:
  struct Item {
    std::string bytes;
    MPI_Request request;
  };
  MPI_Comm comm_;
  std::list<Item> items_;  // stable addresses for the buffers
};

// Receives a waiting message, if any: its source, tag and bytes.
bool Receive(MPI_Comm comm, int source, int* from, int* tag, std::string* bytes) {
  int flag = 0;
  MPI_Status st;
  Check(MPI_Iprobe(source, MPI_ANY_TAG, comm, &flag, &st), "MPI_Iprobe");
  if (!flag) return false;
  int n = 0;
  Check(MPI_Get_count(&st, MPI_BYTE, &n), "MPI_Get_count");
  bytes->assign(static_cast<std::size_t>(n), '\0');
  Check(MPI_Recv(bytes->data(), n, MPI_BYTE, st.MPI_SOURCE, st.MPI_TAG, comm, MPI_STATUS_IGNORE),
        "MPI_Recv");
  *from = st.MPI_SOURCE;
  *tag = st.MPI_TAG;
  return true;
}

double Seconds(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

}  // namespace

MpiSession::MpiSession() {
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (initialised) throw std::runtime_error("MPI is already initialised");
  int provided = 0;
  Check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SERIALIZED, &provided), "MPI_Init_thread");
  if (provided < MPI_THREAD_SERIALIZED) {
    MPI_Finalize();
    throw std::runtime_error("the MPI library gives thread level " + std::to_string(provided) +
                             "; the study runner needs MPI_THREAD_SERIALIZED");
  }
  auto* comm = new MPI_Comm;
  MPI_Comm_dup(MPI_COMM_WORLD, comm);
  comm_ = comm;
  MPI_Comm_rank(*comm, &rank_);
  MPI_Comm_size(*comm, &size_);
  MPI_Comm local;
  MPI_Comm_split_type(*comm, MPI_COMM_TYPE_SHARED, rank_, MPI_INFO_NULL, &local);
  MPI_Comm_size(local, &local_size_);
  MPI_Comm_free(&local);
  char name[MPI_MAX_PROCESSOR_NAME];
  int n = 0;
  MPI_Get_processor_name(name, &n);
  host_.assign(name, static_cast<std::size_t>(n));
}

MpiSession::~MpiSession() {
  auto* comm = static_cast<MPI_Comm*>(comm_);
  if (comm != nullptr) {
    MPI_Comm_free(comm);
    delete comm;
  }
  MPI_Finalize();
}

std::string MpiSession::Broadcast(const std::string& text) {
  std::uint64_t n = rank_ == 0 ? text.size() : 0;
  Check(MPI_Bcast(&n, 1, MPI_UINT64_T, 0, Comm(comm_)), "MPI_Bcast");
  std::string out = rank_ == 0 ? text : std::string(n, '\0');
  Check(MPI_Bcast(out.data(), static_cast<int>(n), MPI_BYTE, 0, Comm(comm_)), "MPI_Bcast");
  return out;
}

std::vector<std::string> MpiSession::Gather(const std::string& text) {
  int n = static_cast<int>(text.size());
  std::vector<int> sizes(rank_ == 0 ? static_cast<std::size_t>(size_) : 0);
  Check(MPI_Gather(&n, 1, MPI_INT, sizes.data(), 1, MPI_INT, 0, Comm(comm_)), "MPI_Gather");
  std::vector<int> offsets(sizes.size());
  int total = 0;
  for (std::size_t r = 0; r < sizes.size(); ++r) {
    offsets[r] = total;
    total += sizes[r];
  }
  std::string all(static_cast<std::size_t>(total), '\0');
  Check(MPI_Gatherv(text.data(), n, MPI_BYTE, all.data(), sizes.data(), offsets.data(), MPI_BYTE,
                    0, Comm(comm_)),
        "MPI_Gatherv");
  std::vector<std::string> out;
  for (std::size_t r = 0; r < sizes.size(); ++r) {
    out.push_back(all.substr(static_cast<std::size_t>(offsets[r]), static_cast<std::size_t>(sizes[r])));
  }
  return out;
}

void MpiSession::Abort(int code) {
  MPI_Abort(Comm(comm_), code);
  std::_Exit(code);
}

// ---- rank 0 -----------------------------------------------------------------

struct MpiDispatcher::State {
  struct Ticket {
    const RunRequest* request = nullptr;
    int rank = -1;
    bool done = false;
    std::string result;  // wall time + outcome bytes
    std::string error;
  };

  MpiSession* session = nullptr;
  RunFunction local;
  mutable std::mutex mutex;
  std::condition_variable wake;   // the dispatcher thread: work or stop
  std::condition_variable done;   // callers: a ticket finished
  std::vector<RankLoad> ranks;
  std::vector<int> free_slots;    // per rank; [0] is rank 0's own
  std::deque<Ticket*> pending;
  std::map<std::uint64_t, Ticket*> in_flight;
  std::uint64_t next_ticket = 1;
  int next_rank = 1;
  bool stopping = false;
  std::string failure;            // the dispatcher thread's error
  double dispatch_s = 0.0;        // rank 0's time in messages of remote runs
  long remote_runs = 0;
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point end{};
  std::thread thread;

  void Loop();
};

void MpiDispatcher::State::Loop() {
  const MPI_Comm comm = Comm(session->comm());
  Sends sends(comm);
  const int workers = session->size() - 1;
  int byes = 0;
  bool stop_sent = false;
  try {
    for (;;) {
      bool busy = sends.Progress();
      int from = -1, tag = -1;
      std::string bytes;
      const auto r0 = std::chrono::steady_clock::now();
      if (Receive(comm, MPI_ANY_SOURCE, &from, &tag, &bytes)) {
        busy = true;
        std::lock_guard<std::mutex> g(mutex);
        dispatch_s += Seconds(r0, std::chrono::steady_clock::now());
        if (tag == kTagResult) {
          const std::uint64_t id = GetU64(bytes, 0);
          const auto it = in_flight.find(id);
          if (it == in_flight.end()) throw std::runtime_error("a result for no request");
          it->second->result = bytes.substr(8);
          it->second->done = true;
          in_flight.erase(it);
          ++free_slots[static_cast<std::size_t>(from)];
          done.notify_all();
        } else if (tag == kTagBye) {
          ++byes;
        } else {
          throw std::runtime_error("unexpected message tag " + std::to_string(tag) +
                                   " from rank " + std::to_string(from));
        }
      }
      {
        std::unique_lock<std::mutex> lock(mutex);
        // Hand the oldest waiting request to the next worker with a free
        // slot, in rank order from where the last one went.
        if (!pending.empty()) {
          int chosen = -1;
          for (int k = 0; k < workers && chosen < 0; ++k) {
            const int r = 1 + (next_rank - 1 + k) % workers;
            if (free_slots[static_cast<std::size_t>(r)] > 0) chosen = r;
          }
          if (chosen > 0) {
            Ticket* t = pending.front();
            pending.pop_front();
            t->rank = chosen;
            const std::uint64_t id = next_ticket++;
            in_flight[id] = t;
            --free_slots[static_cast<std::size_t>(chosen)];
            next_rank = chosen % workers + 1;
            lock.unlock();
            const auto s0 = std::chrono::steady_clock::now();
            std::string msg;
            PutU64(&msg, id);
            msg += EncodeRunRequest(*t->request);
            sends.Post(std::move(msg), chosen, kTagRequest);
            busy = true;
            const double took = Seconds(s0, std::chrono::steady_clock::now());
            lock.lock();
            dispatch_s += took;
          }
        }
        if (stopping && !stop_sent && pending.empty() && in_flight.empty()) {
          lock.unlock();
          for (int r = 1; r <= workers; ++r) sends.Post(std::string(), r, kTagStop);
          stop_sent = true;
          busy = true;
          lock.lock();
        }
        if (stop_sent && byes == workers && sends.empty()) {
          end = std::chrono::steady_clock::now();
          return;
        }
        if (!busy) wake.wait_for(lock, kPollWait);
      }
    }
  } catch (const std::exception& e) {
    std::lock_guard<std::mutex> g(mutex);
    failure = e.what();
    for (auto& [id, t] : in_flight) {
      t->error = failure;
      t->done = true;
    }
    for (Ticket* t : pending) {
      t->error = failure;
      t->done = true;
    }
    in_flight.clear();
    pending.clear();
    end = std::chrono::steady_clock::now();
    done.notify_all();
  }
}

MpiDispatcher::MpiDispatcher(MpiSession* session, std::vector<RankLoad> ranks, RunFunction local)
    : state_(std::make_unique<State>()) {
  if (session == nullptr || session->rank() != 0) {
    throw ArgumentError("MpiDispatcher runs on rank 0");
  }
  if (ranks.size() != static_cast<std::size_t>(session->size())) {
    throw ArgumentError("MpiDispatcher needs one RankLoad per rank");
  }
  State& s = *state_;
  s.session = session;
  s.local = std::move(local);
  s.ranks = std::move(ranks);
  for (const auto& r : s.ranks) s.free_slots.push_back(r.jobs);
  s.thread = std::thread([&s] { s.Loop(); });
}

MpiDispatcher::~MpiDispatcher() { Stop(); }

int MpiDispatcher::slots() const {
  int n = 0;
  for (const auto& r : state_->ranks) n += r.jobs;
  return n;
}

RunOutcome MpiDispatcher::Run(const RunRequest& request) {
  State& s = *state_;
  std::unique_lock<std::mutex> lock(s.mutex);
  if (!s.failure.empty()) throw std::runtime_error("the MPI dispatcher stopped: " + s.failure);
  if (s.free_slots[0] > 0) {
    // One of rank 0's own slots.
    --s.free_slots[0];
    lock.unlock();
    const auto t0 = std::chrono::steady_clock::now();
    RunOutcome out;
    std::exception_ptr error;
    try {
      out = s.local(request);
    } catch (...) {
      error = std::current_exception();
    }
    const double wall = Seconds(t0, std::chrono::steady_clock::now());
    lock.lock();
    ++s.free_slots[0];
    ++s.ranks[0].runs;
    s.ranks[0].busy_s += wall;
    lock.unlock();
    if (error) std::rethrow_exception(error);
    out.wall_time_s = wall;
    return out;
  }
  State::Ticket t;
  t.request = &request;
  s.pending.push_back(&t);
  s.wake.notify_all();
  s.done.wait(lock, [&t] { return t.done; });
  if (!t.error.empty()) throw std::runtime_error("the MPI dispatcher stopped: " + t.error);
  lock.unlock();
  const auto d0 = std::chrono::steady_clock::now();
  RunOutcome out = DecodeRunOutcome(t.result);
  const double decode_s = Seconds(d0, std::chrono::steady_clock::now());
  lock.lock();
  s.dispatch_s += decode_s;
  ++s.remote_runs;
  RankLoad& load = s.ranks[static_cast<std::size_t>(t.rank)];
  ++load.runs;
  load.busy_s += out.wall_time_s;
  return out;
}

void MpiDispatcher::Stop() {
  State& s = *state_;
  {
    std::lock_guard<std::mutex> g(s.mutex);
    s.stopping = true;
  }
  s.wake.notify_all();
  if (s.thread.joinable()) s.thread.join();
}

double MpiDispatcher::DispatchSecondsPerRun() const {
  std::lock_guard<std::mutex> g(state_->mutex);
  return state_->remote_runs > 0 ? state_->dispatch_s / static_cast<double>(state_->remote_runs)
                                 : 0.0;
}

std::vector<RankLoad> MpiDispatcher::Loads(double* elapsed_s) const {
  std::lock_guard<std::mutex> g(state_->mutex);
  if (elapsed_s != nullptr) {
    const auto end = state_->end == std::chrono::steady_clock::time_point{}
                         ? std::chrono::steady_clock::now()
                         : state_->end;
    *elapsed_s = Seconds(state_->start, end);
  }
  return state_->ranks;
}

// ---- worker ranks -------------------------------------------------------------

void ServeMpiWorker(MpiSession* session, int jobs, const RunFunction& run) {
  const MPI_Comm comm = Comm(session->comm());
  struct Work {
    std::uint64_t id;
    std::string bytes;
  };
  std::mutex mutex;
  std::condition_variable work_cv, main_cv;
  std::deque<Work> work;
  std::deque<std::string> results;
  int running = 0;
  bool quit = false;

  auto compute = [&] {
    std::unique_lock<std::mutex> lock(mutex);
    for (;;) {
      work_cv.wait(lock, [&] { return quit || !work.empty(); });
      if (work.empty()) return;
      Work w = std::move(work.front());
      work.pop_front();
      ++running;
      lock.unlock();
      const auto t0 = std::chrono::steady_clock::now();
      RunOutcome out = OutcomeOrFailure([&run, &w] { return run(DecodeRunRequest(w.bytes)); });
      out.wall_time_s = Seconds(t0, std::chrono::steady_clock::now());
      std::string msg;
      PutU64(&msg, w.id);
      msg += EncodeRunOutcome(out);
      lock.lock();
      results.push_back(std::move(msg));
      --running;
      main_cv.notify_all();
    }
  };
  std::vector<std::thread> threads;
  for (int i = 0; i < jobs; ++i) threads.emplace_back(compute);

  Sends sends(comm);
  bool stopping = false;
  try {
    for (;;) {
      bool busy = sends.Progress();
      int from = -1, tag = -1;
      std::string bytes;
      if (Receive(comm, 0, &from, &tag, &bytes)) {
        busy = true;
        if (tag == kTagRequest) {
          std::lock_guard<std::mutex> g(mutex);
          work.push_back(Work{GetU64(bytes, 0), bytes.substr(8)});
          work_cv.notify_one();
        } else if (tag == kTagStop) {
          stopping = true;
        } else {
          throw std::runtime_error("unexpected message tag " + std::to_string(tag));
        }
      }
      std::unique_lock<std::mutex> lock(mutex);
      while (!results.empty()) {
        std::string msg = std::move(results.front());
        results.pop_front();
        lock.unlock();
        sends.Post(std::move(msg), 0, kTagResult);
        busy = true;
        lock.lock();
      }
      if (stopping && work.empty() && running == 0 && results.empty()) {
        lock.unlock();
        sends.Post(std::string(), 0, kTagBye);
        while (!sends.empty()) {
          sends.Progress();
          std::this_thread::sleep_for(kPollWait);
        }
        break;
      }
      if (!busy) main_cv.wait_for(lock, kPollWait);
    }
  } catch (...) {
    {
      std::lock_guard<std::mutex> g(mutex);
      quit = true;
      work.clear();
    }
    work_cv.notify_all();
    for (auto& t : threads) t.join();
    throw;
  }
  {
    std::lock_guard<std::mutex> g(mutex);
    quit = true;
  }
  work_cv.notify_all();
  for (auto& t : threads) t.join();
}

#endif  // FURROW_HAVE_MPI

}  // namespace furrow
