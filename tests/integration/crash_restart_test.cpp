// A process restarted after a crash is heard by the peers that knew the one it replaces
// (talus/participant_id.hpp): it never takes the crashed participant's shared-memory ports,
// which those peers keep open for sending, and the peer's status reaches it.
#include <gtest/gtest.h>
#include <signal.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <thread>

#include "child_process.hpp"
#include "talus/bus.hpp"
#include "talus/clock.hpp"
#include "talus/participant_id.hpp"
#include "talus/system_config.hpp"
#include "talus/topics.hpp"

using namespace talus;
using namespace talus::testing;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

// The shared-memory ports of `domain` that carry a read-exclusive lock file.
std::set<uint32_t> claimed_ports(int domain) {
  std::set<uint32_t> out;
  const RtpsPortMapping m;
  for (int id = 0; id < kMaxParticipantId; ++id) {
    for (uint32_t port : {m.metatraffic_unicast(domain, id), m.user_unicast(domain, id)}) {
      if (shm_port_claimed(port)) out.insert(port);
    }
  }
  return out;
}

std::set<uint32_t> minus(const std::set<uint32_t>& a, const std::set<uint32_t>& b) {
  std::set<uint32_t> out;
  for (uint32_t x : a)
    if (!b.count(x)) out.insert(x);
  return out;
}

bool eventually(const std::function<bool()>& f, std::chrono::milliseconds limit) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < end) {
    if (f()) return true;
    std::this_thread::sleep_for(10ms);
  }
  return f();
}

}  // namespace

TEST(RestartAfterACrash, TheNewProcessTakesNewSharedMemoryPortsAndHearsItsPeer) {
  if (!fs::exists("/dev/shm")) GTEST_SKIP() << "no /dev/shm";
  const int domain = unique_domain_id();
  const SystemConfig sys = load_system_config(std::string(TALUS_SOURCE_DIR) + "/config/talus.yaml", domain);
  const auto env = test_env(domain);
  const std::set<uint32_t> leftovers = claimed_ports(domain);  // zombies of earlier runs, if any
  // The peer: a SafetyStatus writer that has not written yet, so the first listener stays up.
  bus::Participant peer(sys, "crash-restart-peer");
  auto writer = peer.writer(topics::safety_status());
  const std::set<uint32_t> before = claimed_ports(domain);
  ASSERT_EQ(minus(before, leftovers).size(), 2u) << "the peer's metatraffic and user ports";

  // A talus-status waits for a SafetyStatus; the peer matches it (and opens its ports to send).
  ChildProcess first({bin("talus-status"), "--timeout", "120"}, env);
  ASSERT_TRUE(eventually([&] { return writer->status().matched.load() == 1; }, 20s)) << first.output();
  const std::set<uint32_t> first_ports = minus(claimed_ports(domain), before);
  ASSERT_EQ(first_ports.size(), 2u);
  ASSERT_EQ(::kill(first.pid(), SIGKILL), 0);
  EXPECT_EQ(first.wait(10s), 128 + SIGKILL);
  EXPECT_EQ(minus(claimed_ports(domain), before), first_ports) << "a crash leaves its lock files (zombie ports)";

  // Restarted at once, as talus-launch does: new ports, and the peer's status reaches it.
  ChildProcess second({bin("talus-status"), "--timeout", "20"}, env);
  const auto new_ports = [&] { return minus(minus(claimed_ports(domain), before), first_ports); };
  EXPECT_TRUE(eventually([&] { return new_ports().size() == 2; }, 20s))
      << "the restarted process took the crashed one's ports\n"
      << second.output();
  msg::SafetyStatus s;
  s.state(msg::SAFETY_STATE_DISARMED);
  s.state_reason("crash-restart test");
  int code = -1;
  for (int i = 0; i < 2000 && code < 0; ++i) {
    s.sequence_number(static_cast<uint64_t>(i + 1));
    s.publish_time_ns(realtime_ns());  // talus-status takes only a fresh status
    writer->write(s);
    code = second.wait(10ms);
  }
  EXPECT_EQ(code, 0) << "the restarted process never heard its peer:\n" << second.output();
  EXPECT_NE(second.output().find("DISARMED"), std::string::npos) << second.output();
}

TEST(ParticipantId, SkipsEveryIdWhosePortsCarryALockFile) {
  const RtpsPortMapping m;
  // Domain 0: id k listens on 7410 + 2k (metatraffic) and 7411 + 2k (user).
  EXPECT_EQ(m.metatraffic_unicast(0, 3), 7416u);
  EXPECT_EQ(m.user_unicast(0, 3), 7417u);
  std::set<uint32_t> claimed;
  auto is_claimed = [&](uint32_t p) { return claimed.count(p) > 0; };
  EXPECT_EQ(unclaimed_participant_id(0, m, is_claimed), 0);
  claimed = {7410, 7411, 7413};  // id 0 live, id 1 half a zombie (its user port)
  EXPECT_EQ(unclaimed_participant_id(0, m, is_claimed), 2);
  EXPECT_EQ(unclaimed_participant_id(0, m, is_claimed, 5), 5);
  // Domain 232: ports past 65535 are never offered (Fast DDS would exit the process);
  // 7400 + 250 * 232 + 11 + 2 * 62 = 65535 is the last one.
  const auto none = [](uint32_t) { return false; };
  EXPECT_EQ(unclaimed_participant_id(232, m, none, 62), 62);
  EXPECT_EQ(unclaimed_participant_id(232, m, none, 63), -1);
  EXPECT_EQ(unclaimed_participant_id(0, m, [](uint32_t) { return true; }), -1);
}

TEST(ParticipantId, ALockFileIsAClaim) {
  const std::string dir = "/tmp/talus-participant-id-" + std::to_string(::getpid());
  fs::create_directories(dir);
  EXPECT_FALSE(shm_port_claimed(7411, dir.c_str()));
  std::ofstream(dir + "/fastrtps_port7411_el");
  EXPECT_TRUE(shm_port_claimed(7411, dir.c_str()));
  EXPECT_FALSE(shm_port_claimed(7411, dir.c_str(), "other"));
  fs::remove_all(dir);
}
