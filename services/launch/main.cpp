// talus-launch: starts the processes of a manifest (config/launch/<name>.yaml), waits until
// they are alive, asks the supervisor to arm, shows a live status line, and at the end
// disarms, stops everything and prints a summary. Exit 0 only when the run was healthy.
#include <set>

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <map>

#include "manifest.hpp"
#include "talus/bus.hpp"
#include "talus/child_process.hpp"
#include "talus/clock.hpp"
#include "talus/process.hpp"

using namespace talus;
namespace fs = std::filesystem;

namespace {

const char* state_name(msg::SafetyState s) {
  switch (s) {
    case msg::SAFETY_STATE_BOOT: return "BOOT";
    case msg::SAFETY_STATE_DISARMED: return "DISARMED";
    case msg::SAFETY_STATE_ARMED: return "ARMED";
    case msg::SAFETY_STATE_TRIPPED: return "TRIPPED";
    case msg::SAFETY_STATE_ESTOPPED: return "ESTOPPED";
  }
  return "?";
}

const char* role_name(msg::ProcessRole r) {
  switch (r) {
    case msg::ROLE_BRIDGE: return "bridge";
    case msg::ROLE_CONTROLLER: return "controller";
    case msg::ROLE_SUPERVISOR: return "supervisor";
    case msg::ROLE_RECORDER: return "recorder";
    case msg::ROLE_DASHBOARD: return "dashboard";
    case msg::ROLE_TOOL: return "tool";
  }
  return "?";
}

std::string timestamp() {
  char buf[32];
  const std::time_t t = std::time(nullptr);
  std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", std::localtime(&t));
  return buf;
}

struct Monitor {
  explicit Monitor(bus::Participant& p, msg::DeviceId device)
      : heartbeats(p.reader(topics::heartbeat())),
        status(p.reader(topics::safety_status())),
        // Deep-history readers: the launcher polls, and must see every sample to count drops.
        states(p.reader(topics::controller_state(device), bus::ReaderRole::Record)),
        samples(p.reader(topics::sensor_sample(device), bus::ReaderRole::Record)),
        responses(p.reader(topics::operator_response())),
        requests(p.writer(topics::operator_request())) {}

  void poll() {
    msg::Heartbeat hb;
    while (heartbeats->take(hb)) {
      last_heartbeat[role_name(hb.role())] = monotonic_ns();
      if (hb.role() == msg::ROLE_CONTROLLER) {
        latency_p50_ns = hb.loop().latency_p50_ns();
        latency_p99_ns = hb.loop().latency_p99_ns();
      }
      // The dashboard names its page in its heartbeat ("http://host:port/ ..."): wherever the
      // manifest placed it, the operator learns where to point a browser.
      if (hb.role() == msg::ROLE_DASHBOARD) {
        const std::string text = hb.status_text().c_str();
        const std::string url = text.substr(0, text.find(' '));
        if (url.rfind("http", 0) == 0 && dashboard_urls.insert(url).second) {
          std::cerr << "\ntalus-launch: dashboard at " << url << " (on " << hb.host().c_str() << ")\n";
        }
      }
    }
    msg::SafetyStatus st;
    while (status->take(st)) {
      if (!have_status) trip_text = st.state_reason();
      if (st.state() != state) {
        if (st.state() == msg::SAFETY_STATE_TRIPPED || st.state() == msg::SAFETY_STATE_ESTOPPED) {
          tripped = true;
          trip_text = st.state_reason();
        }
        state = st.state();
      }
      have_status = true;
    }
    msg::ControllerState cs;
    while (states->take(cs)) {
      if (cs.mode() == msg::MODE_FAULT) {
        controller_fault = true;
        fault_text = cs.fault_reason();
      }
      if (state == msg::SAFETY_STATE_ARMED && cs.mode() == msg::MODE_TRACKING && std::isfinite(cs.error())) {
        const double e = cs.error();
        sum_sq += e * e;
        ++n_err;
        max_abs = std::max(max_abs, std::fabs(e));
        window_sq += e * e;
        ++window_n;
      }
      strides = cs.stride_count();
    }
    msg::SensorSample s;
    while (samples->take(s)) {
      if (last_seq && s.sequence_number() > last_seq + 1) gaps += s.sequence_number() - last_seq - 1;
      last_seq = s.sequence_number();
      ++n_samples;
      gate = s.output_gate();
      applied_a = s.applied_current_a();
    }
  }

