#include "talus/safety/monitor.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>

#include "talus/safety/ankle.hpp"
#include "talus/safety/names.hpp"
#include "talus/safety/policy.hpp"

namespace talus::safety {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;
double s_of(int64_t ns) { return static_cast<double>(ns) * 1e-9; }

struct SampleField {
  const char* name;
  double (*get)(const msg::SensorSample&);
};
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

// Insertion sort by rank (stable, in place).
void sort_by_rank(ConditionList& list) {
  for (std::size_t i = 1; i < list.size(); ++i) {
    for (std::size_t j = i; j > 0 && reason_rank(list[j - 1].reason) > reason_rank(list[j].reason); --j) {
      std::swap(list[j - 1], list[j]);
    }
  }
}

}  // namespace

void PrearmReport::fail(const char* fmt, ...) {
  if (!ok && first_failure[0] != '\0') return;  // keep the first (highest-ranked) failure
  ok = false;
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(first_failure.data(), first_failure.size(), fmt, ap);
  va_end(ap);
}

// ---------------------------------------------------------------- EventWindow

void EventWindow::update(uint64_t total, int64_t now_ns) {
  if (!baseline_ || total < last_total_) {
    baseline_ = true;
    last_total_ = total;
    return;
  }
  uint64_t n = total - last_total_;
  last_total_ = total;
  if (n == 0) return;
  last_event_ns_ = now_ns;
  n = std::min<uint64_t>(n, times_.size());
  for (uint64_t i = 0; i < n; ++i) {
    times_[head_] = now_ns;
    head_ = (head_ + 1) % times_.size();
    count_ = std::min(count_ + 1, times_.size());
  }
}

uint32_t EventWindow::count_within(int64_t now_ns, int64_t window_ns) const {
  uint32_t n = 0;
  for (std::size_t i = 0; i < count_; ++i) {
    const std::size_t idx = (head_ + times_.size() - 1 - i) % times_.size();
    if (now_ns - times_[idx] > window_ns) break;
    ++n;
  }
  return n;
}

// ---------------------------------------------------------------- StuckDetector

void StuckDetector::update(double watched, double mover, int64_t hw_ns, const StuckSensorParams& p) {
  // Bit-identical comparison on purpose: a live analogue channel flickers in its last bit.
  const bool same = have_ && std::memcmp(&watched, &watched_, sizeof(double)) == 0 && hw_ns >= changed_hw_ns_;
  if (!same) {
    have_ = true;
    watched_ = watched;
    mover_at_change_ = mover;
    changed_hw_ns_ = hw_ns;
    stuck_ = false;
    unchanged_s_ = 0.0;
    travel_ = 0.0;
    return;
  }
  unchanged_s_ = s_of(hw_ns - changed_hw_ns_);
  travel_ = std::fabs(mover - mover_at_change_);
  stuck_ = unchanged_s_ >= p.window_s && travel_ >= p.min_motor_travel;
}

// ---------------------------------------------------------------- Monitor

Monitor::Monitor(const SupervisorParams& p) : p_(p) {
  validate(p_);
  for (int i = 0; i < 2; ++i) {
    auto& t = dev_[i];
    t.configured = p_.devices[i].present;
    t.id = i == 0 ? msg::DEVICE_LEFT : msg::DEVICE_RIGHT;
    t.kind = p_.devices[i].kind;
    t.lim = &p_.limits_for(t.kind);
    t.thermal = WindingThermalModel(t.lim->thermal);
  }
  procs_.reserve(p_.required.size());
  for (const auto& r : p_.required) {
    ProcessTrack pt;
    pt.req = r;
    pt.device = r.instance == "right" ? msg::DEVICE_RIGHT : msg::DEVICE_LEFT;
    procs_.push_back(pt);
  }
}

void Monitor::on_sample(msg::DeviceId device, const msg::SensorSample& s, int64_t now_ns) {
  auto& t = dev_[device_index(device)];
  if (!t.configured) return;
  // Thermal model over device time; a restarted bridge (time going back) or a gap adds nothing.
  if (t.have_sample) {
    const int64_t dt = s.hw_time_ns() - t.last_hw_ns;
    if (dt > 0) t.thermal.step(s.motor_current_a(), std::min(s_of(dt), 0.1));
  }
  t.last_hw_ns = s.hw_time_ns();
  if (t.kind == msg::DEVICE_KIND_SERIES_ELASTIC) {
    t.stuck.update(s.spring_deflection_m(), s.transmission_position_m(), s.hw_time_ns(), t.lim->stuck);
  } else {
    t.stuck.update(s.cable_tension_n(), s.motor_angle_rad(), s.hw_time_ns(), t.lim->stuck);
  }
  t.sample = s;
  t.sample_rx_ns = now_ns;
  t.have_sample = true;
}

