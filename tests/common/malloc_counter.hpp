#pragma once
// Counts calls to malloc (which Eigen's dynamic matrices and, through operator new, the
// standard library use) so that tests and benchmarks can prove a hot path allocates
// nothing. Include this header in exactly one translation unit of an executable: it
// replaces malloc for the whole program. Needs glibc's __libc_malloc; unavailable (and
// ppfc::testing::kMallocCounting false) under AddressSanitizer, which owns malloc.
#include <atomic>
#include <cstddef>

#if defined(__SANITIZE_ADDRESS__)
#define PPFC_MALLOC_COUNTING 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define PPFC_MALLOC_COUNTING 0
#endif
#endif
#if !defined(PPFC_MALLOC_COUNTING) && defined(__GLIBC__)
#define PPFC_MALLOC_COUNTING 1
#endif
#if !defined(PPFC_MALLOC_COUNTING)
#define PPFC_MALLOC_COUNTING 0
#endif

namespace ppfc::testing {
inline std::atomic<long> g_malloc_calls{0};
inline constexpr bool kMallocCounting = PPFC_MALLOC_COUNTING != 0;
inline long malloc_calls() {
  return g_malloc_calls.load(std::memory_order_relaxed);
}
}  // namespace ppfc::testing

#if PPFC_MALLOC_COUNTING
extern "C" void* __libc_malloc(std::size_t size) noexcept;  // NOLINT(bugprone-reserved-identifier)
extern "C" void* malloc(std::size_t size) noexcept {
  ppfc::testing::g_malloc_calls.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
#endif
