// talus-launch: starts the processes of a manifest (config/launch/<name>.yaml), waits until
// they are alive and (when the manifest says so) arms on the operator's behalf, then follows
// the trial: a live status line, every trip or e-stop announced with its reason and how to go
// on. Trips and e-stops do not end the session: the processes keep running with the output at
// zero, so the operator resets and re-arms (./talus reset, ./talus arm, or keys on this
// terminal) and the trial goes on in the same recording. At the end it disarms, stops
// everything and prints the summary. Exit 0 only when the trial was healthy (session.hpp).
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <map>
#include <set>

#include "deploy_run.hpp"
#include "keys.hpp"
#include "manifest.hpp"
#include "session.hpp"
#include "talus/bus.hpp"
#include "talus/child_process.hpp"
#include "talus/clock.hpp"
#include "talus/enum_names.hpp"
#include "talus/mcap/reader.hpp"
#include "talus/process.hpp"
#include "trial_text.hpp"

using namespace talus;
using namespace talus::launch;
namespace fs = std::filesystem;

namespace {

// One orthosis as the launcher sees it.
struct DeviceView {
  DeviceView(bus::Participant& p, msg::DeviceId d)
      : id(d),
        // Deep-history readers: the launcher polls, and must see every sample to count them.
        states(p.reader(topics::controller_state(d), bus::ReaderRole::Record)),
        samples(p.reader(topics::sensor_sample(d), bus::ReaderRole::Record)) {}
  msg::DeviceId id;
  std::unique_ptr<bus::Reader<msg::ControllerState>> states;
  std::unique_ptr<bus::Reader<msg::SensorSample>> samples;
  LoopCounts loop;
  TrackingStats tracking;
  double applied_a = 0.0;
  msg::OutputGate gate = msg::GATE_NO_COMMAND;
  int64_t latency_p50_ns = 0, latency_p99_ns = 0;  // the controller's heartbeat
  int64_t bridge_period_ns = -1;                   // the bridge's heartbeat: 0 lockstep, -1 unknown
};

// The system seen through DDS: heartbeats, safety status, each device's samples and states.
class SystemView {
 public:
  SystemView(bus::Participant& p, const std::vector<DeviceConfig>& devices)
      : heartbeats_(p.reader(topics::heartbeat())),
        status_(p.reader(topics::safety_status())),
        responses_(p.reader(topics::operator_response())),
        requests_(p.writer(topics::operator_request())),
        origin_("talus-launch@" + hostname()) {
    for (const auto& d : devices) devices_.push_back(std::make_unique<DeviceView>(p, d.id));
  }

  void poll(TrialSession& session, double now_s) {
    msg::Heartbeat hb;
    while (heartbeats_->take(hb)) {
      last_heartbeat_[lower_name(hb.role())] = monotonic_ns();
      for (auto& d : devices_) {
        if (hb.instance().to_string() != lower_name(d->id)) continue;
        if (hb.role() == msg::ROLE_CONTROLLER) {
          d->latency_p50_ns = hb.loop().latency_p50_ns();
          d->latency_p99_ns = hb.loop().latency_p99_ns();
        }
        if (hb.role() == msg::ROLE_BRIDGE) {
          d->bridge_period_ns = hb.loop().period_ns();
          if (d->bridge_period_ns > 0) d->tracking.set_period_s(static_cast<double>(d->bridge_period_ns) * 1e-9);
        }
      }
      // The dashboard names its page in its heartbeat ("http://host:port/ ..."): wherever the
      // manifest placed it, the operator learns where to point a browser.
      if (hb.role() == msg::ROLE_DASHBOARD) {
        const std::string text = hb.status_text().c_str();
        const std::string url = text.substr(0, text.find(' '));
        if (url.rfind("http", 0) == 0 && dashboard_urls_.insert(url).second) {
          std::cerr << "\ntalus-launch: dashboard at " << url << " (on " << hb.host().c_str() << ")\n";
        }
      }
    }
    msg::SafetyStatus st;
    while (status_->take(st)) session.on_status(st, now_s);
    for (auto& d : devices_) {
      msg::ControllerState cs;
      while (d->states->take(cs)) d->tracking.on_state(cs, session.armed());
      msg::SensorSample s;
      while (d->samples->take(s)) {
        d->loop.on_sample(s.sequence_number(), s.publish_time_ns(), s.counters());
        d->applied_a = s.applied_current_a();
        d->gate = s.output_gate();
      }
    }
  }

