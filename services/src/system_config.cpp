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

namespace {
std::vector<DeviceConfig> read_devices(const config::ConfigNode& root) {
  const auto devices = root.child_list("devices");
  if (devices.empty() || devices.size() > 2)
    root.fail("devices", "a rig has 1 or 2 devices, got " + std::to_string(devices.size()));
  std::vector<DeviceConfig> out;
  std::set<std::string> seen;
  for (const auto& d : devices) {
    DeviceConfig dc;
    dc.name = d.required_choice("name", {"left", "right"});
    if (!seen.insert(dc.name).second) d.fail("name", "device '" + dc.name + "' is listed twice");
    dc.id = dc.name == "left" ? msg::DEVICE_LEFT : msg::DEVICE_RIGHT;
    const std::string kind = d.required_choice("kind", {"series_elastic", "cable"});
    dc.kind = kind == "cable" ? msg::DEVICE_KIND_CABLE : msg::DEVICE_KIND_SERIES_ELASTIC;
    out.push_back(dc);
  }
  return out;
}
}  // namespace

SystemConfig load_system_config(const std::string& file, int domain_override, const std::string& rig_override) {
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
  s.log_level =
      root.optional_choice("log_level", "info", {"trace", "debug", "info", "warn", "error", "critical", "off"});
  s.devices = read_devices(root);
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

  s.rig = rig_override;
  if (const char* env = std::getenv("TALUS_RIG"); s.rig.empty() && env && *env) s.rig = env;
  if (!s.rig.empty()) {
    const bool path = s.rig.find('/') != std::string::npos || fs::path(s.rig).extension() == ".yaml";
    fs::path rp = path ? fs::path(s.rig) : fs::path(s.config_dir) / "rigs" / (s.rig + ".yaml");
    if (!fs::is_regular_file(rp)) {
      std::string known;
      std::error_code ec;
      for (const auto& e : fs::directory_iterator(fs::path(s.config_dir) / "rigs", ec)) {
        if (e.path().extension() == ".yaml") known += (known.empty() ? "" : ", ") + e.path().stem().string();
      }
      throw ConfigError("rig '" + s.rig + "': no file " + rp.string() +
                        (known.empty() ? "" : " (rigs: " + known + ")"));
    }
    s.rig_file = fs::absolute(rp).lexically_normal().string();
    const ConfigNode rig = ConfigNode::load_file(s.rig_file);
    s.devices = read_devices(rig);
    rig.optional<std::string>("description", "");
    rig.finish();
  }

  if (const char* env = std::getenv("TALUS_SECURITY"); env && *env) {
    const std::string v = env;
    if (v != "on" && v != "off") throw ConfigError("environment TALUS_SECURITY: '" + v + "' is not on or off");
    s.security.enabled = v == "on";
  }
  if (const char* env = std::getenv("TALUS_SECURITY_DIR"); env && *env)
    s.security.dir = fs::absolute(env).lexically_normal().string();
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
