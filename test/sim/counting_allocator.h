#pragma once
// Allocation counting for the no-heap-allocation tests of the step loop:
// replaces malloc and the global operator new/delete of the test program
// and counts every allocation in g_allocs. Include it from exactly one
// source file of a test executable.

#include <atomic>
#include <cstddef>
#include <new>

#include <gtest/gtest.h>

namespace {
std::atomic<long> g_allocs{0};
}

#if defined(FURROW_SANITIZE)
// Under a sanitizer build (FURROW_SANITIZE, set by scripts/sanitize.sh) the
// sanitizer's runtime owns malloc and operator new: replacing them would
// hand its free() blocks it never allocated. Nothing is replaced and every
// test that reads g_allocs skips itself; the normal build runs them.
#define FURROW_SKIP_WITHOUT_ALLOCATION_COUNTING()                        \
  GTEST_SKIP() << "allocations are not counted under -fsanitize="        \
               << FURROW_SANITIZE                                        \
               << ": the sanitizer's runtime owns malloc and operator new"
#else
// A no-op in the normal build, where the allocations are counted.
#define FURROW_SKIP_WITHOUT_ALLOCATION_COUNTING() static_cast<void>(0)
extern "C" void* __libc_malloc(std::size_t);
extern "C" void __libc_free(void*);
extern "C" void* malloc(std::size_t n) {
  g_allocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}
void* operator new(std::size_t n) {
  g_allocs.fetch_add(1, std::memory_order_relaxed);
  void* p = __libc_malloc(n == 0 ? 1 : n);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
void operator delete(void* p) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t) noexcept { __libc_free(p); }
#endif  // FURROW_SANITIZE
