#include "bridge_config.hpp"

#include <cmath>

#include <arpa/inet.h>

#include <filesystem>

#include <spdlog/spdlog.h>

#include "talus/cable_plant/params_fields.hpp"
#include "talus/config_fields.hpp"
#include "talus/gait/gait_clock.hpp"
#include "talus/limits.hpp"
#include "talus/process.hpp"
#include "talus/sim/sea_params_fields.hpp"
#include "talus/topics.hpp"

namespace talus::bridge {
namespace {
using config::ConfigNode;
using config::Range;

int64_t ms_to_ns(double ms) { return static_cast<int64_t>(ms * 1e6); }

// The bridge's gate; the hardware clamp is the device's drive, so it is given per device kind
// (`safety.series_elastic`, `safety.cable`; a rig may hold both) and the device's is taken.
void read_gate(const ConfigNode& n, GateParams& g, msg::DeviceKind kind) {
  g.command_watchdog_ns = ms_to_ns(n.required<double>("command_watchdog_ms", Range<double>{0.5, 1000.0}));
  g.max_command_age_samples = n.required<unsigned long>("max_command_age_samples", Range<unsigned long>{1, 100});
  g.supervisor_timeout_ns = ms_to_ns(n.required<double>("supervisor_timeout_ms", Range<double>{1.0, 5000.0}));
  for (const auto k : {msg::DEVICE_KIND_SERIES_ELASTIC, msg::DEVICE_KIND_CABLE}) {
    const ConfigNode d = n.child(limits::kind_key(k));
    const double clamp = d.required<double>("hardware_current_limit_a", Range<double>{0.01, 100.0});
    const double reject = d.required<double>("reject_above_a", Range<double>{0.01, 1000.0});
    if (reject < clamp) d.fail("reject_above_a", "must be >= hardware_current_limit_a (" + std::to_string(clamp) + ")");
    if (k == kind) {
      g.hardware_current_limit_a = clamp;
      g.reject_above_a = reject;
    }
  }
  g.assume_armed_for_tests = n.optional<bool>("assume_armed_for_tests", false);
}

void read_layers(const ConfigNode& n, sim::SeaSimParams& p) {
  auto& l = p.plant.layers;
  l.motor = n.optional<bool>("motor", l.motor);
  l.screw = n.optional<bool>("screw", l.screw);
  l.friction = n.optional<bool>("friction", l.friction);
  l.end_stops = n.optional<bool>("end_stops", l.end_stops);
  l.wearer = n.optional<bool>("wearer", l.wearer);
  p.sensors.noise = n.optional<bool>("sensor_noise", p.sensors.noise);
  p.sensors.quantization = n.optional<bool>("quantization", p.sensors.quantization);
  p.sensors.estimate_velocities = n.optional<bool>("estimate_velocities", p.sensors.estimate_velocities);
}

// A parameter file of config/ (path relative to the bridge config's folder).
std::string sibling(const ConfigNode& n, const std::string& key) {
  namespace fs = std::filesystem;
  fs::path p(n.required<std::string>(key));
  if (p.is_relative()) p = fs::path(n.file()).parent_path() / p;
  if (!fs::exists(p)) n.fail(key, "file '" + p.string() + "' does not exist");
  return p.string();
}

void read_sim_sea(const ConfigNode& n, SimSeaOptions& o) {
  const std::string preset = n.required_choice("preset", {"thesis", "realistic"});
  o.world.sim = preset == "thesis" ? sim::sea_thesis_preset() : sim::sea_realistic_preset();
  if (n.has("plant_file")) {
    // The preset's values come from the plant file: one place for every plant parameter.
    const ConfigNode file = ConfigNode::load_file(sibling(n, "plant_file"));
    const ConfigNode section = file.child(preset);
    config::load_fields(section, o.world.sim, [](auto& p, auto&& v) { sim::for_each_field(p, v); });
    file.has("thesis");
    file.has("realistic");
    file.finish();
  }
  if (auto layers = n.optional_child("layers")) read_layers(*layers, o.world.sim);
  o.world.sim.plant.internal_rate_hz =
      n.optional<double>("internal_rate_hz", o.world.sim.plant.internal_rate_hz, Range<double>{10e3, 10e6});
  o.world.sim.sensors.seed = n.optional<unsigned long>("seed", 1);
  o.world.disturbance.weight_kg = n.required<double>("subject_weight_kg", Range<double>{20.0, 200.0});
  o.world.disturbance_on = n.optional<bool>("disturbance", true);
  o.world.start_at_rest = n.optional<bool>("start_at_rest", true);
  o.world.disturbance.grf_scale = n.optional<double>("disturbance_scale", 1.0, Range<double>{0.0, 2.0});
  if (n.optional_choice("disturbance_sampling", "substep", {"substep", "tick"}) == "tick") {
    o.world.disturbance_sampling = world::SeaWorldParams::DisturbanceSampling::PerStep;
  }
  const auto strides = n.child("strides");
  const double period = strides.required<double>("period_s", Range<double>{0.5, 2.0});  // thesis uses 0.7 and 1.0 s
  const double cv = strides.optional<double>("variability_cv", 0.0, Range<double>{0.0, 0.2});
  if (cv > 0.0) {
    o.world.strides = gait::varying_strides(period, cv, strides.optional<int>("count", 200, Range<int>{1, 100000}),
                                            strides.optional<unsigned long>("seed", 1));
  } else {
    o.world.strides = gait::StrideSchedule::constant(period);
  }
  o.estop_file = n.optional<std::string>("hardware_estop_file", "");
}

void read_sim_cable(const ConfigNode& n, SimCableOptions& o) {
  const ConfigNode file = ConfigNode::load_file(sibling(n, "plant_file"));
  config::load_fields(file, o.plant, [](auto& p, auto&& v) { cable_plant::for_each_field(p, v); });
  file.finish();
  o.seed = n.optional<unsigned long>("seed", 1);
  const auto g = n.child("gait");
  o.gait.mean_stride_period_s = g.required<double>("mean_stride_period_s", Range<double>{0.5, 2.0});
  o.gait.stride_cv = g.optional<double>("stride_cv", o.gait.stride_cv, Range<double>{0.0, 0.2});
  o.estop_file = n.optional<std::string>("hardware_estop_file", "");
}

std::string read_ipv4(const ConfigNode& n, const std::string& key) {
  auto text = n.required<std::string>(key);
  in_addr a{};
  if (::inet_pton(AF_INET, text.c_str(), &a) != 1) {
    n.fail(key, "'" + text + "' is not an IPv4 address (dotted quad such as 192.168.1.10)");
  }
  return text;
}

void read_udp(const ConfigNode& n, BridgeConfig& c) {
  UdpOptions& u = c.udp;
  u.bind_address = read_ipv4(n, "bind_address");
  u.bind_port = static_cast<uint16_t>(n.required<int>("bind_port", Range<int>{1, 65535}));
  u.device_address = read_ipv4(n, "device_address");
  u.device_port = static_cast<uint16_t>(n.required<int>("device_port", Range<int>{1, 65535}));
  if (u.device_address == u.bind_address && u.device_port == u.bind_port) {
    n.fail("device_port", "equals bind_port on the same address: the bridge would send its commands to itself");
  }
  const double timeout_ms = n.required<double>("device_timeout_ms", Range<double>{1.0, 10000.0});
  if (timeout_ms * 1e6 < 2.0 * c.period_ns) {
    n.fail("device_timeout_ms", "must be at least two ticks (" + std::to_string(2.0 * c.period_ns / 1e6) + " ms)");
  }
  u.device_timeout_ns = ms_to_ns(timeout_ms);
  u.receive_buffer_bytes = 1024 * n.optional<int>("receive_buffer_kb", 1024, Range<int>{64, 65536});
  u.device_kind = c.device.kind;
  u.should_stop = [] { return shutdown_requested(); };
}

void read_replay(const ConfigNode& n, BridgeConfig& c) {
  namespace fs = std::filesystem;
  ReplayOptions& r = c.replay;
  r.file = n.required<std::string>("file");
  r.loop = n.optional<bool>("loop", false);
  r.period_ns = c.period_ns;
  r.device_kind = c.device.kind;
  r.topic = topics::sensor_sample(c.device.id).name;
  if (c.backend != "replay") return;
  if (r.file.empty()) n.fail("file", "backend replay needs a recording (.csv or .mcap)");
  fs::path p(r.file);
  if (p.is_relative()) p = fs::path(n.file()).parent_path() / p;  // as plant_file: relative to this file
  if (!fs::is_regular_file(p)) n.fail("file", "recording '" + p.string() + "' does not exist");
  if (p.extension() != ".csv" && p.extension() != ".mcap") {
    n.fail("file", "'" + p.string() + "': format unknown from its extension (.csv or .mcap)");
  }
  r.file = p.string();
}

}  // namespace

BridgeConfig load_bridge_config(const std::string& file, const SystemConfig& sys, const std::string& device_override,
                                const std::string& backend_override) {
  bool kind_overridden = false;
  const ConfigNode root = ConfigNode::load_file(file);
  BridgeConfig c;
  c.file = file;
  c.device = resolve_device(root, sys, device_override);
  c.backend = root.required_choice("backend", {"simulated", "sim-sea", "sim-cable", "replay", "udp"});
  if (!backend_override.empty()) c.backend = backend_override;
  // `talus-bridge --backend sim-cable` on a rig whose configured device is series-elastic:
  // take the rig's cable device if it has one, else run this device as the simulated kind and
  // say so (a supervisor started on the same talus.yaml refuses to arm a kind mismatch).
  const auto wanted = c.backend == "sim-cable" ? msg::DEVICE_KIND_CABLE
                      : c.backend == "sim-sea" ? msg::DEVICE_KIND_SERIES_ELASTIC
                                               : c.device.kind;
  if (!backend_override.empty() && device_override.empty() && wanted != c.device.kind) {
    const DeviceConfig* other = nullptr;
    for (const auto& dc : sys.devices) {
      if (dc.kind == wanted) other = &dc;
    }
    if (other) {
      c.device = *other;
    } else {
      c.device.kind = wanted;
      kind_overridden = true;
    }
  }
  // `simulated`: the simulator of the device's kind (talus.yaml or the rig), so one bridge.yaml
  // serves every rig, a mixed bilateral one included.
  if (c.backend == "simulated") c.backend = c.device.kind == msg::DEVICE_KIND_CABLE ? "sim-cable" : "sim-sea";
  const double rate = root.required<double>("rate_hz", Range<double>{10.0, 10000.0});
  c.period_ns = static_cast<int64_t>(1e9 / rate);
  const auto mode = root.child("mode");
  c.lockstep = mode.required_choice("timing", {"realtime", "lockstep"}) == "lockstep";
  c.lockstep_timeout_ns = ms_to_ns(mode.optional<double>("lockstep_timeout_ms", 1000.0, Range<double>{1.0, 60000.0}));
  c.lockstep_wait_supervisor = mode.optional<bool>("lockstep_wait_supervisor", true);
  c.lockstep_resend_ns = ms_to_ns(mode.optional<double>("lockstep_resend_ms", 20.0, Range<double>{1.0, 60000.0}));
  c.command_wait_ns = ms_to_ns(mode.optional<double>("command_wait_ms", 0.5, Range<double>{0.0, 1000.0 / rate}));
  c.max_catch_up_ticks = static_cast<int64_t>(std::llround(
      mode.optional<double>("catch_up_ms", 50.0, Range<double>{0.0, 1000.0}) * 1e6 / static_cast<double>(c.period_ns)));
  c.realtime = read_realtime(root.optional_child("realtime"), 80);
  {
    const ConfigNode safety = root.child("safety");
    c.duplicate_check_ns = ms_to_ns(safety.optional<double>("duplicate_check_ms", 1000.0, Range<double>{0.0, 10000.0}));
    read_gate(safety, c.gate, c.device.kind);
  }
  c.sim_sea.period_s = 1.0 / rate;
  if (auto s = root.optional_child("sim_sea")) read_sim_sea(*s, c.sim_sea);
  else if (c.backend == "sim-sea") root.fail("", "missing required key 'sim_sea' for backend sim-sea");
  if (auto s = root.optional_child("sim_cable")) read_sim_cable(*s, c.sim_cable);
  else if (c.backend == "sim-cable") root.fail("", "missing required key 'sim_cable' for backend sim-cable");
  if (auto s = root.optional_child("udp")) read_udp(*s, c);
  else if (c.backend == "udp") root.fail("", "missing required key 'udp' for backend udp");
  if (auto s = root.optional_child("replay")) read_replay(*s, c);
  else if (c.backend == "replay") root.fail("", "missing required key 'replay' for backend replay");
  root.finish();
  if (kind_overridden) {
    spdlog::warn("device {} is configured as {} in {}; simulating it as {} because --backend {} was asked for",
                 c.device.name, c.device.kind == msg::DEVICE_KIND_CABLE ? "series_elastic" : "cable", sys.file,
                 c.device.kind == msg::DEVICE_KIND_CABLE ? "cable" : "series_elastic", c.backend);
  }
  return c;
}

std::unique_ptr<Backend> make_backend(const BridgeConfig& cfg) {
  const bool cable_device = cfg.device.kind == msg::DEVICE_KIND_CABLE;
  if ((cfg.backend == "sim-sea" && cable_device) || (cfg.backend == "sim-cable" && !cable_device)) {
    throw config::ConfigError(cfg.file + ": backend '" + cfg.backend + "' simulates a " +
                              (cable_device ? "series-elastic" : "cable") + " orthosis, but device '" +
                              cfg.device.name + "' is configured as a " + (cable_device ? "cable" : "series_elastic") +
                              " device in talus.yaml");
  }
  if (cfg.backend == "sim-sea") return std::make_unique<SimSeaBackend>(cfg.sim_sea);
  if (cfg.backend == "sim-cable") return std::make_unique<SimCableBackend>(cfg.sim_cable);
  if (cfg.backend == "udp") return std::make_unique<UdpBackend>(cfg.udp);
  if (cfg.backend == "replay") return std::make_unique<ReplayBackend>(cfg.replay);
  throw config::ConfigError(cfg.file + ": backend '" + cfg.backend + "' is not available in this build yet");
}

}  // namespace talus::bridge
