#pragma once
// The system-wide configuration (config/talus.yaml) every process loads first.
#include <string>
#include <vector>

#include "talus/config.hpp"
#include "talus/contracts.hpp"

namespace talus {

struct DeviceConfig {
  std::string name;  // "left" | "right"; names the topic prefix talus/<name>/
  msg::DeviceId id;
  msg::DeviceKind kind;
};

// DDS Security (docs/security.md): one switch. `dir` holds what `./talus security init` made.
struct SecurityConfig {
  bool enabled = false;  // security.enabled; TALUS_SECURITY=on|off overrides
  std::string dir;       // absolute; security.dir (relative to talus.yaml); TALUS_SECURITY_DIR overrides
  std::string identity;  // TALUS_SECURITY_IDENTITY; empty: derived from the process (security_policy.hpp)
};

struct SystemConfig {
  std::string file;        // where this came from
  std::string config_dir;  // folder of talus.yaml; relative paths resolve against it
  int domain_id = 0;
  std::string dds_profiles;  // absolute path of the Fast DDS XML profiles
  std::string participant_profile;
  std::string log_level;
  std::vector<DeviceConfig> devices;  // talus.yaml's `devices:`, or the rig's
  // A rig profile (config/rigs/<name>.yaml: its `devices:` replace talus.yaml's), selected by
  // --rig or TALUS_RIG; empty: talus.yaml's devices. Every process file has a section per device
  // kind where the kinds differ, so the kinds alone select backend, law and limits.
  std::string rig;       // the name given, empty for none
  std::string rig_file;  // absolute path of the rig file, empty for none
  SecurityConfig security;

  const DeviceConfig* device(const std::string& name) const;
};

// Reads and validates `file`. `domain_override` >= 0 wins over TALUS_DOMAIN_ID, which wins
// over the file. `rig_override` (a name in <config_dir>/rigs/, or a .yaml path) wins over
// TALUS_RIG. Throws config::ConfigError naming file, line and key.
SystemConfig load_system_config(const std::string& file, int domain_override = -1,
                                const std::string& rig_override = "");

// The device a process config names (`device:` key of `node`), or `override_name` from a flag
// when not empty. A name that is not a device of the rig is a ConfigError at that key.
DeviceConfig resolve_device(const config::ConfigNode& node, const SystemConfig& sys, const std::string& override_name);

// Folder holding the configuration: TALUS_CONFIG_DIR, else the source tree's config/.
std::string default_config_dir();

}  // namespace talus
