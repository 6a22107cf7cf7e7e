// HeartbeatBuilder (talus/heartbeat.hpp): the one way every process fills its Heartbeat. Strings
// are cut at the IDL bounds (instance 32, host 64, status_text 128 characters), the counter
// counts from 1, loop and latency statistics are copied when given.
#include <gtest/gtest.h>

#include <unistd.h>
#include <string>

#include "talus/heartbeat.hpp"

using namespace talus;

TEST(HeartbeatBuilder, CutsStringsAtTheIdlBoundsAndCountsFromOne) {
  HeartbeatBuilder b(msg::ROLE_RECORDER, std::string(40, 'i'));
  const msg::Heartbeat& hb = b.next(true, std::string(200, 's'), 7, nullptr, nullptr, 1'000'000);
  EXPECT_EQ(hb.role(), msg::ROLE_RECORDER);
  EXPECT_EQ(std::string(hb.instance().c_str()), std::string(32, 'i'));
  EXPECT_EQ(std::string(hb.status_text().c_str()), std::string(128, 's'));
  EXPECT_LE(std::string(hb.host().c_str()).size(), 64u);
  EXPECT_EQ(hb.pid(), static_cast<uint32_t>(getpid()));
  EXPECT_EQ(hb.counter(), 1u);
  EXPECT_TRUE(hb.healthy());
  EXPECT_GT(hb.publish_time_ns(), 0);
  EXPECT_EQ(hb.loop().period_ns(), 1'000'000);
  EXPECT_EQ(hb.loop().cycles(), 7u);
  EXPECT_EQ(b.next(false, "short", 8, nullptr, nullptr).counter(), 2u);
  EXPECT_STREQ(b.next(false, "short", 8, nullptr, nullptr).status_text().c_str(), "short");
}

TEST(HeartbeatBuilder, CopiesLoopAndLatencyStatistics) {
  HeartbeatBuilder b(msg::ROLE_BRIDGE, "left");
  LoopStats loop;
  loop.overruns = 3;
  loop.jitter.record(20'000);
  LatencyHistogram latency;
  latency.record(150'000);
  const msg::Heartbeat& hb = b.next(true, "ok", 1, &loop, &latency, 1'000'000);
  EXPECT_EQ(hb.loop().overruns(), 3u);
  EXPECT_EQ(hb.loop().jitter_max_ns(), loop.jitter.max());
  EXPECT_GT(hb.loop().jitter_max_ns(), 0);
  EXPECT_EQ(hb.loop().latency_max_ns(), latency.max());
  EXPECT_EQ(hb.loop().latency_p50_ns(), latency.percentile(50));
}
