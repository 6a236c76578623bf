// Counts heap allocations, for the no-allocation tests: malloc is interposed and counts while g_counting is
// true. Include in exactly one source file of a test executable (it defines malloc).
#pragma once

#include <atomic>
#include <cstddef>

namespace {
std::atomic<long> g_mallocs{0};
bool g_counting = false;
}  // namespace

extern "C" void* __libc_malloc(size_t);
extern "C" void* malloc(size_t n) {
  if (g_counting) g_mallocs.fetch_add(1);
  return __libc_malloc(n);
}
