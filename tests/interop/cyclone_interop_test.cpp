// Another vendor's DDS implementation against real Talus processes over real RTPS:
// talus-cyclone-probe (Eclipse Cyclone DDS, types from idl/ through Cyclone's idlc) reads the
// bridge's sensor samples and the supervisor's status, and e-stops the system; the supervisor
// must answer it and go ESTOPPED. Fails when discovery does not match across vendors (Fast DDS
// 2.9's XTypes TypeInformation made Cyclone drop every Talus endpoint) or a type's wire
// layout differs between the two code generators.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <thread>

#include "child_process.hpp"
#include "talus/topics.hpp"

using namespace talus::testing;
using namespace std::chrono_literals;

// The probe names its topics itself (it links nothing of Talus); they must be the contract's.
TEST(Interop, CycloneProbeUsesTheContractsTopicNames) {
  ChildProcess names({bin("talus-cyclone-probe"), "--topics"}, test_env(0));
  ASSERT_EQ(names.wait(10s), 0) << names.output();
  EXPECT_EQ(names.output(), talus::topics::sensor_sample(talus::msg::DEVICE_LEFT).name + "\n" +
                                talus::topics::safety_status().name + "\n" + talus::topics::operator_request().name +
                                "\n" + talus::topics::operator_response().name + "\n");
}

TEST(Interop, CycloneDdsReadsTheSystemAndItsEstopIsObeyed) {
  const int domain = unique_domain_id();
  const auto env = test_env(domain);
  const std::string log = "/tmp/talus-interop-events-" + std::to_string(getpid()) + ".jsonl";
  std::filesystem::remove(log);
  ChildProcess bridge({bin("talus-bridge")}, env);
  ChildProcess supervisor({bin("talus-supervisor"), "--event-log", log}, env);
  std::this_thread::sleep_for(1500ms);
  // Multicast discovery as Cyclone does by default, plus unicast to this host's well-known
  // ports, so the test does not depend on which interface Cyclone picks for multicast.
  auto probe_env = env;
  probe_env["CYCLONEDDS_URI"] =
      "<CycloneDDS><Domain id=\"any\"><Discovery><Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery>"
      "</Domain></CycloneDDS>";
  ChildProcess probe({bin("talus-cyclone-probe"), std::to_string(domain), "3"}, probe_env);
  const int rc = probe.wait(60s);
  EXPECT_EQ(rc, 0) << probe.output() << "\n---- supervisor\n" << supervisor.output().substr(0, 4000);
  EXPECT_NE(probe.output().find("interop ok"), std::string::npos) << probe.output();
  EXPECT_NE(supervisor.output().find("ESTOP from cyclone"), std::string::npos) << supervisor.output().substr(0, 4000);
  bridge.stop();
  supervisor.stop();
  std::filesystem::remove(log);
}