void Monitor::on_command(msg::DeviceId device, const msg::ActuatorCommand& c, int64_t now_ns) {
  auto& t = dev_[device_index(device)];
  if (!t.configured) return;
  t.command = c;
  t.command_rx_ns = now_ns;
  t.have_command = true;
}

void Monitor::on_heartbeat(const HeartbeatInput& hb, int64_t now_ns) {
  if (hb.role == msg::ROLE_SUPERVISOR) {
    if (hb.pid != p_.own_pid || p_.own_host != hb.host) {
      other_supervisor_ = true;
      other_supervisor_rx_ns_ = now_ns;
      other_supervisor_pid_ = hb.pid;
      std::snprintf(other_supervisor_host_.data(), other_supervisor_host_.size(), "%s", hb.host);
    }
    return;
  }
  if (hb.role == msg::ROLE_BRIDGE) {
    for (auto& t : dev_) {
      if (t.configured && std::strcmp(device_label(t.id), hb.instance) == 0) t.bridge_lockstep = hb.loop_period_ns == 0;
    }
  }
  for (auto& pt : procs_) {
    if (pt.req.role != hb.role || pt.req.instance != hb.instance) continue;
    pt.seen = true;
    pt.last_rx_ns = now_ns;
    pt.healthy = hb.healthy;
    std::snprintf(pt.status_text.data(), pt.status_text.size(), "%s", hb.status_text);
  }
}

void Monitor::on_dds(const DdsCounters& c, int64_t now_ns) {
  liveliness_.update(c.heartbeat_liveliness_lost, now_ns);
  for (int i = 0; i < 2; ++i) {
    dev_[i].sample_deadlines.update(c.sample_deadline_missed[i], now_ns);
    dev_[i].command_deadlines.update(c.command_deadline_missed[i], now_ns);
    dev_[i].sample_writers = c.sample_writers[i];
    dev_[i].command_writers = c.command_writers[i];
  }
  foreign_status_writers_ = c.foreign_status_writers;
}

void Monitor::on_log_result(bool ok, const char* what, int64_t now_ns) {
  if (ok) {
    log_failed_ = false;
    return;
  }
  log_failed_ = true;
  log_failed_ns_ = now_ns;
  std::snprintf(log_error_.data(), log_error_.size(), "%s", what);
}

bool Monitor::sample_fresh(const DeviceTrack& t, int64_t now_ns) const {
  return t.have_sample && now_ns - t.sample_rx_ns <= p_.timing.sample_stale_ns;
}

double Monitor::ankle_angle_rad(msg::DeviceId d) const {
  const auto& t = dev_[device_index(d)];
  if (t.kind == msg::DEVICE_KIND_SERIES_ELASTIC) {
    return ankle_angle_from_heel_position_rad(t.sample.heel_position_m(), t.lim->heel_lever_m);
  }
  return t.sample.ankle_angle_rad();
}

