#pragma once
// Counts heap allocations so that tests and benchmarks can prove a hot path allocates
// nothing. Include this header in exactly ONE translation unit of an executable (it is
// the only thing that executable may do to the allocator): it replaces the global
// operator new/delete and, where it can, malloc for the whole program.
//   - operator new: always counted (operator_new).
//   - malloc (Eigen's dynamic matrices, CHOLMOD, and operator new underneath): counted
//     (malloc) through glibc's malloc interposition, forwarding to __libc_malloc & co.,
//     or through the sanitizer allocator's hooks under AddressSanitizer, which owns
//     malloc there; kMallocCounted says whether either is available.
// The counters run from the program's start; count_allocations() gives the difference
// over one call. Set PPFC_ALLOC_TRACE=1 to print a backtrace of every operator new made
// inside count_allocations() (glibc).
#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

#if defined(__GLIBC__)
#include <execinfo.h>
#include <unistd.h>
#endif

#if defined(__SANITIZE_ADDRESS__)
#define PPFC_ALLOCATION_COUNTER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define PPFC_ALLOCATION_COUNTER_ASAN 1
#endif
#endif

namespace ppfc::testing {

#if defined(PPFC_ALLOCATION_COUNTER_ASAN) || defined(__GLIBC__)
inline constexpr bool kMallocCounted = true;
#else
inline constexpr bool kMallocCounted = false;
#endif

/// Allocations counted so far (or over one call: count_allocations()).
struct AllocationCount {
  long operator_new = 0;  // calls of any global operator new / new[]
  long malloc = 0;        // calls of malloc, calloc and realloc (0 unless kMallocCounted)
};

namespace detail {
inline std::atomic<long> g_operator_new_calls{0};
inline std::atomic<long> g_malloc_calls{0};
inline std::atomic<bool> g_tracing{false};
inline const bool g_trace_wanted = std::getenv("PPFC_ALLOC_TRACE") != nullptr;

inline void note_operator_new() {
  g_operator_new_calls.fetch_add(1, std::memory_order_relaxed);
#if defined(__GLIBC__)
  if (g_trace_wanted && g_tracing.load(std::memory_order_relaxed)) {
    void* frames[16];
    backtrace_symbols_fd(frames, backtrace(frames, 16), STDERR_FILENO);
  }
#endif
}
inline void note_malloc() {
  g_malloc_calls.fetch_add(1, std::memory_order_relaxed);
}
inline void* counted_new(std::size_t size) {
  note_operator_new();
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
inline void* counted_new_aligned(std::size_t size, std::align_val_t align) {
  note_operator_new();
  const auto a = static_cast<std::size_t>(align);
  if (void* p = std::aligned_alloc(a, (size + a - 1) / a * a)) return p;
  throw std::bad_alloc();
}
}  // namespace detail

/// The counts since the program started.
inline AllocationCount allocation_count() {
  return {detail::g_operator_new_calls.load(std::memory_order_relaxed),
          detail::g_malloc_calls.load(std::memory_order_relaxed)};
}

/// What `f()` allocates.
template <class F>
AllocationCount count_allocations(F&& f) {
  const AllocationCount before = allocation_count();
  detail::g_tracing.store(true, std::memory_order_relaxed);
  f();
  detail::g_tracing.store(false, std::memory_order_relaxed);
  const AllocationCount after = allocation_count();
  return {after.operator_new - before.operator_new, after.malloc - before.malloc};
}

}  // namespace ppfc::testing

// GCC sees malloc/free behind the replaced operators (once inlined into a caller) and
// warns that they do not pair: a false positive, operator new here is malloc.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif

// Replacement functions may not be inline: hence one translation unit per executable.
void* operator new(std::size_t size) {
  return ppfc::testing::detail::counted_new(size);
}
void* operator new[](std::size_t size) {
  return ppfc::testing::detail::counted_new(size);
}
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  ppfc::testing::detail::note_operator_new();
  return std::malloc(size == 0 ? 1 : size);
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  ppfc::testing::detail::note_operator_new();
  return std::malloc(size == 0 ? 1 : size);
}
void* operator new(std::size_t size, std::align_val_t a) {
  return ppfc::testing::detail::counted_new_aligned(size, a);
}
void* operator new[](std::size_t size, std::align_val_t a) {
  return ppfc::testing::detail::counted_new_aligned(size, a);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete(void* p, const std::nothrow_t&) noexcept {
  std::free(p);
}
void operator delete[](void* p, const std::nothrow_t&) noexcept {
  std::free(p);
}

#if defined(PPFC_ALLOCATION_COUNTER_ASAN)
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*,
                                                                             std::size_t),
                                                         void (*free_hook)(const volatile void*));
namespace ppfc::testing::detail {
inline void malloc_hook(const volatile void*, std::size_t) {
  note_malloc();
}
inline void free_hook(const volatile void*) {}
inline const bool g_hooks_installed =
    __sanitizer_install_malloc_and_free_hooks(malloc_hook, free_hook) != 0;
}  // namespace ppfc::testing::detail
#elif defined(__GLIBC__)
// glibc allows an executable to replace malloc, free, calloc and realloc; forwarding to
// the __libc_ entry points keeps one heap for every allocation function.
extern "C" {
void* __libc_malloc(std::size_t);               // NOLINT(bugprone-reserved-identifier)
void* __libc_calloc(std::size_t, std::size_t);  // NOLINT(bugprone-reserved-identifier)
void* __libc_realloc(void*, std::size_t);       // NOLINT(bugprone-reserved-identifier)
void __libc_free(void*);                        // NOLINT(bugprone-reserved-identifier)
void* malloc(std::size_t size) {
  ppfc::testing::detail::note_malloc();
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  ppfc::testing::detail::note_malloc();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  ppfc::testing::detail::note_malloc();
  return __libc_realloc(p, size);
}
void free(void* p) {
  __libc_free(p);
}
}
#endif
