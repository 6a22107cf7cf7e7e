#pragma once
// Deployment manifests (config/deploy/*.yaml): a rig spread over lab machines. Which hosts
// (address, interface), which Talus process runs on which host with which configuration and
// restart policy, the DDS domain, discovery (multicast, or Fast DDS discovery servers: the
// first is the primary, the others backups), the rig's devices, the clock-offset bound.
// Pure (no DDS): validated through ConfigNode, every error names file:line:key.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "talus/contracts.hpp"

namespace talus::deploy {

enum class Restart { Never, OnFailure, Always };
const char* restart_name(Restart r);

struct DeployProcess {
  std::string name;               // unique in the manifest
  std::string program;            // talus-<tool>
  std::string device;             // bridge / controller: the device it serves (--device)
  std::string config;             // absolute path of its configuration (--config), or empty
  std::vector<std::string> args;  // further arguments, ${TRIAL_DIR} expanded by the launcher
  Restart restart = Restart::OnFailure;
  double restart_delay_s = 1.0;
  int max_restarts = 5;   // after this many restarts the launcher gives up on it
  bool optional = false;  // skipped with a note when not built
  bool record = false;    // dropped by --no-record
  // systemd (talus-deploy): realtime limits and CPUs.
  bool realtime = false;      // LimitRTPRIO / LimitMEMLOCK for SCHED_FIFO + mlockall
  std::vector<int> cpus;      // CPUAffinity; empty: any
  int cpu_quota_percent = 0;  // CPUQuota; 0: none
  std::string where;          // "file:line:col: hosts[0].processes[1]", for messages
  // The heartbeat it sends: role and instance ("left" for a bridge of the left side).
  msg::ProcessRole role() const;
  std::string instance() const;
};

struct DeployHost {
  std::string name;
  std::string address;    // IPv4 the other hosts reach it on
  std::string interface;  // the NIC facing the rig's network (documentation, systemd checks)
  std::vector<DeployProcess> processes;
};

struct DiscoveryServer {
  std::string host;  // a host of the manifest; listens on its address
  int port = 11811;
  int id = 0;  // its index (Fast DDS server id; 0 = primary)
};

struct Discovery {
  enum class Mode { Multicast, Server } mode = Mode::Multicast;
  std::vector<DiscoveryServer> servers;
};

struct DeployManifest {
  std::string file;
  std::string name;
  int domain_id = 0;
  std::string system_file;           // absolute path of the talus.yaml every process loads
  std::vector<std::string> devices;  // the rig's devices (== the system file's)
  Discovery discovery;
  double max_clock_offset_ms = 5.0;  // clocks further apart than this are reported
  std::vector<std::string> require_heartbeats;
  std::vector<DeployHost> hosts;

  const DeployHost* host(const std::string& name) const;
  // "10.0.0.1:11811;10.0.0.2:11811" (Fast DDS's ROS_DISCOVERY_SERVER, index = server id), or
  // empty for multicast discovery.
  std::string discovery_server_list() const;
  // Where a process of this role and instance runs, or nullptr.
  const DeployHost* host_of(msg::ProcessRole role, const std::string& instance) const;
};

// True when `file` is a deployment manifest (it has `hosts:`), not a one-host launch manifest.
bool is_deploy_manifest(const std::string& file);

// Loads and validates `file`. `config_dir` resolves each process's `config:` and the default
// system file. Throws config::ConfigError naming file:line:key.
DeployManifest load_deploy_manifest(const std::string& file, const std::string& config_dir);

}  // namespace talus::deploy
