// Another vendor's DDS implementation against real Talus processes over real RTPS:
// talus-cyclone-probe (Eclipse Cyclone DDS, types from idl/ through Cyclone's idlc) reads the
// bridge's sensor samples and the supervisor's status, and e-stops the system; the supervisor
// must answer it and go ESTOPPED. Fails when discovery does not match across vendors (Fast DDS
// 2.9's XTypes TypeInformation made Cyclone drop every Talus endpoint) or a type's wire
// layout differs between the two code generators.
#include <gtest/gtest.h>

#include <unistd.h>
#include <fstream>

#include <signal.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>

#include "child_process.hpp"
#include "talus/topics.hpp"
#include "test_config.hpp"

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

// Every endpoint of a running demo (launcher, recorder, supervisor, bridge, controller), as
// Fast DDS discovers it, is also discovered by Cyclone DDS: an endpoint whose discovery data
// Cyclone finds invalid (the recorder's raw-typed readers once announced Fast DDS's
// TypeInformation) is silently dropped by it and would be missing from its list.
namespace {

namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

class Discovered : public fdds::DomainParticipantListener {
 public:
  void on_participant_discovery(fdds::DomainParticipant*, rtps::ParticipantDiscoveryInfo&& info) override {
    std::lock_guard<std::mutex> lock(m_);
    names_[info.info.m_guid.guidPrefix] = info.info.m_participantName.to_string();
  }
  void on_subscriber_discovery(fdds::DomainParticipant*, rtps::ReaderDiscoveryInfo&& info) override {
    std::lock_guard<std::mutex> lock(m_);
    if (info.status == rtps::ReaderDiscoveryInfo::REMOVED_READER) endpoints_.erase(info.info.guid());
    if (info.status != rtps::ReaderDiscoveryInfo::DISCOVERED_READER) return;
    endpoints_[info.info.guid()] = {"reader", info.info.guid().guidPrefix, info.info.topicName().to_string()};
  }
  void on_publisher_discovery(fdds::DomainParticipant*, rtps::WriterDiscoveryInfo&& info) override {
    std::lock_guard<std::mutex> lock(m_);
    if (info.status == rtps::WriterDiscoveryInfo::REMOVED_WRITER) endpoints_.erase(info.info.guid());
    if (info.status != rtps::WriterDiscoveryInfo::DISCOVERED_WRITER) return;
    endpoints_[info.info.guid()] = {"writer", info.info.guid().guidPrefix, info.info.topicName().to_string()};
  }
  // "<writer|reader> <participant> <topic>" of every endpoint of a participant named talus*.
  std::multiset<std::string> lines() {
    std::lock_guard<std::mutex> lock(m_);
    std::multiset<std::string> out;
    for (const auto& [guid, e] : endpoints_) {
      const auto it = names_.find(e.prefix);
      if (it == names_.end() || it->second.rfind("talus", 0) != 0) continue;
      out.insert(e.kind + " " + it->second + " " + e.topic);
    }
    return out;
  }

 private:
  struct Endpoint {
    std::string kind;
    rtps::GuidPrefix_t prefix;
    std::string topic;
  };
  std::mutex m_;
  std::map<rtps::GuidPrefix_t, std::string> names_;
  std::map<rtps::GUID_t, Endpoint> endpoints_;
};

std::multiset<std::string> split_lines(const std::string& text) {
  std::multiset<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) {
    if (!l.empty()) out.insert(l);
  }
  return out;
}

}  // namespace

TEST(Interop, CycloneDiscoversEveryEndpointOfARunningDemo) {
  const int domain = unique_domain_id();
  auto env = test_env(domain);
  const std::string dir = "/tmp/talus-interop-demo-" + std::to_string(getpid());
  std::filesystem::remove_all(dir);
  // A private config copy: the supervisor's event log then lives in this test's folder; the
  // demo's dashboard on any free port: tests beside this one run dashboards too.
  ASSERT_NO_FATAL_FAILURE(copy_config(dir + "/config"));
  ASSERT_NO_FATAL_FAILURE(free_dashboard_port(dir + "/config"));
  env["TALUS_CONFIG_DIR"] = dir + "/config";
  Discovered seen;
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipant* fast = factory->create_participant(domain, fdds::PARTICIPANT_QOS_DEFAULT, &seen);
  ASSERT_NE(fast, nullptr);

  ChildProcess demo({bin("talus-launch"), "demo", "--duration", "40", "--trials-dir", dir}, env);
  // Wait until every process has endpoints and the set stops changing (the bridge creates its
  // writers only after listening for another bridge of its device, bridge.yaml duplicate_check_ms).
  const std::vector<const char*> processes = {"talus-record", "talus-supervisor", "talus-bridge-left",
                                              "talus-controller-left", "talus-launch"};
  auto has = [](const std::multiset<std::string>& lines, const char* who) {
    return std::any_of(lines.begin(), lines.end(),
                       [&](const std::string& l) { return l.find(std::string(" ") + who + " ") != std::string::npos; });
  };
  std::multiset<std::string> expected;
  int stable = 0;
  for (int i = 0; i < 450 && stable < 20; ++i) {
    std::this_thread::sleep_for(100ms);
    const auto now = seen.lines();
    const bool all = std::all_of(processes.begin(), processes.end(), [&](const char* w) { return has(now, w); });
    stable = now == expected && all ? stable + 1 : 0;
    expected = now;
  }
  ASSERT_GE(stable, 20) << "the demo's endpoints never settled\n" << demo.output();
  for (const char* who : processes) {
    EXPECT_TRUE(
        std::any_of(expected.begin(), expected.end(),
                    [&](const std::string& l) { return l.find(std::string(" ") + who + " ") != std::string::npos; }))
        << who << " not discovered by Fast DDS: is it running?\n"
        << demo.output();
  }

  auto probe_env = env;
  probe_env["CYCLONEDDS_URI"] =
      "<CycloneDDS><Domain id=\"any\"><Discovery><Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery>"
      "</Domain></CycloneDDS>";
  ChildProcess probe({bin("talus-cyclone-probe"), "--endpoints", std::to_string(domain), "6"}, probe_env);
  ASSERT_EQ(probe.wait(60s), 0) << probe.output();
  const auto cyclone = split_lines(probe.output());
  std::vector<std::string> missing, extra;
  std::set_difference(expected.begin(), expected.end(), cyclone.begin(), cyclone.end(), std::back_inserter(missing));
  std::set_difference(cyclone.begin(), cyclone.end(), expected.begin(), expected.end(), std::back_inserter(extra));
  std::string m;
  for (const auto& l : missing) m += "  " + l + "\n";
  EXPECT_TRUE(missing.empty()) << missing.size() << " of " << expected.size()
                               << " Talus endpoints that Fast DDS discovers are missing at Cyclone DDS:\n"
                               << m;
  std::cout << "Cyclone DDS discovered " << cyclone.size() << " Talus endpoints, Fast DDS " << expected.size() << "\n";
  demo.signal(SIGINT);
  demo.wait(30s);
  factory->delete_participant(fast);
  std::filesystem::remove_all(dir);
}
