#include "rig.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "bridge_config.hpp"
#include "bridge_tick.hpp"
#include "controller_config.hpp"
#include "device_controller.hpp"
#include "device_law.hpp"
#include "safety_config.hpp"
#include "session.hpp"
#include "talus/limits.hpp"
#include "talus/mcap/contracts.hpp"
#include "talus/mcap/sink.hpp"
#include "talus/mcap/writer.hpp"
#include "talus/safety/device_watch.hpp"
#include "talus/safety/names.hpp"
#include "talus/topics.hpp"
#include "talus/wire.hpp"

namespace talus::simrun {
namespace {

namespace fs = std::filesystem;

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The trial as talus-record writes it (same topics, omgidl schemas, CDR as on the wire),
// with simulated time as log and publish time. Written next to the target and renamed into
// place when complete: an interrupted run leaves no half file under the requested name.
class RigRecording {
 public:
  RigRecording(const std::string& path, const std::vector<std::pair<std::string, std::string>>& config_files,
               const std::map<std::string, std::string>& trial)
      : path_(path), part_(path + ".part") {
    if (path.empty()) return;
    if (fs::exists(path)) throw std::runtime_error(path + ": exists; talus-sim does not overwrite recordings");
    mcap::WriterOptions wo;
    wo.library = "talus-sim";
    writer_ = std::make_unique<mcap::McapWriter>(std::make_unique<mcap::FileSink>(part_, true), wo);
    mcap::Metadata t;
    t.name = "trial";
    for (const auto& [k, v] : trial) t.metadata[k] = v;
    t.metadata["log_time"] = "simulated time, ns since the start of the run";
    t.metadata["publish_time"] = "simulated time, ns since the start of the run";
    writer_->write_metadata(t);
    mcap::Metadata v;
    v.name = "version";
    v.metadata["release"] = mcap::contracts::software_version();
    v.metadata["commit"] = mcap::contracts::software_commit();
    v.metadata["writer"] = "talus-sim --rig";
    writer_->write_metadata(v);
    mcap::Metadata c;
    c.name = "config";
    for (const auto& [key, file] : config_files) c.metadata[key] = read_text(file);
    writer_->write_metadata(c);
  }

  template <typename T>
  int channel(const Topic<T>& topic) {
    if (!writer_) return -1;
    const std::string type = wire::type_name<T>();
    const auto* schema = mcap::contracts::find(type);
    const uint16_t sid = writer_->add_schema(type, mcap::contracts::kSchemaEncoding, schema ? schema->idl : "");
    mcap::KeyValues md;
    md["talus_qos_class"] = qos_class_name(topic.qos);
    md["topic_type"] = type;
    return writer_->add_channel(sid, topic.name, mcap::contracts::kMessageEncoding, md);
  }

  template <typename T>
  void write(int channel, uint32_t seq, uint64_t time_ns, const T& m) {
    if (channel < 0) return;
    const auto bytes = wire::serialize(m);
    writer_->write(static_cast<uint16_t>(channel), seq, time_ns, time_ns, bytes.data(), bytes.size());
  }

  void close() {
    if (!writer_) return;
    writer_->close();
    if (const auto e = writer_->error()) throw std::runtime_error(*e);
    fs::rename(part_, path_);
    writer_.reset();
  }

  ~RigRecording() {
    if (writer_) {
      writer_.reset();
      std::error_code ec;
      fs::remove(part_, ec);
    }
  }

 private:
  std::string path_, part_;
  std::unique_ptr<mcap::McapWriter> writer_;
};

// The supervisor's verdict over simulated time, from --arm-at / --disarm-at.
class ArmingSchedule {
 public:
  ArmingSchedule(const std::vector<double>& arm_s, const std::vector<double>& disarm_s) {
    for (const double t : arm_s) add(t, true, "--arm-at");
    for (const double t : disarm_s) add(t, false, "--disarm-at");
    std::sort(events_.begin(), events_.end());
    if (arm_s.empty()) events_.insert(events_.begin(), {0, true});  // armed from the start
  }
  bool armed(int64_t now_ns) const {
    bool a = false;
    for (const auto& [t, arm] : events_) {
      if (t > now_ns) break;
      a = arm;
    }
    return a;
  }

