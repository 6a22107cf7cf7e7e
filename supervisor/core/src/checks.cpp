#include "talus/safety/checks.hpp"

#include <cmath>

#include "talus/safety/names.hpp"

namespace talus::safety {
namespace {

struct SampleField {
  const char* name;
  double (*get)(const msg::SensorSample&);
};
// The field tables stay aligned as written.
// clang-format off
#define TALUS_FIELD(n) SampleField{#n, [](const msg::SensorSample& s) { return s.n(); }}
constexpr SampleField kSampleFields[] = {
    TALUS_FIELD(transmission_position_m), TALUS_FIELD(transmission_velocity_mps), TALUS_FIELD(heel_position_m),
    TALUS_FIELD(heel_velocity_mps),       TALUS_FIELD(spring_deflection_m),       TALUS_FIELD(motor_current_a),
    TALUS_FIELD(arch_fsr_v),              TALUS_FIELD(ankle_angle_rad),           TALUS_FIELD(ankle_velocity_radps),
    TALUS_FIELD(motor_angle_rad),         TALUS_FIELD(motor_velocity_radps),      TALUS_FIELD(cable_tension_n),
    TALUS_FIELD(heel_fsr_v),              TALUS_FIELD(toe_fsr_v),                 TALUS_FIELD(applied_current_a),
};
#undef TALUS_FIELD
#define TALUS_TRUTH(n) SampleField{"truth." #n, [](const msg::SensorSample& s) { return s.truth().n(); }}
constexpr SampleField kTruthFields[] = {
    TALUS_TRUTH(heel_position_m), TALUS_TRUTH(heel_velocity_mps), TALUS_TRUTH(transmission_position_m),
    TALUS_TRUTH(ankle_angle_rad), TALUS_TRUTH(cable_tension_n),   TALUS_TRUTH(disturbance_n),
    TALUS_TRUTH(gait_phase),      TALUS_TRUTH(stride_period_s),
};
#undef TALUS_TRUTH
// clang-format on

const SampleField* first_non_finite(const msg::SensorSample& s) {
  for (const auto& f : kSampleFields) {
    if (!std::isfinite(f.get(s))) return &f;
  }
  if (s.truth().present()) {
    for (const auto& f : kTruthFields) {
      if (!std::isfinite(f.get(s))) return &f;
    }
  }
  return nullptr;
}

// The channels a device's limits are computed from.
const char* first_invalid_channel(const msg::SensorSample& s, msg::DeviceKind kind) {
  const auto& v = s.valid();
  if (!v.motor_current()) return "motor_current";
  if (kind == msg::DEVICE_KIND_SERIES_ELASTIC) {
    if (!v.transmission()) return "transmission";
    if (!v.spring()) return "spring";
  } else {
    if (!v.ankle()) return "ankle";
    if (!v.motor_angle()) return "motor_angle";
    if (!v.cable_tension()) return "cable_tension";
  }
  return nullptr;
}

const char* kind_name(msg::DeviceKind k) { return k == msg::DEVICE_KIND_CABLE ? "cable" : "series_elastic"; }

}  // namespace

void check_hardware_estop(const msg::SensorSample& s, const CheckSite& at, ConditionList& out) {
  if (s.hw_estop_active()) {
    out.add(make_trip(msg::TRIP_HARDWARE_ESTOP, at.device, 1.0, 0.0, at.real_ns, at.seq, "hardware e-stop active on %s",
                      at.label));
  }
}

bool check_sample_valid(const msg::SensorSample& s, msg::DeviceId device, msg::DeviceKind kind, const CheckSite& at,
                        ConditionList& out) {
  if (const SampleField* f = first_non_finite(s)) {
    out.add(make_trip(msg::TRIP_NON_FINITE, at.device, f->get(s), 0.0, at.real_ns, at.seq,
                      "sample %s: %s is not finite", at.label, f->name));
    return false;
  }
  if (s.device_id() != device || s.device_kind() != kind) {
    out.add(make_trip(msg::TRIP_NON_FINITE, at.device, 0.0, 0.0, at.real_ns, at.seq,
                      "sample invalid: %s/%s on the %s topic (configured %s)", device_label(s.device_id()),
                      kind_name(s.device_kind()), at.label, kind_name(kind)));
    return false;
  }
  if (const char* ch = first_invalid_channel(s, kind)) {
    out.add(make_trip(msg::TRIP_NON_FINITE, at.device, 0.0, 0.0, at.real_ns, at.seq,
                      "sample invalid: %s channel of %s not valid", ch, at.label));
    return false;
  }
  return true;
}

void check_sample_age(bool have, int64_t age_ns, const TimingLimits& T, const CheckSite& at, ConditionList& out) {
  if (!have) {
    out.add(make_trip(msg::TRIP_SAMPLE_STALE, at.device, 0.0, seconds_of(T.sample_stale_ns), at.real_ns, at.seq,
                      "no sensor sample from %s yet", at.label));
  } else if (age_ns > T.sample_stale_ns) {
    out.add(make_trip(msg::TRIP_SAMPLE_STALE, at.device, seconds_of(age_ns), seconds_of(T.sample_stale_ns), at.real_ns,
                      at.seq, "newest sample of %s is %.0f ms old (limit %.0f ms)", at.label, age_ns * 1e-6,
                      T.sample_stale_ns * 1e-6));
  }
}

void check_ankle_angle(double theta, const AnkleAngleLimits& a, const CheckSite& at, ConditionList& out,
                       ConditionList& warnings) {
  if (theta < a.min_rad || theta > a.max_rad) {
    const double lim = theta < a.min_rad ? a.min_rad : a.max_rad;
    out.add(make_trip(msg::TRIP_ANKLE_ANGLE, at.device, theta, lim, at.real_ns, at.seq,
                      "ankle angle %.1f deg %s %.1f deg (%s)", theta * kRadToDeg, theta < lim ? "<" : ">",
                      lim * kRadToDeg, at.label));
  } else if (theta < a.min_rad + a.warn_band_rad || theta > a.max_rad - a.warn_band_rad) {
    const double lim = theta < 0 ? a.min_rad : a.max_rad;
    warnings.add(make_trip(msg::TRIP_ANKLE_ANGLE, at.device, theta, lim, at.real_ns, at.seq,
                           "ankle angle %.1f deg within %.1f deg of the %.1f deg limit (%s)", theta * kRadToDeg,
                           a.warn_band_rad * kRadToDeg, lim * kRadToDeg, at.label));
  }
}

void check_ankle_velocity(double omega, double max_radps, const CheckSite& at, ConditionList& out) {
  if (std::fabs(omega) > max_radps) {
    out.add(make_trip(msg::TRIP_ANKLE_VELOCITY, at.device, omega, std::copysign(max_radps, omega), at.real_ns, at.seq,
                      "ankle velocity %.2f rad/s beyond +-%.2f rad/s (%s)", omega, max_radps, at.label));
  }
}

void check_spring_deflection(double xs, const DeviceLimits& L, const CheckSite& at, ConditionList& out) {
  if (std::fabs(xs) > L.spring_deflection_max_m) {
    out.add(make_trip(msg::TRIP_SPRING_DEFLECTION, at.device, xs, std::copysign(L.spring_deflection_max_m, xs),
                      at.real_ns, at.seq, "spring deflection %.1f mm beyond +-%.1f mm (%s)", xs * 1e3,
                      L.spring_deflection_max_m * 1e3, at.label));
  } else if (std::fabs(xs) >= L.spring_sensor_range_m) {
    out.add(make_trip(msg::TRIP_SPRING_DEFLECTION, at.device, xs, std::copysign(L.spring_sensor_range_m, xs),
                      at.real_ns, at.seq, "spring potentiometer saturated at %.1f mm: deflection unknown (%s)",
                      xs * 1e3, at.label));
  }
}

void check_transmission_travel(double x1, const DeviceLimits& L, const CheckSite& at, ConditionList& out) {
  if (x1 < L.transmission_min_m || x1 > L.transmission_max_m) {
    const double lim = x1 < L.transmission_min_m ? L.transmission_min_m : L.transmission_max_m;
    out.add(make_trip(msg::TRIP_TRANSMISSION_TRAVEL, at.device, x1, lim, at.real_ns, at.seq,
                      "ball-screw nut at %.1f mm outside [%.1f, %.1f] mm (%s)", x1 * 1e3, L.transmission_min_m * 1e3,
                      L.transmission_max_m * 1e3, at.label));
  }
}

void check_cable_tension(double tension, const DeviceLimits& L, const CheckSite& at, ConditionList& out) {
  if (std::fabs(tension) > L.cable_tension_max_n) {
    out.add(make_trip(msg::TRIP_CABLE_TENSION, at.device, tension, L.cable_tension_max_n, at.real_ns, at.seq,
                      "cable tension %.0f N beyond %.0f N (%s)", tension, L.cable_tension_max_n, at.label));
  }
}

void check_motor_current_peak(double i, const DeviceLimits& L, const CheckSite& at, ConditionList& out) {
  if (std::fabs(i) > L.motor_current_peak_a) {
    out.add(make_trip(msg::TRIP_MOTOR_CURRENT_PEAK, at.device, i, std::copysign(L.motor_current_peak_a, i), at.real_ns,
                      at.seq, "motor current %.2f A beyond +-%.2f A (%s)", i, L.motor_current_peak_a, at.label));
  }
}

void check_winding_thermal(const WindingThermalModel& th, const CheckSite& at, ConditionList& out) {
  if (th.over_limit()) {
    out.add(make_trip(msg::TRIP_MOTOR_CURRENT_THERMAL, at.device, th.equivalent_current_a(), th.continuous_limit_a(),
                      at.real_ns, at.seq, "winding I2t: %.2f A equivalent > %.2f A continuous (%s)",
                      th.equivalent_current_a(), th.continuous_limit_a(), at.label));
  }
}

void check_stuck_sensor(bool stuck, double unchanged_for_s, double travel, msg::DeviceKind kind,
                        const StuckSensorParams& p, const CheckSite& at, ConditionList& out) {
  if (!stuck) return;
  const bool sea = kind == msg::DEVICE_KIND_SERIES_ELASTIC;
  out.add(make_trip(msg::TRIP_STUCK_SENSOR, at.device, unchanged_for_s, p.window_s, at.real_ns, at.seq,
                    "%s reading unchanged for %.0f ms while the motor moved %.3g %s (%s)",
                    sea ? "spring potentiometer" : "load cell", unchanged_for_s * 1e3, travel, sea ? "m" : "rad",
                    at.label));
}

void check_command(const msg::ActuatorCommand& c, const DeviceLimits& L, const CheckSite& at, ConditionList& out) {
  const double fields[] = {c.motor_current_a(), c.force_n(), c.torque_nm()};
  const char* names[] = {"motor_current_a", "force_n", "torque_nm"};
  bool finite = true;
  for (int k = 0; k < 3 && finite; ++k) {
    if (!std::isfinite(fields[k])) {
      out.add(make_trip(msg::TRIP_NON_FINITE, at.device, fields[k], 0.0, at.real_ns, at.seq,
                        "command %s: %s is not finite", at.label, names[k]));
      finite = false;
    }
  }
  if (finite && c.device_id() != at.device) {
    out.add(make_trip(msg::TRIP_NON_FINITE, at.device, 0.0, 0.0, at.real_ns, at.seq,
                      "command invalid: for %s on the %s topic", device_label(c.device_id()), at.label));
  }
  if (finite && std::fabs(c.motor_current_a()) > L.commanded_current_max_a) {
    out.add(make_trip(msg::TRIP_COMMANDED_CURRENT, at.device, c.motor_current_a(),
                      std::copysign(L.commanded_current_max_a, c.motor_current_a()), at.real_ns, at.seq,
                      "commanded current %.2f A beyond +-%.2f A (%s)", c.motor_current_a(), L.commanded_current_max_a,
                      at.label));
  }
  if (c.mode() == msg::MODE_FAULT) {
    out.add(make_trip(msg::TRIP_CONTROLLER_FAULT, at.device, 1.0, 0.0, at.real_ns, at.seq,
                      "controller reports MODE_FAULT (%s)", at.label));
  }
}

void check_command_age(bool have, int64_t age_ns, uint64_t seq, bool have_sample, uint64_t newest,
                       const TimingLimits& T, const CheckSite& at, ConditionList& out) {
  if (!have) {
    out.add(make_trip(msg::TRIP_COMMAND_STALE, at.device, 0.0, seconds_of(T.command_stale_ns), at.real_ns, 0,
                      "no actuator command for %s yet", at.label));
  } else if (age_ns > T.command_stale_ns) {
    out.add(make_trip(msg::TRIP_COMMAND_STALE, at.device, seconds_of(age_ns), seconds_of(T.command_stale_ns),
                      at.real_ns, seq, "newest command for %s is %.0f ms old (limit %.0f ms)", at.label, age_ns * 1e-6,
                      T.command_stale_ns * 1e-6));
  } else if (have_sample && newest > seq + T.command_max_age_samples) {
    out.add(make_trip(msg::TRIP_COMMAND_STALE, at.device, static_cast<double>(newest - seq),
                      static_cast<double>(T.command_max_age_samples), at.real_ns, newest,
                      "newest command answers sample %llu, %llu behind (%s)", static_cast<unsigned long long>(seq),
                      static_cast<unsigned long long>(newest - seq), at.label));
  }
}

void check_deadline_misses(uint32_t sm, uint32_t cm, bool bridge_lockstep, const TimingLimits& T, const CheckSite& at,
                           ConditionList& out) {
  if (bridge_lockstep || (sm <= T.deadline_misses_max && cm <= T.deadline_misses_max)) return;
  const bool samples = sm > T.deadline_misses_max;
  out.add(make_trip(msg::TRIP_DEADLINE_MISSED, at.device, samples ? sm : cm, T.deadline_misses_max, at.real_ns, at.seq,
                    "%u DDS deadline misses on %s/%s in %.1f s (limit %u)", samples ? sm : cm, at.label,
                    samples ? "sensor_sample" : "actuator_command", seconds_of(T.deadline_window_ns),
                    T.deadline_misses_max));
}

void check_duplicate_publishers(int32_t sample_writers, int32_t command_writers, const CheckSite& at,
                                ConditionList& out) {
  // Two bridges or two controllers for one device interleave their samples or commands: no
  // verdict on either stream means anything. A killed process stays matched until its DDS
  // lease ends (3 s), so a quick restart shows here briefly too.
  if (sample_writers > 1) {
    out.add(make_trip(msg::TRIP_DUPLICATE_PUBLISHER, at.device, sample_writers, 1.0, at.real_ns, at.seq,
                      "%d publishers of %s sensor samples: a second bridge for %s (or a killed one's lease)",
                      static_cast<int>(sample_writers), at.label, at.label));
  }
  if (command_writers > 1) {
    out.add(make_trip(msg::TRIP_DUPLICATE_PUBLISHER, at.device, command_writers, 1.0, at.real_ns, at.seq,
                      "%d publishers of %s commands: a second controller for %s (or a killed one's lease)",
                      static_cast<int>(command_writers), at.label, at.label));
  }
}

}  // namespace talus::safety
