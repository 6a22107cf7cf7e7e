#include "talus/system_config.hpp"

#include <cstdlib>
#include <filesystem>
#include <set>

namespace talus {
namespace fs = std::filesystem;

const DeviceConfig* SystemConfig::device(const std::string& name) const {
  for (const auto& d : devices) {
    if (d.name == name) return &d;
  }
  return nullptr;
}

DeviceConfig resolve_device(const config::ConfigNode& node, const SystemConfig& sys, const std::string& override_name) {
  const std::string name = override_name.empty() ? node.required<std::string>("device") : override_name;
  node.has("device");  // read either way, so finish() accepts it
  const DeviceConfig* d = sys.device(name);
  if (!d) node.fail("device", "'" + name + "' is not a device of this rig (" + sys.file + ")");
  return *d;
}

std::string default_config_dir() {
  if (const char* env = std::getenv("TALUS_CONFIG_DIR"); env && *env) return env;
  return TALUS_DEFAULT_CONFIG_DIR;
}

SystemConfig load_system_config(const std::string& file, int domain_override) {
  using config::ConfigError;
  using config::ConfigNode;
  using config::Range;
  const ConfigNode root = ConfigNode::load_file(file);
  SystemConfig s;
  s.file = file;
  s.config_dir = fs::absolute(fs::path(file)).parent_path().string();
  // DDS allows domain ids 0..232 with the default port mapping.
  s.domain_id = root.required<int>("domain_id", Range<int>{0, 232});
  const std::string profiles = root.required<std::string>("dds_profiles");
  fs::path p(profiles);
  if (p.is_relative()) p = fs::path(s.config_dir) / p;
  if (!fs::exists(p)) root.fail("dds_profiles", "file '" + p.string() + "' does not exist");
  s.dds_profiles = p.string();
  s.participant_profile = root.required<std::string>("participant_profile");
  s.log_level = root.optional_choice("log_level", "info", {"trace", "debug", "info", "warn", "error", "critical", "off"});
  const auto devices = root.child_list("devices");
  if (devices.empty() || devices.size() > 2) root.fail("devices", "a rig has 1 or 2 devices, got " + std::to_string(devices.size()));
  std::set<std::string> seen;
  for (const auto& d : devices) {
    DeviceConfig dc;
    dc.name = d.required_choice("name", {"left", "right"});
    if (!seen.insert(dc.name).second) d.fail("name", "device '" + dc.name + "' is listed twice");
    dc.id = dc.name == "left" ? msg::DEVICE_LEFT : msg::DEVICE_RIGHT;
    const std::string kind = d.required_choice("kind", {"series_elastic", "cable"});
    dc.kind = kind == "cable" ? msg::DEVICE_KIND_CABLE : msg::DEVICE_KIND_SERIES_ELASTIC;
    s.devices.push_back(dc);
  }
  s.security.dir = (fs::path(s.config_dir) / "security").string();
  if (root.has("security")) {
    const ConfigNode sec = root.child("security");
    s.security.enabled = sec.required<bool>("enabled");
    fs::path dir(sec.optional<std::string>("dir", "security"));
    if (dir.is_relative()) dir = fs::path(s.config_dir) / dir;
    s.security.dir = dir.lexically_normal().string();
    sec.finish();
  }
  root.finish();

  if (const char* env = std::getenv("TALUS_SECURITY"); env && *env) {
    const std::string v = env;
    if (v != "on" && v != "off") throw ConfigError("environment TALUS_SECURITY: '" + v + "' is not on or off");
    s.security.enabled = v == "on";
  }
  if (const char* env = std::getenv("TALUS_SECURITY_DIR"); env && *env) s.security.dir = fs::absolute(env).lexically_normal().string();
  if (const char* env = std::getenv("TALUS_SECURITY_IDENTITY"); env && *env) s.security.identity = env;

  if (const char* env = std::getenv("TALUS_DOMAIN_ID"); env && *env) {
    char* end = nullptr;
    const long v = std::strtol(env, &end, 10);
    if (*end != '\0' || v < 0 || v > 232) {
      throw ConfigError("environment TALUS_DOMAIN_ID: '" + std::string(env) + "' is not a domain id in [0, 232]");
    }
    s.domain_id = static_cast<int>(v);
  }
  if (domain_override >= 0) s.domain_id = domain_override;
  return s;
}

}  // namespace talus
