// The one `realtime:` policy (talus/realtime.hpp): parsing, the env override, the order of
// priorities, and what applying it does to a real thread (as root: SCHED_FIFO in force; as a
// user without the right: normal scheduling and `permitted == false`).
#include <gtest/gtest.h>
#include <pthread.h>
#include <sched.h>

#include <cstdlib>
#include <thread>

#include "talus/config.hpp"
#include "talus/realtime.hpp"

using namespace talus;
using config::ConfigError;
using config::ConfigNode;

namespace {

RealtimeSettings parse(const std::string& yaml, int default_priority = 80) {
  const ConfigNode root = ConfigNode::load_string(yaml, "bridge.yaml");
  return read_realtime(root.optional_child("realtime"), default_priority);
}

class Realtime : public ::testing::Test {
 protected:
  void SetUp() override { unsetenv("TALUS_REALTIME"); }
  void TearDown() override { unsetenv("TALUS_REALTIME"); }
};

TEST_F(Realtime, ParsesEveryKeyAndDefaultsBelowThePriority) {
  const auto rt = parse(
      "realtime:\n  sched_fifo: auto\n  priority: 75\n  middleware_priority: 65\n  cpu: 1\n  lock_memory: true\n");
  EXPECT_EQ(rt.sched_fifo, RealtimeSettings::Fifo::Auto);
  EXPECT_EQ(rt.priority, 75);
  EXPECT_EQ(rt.middleware_priority, 65);
  EXPECT_EQ(rt.cpu, 1);
  EXPECT_TRUE(rt.lock_memory);
  const auto d = parse("realtime:\n  sched_fifo: true\n", 70);
  EXPECT_EQ(d.sched_fifo, RealtimeSettings::Fifo::On);
  EXPECT_EQ(d.priority, 70);
  EXPECT_EQ(d.middleware_priority, 60);
  EXPECT_FALSE(parse("other: 1\n").enabled()) << "no section: normal scheduling";
  EXPECT_FALSE(parse("realtime:\n  sched_fifo: false\n").enabled());
}

TEST_F(Realtime, BadValuesNameFileLineAndKey) {
  try {
    parse("realtime:\n  sched_fifo: maybe\n");
    FAIL() << "accepted sched_fifo: maybe";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("bridge.yaml:2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("realtime.sched_fifo"), std::string::npos) << e.what();
  }
  try {
    parse("realtime:\n  sched_fifo: auto\n  priority: 60\n  middleware_priority: 60\n");
    FAIL() << "accepted DDS threads at the loop's priority";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("realtime.middleware_priority"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("must be below priority"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse("realtime:\n  priority: 100\n"), ConfigError);
}

TEST_F(Realtime, EnvironmentOverridesTheFile) {
  setenv("TALUS_REALTIME", "off", 1);
  EXPECT_FALSE(parse("realtime:\n  sched_fifo: true\n").enabled());
  setenv("TALUS_REALTIME", "auto", 1);
  EXPECT_EQ(parse("realtime:\n  sched_fifo: false\n").sched_fifo, RealtimeSettings::Fifo::Auto);
}

// On a fresh thread (the test's own stays as it is): the DDS threads' policy, then the loop's.
TEST_F(Realtime, AppliesTheMiddlewarePriorityThenTheLoopPriority) {
  const auto rt = parse("realtime:\n  sched_fifo: auto\n  priority: 30\n  middleware_priority: 20\n");
  std::thread([&] {
    const RealtimeOutcome first = prepare_middleware_threads(rt);
    int policy = -1;
    sched_param p{};
    pthread_getschedparam(pthread_self(), &policy, &p);
    if (!first.permitted) {
      EXPECT_EQ(policy, SCHED_OTHER) << "refused: stays on normal scheduling";
      EXPECT_FALSE(first.fifo);
      return;
    }
    ASSERT_TRUE(first.fifo);
    EXPECT_EQ(policy, SCHED_FIFO);
    EXPECT_EQ(p.sched_priority, 20);
    int inherited = -1;
    sched_param ip{};
    std::thread([&] { pthread_getschedparam(pthread_self(), &inherited, &ip); }).join();
    EXPECT_EQ(inherited, SCHED_FIFO) << "a thread started now (as Fast DDS's are) inherits the middleware policy";
    EXPECT_EQ(ip.sched_priority, 20);
    EXPECT_TRUE(apply_loop_realtime(rt).fifo);
    pthread_getschedparam(pthread_self(), &policy, &p);
    EXPECT_EQ(p.sched_priority, 30);
  }).join();
}

}  // namespace
