// DeferredWriter (talus/deferred_writer.hpp) over real DDS: every sample the loop hands over
// reaches a reader, in order and unchanged, written from the writer's own thread; handing one
// over allocates nothing on the loop's thread; a full ring refuses (counted) and never
// overwrites; destruction writes what is still queued.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "child_process.hpp"
#include "talus/deferred_writer.hpp"
#include "talus/heap_count.hpp"
#include "talus/system_config.hpp"
#include "talus/topics.hpp"

using namespace talus;
using namespace std::chrono_literals;

namespace {

class DeferredWriterTest : public ::testing::Test {
 protected:
  void SetUp() override {
    for (const auto& [k, v] : talus::testing::test_env(talus::testing::unique_domain_id()))
      setenv(k.c_str(), v.c_str(), 1);
    sys_ = load_system_config(std::string(TALUS_SOURCE_DIR) + "/config/talus.yaml");
    participant_ = std::make_unique<bus::Participant>(sys_, "deferred-writer-test");
    reader_ = participant_->reader(topics::controller_state(msg::DEVICE_LEFT), bus::ReaderRole::Record);
  }

  static msg::ControllerState widest() {
    msg::ControllerState s;
    s.adaptive_estimates().resize(16);
    return s;
  }
  static msg::ControllerState sample(uint64_t i) {
    msg::ControllerState s;
    s.sequence_number(i);
    s.error(1e-6 * static_cast<double>(i));
    s.adaptive_estimates().assign(i % 17, static_cast<double>(i));  // 0..16 estimates
    return s;
  }
  std::unique_ptr<bus::DeferredWriter<msg::ControllerState>> make_writer(std::size_t capacity,
                                                                         std::chrono::milliseconds period) {
    auto w = std::make_unique<bus::DeferredWriter<msg::ControllerState>>(
        participant_->writer(topics::controller_state(msg::DEVICE_LEFT)), capacity, widest(), period);
    const auto deadline = std::chrono::steady_clock::now() + 10s;
    while (w->status().matched == 0 && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(10ms);
    EXPECT_GT(w->status().matched, 0) << "the reader never matched";
    return w;
  }
  // Takes into `got` until it holds `want` samples or 10 s passed (the record reader keeps
  // 1000: take while writing more than that).
  std::vector<msg::ControllerState> take(std::size_t want, std::vector<msg::ControllerState> got = {}) {
    msg::ControllerState s;
    const auto deadline = std::chrono::steady_clock::now() + 10s;
    while (got.size() < want && std::chrono::steady_clock::now() < deadline) {
      if (reader_->wait(50ms))
        while (reader_->take(s)) got.push_back(s);
    }
    return got;
  }

  SystemConfig sys_;
  std::unique_ptr<bus::Participant> participant_;
  std::unique_ptr<bus::Reader<msg::ControllerState>> reader_;
};

TEST_F(DeferredWriterTest, EverySampleArrivesInOrderAndHandingItOverAllocatesNothing) {
  auto writer = make_writer(1000, 5ms);
  constexpr uint64_t kCount = 3000;  // 3 s at 1 kHz, three times the ring
  uint64_t allocations = 0;
  msg::ControllerState s = widest();
  std::vector<msg::ControllerState> got;
  msg::ControllerState in;
  auto next = std::chrono::steady_clock::now();
  for (uint64_t i = 1; i <= kCount; ++i) {
    s = sample(i);  // built outside the counted window: the loop's own sample is reused
    const uint64_t before = thread_heap_allocations();
    EXPECT_TRUE(writer->write(s));
    allocations += thread_heap_allocations() - before;
    while (reader_->take(in)) got.push_back(in);
    next += 1ms;
    std::this_thread::sleep_until(next);
  }
  got = take(kCount, std::move(got));
  EXPECT_EQ(allocations, 0u) << "write() allocated on the loop's thread";
  ASSERT_EQ(got.size(), kCount);
  for (uint64_t i = 1; i <= kCount; ++i) {
    ASSERT_EQ(got[i - 1].sequence_number(), i);
    ASSERT_EQ(got[i - 1], sample(i)) << "sample " << i << " changed on its way";
  }
  EXPECT_EQ(writer->refused(), 0u);
  EXPECT_EQ(writer->written(), kCount);
}

TEST_F(DeferredWriterTest, AFullRingRefusesNewSamplesAndDestructionWritesTheQueuedOnes) {
  auto writer = make_writer(100, std::chrono::milliseconds(60'000));  // the writer thread sleeps
  std::this_thread::sleep_for(50ms);                                  // past its first wake-up, if any
  for (uint64_t i = 1; i <= 130; ++i) writer->write(sample(i));
  EXPECT_EQ(writer->refused(), 30u);
  const auto t0 = std::chrono::steady_clock::now();
  writer.reset();  // wakes the thread at once, writes the 100 queued, joins
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 5s) << "destruction waited for the period";
  const std::vector<msg::ControllerState> got = take(100);
  ASSERT_EQ(got.size(), 100u);
  for (uint64_t i = 1; i <= 100; ++i) EXPECT_EQ(got[i - 1].sequence_number(), i) << "the oldest are kept";
}

}  // namespace
