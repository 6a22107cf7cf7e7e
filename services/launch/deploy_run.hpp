#pragma once
// talus-launch with a deployment manifest (config/deploy/*.yaml):
//   --host NAME   start and supervise that host's processes (and its discovery server)
//   --status      every host's processes as their DDS heartbeats show them
#include <string>

#include "deploy_manifest.hpp"
#include "talus/process.hpp"

namespace talus::deploy {

struct HostRunOptions {
  std::string host;
  std::string trials_dir = "trials";
  double duration_s = 0;  // 0: until SIGINT/SIGTERM
  bool no_record = false;
};

// Effective system configuration for a deployment: the manifest's system file and domain
// (TALUS_DOMAIN_ID or --domain still win), and ROS_DISCOVERY_SERVER set in this process's
// environment when the manifest uses discovery servers (Fast DDS then makes every participant
// a discovery client of them; children inherit it).
SystemConfig deploy_system(const CommonOptions& common, const DeployManifest& m);

int run_host(const CommonOptions& common, const DeployManifest& m, const HostRunOptions& opt);
int show_status(const CommonOptions& common, const DeployManifest& m, double listen_s);

}  // namespace talus::deploy
