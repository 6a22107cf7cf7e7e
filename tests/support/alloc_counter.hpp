#pragma once
// Counts allocations inside a window: every global operator new (replaced in alloc_counter.cpp)
// and, outside AddressSanitizer builds, every malloc / calloc / realloc (interposed: Eigen's heap
// path and C code call malloc directly). Link `talus_alloc_counter` into a test binary of its
// own: it replaces the allocator of the whole binary.
#include <cstddef>
#include <cstdint>

namespace talus::test {

struct AllocCounts {
  uint64_t news = 0;     // operator new / new[] calls
  uint64_t mallocs = 0;  // malloc / calloc / realloc calls (0 when !counts_malloc())
};

// False in sanitizer builds, where the sanitizer owns malloc.
bool counts_malloc();

void alloc_count_begin();        // resets the counts and starts counting
std::size_t alloc_count_end();   // stops; operator new calls since begin()
AllocCounts alloc_counts_end();  // stops; both counts since begin()
AllocCounts alloc_counts();      // since begin(), still counting

// The window as a scope: counting from construction to destruction.
class CountingAllocations {
 public:
  CountingAllocations() { alloc_count_begin(); }
  ~CountingAllocations() { alloc_count_end(); }
  CountingAllocations(const CountingAllocations&) = delete;
  CountingAllocations& operator=(const CountingAllocations&) = delete;
  uint64_t news() const { return alloc_counts().news; }
  uint64_t mallocs() const { return alloc_counts().mallocs; }
};

}  // namespace talus::test
