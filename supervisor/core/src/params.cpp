#include "talus/safety/params.hpp"

#include <stdexcept>

namespace talus::safety {

DeviceLimits series_elastic_defaults() { return DeviceLimits{}; }

DeviceLimits cable_defaults() {
  DeviceLimits d;
  // The IFAC 2024 device limits "the angular position of the ankle device and current supplied
  // to the motor" without numbers; the prototype's sagittal range is used for both devices.
  // Motor: maxon EC 45 flat 70 W 24 V, no. 651615 (the sim-cable plant's motor), data sheet
  // lines 6 and 19; drive ESCON 50/5 (15 A peak), clamped at the law's 10 A (config/safety.yaml).
  d.thermal.nominal_current_a = 3.29;
  d.thermal.time_constant_s = 43.1;
  d.motor_current_peak_a = 11.0;
  d.commanded_current_max_a = 10.0;
  // 90 % of the 445 N (100 lbf) inline load cell range: above it the reading saturates.
  d.cable_tension_max_n = 400.0;
  d.stuck.min_motor_travel = 1.0;  // [rad] at the motor: ~1.7 mm of cable (12:1, 20 mm spool)
  return d;
}

namespace {
void require(bool ok, const std::string& where, const std::string& what) {
  if (!ok) throw std::invalid_argument(where + ": " + what);
}
}  // namespace

void validate(const DeviceLimits& d, const std::string& w) {
  const auto& a = d.ankle;
  require(std::isfinite(a.min_rad) && std::isfinite(a.max_rad) && a.min_rad < a.max_rad, w,
          "ankle angle min must be below max");
  require(a.min_rad > -M_PI / 2 && a.max_rad < M_PI / 2, w, "ankle angle limits must lie within (-90, 90) deg");
  require(a.warn_band_rad >= 0 && 2 * a.warn_band_rad < a.max_rad - a.min_rad, w,
          "ankle warning band must be >= 0 and leave room between the limits");
  require(d.ankle_velocity_max_radps > 0, w, "ankle velocity limit must be positive");
  require(d.motor_current_peak_a > 0, w, "motor peak current must be positive");
  require(d.thermal.nominal_current_a > 0, w, "motor nominal current must be positive");
  require(d.thermal.time_constant_s > 0, w, "winding thermal time constant must be positive");
  require(d.thermal.trip_fraction > 0, w, "thermal trip fraction must be positive");
  require(d.thermal.rearm_fraction > 0 && d.thermal.rearm_fraction < d.thermal.trip_fraction, w,
          "thermal re-arm fraction must lie in (0, trip fraction)");
  require(d.thermal.initial_fraction >= 0, w, "thermal initial fraction must be >= 0");
  require(d.commanded_current_max_a > 0, w, "commanded current limit must be positive");
  require(d.heel_lever_m > 0, w, "heel lever must be positive");
  require(d.spring_deflection_max_m > 0 && d.spring_sensor_range_m > 0, w, "spring limits must be positive");
  require(d.transmission_min_m < d.transmission_max_m, w, "transmission min must be below max");
  require(d.cable_tension_max_n > 0, w, "cable tension limit must be positive");
  require(d.stuck.window_s > 0 && d.stuck.min_motor_travel > 0, w, "stuck-sensor window and travel must be positive");
}

void validate(const SupervisorParams& p) {
  require(p.devices[0].present || p.devices[1].present, "devices", "at least one device is required");
  validate(p.series_elastic, "series_elastic");
  validate(p.cable, "cable");
  const auto& t = p.timing;
  require(t.sample_stale_ns > 0 && t.command_stale_ns > 0, "timing", "staleness limits must be positive");
  require(t.command_max_age_samples >= 1, "timing", "command_max_age_samples must be >= 1");
  require(t.heartbeat_timeout_ns > 0, "timing", "heartbeat timeout must be positive");
  require(t.deadline_ns > 0, "timing", "deadline must be positive");
  require(t.deadline_window_ns > 0, "timing", "deadline window must be positive");
  require(t.deadline_misses_max < 256, "timing", "deadline_misses_max must be < 256");
  require(t.liveliness_hold_ns >= 0 && t.max_request_age_ns > 0, "timing", "hold and request age must be positive");
  for (int i = 0; i < 2; ++i) {
    if (!p.devices[i].present) continue;
    bool bridge = false;
    for (const auto& r : p.required) {
      if (r.role == msg::ROLE_BRIDGE && r.instance == (i == 0 ? "left" : "right")) bridge = true;
    }
    require(bridge, "processes.required", std::string("no bridge listed for device ") + (i == 0 ? "left" : "right"));
  }
}

}  // namespace talus::safety
