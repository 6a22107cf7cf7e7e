#pragma once
// systemd units from a deployment manifest (talus-deploy --systemd DIR): per host one target
// (talus-<host>.target) wanting a service per process, the discovery servers of that host as
// their own services ordered first. Restart= from each process's restart policy; realtime
// limits (LimitRTPRIO, LimitMEMLOCK), CPUAffinity, CPUQuota from the manifest. A restarted
// bridge or controller comes up with zero output into a rig the supervisor holds DISARMED or
// TRIPPED (a lost heartbeat latches); nothing here ever arms. Pure text, no DDS.
#include <map>
#include <string>
#include <vector>

#include "deploy_manifest.hpp"

namespace talus::deploy {

struct SystemdOptions {
  std::string bin_dir;     // where talus-* are installed (absolute)
  std::string config_dir;  // TALUS_CONFIG_DIR of every process (absolute)
  std::string trials_dir;  // ${TRIAL_DIR} becomes <trials_dir>/<manifest name>
  std::string discovery_server = "/usr/bin/fast-discovery-server";
  std::string user;  // User= (empty: none, i.e. root)
};

struct Unit {
  std::string file;  // e.g. "talus-bridge-left.service"
  std::string text;
};

// host name -> its units.
std::map<std::string, std::vector<Unit>> systemd_units(const DeployManifest& m, const SystemdOptions& o);

}  // namespace talus::deploy
