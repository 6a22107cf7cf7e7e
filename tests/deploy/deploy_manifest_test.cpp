// Deployment manifests (config/deploy/): the shipped ones load and say what they should; every
// mistake a lab is likely to make is refused with file:line:key.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "deploy_manifest.hpp"
#include "manifest.hpp"
#include "talus/config.hpp"

using namespace talus;
using namespace talus::deploy;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

namespace {

const std::string kConfig = std::string(TALUS_SOURCE_DIR) + "/config";

DeployManifest shipped(const std::string& name) {
  return load_deploy_manifest(kConfig + "/deploy/" + name + ".yaml", kConfig);
}

// A valid three-host manifest with one line replaced, to check one error at a time.
const char* kBase = R"(name: t
domain_id: 7
devices: [left]
discovery:
  mode: server
  servers:
    - host: op
      port: 11811
    - host: ctl
hosts:
  - name: rig
    address: 10.0.0.1
    processes:
      - name: bridge-left
        program: talus-bridge
        device: left
  - name: ctl
    address: 10.0.0.2
    processes:
      - name: controller-left
        program: talus-controller
        device: left
        config: controller.yaml
  - name: op
    address: 10.0.0.3
    processes:
      - name: supervisor
        program: talus-supervisor
)";

std::string write(const std::string& text) {
  const std::string f = "/tmp/talus-deploy-test-" + std::to_string(getpid()) + ".yaml";
  std::ofstream(f) << text;
  return f;
}

std::string with(const std::string& from, const std::string& to) {
  std::string s = kBase;
  const auto p = s.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  if (p != std::string::npos) s.replace(p, from.size(), to);
  return s;
}

std::string error_of(const std::string& text) {
  const std::string f = write(text);
  try {
    load_deploy_manifest(f, kConfig);
  } catch (const config::ConfigError& e) {
    fs::remove(f);
    return e.what();
  }
  fs::remove(f);
  return "(no error)";
}

}  // namespace

TEST(DeployManifest, ShippedOneHostIsTheDemo) {
  const DeployManifest m = shipped("one-host");
  ASSERT_EQ(m.hosts.size(), 1u);
  EXPECT_EQ(m.discovery.mode, Discovery::Mode::Multicast);
  EXPECT_EQ(m.discovery_server_list(), "");
  // Same processes, same order, same arguments as config/launch/demo.yaml (device: and
  // config: are the demo's defaults spelled out).
  const launch::Manifest demo = launch::load_manifest(kConfig + "/launch/demo.yaml");
  const auto& procs = m.hosts[0].processes;
  ASSERT_EQ(procs.size(), demo.processes.size());
  for (std::size_t i = 0; i < procs.size(); ++i) {
    EXPECT_EQ(procs[i].name, demo.processes[i].name);
    EXPECT_EQ(procs[i].program, demo.processes[i].program);
    EXPECT_EQ(procs[i].optional, demo.processes[i].optional);
    EXPECT_EQ(procs[i].record, demo.processes[i].record);
    std::vector<std::string> args = procs[i].args;
    if (!procs[i].device.empty()) args.insert(args.begin(), {"--device", procs[i].device});
    EXPECT_EQ(args, demo.processes[i].args) << procs[i].name;
  }
  EXPECT_EQ(m.require_heartbeats, demo.require_heartbeats);
}

TEST(DeployManifest, ShippedThreeHostUsesAServerAndABackup) {
  const DeployManifest m = shipped("three-host");
  ASSERT_EQ(m.hosts.size(), 3u);
  EXPECT_EQ(m.discovery.mode, Discovery::Mode::Server);
  EXPECT_EQ(m.discovery_server_list(), "10.10.0.13:11811;10.10.0.12:11811");
  EXPECT_EQ(m.host_of(msg::ROLE_BRIDGE, "left")->name, "rig");
  EXPECT_EQ(m.host_of(msg::ROLE_CONTROLLER, "left")->name, "control");
  EXPECT_EQ(m.host_of(msg::ROLE_SUPERVISOR, "")->name, "operator");
  EXPECT_EQ(m.host_of(msg::ROLE_RECORDER, "")->name, "operator");
  EXPECT_EQ(m.host("rig")->processes[0].cpus, std::vector<int>{3});
  EXPECT_TRUE(m.host("rig")->processes[0].realtime);
  EXPECT_EQ(m.host("rig")->processes[0].config, kConfig + "/bridge.yaml");
}

TEST(DeployManifest, ShippedBilateralHasBothSidesAndOneSupervisor) {
  const DeployManifest m = shipped("bilateral");
  EXPECT_EQ(m.devices, (std::vector<std::string>{"left", "right"}));
  EXPECT_EQ(m.host_of(msg::ROLE_BRIDGE, "left")->name, "rig-left");
  EXPECT_EQ(m.host_of(msg::ROLE_BRIDGE, "right")->name, "rig-right");
  EXPECT_EQ(m.host_of(msg::ROLE_CONTROLLER, "right")->name, "control");
  EXPECT_EQ(m.system_file, kConfig + "/deploy/bilateral-talus.yaml");
}