  bool alive(const std::string& role) const {
    auto it = last_heartbeat_.find(role);
    return it != last_heartbeat_.end() && monotonic_ns() - it->second < 1'000'000'000;
  }

  // Sends an operator request and waits for the supervisor's answer (polling meanwhile).
  bool request(msg::OperatorCommand cmd, const std::string& reason, TrialSession& session, double now_s,
               std::string& answer, int timeout_ms = 3000) {
    msg::OperatorRequest r;
    r.request_id(++request_id_);
    r.publish_time_ns(realtime_ns());
    r.command(cmd);
    r.operator_id(getenv("USER") ? getenv("USER") : "operator");
    r.origin(origin_);
    r.reason(reason);
    requests_->write(r);
    const int64_t end = monotonic_ns() + int64_t{timeout_ms} * 1'000'000;
    msg::OperatorResponse resp;
    while (monotonic_ns() < end) {
      while (responses_->take(resp)) {
        if (resp.request_id() == r.request_id() && resp.origin() == r.origin()) {
          answer = resp.reason();
          return resp.accepted();
        }
      }
      poll(session, now_s);
      sleep_or_shutdown(std::chrono::milliseconds(10));
    }
    answer = "no answer from the supervisor within " + std::to_string(timeout_ms) + " ms";
    return false;
  }

  std::vector<std::unique_ptr<DeviceView>>& devices() { return devices_; }
  const std::set<std::string>& dashboard_urls() const { return dashboard_urls_; }

 private:
  std::unique_ptr<bus::Reader<msg::Heartbeat>> heartbeats_;
  std::unique_ptr<bus::Reader<msg::SafetyStatus>> status_;
  std::unique_ptr<bus::Reader<msg::OperatorResponse>> responses_;
  std::unique_ptr<bus::Writer<msg::OperatorRequest>> requests_;
  std::vector<std::unique_ptr<DeviceView>> devices_;
  std::map<std::string, int64_t> last_heartbeat_;
  std::set<std::string> dashboard_urls_;
  std::string origin_;
  uint64_t request_id_ = static_cast<uint64_t>(getpid()) << 32;
};

std::string resolve_manifest(const CommonOptions& common, const std::string& name) {
  if (fs::is_regular_file(name)) return name;  // a file; a folder of that name is not a manifest
  // A launch manifest (config/launch/NAME.yaml), else a deployment (config/deploy/NAME.yaml,
  // or "deploy/NAME").
  std::string launch = config_path(common, "", "launch/" + name + ".yaml");
  if (fs::is_regular_file(launch)) return launch;
  for (const std::string& alt : {name + ".yaml", "deploy/" + name + ".yaml"}) {
    std::string f = config_path(common, "", alt);
    if (fs::is_regular_file(f)) return f;
  }
  return launch;
}

// "missed 3 (0.03 %)"
std::string count_text(const char* what, uint64_t n, const LoopCounts& l) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%s %llu (%.2f %%)", what, static_cast<unsigned long long>(n), 100.0 * l.fraction(n));
  return buf;
}

const char* kHowToGoOn = "fix the cause, then ./talus reset and ./talus arm";

std::string interruption_text(const Interruption& i) {
  std::string s =
      launch::format_number("t=%.1f s ", i.at_s) + short_name(i.state) + ": " + short_name(i.reason) + ": " + i.detail;
  if (i.from_earlier_run) s += " (latched from an earlier run)";
  if (i.reset_at_s >= 0) s += launch::format_number("; reset at t=%.1f s", i.reset_at_s);
  if (i.rearmed_at_s >= 0) s += launch::format_number(", re-armed at t=%.1f s", i.rearmed_at_s);
  if (!i.is_failure()) s += i.from_earlier_run ? "" : " (operator e-stop: not a failure)";
  return s;
}

