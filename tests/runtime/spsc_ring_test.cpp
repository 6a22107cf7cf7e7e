// SpscRing (talus/spsc_ring.hpp): first in, first out across the wrap; a full ring refuses the
// new element and counts it, never overwriting one not yet read; one producer and one consumer
// thread see every element once, in order; pushing reuses the slots' storage.
#include <gtest/gtest.h>

#include <thread>
#include <vector>

#include "talus/spsc_ring.hpp"

using talus::SpscRing;

TEST(SpscRing, FirstInFirstOutAcrossTheWrap) {
  SpscRing<int> ring(3, 0);
  EXPECT_EQ(ring.capacity(), 3u);
  EXPECT_EQ(ring.front(), nullptr);
  int next_in = 0, next_out = 0;
  for (int round = 0; round < 10; ++round) {  // 10 × 2 through 4 slots: wraps several times
    ASSERT_TRUE(ring.push(next_in++));
    ASSERT_TRUE(ring.push(next_in++));
    EXPECT_EQ(ring.size(), 2u);
    for (int k = 0; k < 2; ++k) {
      ASSERT_NE(ring.front(), nullptr);
      EXPECT_EQ(*ring.front(), next_out++);
      ring.pop();
    }
    EXPECT_EQ(ring.front(), nullptr);
  }
  EXPECT_EQ(ring.refused(), 0u);
}

TEST(SpscRing, AFullRingRefusesAndCountsAndKeepsWhatItHolds) {
  SpscRing<int> ring(2, 0);
  EXPECT_TRUE(ring.push(1));
  EXPECT_TRUE(ring.push(2));
  EXPECT_FALSE(ring.push(3));
  EXPECT_FALSE(ring.push(4));
  EXPECT_EQ(ring.refused(), 2u);
  EXPECT_EQ(ring.size(), 2u);
  EXPECT_EQ(*ring.front(), 1);
  ring.pop();
  EXPECT_TRUE(ring.push(5));  // room again after a pop
  EXPECT_EQ(*ring.front(), 2);
  ring.pop();
  EXPECT_EQ(*ring.front(), 5);
}

TEST(SpscRing, PushingReusesTheSlotsStorage) {
  const std::vector<double> widest(16, 0.0);
  SpscRing<std::vector<double>> ring(4, widest);
  const std::vector<double> small{1.0, 2.0}, full(16, 3.0);
  for (int i = 0; i < 12; ++i) {
    ASSERT_TRUE(ring.push(i % 2 ? small : full));
    const std::vector<double>* v = ring.front();
    ASSERT_NE(v, nullptr);
    EXPECT_GE(v->capacity(), 16u) << "the slot kept the prototype's capacity";
    ring.pop();
  }
}

TEST(SpscRing, OneProducerAndOneConsumerThreadSeeEveryElementInOrder) {
  constexpr uint64_t kCount = 2'000'000;
  SpscRing<uint64_t> ring(64, 0);
  uint64_t expected = 0, out_of_order = 0;
  std::thread consumer([&] {
    while (expected < kCount) {
      if (const uint64_t* v = ring.front()) {
        out_of_order += *v != expected;
        ++expected;
        ring.pop();
      }
    }
  });
  uint64_t refused = 0;
  for (uint64_t i = 0; i < kCount;) {
    if (ring.push(i)) ++i;
    else ++refused;  // full: the consumer is behind; try the same element again
  }
  consumer.join();
  EXPECT_EQ(expected, kCount);
  EXPECT_EQ(out_of_order, 0u);
  EXPECT_EQ(ring.refused(), refused);
}
