// What a reader that joins late gets, with the shipped profiles, over real DDS.
// Reliable writers keep a second of history so the recorder can be repaired after a stall
// (config/fastdds_profiles.xml). That history must reach the recorder, and never a consumer:
// a bridge or controller that (re)starts must act on live SafetyStatus only, not on a stale
// ARMED replayed from the supervisor's history.
#include <gtest/gtest.h>

#include <string>
#include <thread>

#include "child_process.hpp"
#include "talus/bus.hpp"
#include "talus/system_config.hpp"
#include "talus/topics.hpp"

using namespace talus;
using namespace std::chrono_literals;

namespace {

class LateJoiner : public ::testing::Test {
 protected:
  void SetUp() override {
    sys_ = load_system_config(std::string(TALUS_SOURCE_DIR) + "/config/talus.yaml", talus::testing::unique_domain_id());
    publisher_ = std::make_unique<bus::Participant>(sys_, "late-joiner-writer");
    late_ = std::make_unique<bus::Participant>(sys_, "late-joiner-reader");
  }

  // Waits until `r` has matched a writer (discovery between the two participants).
  template <typename R>
  static bool matched(const R& r) {
    for (int i = 0; i < 500 && r.status().matched.load() == 0; ++i) std::this_thread::sleep_for(10ms);
    return r.status().matched.load() > 0;
  }

  SystemConfig sys_;
  std::unique_ptr<bus::Participant> publisher_;
  std::unique_ptr<bus::Participant> late_;
};

constexpr int kHistory = 200;  // written before the late reader exists (< the writers' 1000)

TEST_F(LateJoiner, ConsumerNeverSeesSafetyHistoryRecorderGetsAllOfIt) {
  auto writer = publisher_->writer(topics::safety_status());
  msg::SafetyStatus s;
  s.state(msg::SAFETY_STATE_ARMED);
  for (int i = 1; i <= kHistory; ++i) {
    s.sequence_number(i);
    ASSERT_TRUE(writer->write(s));
  }

  auto consumer = late_->reader(topics::safety_status());
  auto recorder = late_->reader(topics::safety_status(), bus::ReaderRole::Record);
  ASSERT_TRUE(matched(*consumer));
  ASSERT_TRUE(matched(*recorder));

  // The recorder gets the whole history, in order.
  msg::SafetyStatus got;
  uint64_t expect = 1;
  for (int i = 0; i < 500 && expect <= kHistory; ++i) {
    if (!recorder->wait(10ms)) continue;
    while (recorder->take(got)) {
      ASSERT_EQ(got.sequence_number(), expect);
      ++expect;
    }
  }
  EXPECT_EQ(expect, uint64_t{kHistory + 1})
      << "recorder got " << expect - 1 << " of " << kHistory << " historic samples";

  // The consumer gets nothing of it (give a replay ample time to arrive) ...
  EXPECT_FALSE(consumer->wait(300ms));
  EXPECT_FALSE(consumer->take(got)) << "a consumer received historic SafetyStatus " << got.sequence_number();

  // ... and the live status as soon as it is published.
  s.state(msg::SAFETY_STATE_TRIPPED);
  s.sequence_number(kHistory + 1);
  ASSERT_TRUE(writer->write(s));
  ASSERT_TRUE(consumer->wait(2s));
  ASSERT_TRUE(consumer->take(got));
  EXPECT_EQ(got.sequence_number(), uint64_t{kHistory + 1});
  EXPECT_EQ(got.state(), msg::SAFETY_STATE_TRIPPED);
  EXPECT_FALSE(consumer->take(got));
}

TEST_F(LateJoiner, ConsumerNeverSeesControllerStateHistory) {
  const auto topic = topics::controller_state(msg::DEVICE_LEFT);
  auto writer = publisher_->writer(topic);
  msg::ControllerState st;
  for (int i = 1; i <= kHistory; ++i) {
    st.sequence_number(i);
    ASSERT_TRUE(writer->write(st));
  }
  auto consumer = late_->reader(topic);
  auto recorder = late_->reader(topic, bus::ReaderRole::Record);
  ASSERT_TRUE(matched(*consumer));
  ASSERT_TRUE(matched(*recorder));

  msg::ControllerState got;
  int n = 0;
  for (int i = 0; i < 500 && n < kHistory; ++i) {
    if (recorder->wait(10ms)) {
      while (recorder->take(got)) ++n;
    }
  }
  EXPECT_EQ(n, kHistory);
  EXPECT_FALSE(consumer->wait(300ms));
  EXPECT_FALSE(consumer->take(got));
}

}  // namespace
