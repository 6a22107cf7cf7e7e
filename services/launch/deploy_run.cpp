#include "deploy_run.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>

#include "talus/bus.hpp"
#include "talus/child_process.hpp"
#include "talus/clock.hpp"
#include "talus/enum_names.hpp"
#include "trial_text.hpp"

namespace talus::deploy {
namespace fs = std::filesystem;

namespace {

// Where the rig stands, from the supervisor's status and everybody's heartbeats.
class RigView {
 public:
  RigView(bus::Participant& p, bool operator_requests)
      : heartbeats_(p.reader(topics::heartbeat())), status_(p.reader(topics::safety_status())) {
    if (operator_requests) {
      requests_ = p.writer(topics::operator_request());
      responses_ = p.reader(topics::operator_response());
    }
  }

  struct Seen {
    msg::Heartbeat last;
    int64_t rx_mono_ns = 0;
    int64_t min_offset_ns = INT64_MAX;  // receive realtime - publish realtime: clock offset + latency
    uint64_t count = 0;
  };

  void poll() {
    msg::Heartbeat hb;
    bus::SampleMeta meta;
    while (heartbeats_->take(hb, &meta)) {
      // When it arrived, not when this poll took it: the poll runs every 20 ms, which a
      // heartbeat every 100 ms can sit in phase with for a whole listen, and the offset below
      // would then count the wait (a bridge read +13.8 ms for a minute, stop 28).
      const int64_t rx_real = meta.reception_time_ns > 0 ? meta.reception_time_ns : realtime_ns();
      const std::string key = std::string(hb.host().c_str()) + "/" + std::to_string(hb.pid());
      Seen& s = seen_[key];
      s.last = hb;
      s.rx_mono_ns = monotonic_ns();
      s.min_offset_ns = std::min(s.min_offset_ns, rx_real - hb.publish_time_ns());
      ++s.count;
    }
    msg::SafetyStatus st;
    while (status_->take(st)) {
      state_ = st.state();
      status_rx_ns_ = monotonic_ns();
      reason_ = st.state_reason().c_str();
    }
  }

