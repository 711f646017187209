#pragma once
// Counts heap allocations: the global operator new and new[] are replaced by ones that count and
// call malloc. Include this header in exactly one translation unit of a benchmark executable, and
// read rameno_bench::allocations before and after the code measured.
#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

namespace rameno_bench {
inline std::atomic<long> allocations{0};

inline void* counted_malloc(std::size_t n) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
}  // namespace rameno_bench

// The replacement pairs malloc with free on purpose; GCC's -Wmismatched-new-delete cannot see
// that the new and delete below belong together once they are inlined.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
void* operator new(std::size_t n) { return rameno_bench::counted_malloc(n); }
void* operator new[](std::size_t n) { return rameno_bench::counted_malloc(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
