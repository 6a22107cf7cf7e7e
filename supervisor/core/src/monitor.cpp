#include "talus/safety/monitor.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>

#include "talus/safety/ankle.hpp"
#include "talus/safety/checks.hpp"
#include "talus/safety/names.hpp"
#include "talus/safety/policy.hpp"

namespace talus::safety {
namespace {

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
  const bool same =
      have_ &&
      std::memcmp(&watched, &watched_, sizeof(double)) == 0 &&  // NOLINT(bugprone-suspicious-memory-comparison)
      hw_ns >= changed_hw_ns_;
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
  unchanged_s_ = seconds_of(hw_ns - changed_hw_ns_);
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

uint64_t Monitor::deadline_misses(int64_t gap_ns) const {
  const int64_t period = p_.timing.deadline_ns;
  return period > 0 && gap_ns >= period ? static_cast<uint64_t>(gap_ns / period) : 0;
}

void Monitor::on_sample(msg::DeviceId device, const msg::SensorSample& s, int64_t now_ns) {
  auto& t = dev_[device_index(device)];
  if (!t.configured) return;
  // Thermal model over device time; a restarted bridge (time going back) or a gap adds nothing.
  if (t.have_sample) {
    const int64_t dt = s.hw_time_ns() - t.last_hw_ns;
    if (dt > 0) t.thermal.step(s.motor_current_a(), std::min(seconds_of(dt), 0.1));
  }
  t.last_hw_ns = s.hw_time_ns();
  if (t.kind == msg::DEVICE_KIND_SERIES_ELASTIC) {
    t.stuck.update(s.spring_deflection_m(), s.transmission_position_m(), s.hw_time_ns(), t.lim->stuck);
  } else {
    t.stuck.update(s.cable_tension_n(), s.motor_angle_rad(), s.hw_time_ns(), t.lim->stuck);
  }
  if (t.have_sample) t.sample_deadline_misses += deadline_misses(now_ns - t.sample_rx_ns);
  t.sample_deadlines.update(t.sample_deadline_misses, now_ns);
  t.sample = s;
  t.sample_rx_ns = now_ns;
  t.have_sample = true;
}

void Monitor::on_command(msg::DeviceId device, const msg::ActuatorCommand& c, int64_t now_ns) {
  auto& t = dev_[device_index(device)];
  if (!t.configured) return;
  if (t.have_command) t.command_deadline_misses += deadline_misses(now_ns - t.command_rx_ns);
  t.command_deadlines.update(t.command_deadline_misses, now_ns);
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
      if (t.configured && std::strcmp(device_label(t.id), hb.instance) == 0) {
        t.bridge_lockstep = hb.loop_period_ns == 0;
        t.bridge_periodic = hb.loop_period_ns > 0;
      }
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
  CheckSite at{t.id, device_label(t.id), real_ns, 0};
  if (!t.have_sample) {
    check_sample_age(false, 0, T, at, out);
  } else {
    const auto& s = t.sample;
    at.seq = s.sequence_number();
    check_hardware_estop(s, at, out);
    const bool usable = check_sample_valid(s, t.id, t.kind, at, out);
    check_sample_age(true, now_ns - t.sample_rx_ns, T, at, out);
    if (usable) {
      const bool sea = t.kind == msg::DEVICE_KIND_SERIES_ELASTIC;
      const double theta =
          sea ? ankle_angle_from_heel_position_rad(s.heel_position_m(), L.heel_lever_m) : s.ankle_angle_rad();
      const double omega =
          sea ? ankle_velocity_from_heel_velocity_radps(s.heel_position_m(), s.heel_velocity_mps(), L.heel_lever_m)
              : s.ankle_velocity_radps();
      check_ankle_angle(theta, L.ankle, at, out, warnings);
      check_ankle_velocity(omega, L.ankle_velocity_max_radps, at, out);
      if (sea) {
        check_spring_deflection(s.spring_deflection_m(), L, at, out);
        check_transmission_travel(s.transmission_position_m(), L, at, out);
      } else {
        check_cable_tension(s.cable_tension_n(), L, at, out);
      }
      check_motor_current_peak(s.motor_current_a(), L, at, out);
      check_winding_thermal(t.thermal, at, out);
      check_stuck_sensor(t.stuck.stuck(), t.stuck.unchanged_for_s(), t.stuck.travel(), t.kind, L.stuck, at, out);
    }
  }

  CheckSite cmd_at = at;
  cmd_at.seq = t.have_command ? t.command.sample_sequence_number() : 0;
  if (t.have_command) check_command(t.command, L, cmd_at, out);
  check_command_age(t.have_command, now_ns - t.command_rx_ns, cmd_at.seq, t.have_sample, t.sample.sequence_number(), T,
                    cmd_at, out);

  CheckSite dds_at = at;
  dds_at.seq = t.sample.sequence_number();
  check_deadline_misses(t.sample_deadlines.count_within(now_ns, T.deadline_window_ns),
                        t.command_deadlines.count_within(now_ns, T.deadline_window_ns), t.bridge_lockstep, T, dds_at,
                        out);
  dds_at.seq = t.have_sample ? t.sample.sequence_number() : 0;
  check_duplicate_publishers(t.sample_writers, t.command_writers, dds_at, out);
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
      out.add(make_trip(msg::TRIP_HEARTBEAT_LOST, pt.device, 0.0, seconds_of(T.heartbeat_timeout_ns), real_ns, 0,
                        "no heartbeat from %s %s yet", role, inst));
    } else if (now_ns - pt.last_rx_ns > T.heartbeat_timeout_ns) {
      const int64_t age = now_ns - pt.last_rx_ns;
      out.add(make_trip(msg::TRIP_HEARTBEAT_LOST, pt.device, seconds_of(age), seconds_of(T.heartbeat_timeout_ns),
                        real_ns, 0, "no heartbeat from %s %s for %.2f s (limit %.2f s)", role, inst, seconds_of(age),
                        seconds_of(T.heartbeat_timeout_ns)));
    } else if (!pt.healthy) {
      const auto reason = pt.req.role == msg::ROLE_CONTROLLER ? msg::TRIP_CONTROLLER_FAULT : msg::TRIP_HEARTBEAT_LOST;
      out.add(make_trip(reason, pt.device, 0.0, 1.0, real_ns, 0, "%s %s reports unhealthy: %.50s", role, inst,
                        pt.status_text.data()));
    }
  }
  if (liveliness_.any() && now_ns - liveliness_.last_event_ns() <= T.liveliness_hold_ns) {
    out.add(make_trip(msg::TRIP_LIVELINESS_LOST, msg::DEVICE_LEFT,
                      liveliness_.count_within(now_ns, T.liveliness_hold_ns), 0.0, real_ns, 0,
                      "DDS liveliness of a heartbeat writer lost %.2f s ago",
                      seconds_of(now_ns - liveliness_.last_event_ns())));
  }
  // Bridges and controllers obey the sole SafetyStatus writer they have matched and zero the
  // output while there are two; the supervisor says why (reported against the first device).
  if (foreign_status_writers_ > 0) {
    const msg::DeviceId first = dev_[0].configured ? dev_[0].id : dev_[1].id;
    out.add(
        make_trip(msg::TRIP_DUPLICATE_PUBLISHER, first, foreign_status_writers_, 0.0, real_ns, 0,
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