  // ARMED by the newest status, as long as that status is fresh (< 1 s).
  bool armed() const {
    return status_rx_ns_ > 0 && monotonic_ns() - status_rx_ns_ < 1'000'000'000 && state_ == msg::SAFETY_STATE_ARMED;
  }
  bool have_status() const { return status_rx_ns_ > 0 && monotonic_ns() - status_rx_ns_ < 1'000'000'000; }
  msg::SafetyState state() const { return state_; }
  const std::string& reason() const { return reason_; }
  const std::map<std::string, Seen>& seen() const { return seen_; }

  // Live heartbeats of this role (and instance, if not empty) within `max_age_ns`.
  std::vector<const Seen*> live(msg::ProcessRole role, const std::string& instance,
                                int64_t max_age_ns = 1'000'000'000) const {
    std::vector<const Seen*> out;
    for (const auto& [k, s] : seen_) {
      if (s.last.role() != role) continue;
      if (!instance.empty() && instance != s.last.instance().c_str()) continue;
      if (monotonic_ns() - s.rx_mono_ns > max_age_ns) continue;
      out.push_back(&s);
    }
    return out;
  }

  bool disarm(const std::string& reason) {
    if (!requests_) return false;
    msg::OperatorRequest r;
    r.request_id((static_cast<uint64_t>(getpid()) << 32) + ++request_id_);
    r.publish_time_ns(realtime_ns());
    r.command(msg::OPERATOR_DISARM);
    r.operator_id("talus-launch");
    r.origin("talus-launch@" + hostname());
    r.reason(reason);
    requests_->write(r);
    const int64_t end = monotonic_ns() + 3'000'000'000LL;
    msg::OperatorResponse resp;
    while (monotonic_ns() < end) {
      while (responses_->take(resp)) {
        if (resp.request_id() == r.request_id()) return resp.accepted();
      }
      poll();
      sleep_or_shutdown(std::chrono::milliseconds(10));
    }
    return false;
  }

 private:
  std::unique_ptr<bus::Reader<msg::Heartbeat>> heartbeats_;
  std::unique_ptr<bus::Reader<msg::SafetyStatus>> status_;
  std::unique_ptr<bus::Writer<msg::OperatorRequest>> requests_;
  std::unique_ptr<bus::Reader<msg::OperatorResponse>> responses_;
  std::map<std::string, Seen> seen_;
  msg::SafetyState state_ = msg::SAFETY_STATE_DISARMED;
  int64_t status_rx_ns_ = 0;
  std::string reason_;
  uint64_t request_id_ = 0;
};

struct Managed {
  DeployProcess spec;
  std::vector<std::string> argv;
  std::string log_base;
  std::unique_ptr<ChildProcess> child;
  int restarts = 0;
  int64_t restart_at_ns = 0;  // > 0: waiting to restart
  bool given_up = false;
};

}  // namespace

SystemConfig deploy_system(const CommonOptions& common, const DeployManifest& m) {
  const bool domain_from_env = getenv("TALUS_DOMAIN_ID") && *getenv("TALUS_DOMAIN_ID");
  SystemConfig sys = load_system_config(m.system_file, common.domain_id);
  if (common.domain_id < 0 && !domain_from_env) sys.domain_id = m.domain_id;
  init_logging("talus-launch", common.log_level.empty() ? sys.log_level : common.log_level);
  const std::string servers = m.discovery_server_list();
  if (!servers.empty()) setenv("ROS_DISCOVERY_SERVER", servers.c_str(), 1);
  else unsetenv("ROS_DISCOVERY_SERVER");
  return sys;
}

int run_host(const CommonOptions& common, const DeployManifest& m, const HostRunOptions& opt) {
  const DeployHost* host = m.host(opt.host);
  if (!host) {
    std::string names;
    for (const auto& h : m.hosts) names += " " + h.name;
    throw config::ConfigError(m.file + ": --host " + opt.host + " is not a host of this manifest (hosts:" + names +
                              ")");
  }
  const SystemConfig sys = deploy_system(common, m);
  const fs::path bin_dir = fs::canonical("/proc/self/exe").parent_path();
  const fs::path trial =
      fs::absolute(fs::path(opt.trials_dir) / (launch::trial_timestamp() + "-" + m.name + "-" + host->name));

  // Everything is checked before anything starts.
  std::vector<Managed> procs;
  for (const auto& d : m.discovery.servers) {
    if (d.host != host->name) continue;
    // Fast DDS's own discovery server (fastdds-tools); its id is its place in the list, as
    // ROS_DISCOVERY_SERVER numbers them.
    Managed s;
    s.spec.name = "discovery-server-" + std::to_string(d.id);
    s.spec.program = "fastdds";
    s.spec.restart = Restart::Always;
    s.argv = {"/usr/bin/fast-discovery-server",
              "-i",
              std::to_string(d.id),
              "-l",
              host->address,
              "-p",
              std::to_string(d.port)};
    if (!fs::exists(s.argv[0])) {
      throw std::runtime_error(m.file + ": host " + host->name + " runs discovery server " + std::to_string(d.id) +
                               ", which needs " + s.argv[0] + " (Debian package fastdds-tools)");
    }
    procs.push_back(std::move(s));
  }
  std::vector<std::string> skipped;
  for (const auto& p : host->processes) {
    if (p.record && opt.no_record) continue;
    if (!fs::exists(bin_dir / p.program)) {
      if (p.optional) {
        skipped.push_back(p.program);
        continue;
      }
      throw std::runtime_error(p.where + ": process '" + p.name + "' needs " + p.program + ", which is not built");
    }
    Managed s;
    s.spec = p;
    s.argv = {(bin_dir / p.program).string(), "--system", m.system_file};
    if (!p.device.empty()) s.argv.insert(s.argv.end(), {"--device", p.device});
    if (!p.config.empty()) s.argv.insert(s.argv.end(), {"--config", p.config});
    for (std::string a : p.args) {
      for (std::size_t pos; (pos = a.find("${TRIAL_DIR}")) != std::string::npos;) a.replace(pos, 12, trial.string());
      s.argv.push_back(a);
    }
    procs.push_back(std::move(s));
  }
  fs::create_directories(trial / "logs");
  std::cerr << "talus-launch: " << m.name << " host " << host->name << " (" << host->address << "), domain "
            << sys.domain_id << ", discovery "
            << (m.discovery.mode == Discovery::Mode::Server ? "server " + m.discovery_server_list()
                                                            : std::string("multicast"))
            << "\ntalus-launch: trial folder " << trial.string() << "\n";
  for (const auto& p : skipped) std::cerr << "talus-launch: not there yet, skipped: " << p << "\n";

  std::map<std::string, std::string> env = {{"TALUS_DOMAIN_ID", std::to_string(sys.domain_id)},
                                            {"TALUS_TRIAL_DIR", trial.string()},
                                            {"TALUS_SECURITY", sys.security.enabled ? "on" : "off"},
                                            {"TALUS_SECURITY_DIR", sys.security.dir}};
  if (const char* d = getenv("TALUS_CONFIG_DIR")) env["TALUS_CONFIG_DIR"] = d;
  if (!common.config_dir.empty()) env["TALUS_CONFIG_DIR"] = fs::absolute(common.config_dir).string();

  auto start = [&](Managed& p) {
    const std::string log =
        (trial / "logs" / (p.spec.name + (p.restarts ? "." + std::to_string(p.restarts) : "") + ".log")).string();
    p.child = std::make_unique<ChildProcess>(p.argv, env, log);
    p.restart_at_ns = 0;
    std::cerr << "talus-launch: started " << p.spec.name << " (pid " << p.child->pid() << ")"
              << (p.restarts ? " restart " + std::to_string(p.restarts) : std::string()) << "\n";
  };
  // Discovery servers first: the others find each other through them.
  for (auto& p : procs) {
    if (p.spec.program == "fastdds") start(p);
  }
  if (!m.discovery.servers.empty()) sleep_or_shutdown(std::chrono::milliseconds(300));
  bus::Participant participant(sys, "talus-launch-" + host->name);
  const bool runs_supervisor = std::any_of(host->processes.begin(), host->processes.end(),
                                           [](const DeployProcess& p) { return p.role() == msg::ROLE_SUPERVISOR; });
  RigView view(participant, true);
  for (auto& p : procs) {
    if (p.spec.program != "fastdds") start(p);
  }

  int unplanned = 0;
  const int64_t t0 = monotonic_ns();
  int64_t last_line = 0;
  while (!shutdown_requested() && (opt.duration_s <= 0 || monotonic_ns() - t0 < opt.duration_s * 1e9)) {
    view.poll();
    const int64_t now = monotonic_ns();
    for (auto& p : procs) {
      if (p.given_up || !p.child) continue;
      if (p.child->running()) continue;
      if (p.restart_at_ns == 0) {
        const int rc = p.child->exit_code();
        const bool failed = rc != 0;
        unplanned += failed ? 1 : 0;
        std::cerr << "\ntalus-launch: " << p.spec.name << " exited with code " << rc << " (log: " << p.child->log_path()
                  << ")\n";
        // Exit code 2 is a bad configuration (process.hpp): it fails again, so it is not retried.
        const bool wants =
            rc != 2 && (p.spec.restart == Restart::Always || (p.spec.restart == Restart::OnFailure && failed));
        if (rc == 2)
          std::cerr << "talus-launch: " << p.spec.name << ": bad configuration, not restarted (see its log)\n";
        if (!wants || p.restarts >= p.spec.max_restarts) {
          if (wants) std::cerr << "talus-launch: " << p.spec.name << ": gave up after " << p.restarts << " restarts\n";
          p.given_up = true;
          continue;
        }
        p.restart_at_ns = now + static_cast<int64_t>(p.spec.restart_delay_s * 1e9);
        continue;
      }
      if (now < p.restart_at_ns) continue;
      // A bridge or controller comes back only into a system that is not ARMED: the
      // supervisor normally has tripped already (heartbeat lost); if it still says ARMED,
      // ask it to disarm and wait. Nobody re-arms here: that is the operator's decision.
      const bool moves = p.spec.role() == msg::ROLE_BRIDGE || p.spec.role() == msg::ROLE_CONTROLLER;
      if (moves && view.armed()) {
        std::cerr << "talus-launch: " << p.spec.name << " waits to restart: the rig is ARMED; asking to disarm\n";
        view.disarm("talus-launch: restarting " + p.spec.name + " on " + host->name);
        p.restart_at_ns = monotonic_ns() + 200'000'000;
        continue;
      }
      ++p.restarts;
      start(p);
      if (moves) {
        std::cerr << "talus-launch: " << p.spec.name << " restarted into a "
                  << (view.have_status() ? short_name(view.state()) : "(no supervisor status)")
                  << " system; the operator arms when ready (./talus reset, ./talus arm)\n";
      }
    }
    if (now - last_line > 5'000'000'000LL) {
      last_line = now;
      std::string line = launch::format_number("talus-launch: t=%.0fs ", (now - t0) * 1e-9) + host->name + ": ";
      for (const auto& p : procs) {
        line += p.spec.name + (p.child && p.child->running() ? " up" : p.given_up ? " DOWN" : " restarting") + ", ";
      }
      line += "rig " + std::string(view.have_status() ? short_name(view.state()) : "no supervisor status");
      std::cerr << line << "\n";
    }
    sleep_or_shutdown(std::chrono::milliseconds(20));
  }
  // Stop: disarm first when this host holds the supervisor (the others' outputs go to zero
  // by the dead-man anyway once it is gone), then everything in reverse start order.
  view.poll();
  if (runs_supervisor && view.armed()) view.disarm("end of " + m.name + " on " + host->name);
  for (auto it = procs.rbegin(); it != procs.rend(); ++it) {
    if (it->child) it->child->stop();
  }
  std::cerr << "talus-launch: " << host->name << " stopped; " << unplanned << " unplanned exit(s)\n";
  return unplanned == 0 ? 0 : 1;
}

int show_status(const CommonOptions& common, const DeployManifest& m, double listen_s) {
  const SystemConfig sys = deploy_system(common, m);
  bus::Participant participant(sys, "talus-launch-status");
  RigView view(participant, false);
  const int64_t end = monotonic_ns() + static_cast<int64_t>(listen_s * 1e9);
  while (monotonic_ns() < end && !shutdown_requested()) {
    view.poll();
    sleep_or_shutdown(std::chrono::milliseconds(20));
  }
  view.poll();
  const double bound_ms = m.max_clock_offset_ms;
  int problems = 0;
  std::cout << "== " << m.name << ": domain " << sys.domain_id << ", " << listen_s << " s of heartbeats\n";
  std::cout << "rig: "
            << (view.have_status() ? short_name(view.state()) + std::string(" (") + view.reason() + ")"
                                   : std::string("NO SUPERVISOR STATUS"))
            << "\n";
  for (const auto& h : m.hosts) {
    std::cout << "host " << h.name << " (" << h.address << ")\n";
    for (const auto& p : h.processes) {
      if (p.role() == msg::ROLE_TOOL) continue;
      const auto live = view.live(p.role(), p.instance(), static_cast<int64_t>(1.5e9));
      std::string line = "  " + p.name + ": ";
      if (live.empty()) {
        line += p.optional ? "not running (optional)" : "MISSING (no heartbeat)";
        problems += p.optional ? 0 : 1;
      } else {
        for (const auto* s : live) {
          const double age_ms = (monotonic_ns() - s->rx_mono_ns) * 1e-6;
          const double offset_ms = s->min_offset_ns * 1e-6;
          line += std::string("up on ") + s->last.host().c_str() + " pid " + std::to_string(s->last.pid()) +
                  (s->last.healthy() ? ", healthy" : ", UNHEALTHY") +
                  launch::format_number(", last %.0f ms ago", age_ms) +
                  launch::format_number(", clock %+.2f ms", offset_ms) +
                  (std::abs(offset_ms) > bound_ms ? launch::format_number(" OFF BY MORE THAN %.2f ms", bound_ms) : "") +
                  ", " + s->last.status_text().c_str();
          // The bridge times sample -> command on its own monotonic clock: a round trip across
          // hosts that no clock offset skews (the controller's latency subtracts two hosts' stamps).
          if (s->last.role() == msg::ROLE_BRIDGE && s->last.loop().latency_p99_ns() > 0) {
            line += launch::format_number(", round trip p50 %.2f", s->last.loop().latency_p50_ns() * 1e-6) +
                    launch::format_number(" / p99 %.2f ms", s->last.loop().latency_p99_ns() * 1e-6);
          }
          line += "; ";
          if (std::abs(offset_ms) > bound_ms) ++problems;
          if (!s->last.healthy()) ++problems;
        }
        if (live.size() > 1) {
          line += "MORE THAN ONE";
          ++problems;
        }
      }
      std::cout << line << "\n";
    }
  }
  std::cout << "(clock: receive time on this host minus the heartbeat's stamp, the smallest over the window: the"
               " offset of that host's clock plus the network latency)\n";
  std::cout << (problems ? std::to_string(problems) + " problem(s)" : std::string("all processes up")) << "\n";
  return problems ? 1 : 0;
}

}  // namespace talus::deploy
