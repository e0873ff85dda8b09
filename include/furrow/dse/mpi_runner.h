#pragma once
/// @file
/// A study's runs on the processes of an MPI job (`mpirun -n N furrow
/// study ...`, a hostfile, `srun`).
///
/// Rank 0 runs the study as on one process: the same RunStudy, the same
/// searches in their own order, the only journal. Its RunFunction is an
/// MpiDispatcher: each run request goes to a free run slot, one of rank 0's
/// own `jobs` threads or one of a worker rank's, in the order the study
/// asks for them (a queue, first in first out), and the outcome comes back
/// bit for bit (run_codec.h). A worker rank only computes (ServeMpiWorker):
/// it never writes a file. Because a run is a pure function of its request,
/// the study's outputs are those of `--jobs 1`, whatever the ranks, their
/// threads and their hosts.
///
/// Threading: one thread per process calls MPI (rank 0's dispatcher
/// thread, a worker's main thread), under MPI_THREAD_SERIALIZED. Waiting is
/// polling with a short sleep, never a blocking MPI call that would spin a
/// core an oversubscribed host needs for runs. Every send is non-blocking,
/// so a large outcome and a request crossing each other cannot deadlock.
///
/// Faults: MPI (without fault-tolerance extensions) cannot survive a dead
/// process; Open MPI's mpirun ends the whole job when one process dies.
/// Rank 0 journals every finished run as it arrives (study_journal.h), so
/// `--resume` continues from all runs reported done.

#include <memory>
#include <string>
#include <vector>

#include "furrow/dse/study.h"

namespace furrow {

/// True when this build has MPI (CMake option FURROW_WITH_MPI).
bool MpiBuiltIn();

/// The MPI library this build uses ("Open MPI 4.1.4"), or "" without MPI.
std::string MpiLibraryName();

/// What an MPI launcher told this process in its environment, read without
/// initialising MPI: Open MPI's mpirun sets OMPI_COMM_WORLD_SIZE and _RANK;
/// MPICH's and Intel MPI's Hydra, and srun --mpi=pmi2, set PMI_SIZE and
/// PMI_RANK; srun --mpi=pmix sets PMIX_RANK (its size is then
/// SLURM_STEP_NUM_TASKS, when set).
struct MpiLaunch {
  bool launched = false;  ///< One of the variables is set.
  int size = 1;           ///< Processes (0: launched, count unknown).
  int rank = 0;
  std::string variable;   ///< The variable the size came from.
};
MpiLaunch DetectMpiLaunch();

/// One process of an MPI job: MPI_Init_thread on construction (thread
/// level MPI_THREAD_SERIALIZED), MPI_Finalize on destruction.
class MpiSession {
 public:
  /// Throws std::runtime_error when MPI is not built in, or when the MPI
  /// library cannot start or lacks MPI_THREAD_SERIALIZED.
  MpiSession();
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  /// This process's host name (MPI_Get_processor_name).
  const std::string& host() const { return host_; }
  /// The processes of this job on this host (shared-memory node).
  int local_size() const { return local_size_; }

  /// Collective: every rank gets rank 0's `text` (the others' is ignored).
  std::string Broadcast(const std::string& text);
  /// Collective: rank 0 gets every rank's text, by rank; the others an
  /// empty list.
  std::vector<std::string> Gather(const std::string& text);
  /// Ends every process of the job with `code` (MPI_Abort).
  [[noreturn]] void Abort(int code);

  /// The communicator (an MPI_Comm, as an opaque handle for the runner).
  void* comm() const { return comm_; }

 private:
  int rank_ = 0;
  int size_ = 1;
  int local_size_ = 1;
  std::string host_;
  void* comm_ = nullptr;
};

/// One rank's share of a study: its run slots, the runs it made and the
/// time its slots spent in runs.
struct RankLoad {
  int rank = 0;
  std::string host;
  int jobs = 0;      ///< Run slots (threads).
  long runs = 0;     ///< Runs executed there.
  double busy_s = 0; ///< Sum of those runs' wall times.
};

/// Rank 0's RunFunction: hands run requests to free run slots over the job
/// (see the file comment) and returns their outcomes.
class MpiDispatcher {
 public:
  /// `ranks[r]` describes rank r (ranks[0]: rank 0 itself, whose runs call
  /// `local`; rank 0 with 0 jobs only dispatches). Starts the dispatcher
  /// thread. Every worker rank must be in ServeMpiWorker.
  MpiDispatcher(MpiSession* session, std::vector<RankLoad> ranks, RunFunction local);
  /// Stop().
  ~MpiDispatcher();
  MpiDispatcher(const MpiDispatcher&) = delete;
  MpiDispatcher& operator=(const MpiDispatcher&) = delete;

  /// Run slots over all ranks.
  int slots() const;
  /// Runs one request on a free slot, waiting for one (thread-safe). The
  /// outcome's wall_time_s is the run's own, measured where it ran.
  RunOutcome Run(const RunRequest& request);
  /// Tells every worker to finish and waits until each has: no run may be
  /// in progress (RunStudy has returned). Idempotent.
  void Stop();
  /// Every rank's load, by rank, and the seconds since construction.
  std::vector<RankLoad> Loads(double* elapsed_s = nullptr) const;
  /// Rank 0's own time per run made elsewhere: receiving and decoding its
  /// outcome, encoding and sending its request (the dispatcher's cost, to
  /// set beside the journal's).
  double DispatchSecondsPerRun() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

/// A worker rank's life: serves rank 0's run requests on `jobs` threads
/// with `run` until rank 0's dispatcher stops. A run that throws is sent
/// back as a failed outcome with the exception's message, as RunStudy
/// records it on one process.
void ServeMpiWorker(MpiSession* session, int jobs, const RunFunction& run);

}  // namespace furrow