void Monitor::evaluate_device(const DeviceTrack& t, int64_t now_ns, int64_t real_ns, ConditionList& out,
                              ConditionList& warnings) const {
  const auto& L = *t.lim;
  const auto& T = p_.timing;
  const char* dn = device_label(t.id);
  if (!t.have_sample) {
    out.add(make_trip(msg::TRIP_SAMPLE_STALE, t.id, 0.0, s_of(T.sample_stale_ns), real_ns, 0,
                      "no sensor sample from %s yet", dn));
  } else {
    const auto& s = t.sample;
    const uint64_t seq = s.sequence_number();
    if (s.hw_estop_active()) {
      out.add(make_trip(msg::TRIP_HARDWARE_ESTOP, t.id, 1.0, 0.0, real_ns, seq, "hardware e-stop active on %s", dn));
    }
    bool usable = true;
    if (const SampleField* f = first_non_finite(s)) {
      out.add(make_trip(msg::TRIP_NON_FINITE, t.id, f->get(s), 0.0, real_ns, seq, "sample %s: %s is not finite", dn,
                        f->name));
      usable = false;
    } else if (s.device_id() != t.id || s.device_kind() != t.kind) {
      out.add(make_trip(msg::TRIP_NON_FINITE, t.id, 0.0, 0.0, real_ns, seq,
                        "sample invalid: %s/%s on the %s topic (configured %s)", device_label(s.device_id()),
                        kind_name(s.device_kind()), dn, kind_name(t.kind)));
      usable = false;
    } else if (const char* ch = first_invalid_channel(s, t.kind)) {
      out.add(make_trip(msg::TRIP_NON_FINITE, t.id, 0.0, 0.0, real_ns, seq, "sample invalid: %s channel of %s not valid",
                        ch, dn));
      usable = false;
    }
    const int64_t age = now_ns - t.sample_rx_ns;
    if (age > T.sample_stale_ns) {
      out.add(make_trip(msg::TRIP_SAMPLE_STALE, t.id, s_of(age), s_of(T.sample_stale_ns), real_ns, seq,
                        "newest sample of %s is %.0f ms old (limit %.0f ms)", dn, age * 1e-6, T.sample_stale_ns * 1e-6));
    }
    if (usable) {
      const bool sea = t.kind == msg::DEVICE_KIND_SERIES_ELASTIC;
      const double theta = sea ? ankle_angle_from_heel_position_rad(s.heel_position_m(), L.heel_lever_m)
                               : s.ankle_angle_rad();
      const double omega = sea ? ankle_velocity_from_heel_velocity_radps(s.heel_position_m(), s.heel_velocity_mps(),
                                                                          L.heel_lever_m)
                               : s.ankle_velocity_radps();
      if (theta < L.ankle.min_rad || theta > L.ankle.max_rad) {
        const double lim = theta < L.ankle.min_rad ? L.ankle.min_rad : L.ankle.max_rad;
        out.add(make_trip(msg::TRIP_ANKLE_ANGLE, t.id, theta, lim, real_ns, seq, "ankle angle %.1f deg %s %.1f deg (%s)",
                          theta * kRadToDeg, theta < lim ? "<" : ">", lim * kRadToDeg, dn));
      } else if (theta < L.ankle.min_rad + L.ankle.warn_band_rad || theta > L.ankle.max_rad - L.ankle.warn_band_rad) {
        const double lim = theta < 0 ? L.ankle.min_rad : L.ankle.max_rad;
        warnings.add(make_trip(msg::TRIP_ANKLE_ANGLE, t.id, theta, lim, real_ns, seq,
                               "ankle angle %.1f deg within %.1f deg of the %.1f deg limit (%s)", theta * kRadToDeg,
                               L.ankle.warn_band_rad * kRadToDeg, lim * kRadToDeg, dn));
      }
      if (std::fabs(omega) > L.ankle_velocity_max_radps) {
        out.add(make_trip(msg::TRIP_ANKLE_VELOCITY, t.id, omega, std::copysign(L.ankle_velocity_max_radps, omega),
                          real_ns, seq, "ankle velocity %.2f rad/s beyond +-%.2f rad/s (%s)", omega,
                          L.ankle_velocity_max_radps, dn));
      }
      if (sea) {
        const double xs = s.spring_deflection_m();
        if (std::fabs(xs) > L.spring_deflection_max_m) {
          out.add(make_trip(msg::TRIP_SPRING_DEFLECTION, t.id, xs, std::copysign(L.spring_deflection_max_m, xs), real_ns,
                            seq, "spring deflection %.1f mm beyond +-%.1f mm (%s)", xs * 1e3,
                            L.spring_deflection_max_m * 1e3, dn));
        } else if (std::fabs(xs) >= L.spring_sensor_range_m) {
          out.add(make_trip(msg::TRIP_SPRING_DEFLECTION, t.id, xs, std::copysign(L.spring_sensor_range_m, xs), real_ns,
                            seq, "spring potentiometer saturated at %.1f mm: deflection unknown (%s)", xs * 1e3, dn));
        }
        const double x1 = s.transmission_position_m();
        if (x1 < L.transmission_min_m || x1 > L.transmission_max_m) {
          const double lim = x1 < L.transmission_min_m ? L.transmission_min_m : L.transmission_max_m;
          out.add(make_trip(msg::TRIP_TRANSMISSION_TRAVEL, t.id, x1, lim, real_ns, seq,
                            "ball-screw nut at %.1f mm outside [%.1f, %.1f] mm (%s)", x1 * 1e3,
                            L.transmission_min_m * 1e3, L.transmission_max_m * 1e3, dn));
        }
      } else if (std::fabs(s.cable_tension_n()) > L.cable_tension_max_n) {
        out.add(make_trip(msg::TRIP_CABLE_TENSION, t.id, s.cable_tension_n(), L.cable_tension_max_n, real_ns, seq,
                          "cable tension %.0f N beyond %.0f N (%s)", s.cable_tension_n(), L.cable_tension_max_n, dn));
      }
      const double i = s.motor_current_a();
      if (std::fabs(i) > L.motor_current_peak_a) {
        out.add(make_trip(msg::TRIP_MOTOR_CURRENT_PEAK, t.id, i, std::copysign(L.motor_current_peak_a, i), real_ns, seq,
                          "motor current %.2f A beyond +-%.2f A (%s)", i, L.motor_current_peak_a, dn));
      }
      if (t.thermal.over_limit()) {
        out.add(make_trip(msg::TRIP_MOTOR_CURRENT_THERMAL, t.id, t.thermal.equivalent_current_a(),
                          t.thermal.continuous_limit_a(), real_ns, seq,
                          "winding I2t: %.2f A equivalent > %.2f A continuous (%s)", t.thermal.equivalent_current_a(),
                          t.thermal.continuous_limit_a(), dn));
      }
      if (t.stuck.stuck()) {
        out.add(make_trip(msg::TRIP_STUCK_SENSOR, t.id, t.stuck.unchanged_for_s(), L.stuck.window_s, real_ns, seq,
                          "%s reading unchanged for %.0f ms while the motor moved %.3g %s (%s)",
                          sea ? "spring potentiometer" : "load cell", t.stuck.unchanged_for_s() * 1e3, t.stuck.travel(),
                          sea ? "m" : "rad", dn));
      }
    }
  }

  // Commands.
  if (!t.have_command) {
    out.add(make_trip(msg::TRIP_COMMAND_STALE, t.id, 0.0, s_of(T.command_stale_ns), real_ns, 0,
                      "no actuator command for %s yet", dn));
  } else {
    const auto& c = t.command;
    const uint64_t seq = c.sample_sequence_number();
    const double fields[] = {c.motor_current_a(), c.force_n(), c.torque_nm()};
    const char* names[] = {"motor_current_a", "force_n", "torque_nm"};
    bool finite = true;
    for (int k = 0; k < 3 && finite; ++k) {
      if (!std::isfinite(fields[k])) {
        out.add(make_trip(msg::TRIP_NON_FINITE, t.id, fields[k], 0.0, real_ns, seq, "command %s: %s is not finite", dn,
                          names[k]));
        finite = false;
      }
    }
    if (finite && c.device_id() != t.id) {
      out.add(make_trip(msg::TRIP_NON_FINITE, t.id, 0.0, 0.0, real_ns, seq, "command invalid: for %s on the %s topic",
                        device_label(c.device_id()), dn));
    }
    if (finite && std::fabs(c.motor_current_a()) > L.commanded_current_max_a) {
      out.add(make_trip(msg::TRIP_COMMANDED_CURRENT, t.id, c.motor_current_a(),
                        std::copysign(L.commanded_current_max_a, c.motor_current_a()), real_ns, seq,
                        "commanded current %.2f A beyond +-%.2f A (%s)", c.motor_current_a(), L.commanded_current_max_a,
                        dn));
    }
    if (c.mode() == msg::MODE_FAULT) {
      out.add(make_trip(msg::TRIP_CONTROLLER_FAULT, t.id, 1.0, 0.0, real_ns, seq, "controller reports MODE_FAULT (%s)",
                        dn));
    }
    const int64_t age = now_ns - t.command_rx_ns;
    if (age > T.command_stale_ns) {
      out.add(make_trip(msg::TRIP_COMMAND_STALE, t.id, s_of(age), s_of(T.command_stale_ns), real_ns, seq,
                        "newest command for %s is %.0f ms old (limit %.0f ms)", dn, age * 1e-6, T.command_stale_ns * 1e-6));
    } else if (t.have_sample && t.sample.sequence_number() > seq + T.command_max_age_samples) {
      out.add(make_trip(msg::TRIP_COMMAND_STALE, t.id, static_cast<double>(t.sample.sequence_number() - seq),
                        static_cast<double>(T.command_max_age_samples), real_ns, t.sample.sequence_number(),
                        "newest command answers sample %llu, %llu behind (%s)", static_cast<unsigned long long>(seq),
                        static_cast<unsigned long long>(t.sample.sequence_number() - seq), dn));
    }
  }

  const uint32_t sm = t.sample_deadlines.count_within(now_ns, T.deadline_window_ns);
  const uint32_t cm = t.command_deadlines.count_within(now_ns, T.deadline_window_ns);
  if (!t.bridge_lockstep && (sm > T.deadline_misses_max || cm > T.deadline_misses_max)) {
    const bool samples = sm > T.deadline_misses_max;
    out.add(make_trip(msg::TRIP_DEADLINE_MISSED, t.id, samples ? sm : cm, T.deadline_misses_max, real_ns,
                      t.sample.sequence_number(), "%u DDS deadline misses on %s/%s in %.1f s (limit %u)",
                      samples ? sm : cm, dn, samples ? "sensor_sample" : "actuator_command",
                      s_of(T.deadline_window_ns), T.deadline_misses_max));
  }
  // Two bridges or two controllers for one device interleave their samples or commands: no
  // verdict on either stream means anything. A killed process stays matched until its DDS
  // lease ends (3 s), so a quick restart shows here briefly too.
  const uint64_t seq = t.have_sample ? t.sample.sequence_number() : 0;
  if (t.sample_writers > 1) {
    out.add(make_trip(msg::TRIP_DUPLICATE_PUBLISHER, t.id, t.sample_writers, 1.0, real_ns, seq,
                      "%d publishers of %s sensor samples: a second bridge for %s (or a killed one's lease)",
                      static_cast<int>(t.sample_writers), dn, dn));
  }
  if (t.command_writers > 1) {
    out.add(make_trip(msg::TRIP_DUPLICATE_PUBLISHER, t.id, t.command_writers, 1.0, real_ns, seq,
                      "%d publishers of %s commands: a second controller for %s (or a killed one's lease)",
                      static_cast<int>(t.command_writers), dn, dn));
  }
}

