// A counting global operator new for the allocation tests: include it in exactly one source
// file of a test binary (it replaces the binary's global allocation functions).
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

namespace pushgn::test {

inline std::atomic<long> allocation_count{0};

inline void* counted_new(std::size_t n, std::size_t align) {
  allocation_count.fetch_add(1, std::memory_order_relaxed);
  if (n == 0) n = 1;
  void* p =
      align > alignof(std::max_align_t) ? std::aligned_alloc(align, (n + align - 1) / align * align) : std::malloc(n);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}

// Allocations made by `f`.
template <class F>
long count_allocations(F&& f) {
  const long before = allocation_count.load();
  f();
  return allocation_count.load() - before;
}

}  // namespace pushgn::test

void* operator new(std::size_t n) { return pushgn::test::counted_new(n, 0); }
void* operator new[](std::size_t n) { return pushgn::test::counted_new(n, 0); }
void* operator new(std::size_t n, std::align_val_t a) {
  return pushgn::test::counted_new(n, static_cast<std::size_t>(a));
}
void* operator new[](std::size_t n, std::align_val_t a) {
  return pushgn::test::counted_new(n, static_cast<std::size_t>(a));
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
