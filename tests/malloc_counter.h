// Counts heap allocations, for the no-allocation tests: every allocation is counted while g_counting is true.
// Include in exactly one source file of a test executable (it defines malloc, or installs a sanitizer hook).
//
// Two mechanisms, the same counts for the tests:
//   - a normal build interposes malloc (operator new calls it);
//   - under AddressSanitizer (the sanitizer build of CI, build-san/), whose allocator owns malloc and must be
//     the one to replace it, the allocator's own hook counts instead: __sanitizer_install_malloc_and_free_hooks
//     calls us for every malloc, calloc, realloc and operator new.
#pragma once

#include <atomic>
#include <cstddef>

#if defined(__SANITIZE_ADDRESS__)
#define VSPLAN_MALLOC_COUNTER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define VSPLAN_MALLOC_COUNTER_ASAN 1
#endif
#endif

namespace {
std::atomic<long> g_mallocs{0};
// Atomic, not a plain bool: the compiler knows that the builtin malloc reads no global of ours, and would drop a
// `g_counting = true` that only a malloc call follows (the sanitizer build, where the counting is in a hook).
std::atomic<bool> g_counting{false};
}  // namespace

#ifdef VSPLAN_MALLOC_COUNTER_ASAN
// Declared here: GCC ships no <sanitizer/allocator_interface.h>; libasan (GCC and clang) defines it.
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*, size_t),
                                                         void (*free_hook)(const volatile void*));
namespace {
void CountingMallocHook(const volatile void*, size_t) {
  if (g_counting) g_mallocs.fetch_add(1);
}
void IgnoreFree(const volatile void*) {}
// The runtime refuses a null hook (it returns 0 and installs nothing), hence the empty free hook.
[[maybe_unused]] const int g_malloc_hook_installed =
    __sanitizer_install_malloc_and_free_hooks(CountingMallocHook, IgnoreFree);
}  // namespace
#else
extern "C" void* __libc_malloc(size_t);
extern "C" void* malloc(size_t n) {
  if (g_counting) g_mallocs.fetch_add(1);
  return __libc_malloc(n);
}
#endif