void Monitor::evaluate(int64_t now_ns, int64_t real_ns, ConditionList& out, ConditionList& warnings) const {
  out.clear();
  warnings.clear();
  for (const auto& t : dev_) {
    if (t.configured) evaluate_device(t, now_ns, real_ns, out, warnings);
  }
  const auto& T = p_.timing;
  for (const auto& pt : procs_) {
    const char* role = role_name(pt.req.role);
    const char* inst = pt.req.instance.c_str();
    if (!pt.seen) {
      out.add(make_trip(msg::TRIP_HEARTBEAT_LOST, pt.device, 0.0, s_of(T.heartbeat_timeout_ns), real_ns, 0,
                        "no heartbeat from %s %s yet", role, inst));
    } else if (now_ns - pt.last_rx_ns > T.heartbeat_timeout_ns) {
      const int64_t age = now_ns - pt.last_rx_ns;
      out.add(make_trip(msg::TRIP_HEARTBEAT_LOST, pt.device, s_of(age), s_of(T.heartbeat_timeout_ns), real_ns, 0,
                        "no heartbeat from %s %s for %.2f s (limit %.2f s)", role, inst, s_of(age),
                        s_of(T.heartbeat_timeout_ns)));
    } else if (!pt.healthy) {
      const auto reason = pt.req.role == msg::ROLE_CONTROLLER ? msg::TRIP_CONTROLLER_FAULT : msg::TRIP_HEARTBEAT_LOST;
      out.add(make_trip(reason, pt.device, 0.0, 1.0, real_ns, 0, "%s %s reports unhealthy: %.50s", role, inst,
                        pt.status_text.data()));
    }
  }
  if (liveliness_.any() && now_ns - liveliness_.last_event_ns() <= T.liveliness_hold_ns) {
    out.add(make_trip(msg::TRIP_LIVELINESS_LOST, msg::DEVICE_LEFT, liveliness_.count_within(now_ns, T.liveliness_hold_ns),
                      0.0, real_ns, 0, "DDS liveliness of a heartbeat writer lost %.2f s ago",
                      s_of(now_ns - liveliness_.last_event_ns())));
  }
  // Bridges and controllers obey the sole SafetyStatus writer they have matched and zero the
  // output while there are two; the supervisor says why (reported against the first device).
  if (foreign_status_writers_ > 0) {
    const msg::DeviceId first = dev_[0].configured ? dev_[0].id : dev_[1].id;
    out.add(make_trip(msg::TRIP_DUPLICATE_PUBLISHER, first, foreign_status_writers_, 0.0, real_ns, 0,
                      "%d other SafetyStatus writer(s) on the domain: a second supervisor, or a peer forging the verdict",
                      static_cast<int>(foreign_status_writers_)));
  }
  if (log_failed_) {
    out.add(make_trip(msg::TRIP_RECORDER_FAULT, msg::DEVICE_LEFT, 1.0, 0.0, real_ns, 0, "event log write failed: %.60s",
                      log_error_.data()));
  }
  sort_by_rank(out);
}