 private:
  void add(double t_s, bool arm, const char* flag) {
    if (!std::isfinite(t_s) || t_s < 0.0) throw std::runtime_error(std::string(flag) + ": needs times >= 0 s");
    events_.emplace_back(static_cast<int64_t>(std::llround(t_s * 1e9)), arm);
  }
  std::vector<std::pair<int64_t, bool>> events_;
};

std::string file_or(const std::string& explicit_file, const std::string& dir, const char* name) {
  return explicit_file.empty() ? (fs::path(dir) / name).string() : explicit_file;
}

}  // namespace

int run_rig(const RigOptions& o) {
  const auto wall0 = std::chrono::steady_clock::now();
  const std::string dir = o.config_dir.empty() ? default_config_dir() : o.config_dir;
  const std::string system_file = (fs::path(dir) / "talus.yaml").string();
  const std::string bridge_file = file_or(o.bridge_config, dir, "bridge.yaml");
  const std::string controller_file = file_or(o.controller_config, dir, "controller.yaml");
  const SystemConfig sys = load_system_config(system_file);
  bridge::BridgeConfig bc = bridge::load_bridge_config(bridge_file, sys, o.device, o.backend);
  if (bc.backend == "udp")
    throw std::runtime_error("--rig runs offline: backend udp needs a device, use sim-sea or sim-cable");
  const controller::ControllerConfig cc =
      controller::load_controller_config(controller_file, sys, o.device.empty() ? bc.device.name : o.device, o.law);
  if (cc.device.id != bc.device.id) {
    throw std::runtime_error("bridge config drives device " + bc.device.name + ", controller config " + cc.device.name);
  }

  // The same cross-file current-limit check as the processes (issue 13.5): a rig that could not
  // start over DDS does not run offline either.
  const std::string safety_file = file_or(o.safety_config, dir, "safety.yaml");
  limits::enforce_current_limits({bridge_file, controller_file, safety_file}, sys, {bc.device.kind});
  const supervisor::SafetyConfig sc = supervisor::load_safety_config(safety_file, sys);
  const ArmingSchedule schedule(o.arm_at_s, o.disarm_at_s);
  auto backend = bridge::make_backend(bc);
  // No supervisor process offline: the gate is given its verdict from the schedule (--arm-at /
  // --disarm-at; armed from the start without them), one sole supervisor and one controller
  // matched; every other check it keeps.
  bridge::GateParams gp = bc.gate;
  gp.assume_armed_for_tests = false;
  bridge::OutputGate gate(bc.device.id, gp);
  gate.on_writers(1, 1);
  controller::DeviceController law(cc, cc.law);  // enabled once armed, as talus-controller follows the verdict
  // What talus-supervisor would have tripped on, watching the run (its Monitor, safety.yaml).
  safety::DeviceWatch watch(sc.params, bc.device.id);

  const uint64_t n_ticks =
      o.ticks > 0 ? o.ticks
                  : static_cast<uint64_t>(std::llround(o.duration_s * 1e9 / static_cast<double>(bc.period_ns)));
  const int64_t period = bc.period_ns;

  RigRecording rec(o.mcap_path,
                   {{"talus.yaml", system_file}, {"bridge.yaml", bridge_file}, {"controller.yaml", controller_file}},
                   {{"trial", fs::path(o.mcap_path).stem().string()},
                    {"source", "talus-sim --rig (offline, no DDS)"},
                    {"device", bc.device.name},
                    {"backend", bc.backend},
                    {"law", controller::law_name(cc.law)},
                    {"ticks", std::to_string(n_ticks)}});
  const int ch_sample = rec.channel(topics::sensor_sample(bc.device.id));
  const int ch_command = rec.channel(topics::actuator_command(bc.device.id));
  const int ch_state = rec.channel(topics::controller_state(bc.device.id));

  FILE* csv = nullptr;
  if (!o.csv_path.empty()) {
    csv = std::fopen(o.csv_path.c_str(), "w");
    if (!csv) throw std::runtime_error("cannot open " + o.csv_path + " for writing");
    std::fputs(
        "seq,t_s,truth_heel_m,truth_transmission_m,heel_m,reference,error,current_cmd_a,applied_current_a,gate\n", csv);
  }

  msg::SensorSample s;
  msg::ActuatorCommand c;
  msg::ControllerState st;
  bridge::GateDecision last{};
  std::string end_reason;
  // The tracking error in the device's terms, as talus-launch reports it (services/launch/session.hpp):
  // heel [mm]; or ankle [deg] in perturbation, tension [N] in tensioning, sub-laws, slack.
  launch::TrackingStats tracking(static_cast<double>(period) * 1e-9);
  double max_current = 0.0;
  uint64_t done = 0, open_ticks = 0, armings = 0;
  bool was_armed = false;
  const uint64_t progress_every = std::max<uint64_t>(1, n_ticks / 10);

  for (uint64_t k = 1; k <= n_ticks; ++k) {
    // Bridge: read the device, report the previous interval's output (talus-bridge tick()).
    if (!backend->read(s)) {
      end_reason = "backend " + backend->name() + " stopped: " + backend->error();
      break;
    }
    const int64_t now = static_cast<int64_t>(k) * period;  // the gate's clock: simulated
    const bool armed = schedule.armed(now);
    armings += armed && !was_armed;
    was_armed = armed;
    gate.on_status(
        {true, armed ? msg::SAFETY_STATE_ARMED : msg::SAFETY_STATE_DISARMED, now, talus::SampleSource::Sole});
    bridge::stamp_sample(s, bc.device.id, k, last, gate, *backend, 0);
    s.publish_time_ns(s.hw_time_ns());

    // Controller: the law answers the sample (talus-controller on_sample()), enabled while armed.
    const controller::Answer a = law.answer(s, armed, st);
    controller::fill_answer(cc.device.id, s, k, law.law(), a, law.fault_reason(), s.hw_time_ns(), c, st);

    // Bridge: the answer through the OutputGate to the actuator.
    gate.on_command(bridge::command_input(c, now));
    last = gate.decide(now, k, s.hw_estop_active());
    backend->write(bridge::ActuatorFrame{last.current_a, last.gate == msg::GATE_OPEN});

    const auto t_ns = static_cast<uint64_t>(std::max<int64_t>(0, s.hw_time_ns()));
    rec.write(ch_sample, static_cast<uint32_t>(k), t_ns, s);
    rec.write(ch_command, static_cast<uint32_t>(k), t_ns, c);
    rec.write(ch_state, static_cast<uint32_t>(k), t_ns, st);
    if (csv) {
      std::fprintf(csv, "%llu,%.6f,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%d\n", static_cast<unsigned long long>(k),
                   static_cast<double>(s.hw_time_ns()) * 1e-9, s.truth().heel_position_m(),
                   s.truth().transmission_position_m(), s.heel_position_m(), st.reference(), st.error(),
                   c.motor_current_a(), last.current_a, static_cast<int>(last.gate));
    }
    watch.tick(s, c, now, armed);
    tracking.on_state(st, armed);
    max_current = std::max(max_current, std::abs(last.current_a));
    open_ticks += last.gate == msg::GATE_OPEN;
    done = k;
    if (o.progress && k % progress_every == 0) {
      std::fprintf(stderr, "[rig] %3d%%  tick %llu\n", static_cast<int>(100 * k / n_ticks),
                   static_cast<unsigned long long>(k));
    }
  }
  backend->safe_stop();
  if (csv) std::fclose(csv);
  rec.close();

  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const bool fault = law.faulted();
  const std::string& fault_reason = law.fault_reason();
  const bool ok = !fault && end_reason.empty();
  if (o.as_json) {
    nlohmann::json j{{"ok", ok},
                     {"ticks", done},
                     {"simulated_s", static_cast<double>(done) * static_cast<double>(period) * 1e-9},
                     {"wall_s", wall},
                     {"device", bc.device.name},
                     {"backend", bc.backend},
                     {"law", controller::law_name(cc.law)},
                     {"max_applied_current_a", max_current},
                     {"gate_open_ticks", open_ticks}};
    // The figures in the device's terms, each key naming its unit (TrackingStats::figures):
    // heel_error_mm / ankle_error_perturbation_deg / tension_error_tensioning_n {rms, max, samples},
    // sublaw_s, slack_*, tension_band, perturbation_peak.
    for (const auto& f : tracking.figures(static_cast<double>(period) * 1e-9)) {
      const nlohmann::json v = f.count ? nlohmann::json(static_cast<uint64_t>(f.value)) : nlohmann::json(f.value);
      const auto dot = f.key.find('.');
      if (dot == std::string::npos) j[f.key] = v;
      else j[f.key.substr(0, dot)][f.key.substr(dot + 1)] = v;
    }
    j["armings"] = armings;
    j["spring_guard_ticks"] = law.spring_guard_ticks();
    nlohmann::json trips{{"ticks", watch.ticks_tripped()}};
    if (watch.tripped()) {
      trips["first"] = {{"reason", safety::reason_name(watch.first().reason)},
                        {"t_s", static_cast<double>(watch.first().time_ns) * 1e-9},
                        {"armed", watch.first_armed()},
                        {"value", watch.first().value},
                        {"limit", watch.first().limit},
                        {"detail", watch.first().detail.data()}};
    }
    j["trips"] = trips;
    if (watch.max_ankle_armed_rad() >= watch.min_ankle_armed_rad()) {
      j["ankle_deg_while_armed"] = {{"min", watch.min_ankle_armed_rad() * 180.0 / M_PI},
                                    {"max", watch.max_ankle_armed_rad() * 180.0 / M_PI}};
    }
    if (fault) j["fault"] = fault_reason;
    if (!end_reason.empty()) j["ended"] = end_reason;
    if (!o.mcap_path.empty()) j["mcap"] = o.mcap_path;
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf("rig %s: backend %s, law %s, %llu ticks (%.3f s simulated) in %.2f s wall: %s\n",
                bc.device.name.c_str(), bc.backend.c_str(), controller::law_name(cc.law),
                static_cast<unsigned long long>(done), static_cast<double>(done) * static_cast<double>(period) * 1e-9,
                wall, ok ? "ok" : (fault ? ("law fault: " + fault_reason).c_str() : end_reason.c_str()));
    for (const auto& q : tracking.quantities()) {
      if (!q.n) continue;
      std::printf("  %s rms %.3g %s, max %.3g %s over %llu samples\n", q.name, q.rms(), q.unit, q.max_abs * q.scale,
                  q.unit, static_cast<unsigned long long>(q.n));
    }
    const std::string sub = tracking.sublaw_text(static_cast<double>(period) * 1e-9);
    if (!sub.empty()) std::printf("  sub-laws: %s\n", sub.c_str());
    const std::string strides = tracking.stride_text();
    if (!strides.empty()) std::printf("  per stride: %s\n", strides.c_str());
    std::printf("  %u strides; max applied current %.2f A; gate open %llu of %llu ticks\n", tracking.strides(),
                max_current, static_cast<unsigned long long>(open_ticks), static_cast<unsigned long long>(done));
    if (!o.arm_at_s.empty() || !o.disarm_at_s.empty())
      std::printf("  armed %llu times\n", static_cast<unsigned long long>(armings));
    if (law.spring_guard_ticks() > 0)
      std::printf("  the spring guard (controller.yaml output.spring_guard_m) held the current on %llu ticks\n",
                  static_cast<unsigned long long>(law.spring_guard_ticks()));
    if (watch.max_ankle_armed_rad() >= watch.min_ankle_armed_rad()) {
      std::printf("  ankle while armed %.2f ... %.2f deg\n", watch.min_ankle_armed_rad() * 180.0 / M_PI,
                  watch.max_ankle_armed_rad() * 180.0 / M_PI);
    }
    if (watch.tripped()) {
      std::printf(
          "  the supervisor (safety.yaml) would have tripped at t = %.3f s%s: %s: %s (limits exceeded on %llu ticks)\n",
          static_cast<double>(watch.first().time_ns) * 1e-9, watch.first_armed() ? "" : " (disarmed)",
          safety::reason_name(watch.first().reason), watch.first().detail.data(),
          static_cast<unsigned long long>(watch.ticks_tripped()));
    } else {
      std::printf("  within the supervisor's limits (safety.yaml) on every tick\n");
    }
    if (!o.mcap_path.empty()) std::printf("  recording: %s\n", o.mcap_path.c_str());
  }
  return ok ? 0 : 2;
}

}  // namespace talus::simrun