TEST(DeployManifest, TheBaseOfTheseTestsIsValid) {
  const DeployManifest m = load_deploy_manifest(write(kBase), kConfig);
  EXPECT_EQ(m.domain_id, 7);
  EXPECT_EQ(m.discovery_server_list(), "10.0.0.3:11811;10.0.0.2:11811");
  EXPECT_EQ(m.discovery.servers[1].id, 1);
  EXPECT_EQ(m.host("ctl")->processes[0].restart, Restart::OnFailure);
}

TEST(DeployManifest, ASecondBridgeForADeviceNamesTheFirst) {
  const std::string e = error_of(with("        config: controller.yaml\n",
                                      "        config: controller.yaml\n      - name: bridge-again\n"
                                      "        program: talus-bridge\n        device: left\n"));
  EXPECT_THAT(e, HasSubstr(":26:17: hosts[1].processes[1].device: device 'left' already has a bridge (host rig, "));
  EXPECT_THAT(e, HasSubstr(":14:9: hosts[0].processes[0]"));
}

TEST(DeployManifest, MistakesNameFileLineAndKey) {
  EXPECT_THAT(error_of(with("10.0.0.2", "10.0.0.300")),
              HasSubstr(":18:14: hosts[1].address: '10.0.0.300' is not an IPv4 address"));
  EXPECT_THAT(error_of(with("10.0.0.2", "10.0.0.1")),
              HasSubstr(":18:14: hosts[1].address: 10.0.0.1 is given to two hosts"));
  EXPECT_THAT(error_of(with("    - host: ctl", "    - host: nowhere")),
              HasSubstr(":9:13: discovery.servers[1].host: 'nowhere' is not a host of this manifest"));
  EXPECT_THAT(error_of(with("mode: server", "mode: broadcast")), HasSubstr(":5:9: discovery.mode:"));
  EXPECT_THAT(error_of(with("        device: left\n  - name: ctl", "        device: right\n  - name: ctl")),
              HasSubstr("hosts[0].processes[0].device:"));
  EXPECT_THAT(error_of(with("config: controller.yaml", "config: nope.yaml")),
              HasSubstr(":23:17: hosts[1].processes[0].config: file '" + kConfig + "/nope.yaml' does not exist"));
  EXPECT_THAT(error_of(with("        program: talus-supervisor\n", "        program: talus-record\n")),
              HasSubstr("hosts: no host runs talus-supervisor"));
  EXPECT_THAT(error_of(with("        program: talus-supervisor\n",
                            "        program: talus-supervisor\n        restart: sometimes\n")),
              HasSubstr(":29:18: hosts[2].processes[0].restart: 'sometimes' is not one of: never, on-failure, always"));
  EXPECT_THAT(error_of(with("        program: talus-supervisor\n",
                            "        program: talus-supervisor\n        args: [\"--domain\", \"3\"]\n")),
              HasSubstr("hosts[2].processes[0].args: --domain is set by the manifest"));
  EXPECT_THAT(error_of(with("        program: talus-supervisor\n",
                            "        program: talus-supervisor\n        device: left\n")),
              HasSubstr("hosts[2].processes[0].device: only talus-bridge and talus-controller"));
  EXPECT_THAT(
      error_of(with("        program: talus-supervisor\n", "        program: talus-supervisor\n        cpus: [1.5]\n")),
      HasSubstr("hosts[2].processes[0].cpus: CPU numbers are whole numbers"));
  EXPECT_THAT(error_of(with("domain_id: 7", "domain_id: 300")), HasSubstr(":2:12: domain_id:"));
  EXPECT_THAT(error_of(with("devices: [left]", "devices: [left, right]")),
              HasSubstr(":3:17: devices[1]: 'right' is not a device of "));
  EXPECT_THAT(error_of(with("    address: 10.0.0.3\n", "    address: 10.0.0.3\n    adress: 1.2.3.4\n")),
              HasSubstr("hosts[2].adress"));
}

TEST(DeployManifest, ALaunchManifestIsNotADeployment) {
  EXPECT_FALSE(is_deploy_manifest(kConfig + "/launch/demo.yaml"));
  EXPECT_TRUE(is_deploy_manifest(kConfig + "/deploy/three-host.yaml"));
}

// The bilateral rig's supervisor runs the shipped safety.yaml: its required processes are per
// device (processes.required_per_device), so no second copy of the limits can drift apart.
TEST(DeployManifest, BilateralRigUsesTheShippedSafetyLimits) {
  const DeployManifest m = shipped("bilateral");
  int supervisors = 0;
  for (const auto& h : m.hosts) {
    for (const auto& p : h.processes) {
      if (p.program != "talus-supervisor") continue;
      ++supervisors;
      EXPECT_TRUE(p.config.empty() || fs::weakly_canonical(p.config) == fs::weakly_canonical(kConfig + "/safety.yaml"))
          << p.config;
    }
  }
  EXPECT_EQ(supervisors, 1);
}
