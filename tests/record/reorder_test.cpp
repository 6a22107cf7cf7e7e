// WriterReorder: one writer's samples back in sequence order, nothing dropped.
#include <gtest/gtest.h>

#include "talus/record/reorder.hpp"

using talus::record::WriterReorder;

namespace {
constexpr int64_t kMs = 1'000'000;
using R = WriterReorder<int>;

std::vector<uint64_t> seqs(const std::vector<R::Item>& v) {
  std::vector<uint64_t> out;
  for (const auto& i : v) out.push_back(i.sequence);
  return out;
}
}  // namespace

// The late joiner: live 3..10 arrive before the history's 1, 2; all within the hold.
TEST(WriterReorder, ALateJoinersHistoryGoesFirst) {
  R r(300 * kMs, 100);
  std::vector<R::Item> out;
  for (uint64_t s = 3; s <= 10; ++s) r.push(s, static_cast<int64_t>(s) * kMs, 0, out);
  EXPECT_TRUE(out.empty()) << "a new writer's first samples are held";
  r.push(1, 11 * kMs, 0, out);
  r.push(2, 12 * kMs, 0, out);
  EXPECT_TRUE(out.empty());
  r.poll(320 * kMs, out);
  EXPECT_EQ(seqs(out), (std::vector<uint64_t>{1, 2, 3, 4, 5, 6, 7, 8, 9, 10}));
  out.clear();
  r.push(11, 321 * kMs, 0, out);
  EXPECT_EQ(seqs(out), (std::vector<uint64_t>{11})) << "in order: released at once";
}

TEST(WriterReorder, AHoleWaitsForItsRepairThenForTheHoldOnly) {
  R r(100 * kMs, 100);
  std::vector<R::Item> out;
  r.push(1, 0, 0, out);
  r.poll(100 * kMs, out);
  ASSERT_EQ(seqs(out), (std::vector<uint64_t>{1}));
  out.clear();
  r.push(3, 101 * kMs, 0, out);
  r.push(4, 102 * kMs, 0, out);
  EXPECT_TRUE(out.empty()) << "2 is missing";
  r.push(2, 103 * kMs, 0, out);
  EXPECT_EQ(seqs(out), (std::vector<uint64_t>{2, 3, 4})) << "the repair fills the hole";
  out.clear();
  r.push(6, 110 * kMs, 0, out);  // 5 never comes
  r.poll(150 * kMs, out);
  EXPECT_TRUE(out.empty());
  r.poll(210 * kMs, out);
  EXPECT_EQ(seqs(out), (std::vector<uint64_t>{6})) << "released after the hold; the gap is counted elsewhere";
  out.clear();
  r.push(5, 220 * kMs, 0, out);
  EXPECT_EQ(seqs(out), (std::vector<uint64_t>{5})) << "too late for its place: still written, counted";
  EXPECT_EQ(r.late(), 1u);
}

TEST(WriterReorder, CapacityBoundsWhatIsHeldAndFlushEmptiesIt) {
  R r(1000 * kMs, 4);
  std::vector<R::Item> out;
  for (uint64_t s = 10; s < 20; ++s) r.push(s, 0, static_cast<int>(s), out);
  EXPECT_LE(r.held(), 4u);
  r.flush(out);
  EXPECT_EQ(r.held(), 0u);
  ASSERT_EQ(out.size(), 10u);
  for (std::size_t i = 0; i < out.size(); ++i) {
    EXPECT_EQ(out[i].sequence, 10 + i);
    EXPECT_EQ(out[i].payload, static_cast<int>(10 + i)) << "the payload travels with its sample";
  }
}