PrearmReport Monitor::prearm(int64_t now_ns, const ConditionList& conditions) const {
  PrearmReport r;
  r.ok = true;
  if (!conditions.empty()) {
    r.fail("%s", conditions[0].detail.data());
    return r;
  }
  for (const auto& t : dev_) {
    if (!t.configured) continue;
    const auto& a = t.lim->ankle;
    const double theta = ankle_angle_rad(t.id);
    if (theta < a.min_rad + a.warn_band_rad || theta > a.max_rad - a.warn_band_rad) {
      r.fail("ankle angle %.1f deg of %s is inside the %.1f deg warning band of its limits [%.1f, %.1f] deg",
             theta * kRadToDeg, device_label(t.id), a.warn_band_rad * kRadToDeg, a.min_rad * kRadToDeg,
             a.max_rad * kRadToDeg);
    }
    if (!t.thermal.cool_enough_to_arm()) {
      r.fail("motor winding of %s still warm: I2t load %.2f, arming below %.2f", device_label(t.id),
             t.thermal.load_fraction(), t.thermal.params().rearm_fraction);
    }
  }
  if (other_supervisor_ && now_ns - other_supervisor_rx_ns_ <= p_.timing.heartbeat_timeout_ns) {
    r.fail("another supervisor is running on this domain (pid %u on %s)", other_supervisor_pid_,
           other_supervisor_host_.data());
  }
  return r;
}

