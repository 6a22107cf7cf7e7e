#include "deploy_systemd.hpp"

#include <cmath>
#include <sstream>

namespace talus::deploy {

namespace {

// systemd's ExecStart quoting: double quotes, backslash-escaped; '%' and '$' doubled/escaped.
std::string quote(const std::string& a) {
  std::string s = "\"";
  for (char c : a) {
    if (c == '"' || c == '\\') s += '\\';
    if (c == '%') s += '%';
    if (c == '$') s += '$';
    s += c;
  }
  return s + "\"";
}

std::string restart_value(Restart r) {
  switch (r) {
    case Restart::Never:
      return "no";
    case Restart::OnFailure:
      return "on-failure";
    case Restart::Always:
      return "always";
  }
  return "no";
}

}  // namespace

std::map<std::string, std::vector<Unit>> systemd_units(const DeployManifest& m, const SystemdOptions& o) {
  std::map<std::string, std::vector<Unit>> out;
  const std::string servers = m.discovery_server_list();
  const std::string trial_dir = o.trials_dir + "/" + m.name;
  std::vector<std::string> all_servers;
  for (const auto& d : m.discovery.servers)
    all_servers.push_back("talus-discovery-" + std::to_string(d.id) + ".service");
  for (const auto& h : m.hosts) {
    auto& units = out[h.name];
    std::vector<std::string> wanted;
    auto environment = [&](std::ostringstream& u) {
      u << "Environment=TALUS_DOMAIN_ID=" << m.domain_id << "\n"
        << "Environment=TALUS_CONFIG_DIR=" << o.config_dir << "\n";
      if (!servers.empty()) u << "Environment=\"ROS_DISCOVERY_SERVER=" << servers << "\"\n";
      if (!o.user.empty()) u << "User=" << o.user << "\n";
    };
    for (const auto& d : m.discovery.servers) {
      if (d.host != h.name) continue;
      const std::string file = "talus-discovery-" + std::to_string(d.id) + ".service";
      std::ostringstream u;
      u << "# Written by talus-deploy from " << m.file << " (host " << h.name << "). Regenerate, do not edit.\n"
        << "[Unit]\nDescription=Talus " << m.name << ": Fast DDS discovery server " << d.id
        << (d.id == 0 ? " (primary)" : " (backup)") << " on " << h.address << ":" << d.port << "\n"
        << "Wants=network-online.target\nAfter=network-online.target\nPartOf=talus-" << h.name << ".target\n\n"
        << "[Service]\nType=simple\n";
      if (!o.user.empty()) u << "User=" << o.user << "\n";
      u << "ExecStart=" << o.discovery_server << " -i " << d.id << " -l " << h.address << " -p " << d.port << "\n"
        << "Restart=always\nRestartSec=1\n\n[Install]\nWantedBy=talus-" << h.name << ".target\n";
      units.push_back({file, u.str()});
      wanted.push_back(file);
    }
    std::string previous;  // processes start in manifest order
    for (const auto& p : h.processes) {
      const std::string file = "talus-" + p.name + ".service";
      std::ostringstream u;
      u << "# Written by talus-deploy from " << m.file << " (host " << h.name << "). Regenerate, do not edit.\n"
        << "[Unit]\nDescription=Talus " << m.name << ": " << p.name << " (" << p.program << ") on " << h.name << "\n"
        << "Wants=network-online.target\nAfter=network-online.target";
      for (const auto& s : all_servers) {
        bool here = false;
        for (const auto& w : wanted) here = here || w == s;
        if (here) u << " " << s;
      }
      if (!previous.empty()) u << " " << previous;
      u << "\nPartOf=talus-" << h.name << ".target\n";
      if (p.max_restarts > 0) {
        u << "StartLimitIntervalSec=" << static_cast<int>(60 + p.max_restarts * p.restart_delay_s) << "\n"
          << "StartLimitBurst=" << p.max_restarts + 1 << "\n";
      }
      u << "\n[Service]\nType=simple\n";
      environment(u);
      u << "ExecStart=" << o.bin_dir << "/" << p.program << " --system " << quote(m.system_file);
      if (!p.device.empty()) u << " --device " << p.device;
      if (!p.config.empty()) u << " --config " << quote(p.config);
      for (std::string a : p.args) {
        for (std::size_t pos; (pos = a.find("${TRIAL_DIR}")) != std::string::npos;) a.replace(pos, 12, trial_dir);
        u << " " << quote(a);
      }
      u << "\nRestart=" << (p.max_restarts == 0 ? "no" : restart_value(p.restart)) << "\n"
        << "RestartSec=" << std::lround(p.restart_delay_s * 1000)
        << "ms\n"
        // SIGTERM: the bridge zeroes its output and stops cleanly; SIGKILL only after 5 s.
        << "KillSignal=SIGTERM\nTimeoutStopSec=5\n";
      if (p.realtime) u << "LimitRTPRIO=99\nLimitMEMLOCK=infinity\n";
      if (!p.cpus.empty()) {
        u << "CPUAffinity=";
        for (std::size_t i = 0; i < p.cpus.size(); ++i) u << (i ? " " : "") << p.cpus[i];
        u << "\n";
      }
      if (p.cpu_quota_percent > 0) u << "CPUQuota=" << p.cpu_quota_percent << "%\n";
      u << "\n[Install]\nWantedBy=talus-" << h.name << ".target\n";
      units.push_back({file, u.str()});
      wanted.push_back(file);
      previous = file;
    }
    std::ostringstream t;
    t << "# Written by talus-deploy from " << m.file << " (host " << h.name << "). Regenerate, do not edit.\n"
      << "[Unit]\nDescription=Talus " << m.name << " on host " << h.name << " (" << h.address
      << (h.interface.empty() ? "" : ", " + h.interface) << ")\nWants=network-online.target";
    for (const auto& w : wanted) t << " " << w;
    t << "\nAfter=network-online.target\n\n[Install]\nWantedBy=multi-user.target\n";
    units.push_back({"talus-" + h.name + ".target", t.str()});
  }
  return out;
}

}  // namespace talus::deploy
