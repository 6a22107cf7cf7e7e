#include "safety_config.hpp"

#include <filesystem>
#include <stdexcept>

#include "talus/safety/names.hpp"

namespace talus::supervisor {
namespace {
namespace fs = std::filesystem;
using config::ConfigError;
using config::ConfigNode;
using config::Range;
using safety::kDegToRad;

int64_t ms_to_ns(double ms) { return static_cast<int64_t>(ms * 1e6); }

void read_thermal(const ConfigNode& n, safety::MotorThermalParams& t) {
  t.nominal_current_a = n.required<double>("nominal_current_a", Range<double>{0.01, 100.0});
  t.time_constant_s = n.required<double>("winding_time_constant_s", Range<double>{0.1, 10000.0});
  t.trip_fraction = n.required<double>("trip_fraction", Range<double>{0.1, 4.0});
  t.rearm_fraction = n.required<double>("rearm_fraction", Range<double>{0.01, 4.0});
  if (t.rearm_fraction >= t.trip_fraction) n.fail("rearm_fraction", "must be below trip_fraction");
  t.initial_fraction = n.required<double>("initial_fraction", Range<double>{0.0, 4.0});
}

// Keys common to both device kinds.
void read_common(const ConfigNode& n, safety::DeviceLimits& d, const char* travel_unit_key) {
  d.ankle.min_rad = n.required<double>("ankle_angle_min_deg", Range<double>{-89.0, 89.0}) * kDegToRad;
  d.ankle.max_rad = n.required<double>("ankle_angle_max_deg", Range<double>{-89.0, 89.0}) * kDegToRad;
  if (d.ankle.min_rad >= d.ankle.max_rad) n.fail("ankle_angle_max_deg", "must be above ankle_angle_min_deg");
  d.ankle.warn_band_rad = n.required<double>("ankle_angle_warn_band_deg", Range<double>{0.0, 45.0}) * kDegToRad;
  if (2 * d.ankle.warn_band_rad >= d.ankle.max_rad - d.ankle.min_rad) {
    n.fail("ankle_angle_warn_band_deg", "leaves no room between the angle limits");
  }
  d.ankle_velocity_max_radps = n.required<double>("ankle_velocity_max_radps", Range<double>{0.1, 100.0});
  d.motor_current_peak_a = n.required<double>("motor_current_peak_a", Range<double>{0.01, 200.0});
  d.commanded_current_max_a = n.required<double>("commanded_current_max_a", Range<double>{0.01, 200.0});
  read_thermal(n.child("motor_thermal"), d.thermal);
  const auto stuck = n.child("stuck_sensor");
  d.stuck.window_s = stuck.required<double>("window_ms", Range<double>{1.0, 10000.0}) * 1e-3;
  d.stuck.min_motor_travel = stuck.required<double>(travel_unit_key, Range<double>{1e-6, 1000.0});
}

safety::DeviceLimits read_series_elastic(const ConfigNode& n) {
  safety::DeviceLimits d = safety::series_elastic_defaults();
  read_common(n, d, "min_motor_travel_m");
  d.heel_lever_m = n.required<double>("heel_lever_m", Range<double>{0.01, 1.0});
  d.spring_deflection_max_m = n.required<double>("spring_deflection_max_m", Range<double>{1e-4, 1.0});
  d.spring_sensor_range_m = n.required<double>("spring_sensor_range_m", Range<double>{1e-4, 1.0});
  d.transmission_min_m = n.required<double>("transmission_min_m", Range<double>{-1.0, 1.0});
  d.transmission_max_m = n.required<double>("transmission_max_m", Range<double>{-1.0, 1.0});
  if (d.transmission_min_m >= d.transmission_max_m) n.fail("transmission_max_m", "must be above transmission_min_m");
  return d;
}

safety::DeviceLimits read_cable(const ConfigNode& n) {
  safety::DeviceLimits d = safety::cable_defaults();
  read_common(n, d, "min_motor_travel_rad");
  d.cable_tension_max_n = n.required<double>("cable_tension_max_n", Range<double>{1.0, 100000.0});
  return d;
}

void read_processes(const ConfigNode& n, const SystemConfig& sys, safety::SupervisorParams& p) {
  p.timing.heartbeat_timeout_ns = ms_to_ns(n.required<double>("heartbeat_timeout_ms", Range<double>{150.0, 10000.0}));
  // Roles required once per device of the rig (talus.yaml or --rig), Heartbeat.instance = the
  // device: one safety.yaml for every rig, one device or two.
  if (n.has("required_per_device")) {
    for (const auto& role : n.required_string_list("required_per_device", 0, 2, [](const std::string& r) {
           if (r != "bridge" && r != "controller")
             throw std::invalid_argument("'" + r + "' is not one of: bridge, controller");
         })) {
      for (const auto& d : sys.devices) p.required.push_back({*safety::parse_role(role), d.name});
    }
  }
  for (const auto& r : n.child_list("required")) {
    safety::RequiredProcess rp;
    const std::string role = r.required_choice("role", {"bridge", "controller", "recorder", "dashboard"});
    rp.role = *safety::parse_role(role);
    rp.instance = r.required<std::string>("instance");
    if (rp.instance.empty() || rp.instance.size() > 32)
      r.fail("instance", "must be 1 to 32 characters (Heartbeat.instance)");
    if (rp.role == msg::ROLE_BRIDGE && !sys.device(rp.instance)) {
      r.fail("instance", "'" + rp.instance + "' is not a device of this rig (" + sys.file + ")");
    }
    for (const auto& other : p.required) {
      if (other.role == rp.role && other.instance == rp.instance)
        r.fail("instance", role + " " + rp.instance + " is listed twice");
    }
    p.required.push_back(rp);
  }
  for (const auto& d : sys.devices) {
    bool found = false;
    for (const auto& r : p.required) found |= r.role == msg::ROLE_BRIDGE && r.instance == d.name;
    if (!found) n.fail("required", "no bridge listed for device '" + d.name + "' of " + sys.file);
  }
}

void read_timing(const ConfigNode& n, safety::TimingLimits& t) {
  t.sample_stale_ns = ms_to_ns(n.required<double>("sample_stale_ms", Range<double>{1.0, 10000.0}));
  t.command_stale_ns = ms_to_ns(n.required<double>("command_stale_ms", Range<double>{1.0, 10000.0}));
  t.command_max_age_samples = n.required<unsigned long>("command_max_age_samples", Range<unsigned long>{1, 100000});
  t.deadline_ns = ms_to_ns(n.required<double>("dds_deadline_ms", Range<double>{1.0, 1000.0}));
  t.deadline_window_ns = ms_to_ns(n.required<double>("dds_deadline_window_ms", Range<double>{10.0, 60000.0}));
  t.deadline_misses_max = n.required<unsigned>("dds_deadline_misses_max", Range<unsigned>{0, 255});
  t.liveliness_hold_ns = ms_to_ns(n.required<double>("liveliness_hold_ms", Range<double>{0.0, 60000.0}));
  t.max_request_age_ns = ms_to_ns(n.required<double>("operator_request_max_age_ms", Range<double>{10.0, 60000.0}));
}

SafetyConfig read(const ConfigNode& root, const std::string& file, const SystemConfig& sys) {
  SafetyConfig c;
  c.file = file;
  c.tick_hz = root.required<double>("tick_hz", Range<double>{100.0, 2000.0});
  c.restart_delay_ns = ms_to_ns(root.required<double>("restart_after_crash_delay_ms", Range<double>{0.0, 60000.0}));
  const std::string log = root.required<std::string>("event_log");
  if (log.empty()) root.fail("event_log", "must name a file");
  fs::path lp(log);
  if (lp.is_relative()) lp = fs::absolute(fs::path(file)).parent_path() / lp;
  c.event_log = lp.lexically_normal().string();
  c.realtime = read_realtime(root.optional_child("realtime"), 70);
  auto& p = c.params;
  for (const auto& d : sys.devices) p.devices[safety::device_index(d.id)] = {true, d.kind};
  read_processes(root.child("processes"), sys, p);
  read_timing(root.child("timing"), p.timing);
  p.series_elastic = read_series_elastic(root.child("series_elastic"));
  p.cable = read_cable(root.child("cable"));
  const auto req = root.child("operator_requests");
  c.operator_origins = parse_origin_policy(
      req.required_string_list("allowed_origins", 1, 64, [](const std::string& r) { parse_origin_policy({r}); }));
  root.finish();
  try {
    safety::validate(p);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(file + ": " + e.what());
  }
  return c;
}

}  // namespace

SafetyConfig load_safety_config(const std::string& file, const SystemConfig& sys) {
  return read(ConfigNode::load_file(file), file, sys);
}

SafetyConfig load_safety_config_string(const std::string& text, const std::string& name, const SystemConfig& sys) {
  return read(ConfigNode::load_string(text, name), name, sys);
}

}  // namespace talus::supervisor
