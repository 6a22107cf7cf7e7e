#pragma once
// Every limit and time the supervisor enforces, as plain structs with documented defaults and
// sources. config/safety.yaml is read into these by the process (supervisor/app); the table of
// what each limit means, which layer enforces it and how it clears is docs/safety.md.
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "talus/msg/Common.hpp"

namespace talus::safety {

constexpr double kDegToRad = M_PI / 180.0;

// Sagittal ankle range of the prototype, thesis §3.2: -25 deg ... +15 deg (dorsiflexion
// positive). The healthy reference gait spans -19.9 ... +13.7 deg (Appendix C fit, see
// talus/gait/ankle_reference.hpp), so a 1 deg warning band stays clear of normal walking.
struct AnkleAngleLimits {
  double min_rad = -25.0 * kDegToRad;
  double max_rad = 15.0 * kDegToRad;
  double warn_band_rad = 1.0 * kDegToRad;  // warning (no trip) within this band of a limit
};

// I^2 t model of the motor winding (see thermal.hpp). Defaults: maxon RE 40, 150 W, 24 V,
// order no. 148877 (thesis §3.1 and Fig. A.1; maxon catalogue 2017/18 data sheet lines 6 and 19).
struct MotorThermalParams {
  double nominal_current_a = 5.77;  // line 6: nominal (max. continuous) current
  double time_constant_s = 41.6;    // line 19: thermal time constant of the winding
  double trip_fraction = 1.0;       // trip when the load exceeds this fraction
  double rearm_fraction = 0.8;      // arm / reset only below this fraction (hysteresis)
  // Load assumed at start-up: the winding may be hot from a run before the supervisor started.
  // 1.0 = at its maximum continuous temperature (fail-safe).
  double initial_fraction = 1.0;
};

// "A reading that stops changing while the motor moves": the watched reading (spring
// potentiometer on the series-elastic device, load cell on the cable device) stays bit-identical
// for at least `window_s` while the motor encoder reports at least `min_motor_travel` of motion.
struct StuckSensorParams {
  double window_s = 0.050;
  double min_motor_travel = 0.001;  // [m] of nut travel (series-elastic) or [rad] of motor angle (cable)
};

// Limits of one kind of device.
struct DeviceLimits {
  AnkleAngleLimits ankle{};
  double ankle_velocity_max_radps = 15.0;
  double motor_current_peak_a = 6.0;     // measured |I| (instantaneous)
  MotorThermalParams thermal{};          // measured I through the I^2 t model
  double commanded_current_max_a = 5.0;  // |ActuatorCommand.motor_current_a|
  // Series-elastic device.
  double heel_lever_m = 0.086;             // z_h = -L sin(theta), thesis Appendix C line 133
  double spring_deflection_max_m = 0.042;  // 50 % of the 84 mm free length, thesis §3.1 (eq. 3.3)
  double spring_sensor_range_m = 0.025;    // |reading| at which the 50 mm potentiometer saturates
  double transmission_min_m = -0.055;      // ball-screw nut travel
  double transmission_max_m = 0.055;
  // Cable device.
  double cable_tension_max_n = 400.0;
  StuckSensorParams stuck{};
};

DeviceLimits series_elastic_defaults();
DeviceLimits cable_defaults();

// Liveness and freshness.
struct TimingLimits {
  // Latching, not reacting (the bridge's watchdog and dead-man react): above host hiccups.
  int64_t sample_stale_ns = 100'000'000;       // newest SensorSample older than this
  int64_t command_stale_ns = 100'000'000;      // newest ActuatorCommand older than this
  uint64_t command_max_age_samples = 100;      // newest command answers a sample this far behind
  int64_t heartbeat_timeout_ns = 500'000'000;  // 10 Hz heartbeats: 5 missed
  // The deadline of the 1 kHz topics (sensor samples, commands), counted here from arrival
  // gaps: a gap of g is floor(g / deadline_ns) misses, as a DDS deadline QoS would count them.
  // Not the DDS deadline QoS: re-arming Fast DDS's deadline timer on every sample cost the
  // bridge and the controller 60-70 us of CPU per tick (docs/performance.md).
  int64_t deadline_ns = 5'000'000;
  int64_t deadline_window_ns = 1'000'000'000;  // deadline misses counted over this window
  uint32_t deadline_misses_max = 100;          // more than this many in the window trips
  int64_t liveliness_hold_ns = 2'000'000'000;  // a liveliness-lost event blocks arm/reset this long
  int64_t max_request_age_ns = 2'000'000'000;  // ARM / RESET requests older than this are refused
};

struct RequiredProcess {
  msg::ProcessRole role = msg::ROLE_BRIDGE;
  std::string instance;  // Heartbeat.instance, e.g. "left"
};

struct DeviceSlot {
  bool present = false;
  msg::DeviceKind kind = msg::DEVICE_KIND_SERIES_ELASTIC;
};

struct SupervisorParams {
  std::array<DeviceSlot, 2> devices{};  // index = DeviceId (from talus.yaml)
  DeviceLimits series_elastic = series_elastic_defaults();
  DeviceLimits cable = cable_defaults();
  TimingLimits timing{};
  std::vector<RequiredProcess> required;  // must send fresh, healthy heartbeats
  uint32_t own_pid = 0;                   // to recognise another supervisor on the domain
  std::string own_host;

  const DeviceLimits& limits_for(msg::DeviceKind k) const {
    return k == msg::DEVICE_KIND_CABLE ? cable : series_elastic;
  }
};

// Throws std::invalid_argument naming the first inconsistent parameter.
void validate(const DeviceLimits& d, const std::string& where);
void validate(const SupervisorParams& p);

inline int device_index(msg::DeviceId id) { return id == msg::DEVICE_RIGHT ? 1 : 0; }

}  // namespace talus::safety
