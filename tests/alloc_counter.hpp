// A counting global operator new for the allocation tests of the real-time paths: include this
// header in exactly one source file of a test executable, then wrap the code under test in an
// AllocationScope and read its count. Every form of operator new is replaced, so that nothing
// allocates unseen (aligned and nothrow forms included). A scope counts the allocations of its
// own thread only: a peer on another thread of the test (a simulated sensor accepting the client)
// is not the code under test.
#pragma once

#include <cstdlib>
#include <new>

namespace mla::test {

inline thread_local long g_allocations = 0;
inline thread_local bool g_counting_allocations = false;

// Counts the allocations this thread makes between its construction and count() (or its
// destruction).
class AllocationScope {
 public:
  AllocationScope() noexcept {
    g_allocations = 0;
    g_counting_allocations = true;
  }
  ~AllocationScope() { g_counting_allocations = false; }
  AllocationScope(const AllocationScope&) = delete;
  AllocationScope& operator=(const AllocationScope&) = delete;
  [[nodiscard]] long count() const noexcept { return g_allocations; }
};

inline void* counted_allocation(std::size_t n, std::size_t alignment = 0) {
  if (g_counting_allocations) ++g_allocations;
  if (n == 0) n = 1;
  void* p = alignment > alignof(std::max_align_t)
                ? std::aligned_alloc(alignment, (n + alignment - 1) / alignment * alignment)
                : std::malloc(n);
  return p;
}

}  // namespace mla::test

void* operator new(std::size_t n) {
  if (void* p = mla::test::counted_allocation(n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  if (void* p = mla::test::counted_allocation(n)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, std::align_val_t a) {
  if (void* p = mla::test::counted_allocation(n, static_cast<std::size_t>(a))) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t a) {
  if (void* p = mla::test::counted_allocation(n, static_cast<std::size_t>(a))) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  return mla::test::counted_allocation(n);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  return mla::test::counted_allocation(n);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