bool Monitor::cleared(const Trip& latched, int64_t now_ns, const ConditionList& conditions, char* why,
                      std::size_t n) const {
  const auto r = latched.reason;
  const auto& t = dev_[device_index(latched.device_id)];
  auto still = [&](const char* fmt, const char* a = "") {
    std::snprintf(why, n, fmt, a);
    return false;
  };
  switch (policy_of(r) ? policy_of(r)->clears : Clears::FreshSampleShows) {
    case Clears::AtReset:
      return true;
    case Clears::LogWritable:
      if (log_failed_) return still("event log still failing: %s", log_error_.data());
      return true;
    case Clears::ConditionGone:
      if (const Trip* c = conditions.find(r)) return still("%s", c->detail.data());
      return true;
    case Clears::FreshSampleShows:
      break;
  }
  // A device condition clears only on a fresh sample showing it gone.
  if (!sample_fresh(t, now_ns)) {
    return still("no fresh sample from %s to show the cause has cleared", device_label(t.id));
  }
  if (const Trip* c = conditions.find(r, t.id)) return still("%s", c->detail.data());
  if (r == msg::TRIP_MOTOR_CURRENT_THERMAL && !t.thermal.cool_enough_to_arm()) {
    std::snprintf(why, n, "motor winding of %s still warm: I2t load %.2f, reset below %.2f", device_label(t.id),
                  t.thermal.load_fraction(), t.thermal.params().rearm_fraction);
    return false;
  }
  if (r == msg::TRIP_STUCK_SENSOR && !t.stuck.changed_recently(t.lim->stuck.window_s)) {
    std::snprintf(why, n, "%s reading of %s unchanged for %.1f s since the trip",
                  t.kind == msg::DEVICE_KIND_CABLE ? "load cell" : "spring potentiometer", device_label(t.id),
                  t.stuck.unchanged_for_s());
    return false;
  }
  return true;
}

}  // namespace talus::safety
