#pragma once
// A fixed-capacity ring between one producer thread and one consumer thread, without locks
// or allocation after construction. The producer is a 1 kHz loop that must never wait: a
// full ring refuses the new element and counts it, it never overwrites one the consumer may
// be reading. The consumer reads the oldest element in place and then releases it.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace talus {

template <typename T>
class SpscRing {
 public:
  // Every slot starts as a copy of `prototype`: copying an element in then reuses the slot's
  // storage (a bounded sequence at its bound in the prototype keeps its capacity), so push()
  // allocates nothing.
  SpscRing(std::size_t capacity, const T& prototype) : slots_(capacity + 1, prototype) {}

  std::size_t capacity() const { return slots_.size() - 1; }

  // Producer: copies `v` in; false (and counted) when the ring is full.
  bool push(const T& v) {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    const std::size_t next = advance(head);
    if (next == tail_.load(std::memory_order_acquire)) {
      refused_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    slots_[head] = v;
    head_.store(next, std::memory_order_release);
    return true;
  }

  // Consumer: the oldest element, or nullptr when empty. It stays valid until pop().
  const T* front() const {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_.load(std::memory_order_acquire)) return nullptr;
    return &slots_[tail];
  }
  // Consumer: releases the element front() returned.
  void pop() { tail_.store(advance(tail_.load(std::memory_order_relaxed)), std::memory_order_release); }

  // Elements pushed and not yet popped (exact from either thread's own side, approximate
  // from a third).
  std::size_t size() const {
    const std::size_t h = head_.load(std::memory_order_acquire), t = tail_.load(std::memory_order_acquire);
    return h >= t ? h - t : h + slots_.size() - t;
  }
  uint64_t refused() const { return refused_.load(std::memory_order_relaxed); }

 private:
  std::size_t advance(std::size_t i) const { return i + 1 == slots_.size() ? 0 : i + 1; }

  std::vector<T> slots_;                          // one more than the capacity: head == tail means empty
  alignas(64) std::atomic<std::size_t> head_{0};  // next slot the producer writes
  alignas(64) std::atomic<std::size_t> tail_{0};  // oldest slot the consumer has not released
  std::atomic<uint64_t> refused_{0};
};

}  // namespace talus
