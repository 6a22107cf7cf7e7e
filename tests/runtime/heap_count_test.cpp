// talus/heap_count.hpp: the counter the bridge and controller report their 1 kHz threads'
// allocations with (./talus bench). It sees this thread's operator new, not another thread's.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "talus/heap_count.hpp"

using talus::thread_heap_allocations;

namespace {
// Makes the pointer escape, so the compiler may not elide the allocation (it is allowed to).
void escape(const void* p) { asm volatile("" : : "g"(p) : "memory"); }
}  // namespace

TEST(HeapCount, CountsThisThreadsOperatorNew) {
  const uint64_t before = thread_heap_allocations();
  auto p = std::make_unique<int>(7);
  std::vector<double> v(100);
  std::string s(200, 'x');  // beyond the small-string buffer
  escape(p.get());
  escape(v.data());
  escape(s.data());
  EXPECT_EQ(thread_heap_allocations() - before, 3u);
  const uint64_t after = thread_heap_allocations();
  double sum = 0;
  for (double x : v) sum += x;  // no allocation
  EXPECT_EQ(thread_heap_allocations(), after);
  EXPECT_EQ(sum + *p + static_cast<double>(s.size()), 207.0);
}

TEST(HeapCount, AnotherThreadsAllocationsAreNotCounted) {
  const uint64_t before = thread_heap_allocations();
  uint64_t theirs = 0;
  std::thread t([&] {
    const uint64_t b = thread_heap_allocations();
    for (int i = 0; i < 50; ++i) {
      auto q = std::make_unique<long>(i);
      escape(q.get());
    }
    theirs = thread_heap_allocations() - b;
  });
  t.join();
  EXPECT_EQ(theirs, 50u);
  // std::thread allocates its state on this thread; nothing of the 50.
  EXPECT_LT(thread_heap_allocations() - before, 5u);
}