  bool alive(const std::string& role, int64_t now) const {
    auto it = last_heartbeat.find(role);
    return it != last_heartbeat.end() && now - it->second < 1'000'000'000;
  }

  // Sends a request and waits for the supervisor's answer.
  bool request(msg::OperatorCommand cmd, const std::string& reason, std::string& answer, int timeout_ms = 3000) {
    msg::OperatorRequest r;
    r.request_id(++request_id);
    r.publish_time_ns(realtime_ns());
    r.command(cmd);
    r.operator_id(getenv("USER") ? getenv("USER") : "operator");
    r.origin("talus-launch@" + hostname());
    r.reason(reason);
    requests->write(r);
    const int64_t end = monotonic_ns() + int64_t{timeout_ms} * 1'000'000;
    msg::OperatorResponse resp;
    while (monotonic_ns() < end) {
      while (responses->take(resp)) {
        if (resp.request_id() == r.request_id() && resp.origin() == r.origin()) {
          answer = resp.reason();
          return resp.accepted();
        }
      }
      poll();
      sleep_or_shutdown(std::chrono::milliseconds(10));
    }
    answer = "no answer from the supervisor within " + std::to_string(timeout_ms) + " ms";
    return false;
  }

  std::unique_ptr<bus::Reader<msg::Heartbeat>> heartbeats;
  std::unique_ptr<bus::Reader<msg::SafetyStatus>> status;
  std::unique_ptr<bus::Reader<msg::ControllerState>> states;
  std::unique_ptr<bus::Reader<msg::SensorSample>> samples;
  std::unique_ptr<bus::Reader<msg::OperatorResponse>> responses;
  std::unique_ptr<bus::Writer<msg::OperatorRequest>> requests;
  std::map<std::string, int64_t> last_heartbeat;
  msg::SafetyState state = msg::SAFETY_STATE_BOOT;
  bool have_status = false, tripped = false, controller_fault = false;
  std::string trip_text, fault_text;
  double sum_sq = 0, max_abs = 0, window_sq = 0;
  uint64_t n_err = 0, window_n = 0, n_samples = 0, gaps = 0, last_seq = 0;
  uint32_t strides = 0;
  int64_t latency_p50_ns = 0, latency_p99_ns = 0;
  msg::OutputGate gate = msg::GATE_NO_COMMAND;
  double applied_a = 0;
  uint64_t request_id = static_cast<uint64_t>(getpid()) << 32;
  std::set<std::string> dashboard_urls;
};

std::string resolve_manifest(const CommonOptions& common, const std::string& name) {
  if (fs::exists(name)) return name;
  return config_path(common, "", "launch/" + name + ".yaml");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"talus-launch: start a Talus system from a manifest, arm it, watch it, stop it"};
  CommonOptions common;
  add_common_options(app, common);
  std::string manifest_name = "demo", trials_dir = "trials";
  double duration_s = 0;
  bool no_record = false;
  app.add_option("manifest", manifest_name, "manifest name in config/launch/ or a file (default: demo)");
  app.add_option("--duration", duration_s, "stop after this many seconds (default: until Ctrl-C)");
  app.add_flag("--no-record", no_record, "do not start the recorder");
  app.add_option("--trials-dir", trials_dir, "where trial folders are created");
  return run_cli("talus-launch", app, argc, argv, [&]() -> int {
    const SystemConfig sys = load_system(common, "talus-launch");
    const launch::Manifest m = launch::load_manifest(resolve_manifest(common, manifest_name));
    const fs::path bin_dir = fs::canonical("/proc/self/exe").parent_path();

    // Everything is checked before anything starts.
    std::vector<launch::ProcessSpec> to_start;
    std::vector<std::string> missing;
    for (const auto& p : m.processes) {
      if (p.record && no_record) continue;
      if (!fs::exists(bin_dir / p.program)) {
        if (p.optional) {
          missing.push_back(p.program);
          continue;
        }
        throw std::runtime_error(m.file + ": process '" + p.name + "' needs " + p.program +
                                 ", which is not built (not there yet?)");
      }
      to_start.push_back(p);
    }
    const fs::path trial = fs::path(trials_dir) / (timestamp() + "-" + m.name);
    fs::create_directories(trial / "logs");
    std::cerr << "talus-launch: trial folder " << fs::absolute(trial).string() << "\n";
    for (const auto& p : missing) std::cerr << "talus-launch: not there yet, skipped: " << p << "\n";

    bus::Participant participant(sys, "talus-launch");
    Monitor mon(participant, sys.devices.front().id);

    std::map<std::string, std::string> env = {{"TALUS_DOMAIN_ID", std::to_string(sys.domain_id)},
                                              {"TALUS_TRIAL_DIR", fs::absolute(trial).string()}};
    if (const char* d = getenv("TALUS_CONFIG_DIR")) env["TALUS_CONFIG_DIR"] = d;
    std::vector<std::unique_ptr<ChildProcess>> children;
    for (const auto& p : to_start) {
      std::vector<std::string> argv{(bin_dir / p.program).string()};
      for (std::string a : p.args) {
        // ${TRIAL_DIR} in a manifest argument: this run's trial folder.
        for (std::size_t pos; (pos = a.find("${TRIAL_DIR}")) != std::string::npos;) {
          a.replace(pos, 12, fs::absolute(trial).string());
        }
        argv.push_back(a);
      }
      children.push_back(std::make_unique<ChildProcess>(argv, env, (trial / "logs" / (p.name + ".log")).string()));
      std::cerr << "talus-launch: started " << p.name << " (pid " << children.back()->pid() << ")\n";
    }

    bool healthy = true;
    std::vector<std::string> problems;
    auto problem = [&](const std::string& s) {
      healthy = false;
      problems.push_back(s);
      std::cerr << "\ntalus-launch: " << s << "\n";
    };
    auto check_children = [&] {
      for (std::size_t i = 0; i < children.size(); ++i) {
        if (!children[i]->running()) {
          problem(to_start[i].name + " exited with code " + std::to_string(children[i]->exit_code()) + " (log: " +
                  children[i]->log_path() + ")");
          return false;
        }
      }
      return true;
    };

    // Wait for the required heartbeats.
    const int64_t up_deadline = monotonic_ns() + 20'000'000'000LL;
    bool up = false;
    while (!shutdown_requested() && monotonic_ns() < up_deadline && check_children()) {
      mon.poll();
      up = true;
      for (const auto& r : m.require_heartbeats) up = up && mon.alive(r, monotonic_ns());
      if (up) break;
      sleep_or_shutdown(std::chrono::milliseconds(20));
    }
    if (!up && healthy) {
      std::string which;
      for (const auto& r : m.require_heartbeats) {
        if (!mon.alive(r, monotonic_ns())) which += " " + r;
      }
      problem("no heartbeat within 20 s from:" + which);
    }
    mon.poll();
    if (healthy && m.arm && (mon.state == msg::SAFETY_STATE_TRIPPED || mon.state == msg::SAFETY_STATE_ESTOPPED)) {
      // Latched from an earlier run (the supervisor restores it from its event log): only an
      // operator may clear it.
      problem(std::string("the supervisor is ") + state_name(mon.state) + " from an earlier run (" + mon.trip_text +
              "); clear the cause, then run ./talus reset");
    }
    if (healthy && m.arm) {
      // Pre-arm checks may need a moment after start-up (fresh data, cooled winding model):
      // ask once a second for up to 30 s, showing each new reason for refusal.
      std::string answer, last_answer;
      bool armed = false;
      const int64_t arm_deadline = monotonic_ns() + 30'000'000'000LL;
      while (!shutdown_requested() && monotonic_ns() < arm_deadline && check_children()) {
        if ((armed = mon.request(msg::OPERATOR_ARM, "talus-launch " + m.name, answer))) break;
        if (answer != last_answer) std::cerr << "talus-launch: waiting to arm: " << answer << "\n";
        last_answer = answer;
        sleep_or_shutdown(std::chrono::seconds(1));
      }
      if (armed) std::cerr << "talus-launch: armed (" << answer << ")\n";
      else if (healthy) problem("arming refused: " + answer);
    }

    const int64_t start = monotonic_ns();
    int64_t last_line = 0;
    const bool tty = isatty(STDERR_FILENO);
    while (healthy && !shutdown_requested() && (duration_s <= 0 || monotonic_ns() - start < duration_s * 1e9)) {
      mon.poll();
      if (!check_children()) break;
      if (mon.tripped) problem(std::string("safety: ") + state_name(mon.state) + ": " + mon.trip_text);
      if (mon.controller_fault) problem("controller fault: " + mon.fault_text);
      const int64_t now = monotonic_ns();
      if (now - last_line > (tty ? 250'000'000 : 2'000'000'000)) {
        last_line = now;
        const double rms = mon.window_n ? std::sqrt(mon.window_sq / static_cast<double>(mon.window_n)) : 0.0;
        mon.window_sq = 0;
        mon.window_n = 0;
        char line[256];
        std::snprintf(line, sizeof line,
                      "t=%6.1fs %-9s | heel error rms %6.2f mm | latency p50/p99 %.2f/%.2f ms | applied %5.2f A | strides %u | drops %lu",
                      (now - start) * 1e-9, state_name(mon.state), rms * 1e3, mon.latency_p50_ns * 1e-6,
                      mon.latency_p99_ns * 1e-6, mon.applied_a, mon.strides, static_cast<unsigned long>(mon.gaps));
        std::cerr << (tty ? "\r" : "") << line << (tty ? "" : "\n") << std::flush;
      }
      sleep_or_shutdown(std::chrono::milliseconds(10));
    }
    if (tty) std::cerr << "\n";

    if (mon.state == msg::SAFETY_STATE_ARMED) {
      std::string answer;
      if (!mon.request(msg::OPERATOR_DISARM, "end of " + m.name, answer)) problem("disarm refused: " + answer);
    }
    for (auto it = children.rbegin(); it != children.rend(); ++it) (*it)->stop();

    std::vector<std::string> recordings;
    for (const auto& e : fs::recursive_directory_iterator(trial)) {
      if (e.path().extension() == ".mcap") recordings.push_back(fs::absolute(e.path()).string());
    }
    const double rms = mon.n_err ? std::sqrt(mon.sum_sq / static_cast<double>(mon.n_err)) : NAN;
    std::cout << "\n== talus-launch summary: " << m.name << "\n"
              << "  trial folder      " << fs::absolute(trial).string() << "\n"
              << "  duration          " << (monotonic_ns() - start) * 1e-9 << " s\n"
              << "  samples seen      " << mon.n_samples << " (" << mon.gaps << " missing by sequence)\n"
              << "  tracking (armed)  rms " << rms * 1e3 << " mm, max " << mon.max_abs * 1e3 << " mm over "
              << mon.n_err << " samples, " << mon.strides << " strides\n"
              << "  latency           sample->command p50 " << mon.latency_p50_ns * 1e-6 << " ms, p99 "
              << mon.latency_p99_ns * 1e-6 << " ms\n"
              << "  final state       " << state_name(mon.state) << "\n";
    for (const auto& r : recordings) std::cout << "  recording         " << r << "\n";
    for (const auto& u : mon.dashboard_urls) std::cout << "  dashboard         " << u << "\n";
    if (recordings.empty()) std::cout << "  recording         none" << (no_record ? " (--no-record)" : "") << "\n";
    for (const auto& p : problems) std::cout << "  problem           " << p << "\n";
    if (mon.n_err == 0 && m.arm && healthy) {
      healthy = false;
      std::cout << "  problem           no tracking data while armed\n";
    }
    std::cout << "  result            " << (healthy ? "healthy" : "NOT healthy") << "\n";
    return healthy ? 0 : 1;
  });
}
