#pragma once
/// @file
/// Keeps the process's BLAS single-threaded.
///
/// Furrow's simulations are single-threaded, and a study runs its own worker
/// threads. Ceres' sparse dependencies link a BLAS; the pthreads build of
/// OpenBLAS (Debian's default) starts a worker per core when it loads, and
/// those workers spin in sched_yield for a while before they sleep. Furrow
/// never calls BLAS in the step loop, so the workers only take CPU time from
/// the simulation and from study workers.

#include <string>

namespace furrow {

/// What LimitBlasThreads() found and did.
struct BlasThreadReport {
  bool openblas = false;          ///< OpenBLAS is loaded in the process.
  int threads_before = 0;         ///< Its thread count before (0: unknown).
  bool workers_stopped = false;   ///< Its idle worker threads were ended.
  /// One line, e.g. "OpenBLAS: 2 threads -> 1, workers stopped".
  std::string Brief() const;
};

/// Sets the BLAS loaded in the process to one thread and ends its idle
/// worker threads: OpenBLAS through openblas_set_num_threads(1) and
/// blas_thread_shutdown_() (the function OpenBLAS runs itself before a
/// fork), looked up at run time, so it is a no-op for a BLAS without them.
/// Call it once at the start of a program, before any other threads start.
/// Later BLAS calls still work, single-threaded in the calling thread.
/// With the environment variable FURROW_KEEP_BLAS_THREADS=1 it does nothing
/// (to measure what it saves).
BlasThreadReport LimitBlasThreads();

}  // namespace furrow
