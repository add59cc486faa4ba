#pragma once
// Counts every global operator new of a test binary, for the "never allocates" checks.
// Include it in exactly ONE source file of a test executable: it replaces the global allocation
// and deallocation functions of that executable.
#include <atomic>
#include <cstdlib>
#include <new>

namespace swan::testing {
namespace allocation_counter_detail {
inline std::atomic<long> count{0};

inline void* Allocate(std::size_t n) {
  count.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(n == 0 ? 1 : n);
}
}  // namespace allocation_counter_detail

/// Number of operator new calls in this process so far.
inline long AllocationCount() { return allocation_counter_detail::count.load(std::memory_order_relaxed); }

}  // namespace swan::testing

// GCC cannot see that these replacements pair malloc with free.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t n) {
  if (void* p = swan::testing::allocation_counter_detail::Allocate(n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  if (void* p = swan::testing::allocation_counter_detail::Allocate(n)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  return swan::testing::allocation_counter_detail::Allocate(n);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  return swan::testing::allocation_counter_detail::Allocate(n);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
#pragma GCC diagnostic pop