// What each continuous recording holds of every device's samples (its trial_end), beside the
// launcher's own count: a recorder that joined late or never heard a device shows here.
std::vector<RecordingCoverage> recording_coverage(const std::vector<std::string>& files,
                                                  const std::vector<std::unique_ptr<DeviceView>>& devices,
                                                  std::vector<std::string>& problems) {
  std::vector<RecordingCoverage> out;
  for (const auto& f : files) {
    mcap::KeyValues end;
    bool closed = false, continuous = true;
    try {
      mcap::McapReader r(f);
      for (const auto& m : r.metadata()) {
        if (m.name == "trial_end") {
          closed = true;
          end = m.metadata;
        }
        const auto mode = m.metadata.find("mode");
        if (m.name == "trial" && mode != m.metadata.end()) continuous = mode->second == "continuous";
      }
    } catch (const std::exception& e) {
      problems.push_back("cannot read " + f + ": " + e.what());
      continue;
    }
    if (!continuous) continue;  // a black box holds the windows around trips only
    for (const auto& d : devices) {
      RecordingCoverage c;
      c.recording = fs::path(f).filename().string();
      c.device = lower_name(d->id);
      c.launcher_ticks = d->loop.ticks();
      c.closed = closed;
      const auto it = end.find(topics::sensor_sample(d->id).name + ".ticks");
      if (it != end.end()) c.recorded_ticks = std::strtoull(it->second.c_str(), nullptr, 10);
      out.push_back(c);
    }
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"talus-launch: start a Talus system from a manifest, arm it, follow the trial, stop it"};
  CommonOptions common;
  add_common_options(app, common);
  std::string manifest_name = "demo", trials_dir = "trials";
  double duration_s = 0;
  bool no_record = false;
  app.add_option("manifest", manifest_name, "manifest name in config/launch/ or a file (default: demo)");
  app.add_option("--duration", duration_s, "stop after this many seconds (default: until Ctrl-C or q)");
  app.add_flag("--no-record", no_record, "do not start the recorder");
  app.add_option("--trials-dir", trials_dir, "where trial folders are created");
  std::string host;
  bool status = false;
  double status_s = 3.0;
  app.add_option("--host", host, "deployment manifest (config/deploy/): start and supervise this host's processes");
  app.add_flag("--status", status, "deployment manifest: every host's processes, from their DDS heartbeats");
  app.add_option("--status-seconds", status_s, "--status: how long to listen (default 3)")
      ->check(CLI::Range(0.5, 60.0));
  app.footer(
      "On a terminal, keys act on the running system: a arm, d disarm, r reset, e or space e-stop, q quit.\n"
      "Trips and e-stops keep every process running with zero output: reset, then arm, and the trial goes on\n"
      "in the same recording. Exit code 0 only when nothing tripped on a limit or fault (an operator e-stop is\n"
      "not a failure), the tick rate was within 0.5 % of the configured one, and (when it arms) it tracked.");
  return run_cli("talus-launch", app, argc, argv, [&]() -> int {
    const std::string manifest_file = resolve_manifest(common, manifest_name);
    if (deploy::is_deploy_manifest(manifest_file)) {
      const std::string config_dir = common.config_dir.empty() ? default_config_dir() : common.config_dir;
      const deploy::DeployManifest dm = deploy::load_deploy_manifest(manifest_file, config_dir);
      if (status) return deploy::show_status(common, dm, status_s);
      if (host.empty()) {
        throw config::ConfigError(manifest_file + ": a deployment manifest needs --host NAME (or --status)");
      }
      deploy::HostRunOptions o;
      o.host = host;
      o.trials_dir = trials_dir;
      o.duration_s = duration_s;
      o.no_record = no_record;
      return deploy::run_host(common, dm, o);
    }
    if (!host.empty() || status) {
      throw config::ConfigError(manifest_file + ": --host and --status need a deployment manifest (config/deploy/)");
    }
    SystemConfig sys = load_system(common, "talus-launch");
    const Manifest m = load_manifest(manifest_file);
    // The manifest's switch wins over talus.yaml, for the launcher and every child alike.
    if (m.security) sys.security.enabled = *m.security;
    const fs::path bin_dir = fs::canonical("/proc/self/exe").parent_path();

    // Everything is checked before anything starts.
    std::vector<ProcessSpec> to_start;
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
    const fs::path trial = fs::path(trials_dir) / (launch::trial_timestamp() + "-" + m.name);
    fs::create_directories(trial / "logs");
    std::cerr << "talus-launch: trial folder " << fs::absolute(trial).string() << "\n";
    for (const auto& p : missing) std::cerr << "talus-launch: not there yet, skipped: " << p << "\n";

    bus::Participant participant(sys, "talus-launch");
    SystemView view(participant, sys.devices);
    TrialSession session;
    const int64_t t0 = monotonic_ns();
    auto now_s = [&] { return static_cast<double>(monotonic_ns() - t0) * 1e-9; };

    std::map<std::string, std::string> env = {{"TALUS_DOMAIN_ID", std::to_string(sys.domain_id)},
                                              {"TALUS_TRIAL_DIR", fs::absolute(trial).string()}};
    if (const char* d = getenv("TALUS_CONFIG_DIR")) env["TALUS_CONFIG_DIR"] = d;
    // --config-dir reaches the children too: every process reads the same folder as the launcher.
    if (!common.config_dir.empty()) env["TALUS_CONFIG_DIR"] = fs::absolute(common.config_dir).string();
    if (!sys.rig.empty()) env["TALUS_RIG"] = sys.rig_file;  // --rig: every process runs this rig's devices
    env["TALUS_SECURITY"] = sys.security.enabled ? "on" : "off";
    env["TALUS_SECURITY_DIR"] = sys.security.dir;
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

    std::vector<std::string> process_problems;
    bool stop = false;
    auto problem = [&](const std::string& s) {
      process_problems.push_back(s);
      std::cerr << "\ntalus-launch: " << s << "\n";
    };
    auto check_children = [&] {
      for (std::size_t i = 0; i < children.size(); ++i) {
        if (!children[i]->running()) {
          problem(to_start[i].name + " exited with code " + std::to_string(children[i]->exit_code()) +
                  " (log: " + children[i]->log_path() + ")");
          return false;
        }
      }
      return true;
    };

    // Up: the required heartbeats and a safety status; and the recorder's, when one was
    // started, so that nothing is armed before the recording it was asked for runs.
    std::vector<std::string> required = m.require_heartbeats;
    const bool recorder_started =
        std::any_of(to_start.begin(), to_start.end(), [](const ProcessSpec& p) { return p.program == "talus-record"; });
    if (recorder_started && std::find(required.begin(), required.end(), "recorder") == required.end()) {
      required.push_back("recorder");
    }
    const int64_t up_deadline = monotonic_ns() + 20'000'000'000LL;
    bool up = false;
    while (!shutdown_requested() && monotonic_ns() < up_deadline && check_children()) {
      view.poll(session, now_s());
      up = session.have_status() || std::find(required.begin(), required.end(), "supervisor") == required.end();
      for (const auto& r : required) up = up && view.alive(r);
      if (up) break;
      sleep_or_shutdown(std::chrono::milliseconds(20));
    }
    if (!up && process_problems.empty()) {
      std::string which;
      for (const auto& r : required) {
        if (!view.alive(r)) which += " " + r;
      }
      problem("no heartbeat within 20 s from:" + which);
    }
    stop = !process_problems.empty();
    view.poll(session, now_s());

    auto ask = [&](msg::OperatorCommand cmd, const std::string& reason) {
      std::string answer;
      const bool ok = view.request(cmd, reason, session, now_s(), answer);
      std::cerr << "\ntalus-launch: " << short_name(cmd) << (ok ? " accepted: " : " refused: ") << answer << "\n";
      return ok;
    };

    if (!stop && session.latched()) {
      // Latched from an earlier run (the supervisor restores it from its event log): the
      // processes stay up and only the operator may clear it.
      std::cerr << "talus-launch: the supervisor is " << short_name(session.state()) << " from an earlier run ("
                << session.reason_text() << "); " << kHowToGoOn << "\n";
    } else if (!stop && m.arm) {
      // Pre-arm checks may need a moment after start-up (fresh data, cooled winding model):
      // ask once a second for up to 30 s, showing each new reason for refusal.
      std::string answer, last_answer;
      bool armed = false;
      const int64_t arm_deadline = monotonic_ns() + 30'000'000'000LL;
      while (!shutdown_requested() && monotonic_ns() < arm_deadline && check_children() && !session.latched()) {
        if ((armed = view.request(msg::OPERATOR_ARM, "talus-launch " + m.name, session, now_s(), answer))) break;
        if (answer != last_answer) std::cerr << "talus-launch: waiting to arm: " << answer << "\n";
        last_answer = answer;
        sleep_or_shutdown(std::chrono::seconds(1));
      }
      if (armed) std::cerr << "talus-launch: armed (" << answer << ")\n";
      else if (!session.latched()) problem("arming refused: " + answer);
    }
    stop = stop || !check_children();

    TerminalKeys keys;
    if (keys.active()) std::cerr << "talus-launch: keys: a arm, d disarm, r reset, e/space e-stop, q quit\n";
    const int64_t start = monotonic_ns();
    int64_t last_line = 0;
    const bool tty = isatty(STDERR_FILENO);
    while (!stop && !shutdown_requested() && (duration_s <= 0 || monotonic_ns() - start < duration_s * 1e9)) {
      view.poll(session, now_s());
      if (!check_children()) break;
      for (const auto& i : session.take_new()) {
        std::cerr << (tty ? "\r\033[K" : "") << "talus-launch: " << short_name(i.state) << ": " << short_name(i.reason)
                  << ": " << i.detail << "\ntalus-launch: output is zero; " << kHowToGoOn
                  << (keys.active() ? " (or keys r, a)" : "") << "\n";
      }
      switch (keys.poll()) {
        case 'a':
          ask(msg::OPERATOR_ARM, "talus-launch operator key");
          break;
        case 'd':
          ask(msg::OPERATOR_DISARM, "talus-launch operator key");
          break;
        case 'r':
          ask(msg::OPERATOR_RESET, "talus-launch operator key");
          break;
        case 'e':
        case ' ':
          ask(msg::OPERATOR_ESTOP, "talus-launch operator key");
          break;
        case 'q':
          stop = true;
          break;
        default:
          break;
      }
      const int64_t now = monotonic_ns();
      if (now - last_line > (tty ? 250'000'000 : 2'000'000'000)) {
        last_line = now;
        std::string line = launch::format_number("t=%6.1fs ", (now - start) * 1e-9) + short_name(session.state());
        if (session.latched()) {
          line += " | " + session.reason_text() + " | output 0 A | " + kHowToGoOn;
        } else {
          for (auto& d : view.devices()) {
            line += std::string(" | ") + lower_name(d->id) + ": " + d->tracking.window_text() +
                    launch::format_number(", %.1f ticks/s", d->loop.window_ticks_per_s()) + ", " +
                    count_text("missed", d->loop.missed_deadlines(), d->loop) + ", " +
                    count_text("missing", d->loop.missing(), d->loop) + ", " +
                    count_text("late", d->loop.answers_late(), d->loop) +
                    launch::format_number(", lat p50/p99 %.2f", d->latency_p50_ns * 1e-6) +
                    launch::format_number("/%.2f ms", d->latency_p99_ns * 1e-6) +
                    launch::format_number(", %5.2f A", d->applied_a);
          }
        }
        std::cerr << (tty ? "\r\033[K" : "") << line << (tty ? "" : "\n") << std::flush;
      }
      sleep_or_shutdown(std::chrono::milliseconds(10));
    }
    if (tty) std::cerr << "\n";

    view.poll(session, now_s());
    if (session.armed()) {
      std::string answer;
      if (!view.request(msg::OPERATOR_DISARM, "end of " + m.name, session, now_s(), answer)) {
        problem("disarm refused: " + answer);
      }
    }
    for (auto it = children.rbegin(); it != children.rend(); ++it) (*it)->stop();

    std::vector<std::string> recordings;
    for (const auto& e : fs::recursive_directory_iterator(trial)) {
      if (e.path().extension() == ".mcap") recordings.push_back(fs::absolute(e.path()).string());
    }
    HealthInputs in;
    in.session = &session;
    in.expect_tracking = m.arm;
    in.process_problems = process_problems;
    in.recorded = recording_coverage(recordings, view.devices(), in.process_problems);
    for (auto& d : view.devices()) {
      in.loops.push_back(&d->loop);
      in.tracking.push_back(&d->tracking);
      if (d->bridge_period_ns > 0) in.configured_rate_hz = 1e9 / static_cast<double>(d->bridge_period_ns);
    }
    const Verdict verdict = judge(in);

    std::cout << "\n== talus-launch summary: " << m.name << "\n"
              << "  trial folder      " << fs::absolute(trial).string() << "\n"
              << "  duration          " << launch::format_number("%.1f s", (monotonic_ns() - start) * 1e-9) << "\n";
    for (auto& d : view.devices()) {
      const LoopCounts& l = d->loop;
      std::cout << "  " << lower_name(d->id) << " loop         " << l.ticks() << " ticks, "
                << launch::format_number("%.1f ticks/s", l.ticks_per_s())
                << (in.configured_rate_hz > 0 ? launch::format_number(" (configured %.0f)", in.configured_rate_hz)
                                              : std::string(" (lockstep)"))
                << ", " << count_text("missed deadlines", l.missed_deadlines(), l) << ", "
                << count_text("missing by sequence", l.missing(), l) << ", "
                << count_text("answers late", l.answers_late(), l) << "\n";
      for (const auto& q : d->tracking.quantities()) {
        if (!q.n) continue;
        std::cout << "  " << lower_name(d->id) << " tracking     " << q.name
                  << launch::format_number(" rms %.3g ", q.rms()) << q.unit
                  << launch::format_number(", max %.3g ", q.max_abs * q.scale) << q.unit << " over " << q.n
                  << " armed samples, " << d->tracking.strides() << " strides\n";
      }
      const std::string sub = d->tracking.sublaw_text(in.configured_rate_hz > 0 ? 1.0 / in.configured_rate_hz : 0.0);
      if (!sub.empty()) std::cout << "  " << lower_name(d->id) << " sub-laws     " << sub << "\n";
      const std::string strides = d->tracking.stride_text();
      if (!strides.empty()) std::cout << "  " << lower_name(d->id) << " per stride   " << strides << "\n";
      std::cout << "  " << lower_name(d->id) << " latency      sample->command p50 "
                << launch::format_number("%.3f ms", d->latency_p50_ns * 1e-6) << ", p99 "
                << launch::format_number("%.3f ms", d->latency_p99_ns * 1e-6) << "\n";
    }
    std::cout << "  interruptions     " << session.interruptions().size() << "\n";
    int k = 0;
    for (const auto& i : session.interruptions()) std::cout << "    " << ++k << ". " << interruption_text(i) << "\n";
    std::cout << "  final state       " << short_name(session.state()) << "\n";
    for (const auto& r : recordings) {
      std::string held;  // what the file holds of each device
      for (const auto& c : in.recorded) {
        if (c.closed && c.recording == fs::path(r).filename().string()) {
          held += (held.empty() ? " (" : ", ") + c.device + " " + std::to_string(c.recorded_ticks) + " samples";
        }
      }
      std::cout << "  recording         " << r << held << (held.empty() ? "" : ")") << "\n";
    }
    for (const auto& u : view.dashboard_urls()) std::cout << "  dashboard         " << u << "\n";
    if (recordings.empty()) std::cout << "  recording         none" << (no_record ? " (--no-record)" : "") << "\n";
    for (const auto& p : verdict.problems) std::cout << "  problem           " << p << "\n";
    std::cout << "  result            " << (verdict.healthy ? "healthy" : "NOT healthy") << "\n";
    return verdict.healthy ? 0 : 1;
  });
}
