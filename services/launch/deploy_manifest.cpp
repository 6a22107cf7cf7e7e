#include "deploy_manifest.hpp"

#include <arpa/inet.h>

#include <filesystem>
#include <map>
#include <set>

#include "talus/config.hpp"
#include "talus/system_config.hpp"

namespace talus::deploy {
namespace fs = std::filesystem;
using config::ConfigNode;
using config::Range;

const char* restart_name(Restart r) {
  switch (r) {
    case Restart::Never:
      return "never";
    case Restart::OnFailure:
      return "on-failure";
    case Restart::Always:
      return "always";
  }
  return "?";
}

msg::ProcessRole DeployProcess::role() const {
  if (program == "talus-bridge") return msg::ROLE_BRIDGE;
  if (program == "talus-controller") return msg::ROLE_CONTROLLER;
  if (program == "talus-supervisor") return msg::ROLE_SUPERVISOR;
  if (program == "talus-record") return msg::ROLE_RECORDER;
  if (program == "talus-dashboard") return msg::ROLE_DASHBOARD;
  return msg::ROLE_TOOL;
}

std::string DeployProcess::instance() const { return device.empty() ? "" : device; }

const DeployHost* DeployManifest::host(const std::string& n) const {
  for (const auto& h : hosts) {
    if (h.name == n) return &h;
  }
  return nullptr;
}

std::string DeployManifest::discovery_server_list() const {
  if (discovery.mode != Discovery::Mode::Server) return "";
  std::string s;
  for (const auto& d : discovery.servers) {
    if (!s.empty()) s += ";";
    s += host(d.host)->address + ":" + std::to_string(d.port);
  }
  return s;
}

const DeployHost* DeployManifest::host_of(msg::ProcessRole role, const std::string& instance) const {
  for (const auto& h : hosts) {
    for (const auto& p : h.processes) {
      if (p.role() == role && (instance.empty() || p.instance().empty() || p.instance() == instance)) return &h;
    }
  }
  return nullptr;
}

bool is_deploy_manifest(const std::string& file) {
  try {
    return ConfigNode::load_file(file).has("hosts");
  } catch (const std::exception&) {
    return false;  // the real load names the problem
  }
}

namespace {

std::vector<std::string> string_list(const ConfigNode& n, const std::string& key) {
  std::vector<std::string> out;
  if (!n.has(key)) return out;
  const YAML::Node a = n.yaml()[key];
  if (!a.IsSequence()) n.fail(key, "expected a list of strings");
  for (const auto& x : a) {
    if (!x.IsScalar()) n.fail(key, "expected a list of strings");
    out.push_back(x.Scalar());
  }
  return out;
}

std::string resolve(const std::string& config_dir, const std::string& f) {
  fs::path p(f);
  if (p.is_relative()) p = fs::path(config_dir) / p;
  return p.lexically_normal().string();
}

}  // namespace

DeployManifest load_deploy_manifest(const std::string& file, const std::string& config_dir) {
  const ConfigNode root = ConfigNode::load_file(file);
  DeployManifest m;
  m.file = file;
  m.name = root.required<std::string>("name");
  m.domain_id = root.required<int>("domain_id", Range<int>{0, 232});
  m.system_file = resolve(config_dir, root.optional<std::string>("system", "talus.yaml"));
  if (!fs::is_regular_file(m.system_file)) root.fail("system", "file '" + m.system_file + "' does not exist");
  const SystemConfig sys = load_system_config(m.system_file);
  m.devices = root.required_string_list("devices", 1, 2, [&](const std::string& d) {
    if (!sys.device(d)) throw std::invalid_argument("'" + d + "' is not a device of " + m.system_file);
  });
  if (m.devices.size() != sys.devices.size()) {
    root.fail("devices", "lists " + std::to_string(m.devices.size()) + " device(s), " + m.system_file + " has " +
                             std::to_string(sys.devices.size()));
  }
  m.max_clock_offset_ms = root.optional<double>("max_clock_offset_ms", 5.0, Range<double>{0.01, 10'000.0});
  for (const auto& r : string_list(root, "require_heartbeats")) {
    if (r != "bridge" && r != "controller" && r != "supervisor" && r != "recorder") {
      root.fail("require_heartbeats", "'" + r + "' is not one of: bridge, controller, supervisor, recorder");
    }
    m.require_heartbeats.push_back(r);
  }

  std::set<std::string> process_names, addresses;
  std::map<std::string, std::string> bridge_of, controller_of;  // device -> where
  std::string supervisor_at;
  for (const auto& h : root.child_list("hosts")) {
    DeployHost host;
    host.name = h.required<std::string>("name");
    if (m.host(host.name)) h.fail("name", "host '" + host.name + "' is listed twice");
    host.address = h.required<std::string>("address");
    in_addr a{};
    if (inet_pton(AF_INET, host.address.c_str(), &a) != 1)
      h.fail("address", "'" + host.address + "' is not an IPv4 address");
    if (!addresses.insert(host.address).second) h.fail("address", host.address + " is given to two hosts");
    host.interface = h.optional<std::string>("interface", "");
    for (const auto& p : h.child_list("processes")) {
      DeployProcess s;
      s.where = p.where();
      s.name = p.required<std::string>("name");
      if (!process_names.insert(s.name).second) p.fail("name", "process '" + s.name + "' is listed twice");
      s.program = p.required<std::string>("program");
      if (s.program.rfind("talus-", 0) != 0 || s.program.find('/') != std::string::npos) {
        p.fail("program", "'" + s.program + "' is not a Talus program name (talus-<tool>)");
      }
      const bool per_device = s.program == "talus-bridge" || s.program == "talus-controller";
      if (per_device) {
        s.device = p.required_choice("device", m.devices);
        auto& seen = s.program == "talus-bridge" ? bridge_of : controller_of;
        const auto it = seen.find(s.device);
        if (it != seen.end()) {
          p.fail("device", "device '" + s.device + "' already has a " + s.program.substr(6) + " (" + it->second + ")");
        }
        seen[s.device] = "host " + host.name + ", " + s.where;
      } else if (p.has("device")) {
        p.fail("device", "only talus-bridge and talus-controller serve one device");
      }
      if (s.program == "talus-supervisor") {
        if (!supervisor_at.empty())
          p.fail("program", "a rig has one supervisor; there is one already (" + supervisor_at + ")");
        supervisor_at = "host " + host.name + ", " + s.where;
      }
      if (p.has("config")) {
        s.config = resolve(config_dir, p.required<std::string>("config"));
        if (!fs::is_regular_file(s.config)) p.fail("config", "file '" + s.config + "' does not exist");
      }
      s.args = string_list(p, "args");
      for (const auto& a : s.args) {
        if (a == "--device" || a == "--config" || a == "--system" || a == "--domain") {
          p.fail("args", a + " is set by the manifest (device:, config:, system:, domain_id:), not in args");
        }
      }
      const std::string r = p.optional_choice("restart", "on-failure", {"never", "on-failure", "always"});
      s.restart = r == "never" ? Restart::Never : r == "always" ? Restart::Always : Restart::OnFailure;
      s.restart_delay_s = p.optional<double>("restart_delay_s", 1.0, Range<double>{0.1, 600.0});
      s.max_restarts = p.optional<int>("max_restarts", 5, Range<int>{0, 1000});
      s.optional = p.optional<bool>("optional", false);
      s.record = p.optional<bool>("record", false);
      s.realtime = p.optional<bool>("realtime", false);
      if (p.has("cpus")) {
        for (double c : p.required_list("cpus", 1, 64, Range<double>{0, 1023})) {
          if (c != static_cast<int>(c)) p.fail("cpus", "CPU numbers are whole numbers");
          s.cpus.push_back(static_cast<int>(c));
        }
      }
      s.cpu_quota_percent = p.optional<int>("cpu_quota_percent", 0, Range<int>{0, 100'000});
      host.processes.push_back(s);
    }
    m.hosts.push_back(host);
  }
  if (m.hosts.empty()) root.fail("hosts", "a deployment has at least one host");
  for (const auto& d : m.devices) {
    if (!bridge_of.count(d)) root.fail("hosts", "device '" + d + "' has no talus-bridge on any host");
    if (!controller_of.count(d)) root.fail("hosts", "device '" + d + "' has no talus-controller on any host");
  }
  if (supervisor_at.empty()) root.fail("hosts", "no host runs talus-supervisor (nothing may move without it)");

  const ConfigNode disc = root.child("discovery");
  const std::string mode = disc.required_choice("mode", {"multicast", "server"});
  if (mode == "server") {
    m.discovery.mode = Discovery::Mode::Server;
    std::set<std::string> endpoints;
    for (const auto& s : disc.child_list("servers")) {
      DiscoveryServer d;
      d.host = s.required<std::string>("host");
      if (!m.host(d.host)) s.fail("host", "'" + d.host + "' is not a host of this manifest");
      d.port = s.optional<int>("port", 11811, Range<int>{1024, 65535});
      if (!endpoints.insert(d.host + ":" + std::to_string(d.port)).second) {
        s.fail("port", d.host + ":" + std::to_string(d.port) + " is listed twice");
      }
      d.id = static_cast<int>(m.discovery.servers.size());
      m.discovery.servers.push_back(d);
    }
    if (m.discovery.servers.empty() || m.discovery.servers.size() > 4) {
      disc.fail("servers", "mode server needs 1 to 4 servers (the first is the primary, the others backups), got " +
                               std::to_string(m.discovery.servers.size()));
    }
  } else if (disc.has("servers")) {
    disc.fail("servers", "servers are for mode: server");
  }
  root.finish();
  return m;
}

}  // namespace talus::deploy
