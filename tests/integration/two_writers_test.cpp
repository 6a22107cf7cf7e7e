// A consumer's KEEP_LAST-1 reader fed by two writers at once (a second controller or bridge
// started by mistake), over real DDS with the shipped profiles. The reader must keep working:
// Fast DDS 2.9.1 drops a sample that is older (by source timestamp) than the one it holds but
// still counts it as unread, and Debian's build asserts on that counter in
// DataReader::get_unread_count(), which aborted talus-bridge. bus::Reader::wait() must not
// depend on it; the supervisor sees the second writer (TRIP_DUPLICATE_PUBLISHER).
#include <gtest/gtest.h>

#include <thread>

#include "child_process.hpp"
#include "talus/bus.hpp"
#include "talus/clock.hpp"
#include "talus/system_config.hpp"
#include "talus/topics.hpp"

using namespace talus;
using namespace std::chrono_literals;

TEST(TwoWriters, KeepLastReaderSurvivesOutOfOrderSourceTimestamps) {
  const auto sys =
      load_system_config(std::string(TALUS_SOURCE_DIR) + "/config/talus.yaml", talus::testing::unique_domain_id());
  bus::Participant writers(sys, "two-writers-writers");
  bus::Participant consumer(sys, "two-writers-consumer");
  const auto topic = topics::actuator_command(msg::DEVICE_LEFT);
  auto a = writers.writer(topic);
  auto b = writers.writer(topic);
  auto reader = consumer.reader(topic);
  for (int i = 0; i < 500 && reader->status().matched.load() < 2; ++i) std::this_thread::sleep_for(10ms);
  ASSERT_EQ(reader->status().matched.load(), 2);

  // a writes "now", b a millisecond in the past: every b sample arrives older than the a
  // sample the reader holds, and is dropped by the KEEP_LAST-1 history.
  msg::ActuatorCommand c;
  uint64_t taken = 0;
  for (uint64_t i = 1; i <= 2000; ++i) {
    c.sequence_number(i);
    const int64_t now = realtime_ns();
    const int64_t t = (i % 2 == 0) ? now - 1'000'000 : now;
    const eprosima::fastrtps::Time_t stamp(static_cast<int32_t>(t / 1'000'000'000),
                                           static_cast<uint32_t>(t % 1'000'000'000));
    auto& w = (i % 2 == 0) ? *b : *a;
    ASSERT_EQ(w.native()->write_w_timestamp(&c, eprosima::fastdds::dds::HANDLE_NIL, stamp), ReturnCode_t::RETCODE_OK);
    if (i % 4 == 0) {
      reader->wait(1ms);
      while (reader->take(c)) ++taken;
    }
  }
  const auto end = std::chrono::steady_clock::now() + 2s;
  while (std::chrono::steady_clock::now() < end) {
    if (reader->wait(20ms)) {
      while (reader->take(c)) ++taken;
    }
  }
  EXPECT_GT(taken, 100u) << "the reader stopped delivering";
  // A wait() with nothing pending blocks for its timeout, it does not return at once.
  const auto t0 = std::chrono::steady_clock::now();
  reader->wait(50ms);
  while (reader->take(c)) ++taken;
  EXPECT_FALSE(reader->wait(50ms));
  EXPECT_GE(std::chrono::steady_clock::now() - t0, 50ms);
}
