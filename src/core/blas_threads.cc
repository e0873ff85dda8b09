#include "furrow/core/blas_threads.h"

#include <dlfcn.h>

#include <cstdlib>

namespace furrow {

std::string BlasThreadReport::Brief() const {
  if (!openblas) return "no OpenBLAS loaded";
  std::string s = "OpenBLAS: " + std::to_string(threads_before) +
                  " thread(s) -> 1";
  if (workers_stopped) s += ", idle workers stopped";
  return s;
}

BlasThreadReport LimitBlasThreads() {
  BlasThreadReport r;
  // For measuring what the limit saves: FURROW_KEEP_BLAS_THREADS=1 leaves
  // the BLAS as it loaded.
  if (const char* keep = std::getenv("FURROW_KEEP_BLAS_THREADS");
      keep != nullptr && std::string(keep) == "1") {
    return r;
  }
  using SetThreads = void (*)(int);
  using GetThreads = int (*)();
  using Shutdown = int (*)();
  auto set = reinterpret_cast<SetThreads>(
      dlsym(RTLD_DEFAULT, "openblas_set_num_threads"));
  if (set == nullptr) return r;
  r.openblas = true;
  if (auto get = reinterpret_cast<GetThreads>(
          dlsym(RTLD_DEFAULT, "openblas_get_num_threads"))) {
    r.threads_before = get();
  }
  set(1);
  if (auto stop = reinterpret_cast<Shutdown>(
          dlsym(RTLD_DEFAULT, "blas_thread_shutdown_"))) {
    r.workers_stopped = stop() == 0;
  }
  return r;
}

}  // namespace furrow
