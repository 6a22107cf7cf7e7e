#include "talus/dashboard/live_model.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <nlohmann/json.hpp>

#include "talus/safety/names.hpp"

namespace talus::dashboard {

using nlohmann::json;

namespace {

const char* law_text(msg::ControlLaw l) {
  switch (l) {
    case msg::LAW_NONE:
      return "none";
    case msg::LAW_ADAPTIVE_BACKSTEPPING:
      return "adaptive_backstepping";
    case msg::LAW_PID:
      return "pid";
    case msg::LAW_SWITCHED_CABLE:
      return "switched_cable";
  }
  return "?";
}
const char* mode_text(msg::ControlMode m) {
  switch (m) {
    case msg::MODE_ZERO_OUTPUT:
      return "ZERO_OUTPUT";
    case msg::MODE_TRACKING:
      return "TRACKING";
    case msg::MODE_STEP_RESPONSE:
      return "STEP_RESPONSE";
    case msg::MODE_FAULT:
      return "FAULT";
  }
  return "?";
}
const char* gate_text(msg::OutputGate g) {
  static const char* names[] = {
      "OPEN",           "NO_COMMAND",       "COMMAND_STALE",   "NOT_ARMED",           "SUPERVISOR_STALE",
      "HARDWARE_ESTOP", "COMMAND_REJECTED", "CONTROLLER_ZERO", "SUPERVISOR_CONFLICT", "COMMAND_CONFLICT"};
  const auto i = static_cast<std::size_t>(g);
  return i < sizeof names / sizeof names[0] ? names[i] : "?";
}
const char* tracked_text(msg::TrackedVariable t) {
  switch (t) {
    case msg::TRACKED_HEEL_POSITION_M:
      return "heel_position_m";
    case msg::TRACKED_ANKLE_ANGLE_RAD:
      return "ankle_angle_rad";
    case msg::TRACKED_CABLE_TENSION_N:
      return "cable_tension_n";
  }
  return "?";
}
// JSON has no NaN: non-finite numbers become null.
json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json trip_json(const msg::Trip& t) {
  return json{{"reason", safety::reason_name(t.reason())},
              {"device", safety::device_label(t.device_id())},
              {"value", num(t.value())},
              {"limit", num(t.limit())},
              {"time_ns", t.time_ns()},
              {"sample", t.sample_sequence_number()},
              {"detail", t.detail()}};
}

json limits_json(const msg::SafetyLimits& l) {
  return json{{"ankle_angle_min_rad", num(l.ankle_angle_min_rad())},
              {"ankle_angle_max_rad", num(l.ankle_angle_max_rad())},
              {"ankle_angle_warn_band_rad", num(l.ankle_angle_warn_band_rad())},
              {"ankle_velocity_max_radps", num(l.ankle_velocity_max_radps())},
              {"motor_current_peak_a", num(l.motor_current_peak_a())},
              {"motor_current_continuous_a", num(l.motor_current_continuous_a())},
              {"commanded_current_max_a", num(l.commanded_current_max_a())},
              {"spring_deflection_max_m", num(l.spring_deflection_max_m())},
              {"cable_tension_max_n", num(l.cable_tension_max_n())},
              {"transmission_min_m", num(l.transmission_min_m())},
              {"transmission_max_m", num(l.transmission_max_m())},
              {"sample_stale_s", num(l.sample_stale_s())},
              {"command_stale_s", num(l.command_stale_s())},
              {"heartbeat_timeout_s", num(l.heartbeat_timeout_s())}};
}

json columns_json(const std::vector<Column>& cols) {
  json a = json::array();
  for (const auto& c : cols) {
    if (c.count == 0) {
      a.push_back(json::array({static_cast<double>(c.t_ns) * 1e-9, nullptr, nullptr}));
    } else {
      a.push_back(json::array({static_cast<double>(c.t_ns) * 1e-9, c.min, c.max}));
    }
  }
  return a;
}

}  // namespace

const char* series_name(std::size_t s) {
  static const char* names[S_COUNT] = {"reference",
                                       "measured",
                                       "error",
                                       "gait_phase",
                                       "sublaw",
                                       "current_command_a",
                                       "motor_current_a",
                                       "applied_current_a",
                                       "spring_deflection_m",
                                       "cable_tension_n",
                                       "ankle_angle_rad"};
  return s < S_COUNT ? names[s] : "?";
}

LiveModel::LiveModel(ModelParams p) : p_(p), health_(64, p.stale_ns, p.forget_ns) {
  for (auto& d : devices_) {
    for (std::size_t i = 0; i < S_COUNT; ++i) {
      d.dec.push_back(std::make_unique<MinMaxDecimator>(p_.column_ns, p_.window_columns));
    }
    d.history.resize(S_COUNT);
  }
}

LiveModel::DeviceSeries& LiveModel::dev(msg::DeviceId d) { return devices_[d == msg::DEVICE_RIGHT ? 1 : 0]; }

void LiveModel::on_sample(const msg::SensorSample& s) {
  auto& d = dev(s.device_id());
  d.seen = true;
  d.kind = s.device_kind();
  d.gate = s.output_gate();
  d.applied_a = s.applied_current_a();
  if (d.last_seq && s.sequence_number() > d.last_seq + 1) d.gaps += s.sequence_number() - d.last_seq - 1;
  d.last_seq = s.sequence_number();
  ++samples_;
  const int64_t t = s.publish_time_ns();
  d.dec[S_MOTOR_CURRENT]->add(t, s.motor_current_a());
  d.dec[S_APPLIED_CURRENT]->add(t, s.applied_current_a());
  if (s.device_kind() == msg::DEVICE_KIND_CABLE) {
    d.dec[S_CABLE_TENSION]->add(t, s.cable_tension_n());
  } else {
    d.dec[S_SPRING_DEFLECTION]->add(t, s.spring_deflection_m());
  }
  d.dec[S_ANKLE_ANGLE]->add(t, s.ankle_angle_rad());
}

void LiveModel::on_state(const msg::ControllerState& s) {
  auto& d = dev(s.device_id());
  d.seen = true;
  d.tracked = s.tracked();
  d.law = s.law();
  d.mode = s.mode();
  d.fault = s.fault_reason();
  const int64_t t = s.publish_time_ns();
  d.dec[S_REFERENCE]->add(t, s.reference());
  d.dec[S_MEASURED]->add(t, s.measured());
  d.dec[S_ERROR]->add(t, s.error());
  d.dec[S_GAIT_PHASE]->add(t, s.gait_phase());
  d.dec[S_SUBLAW]->add(t, static_cast<double>(s.active_sublaw()));
  d.dec[S_CURRENT_COMMAND]->add(t, s.current_command_a());
}

void LiveModel::on_status(const msg::SafetyStatus& s, const std::string& writer_host) {
  status_ = s;
  status_host_ = writer_host;
  have_status_ = true;
}

std::string LiveModel::event_json(const std::string& kind, int64_t time_ns, const std::string& body) const {
  (void)kind;
  (void)time_ns;
  return body;
}

void LiveModel::on_event(const msg::SafetyEvent& e) {
  json j{{"t", "event"},
         {"kind", "transition"},
         {"seq", e.sequence_number()},
         {"time_ns", e.time_ns()},
         {"from", safety::state_name(e.from_state())},
         {"to", safety::state_name(e.to_state())},
         {"operator", e.operator_id()},
         {"reason", e.reason()}};
  if (e.cause().reason() != msg::TRIP_NONE) j["cause"] = trip_json(e.cause());
  std::string text = j.dump(-1, ' ', false, json::error_handler_t::replace);
  events_.push_back(text);
  while (events_.size() > p_.event_history) events_.pop_front();
  new_events_.push_back(std::move(text));
}

void LiveModel::on_request(const msg::OperatorRequest& r) {
  for (const auto& q : requests_) {
    if (q.id == r.request_id() && q.origin == r.origin().to_string()) return;  // a resend
  }
  requests_.push_back({r.request_id(), r.origin().to_string(), r.operator_id().to_string()});
  while (requests_.size() > 256) requests_.pop_front();
}

void LiveModel::on_response(const msg::OperatorResponse& r) {
  std::string op;
  for (const auto& q : requests_) {
    if (q.id == r.request_id() && q.origin == r.origin().to_string()) op = q.operator_id;
  }
  json j{{"t", "event"},
         {"kind", "response"},
         {"time_ns", r.publish_time_ns()},
         {"command", safety::command_name(r.command())},
         {"accepted", r.accepted()},
         {"state", safety::state_name(r.resulting_state())},
         {"operator", op},
         {"origin", r.origin()},
         {"request_id", r.request_id()},
         {"reason", r.reason()}};
  std::string text = j.dump(-1, ' ', false, json::error_handler_t::replace);
  // The supervisor answers a resend again: keep one line per request.
  for (const auto& e : events_) {
    if (e == text) return;
  }
  events_.push_back(text);
  while (events_.size() > p_.event_history) events_.pop_front();
  new_events_.push_back(std::move(text));
}

void LiveModel::on_heartbeat(const msg::Heartbeat& h, int64_t now_mono_ns, int64_t now_real_ns) {
  HeartbeatInfo i;
  i.role = safety::role_name(h.role());
  i.instance = h.instance();
  i.host = h.host();
  i.pid = h.pid();
  i.counter = h.counter();
  i.healthy = h.healthy();
  i.status_text = h.status_text();
  i.period_ns = h.loop().period_ns();
  i.cycles = h.loop().cycles();
  i.overruns = h.loop().overruns();
  i.latency_p50_ns = h.loop().latency_p50_ns();
  i.latency_p99_ns = h.loop().latency_p99_ns();
  i.latency_max_ns = h.loop().latency_max_ns();
  i.jitter_p99_ns = h.loop().jitter_p99_ns();
  i.publish_time_ns = h.publish_time_ns();
  health_.update(i, now_mono_ns, now_real_ns);
}

std::string LiveModel::plot_frame(int64_t now_real_ns) {
  json d = json::object();
  bool any = false;
  for (std::size_t k = 0; k < devices_.size(); ++k) {
    auto& dv = devices_[k];
    if (!dv.seen) continue;
    json series = json::object();
    for (std::size_t i = 0; i < S_COUNT; ++i) {
      // A column closes once the next one has started, or 2 columns after its end when the
      // stream stopped (the writer's clock may run a little ahead of ours).
      dv.dec[i]->flush_before(now_real_ns - 2 * p_.column_ns);
      scratch_.clear();
      if (dv.dec[i]->take(scratch_) == 0) continue;
      auto& h = dv.history[i];
      for (const auto& c : scratch_) h.push_back(c);
      while (h.size() > p_.window_columns) h.pop_front();
      series[series_name(i)] = columns_json(scratch_);
      any = true;
    }
    if (!series.empty()) {
      series["gate"] = gate_text(dv.gate);
      series["applied_a"] = num(dv.applied_a);
      d[k == 0 ? "left" : "right"] = std::move(series);
    }
  }
  if (!any) return {};
  return json{{"t", "plot"}, {"d", std::move(d)}}.dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string LiveModel::status_frame() const {
  if (!have_status_) return {};
  const auto& s = status_;
  json active = json::array(), latched = json::array();
  for (const auto& t : s.active_trips()) active.push_back(trip_json(t));
  for (const auto& t : s.latched_trips()) latched.push_back(trip_json(t));
  json devices = json::object();
  for (std::size_t k = 0; k < devices_.size(); ++k) {
    const auto& dv = devices_[k];
    if (!dv.seen) continue;
    devices[k == 0 ? "left" : "right"] = json{{"kind", dv.kind == msg::DEVICE_KIND_CABLE ? "cable" : "series_elastic"},
                                              {"tracked", tracked_text(dv.tracked)},
                                              {"law", law_text(dv.law)},
                                              {"mode", mode_text(dv.mode)},
                                              {"gate", gate_text(dv.gate)},
                                              {"applied_a", num(dv.applied_a)},
                                              {"sample_gaps", dv.gaps},
                                              {"fault", dv.fault}};
  }
  json j{{"t", "status"},
         {"seq", s.sequence_number()},
         {"time_ns", s.publish_time_ns()},
         {"state", safety::state_name(s.state())},
         {"motion_permitted", s.motion_permitted()},
         {"prearm_ok", s.prearm_ok()},
         {"active", std::move(active)},
         {"latched", std::move(latched)},
         {"limits", limits_json(s.limits())},
         {"limits_source", "talus-supervisor" + (status_host_.empty() ? std::string() : "@" + status_host_) +
                               " (its config/safety.yaml), published on talus/safety/status"},
         {"armed_by", s.armed_by()},
         {"reason", s.state_reason()},
         {"devices", std::move(devices)}};
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

bool LiveModel::status_changed_since_last_frame() {
  if (!have_status_) return false;
  const bool changed =
      !framed_once_ || status_.state() != last_framed_state_ || status_.latched_trips().size() != last_framed_latched_;
  framed_once_ = true;
  last_framed_state_ = status_.state();
  last_framed_latched_ = status_.latched_trips().size();
  last_framed_seq_ = status_.sequence_number();
  return changed;
}

std::string LiveModel::health_frame(int64_t now_mono_ns) {
  json rows = json::array();
  for (const auto& r : health_.rows(now_mono_ns)) {
    rows.push_back(
        json{{"role", r.last.role},
             {"instance", r.last.instance},
             {"host", r.last.host},
             {"pid", r.last.pid},
             {"alive", r.alive},
             {"healthy", r.last.healthy},
             {"age_ms", static_cast<double>(r.age_ns) * 1e-6},
             {"heartbeat_hz", r.heartbeat_hz},
             {"tick_hz", r.tick_hz},
             {"period_ns", r.last.period_ns},
             {"cycles", r.last.cycles},
             {"overruns", r.last.overruns},
             {"latency_p50_us", static_cast<double>(r.last.latency_p50_ns) * 1e-3},
             {"latency_p99_us", static_cast<double>(r.last.latency_p99_ns) * 1e-3},
             {"jitter_p99_us", static_cast<double>(r.last.jitter_p99_ns) * 1e-3},
             {"missed_heartbeats", r.missed_heartbeats},
             {"clock_offset_ms", r.clock_offset_known ? json(static_cast<double>(r.clock_offset_ns) * 1e-6) : json()},
             {"clock_offset_exceeded", r.clock_offset_known && std::llabs(r.clock_offset_ns) > p_.max_clock_offset_ns},
             {"status", r.last.status_text}});
  }
  return json{{"t", "health"},
              {"stale_ms", static_cast<double>(p_.stale_ns) * 1e-6},
              {"max_clock_offset_ms", static_cast<double>(p_.max_clock_offset_ns) * 1e-6},
              {"rows", std::move(rows)}}
      .dump(-1, ' ', false, json::error_handler_t::replace);
}

std::vector<std::string> LiveModel::take_event_frames() {
  std::vector<std::string> out;
  out.swap(new_events_);
  return out;
}

LiveModel::Snapshot LiveModel::snapshot() const {
  Snapshot out;
  out.column_s = static_cast<double>(p_.column_ns) * 1e-9;
  out.window_s = static_cast<double>(p_.column_ns * static_cast<int64_t>(p_.window_columns)) * 1e-9;
  out.events.assign(events_.begin(), events_.end());
  for (std::size_t k = 0; k < devices_.size(); ++k) {
    out.seen[k] = devices_[k].seen;
    for (std::size_t i = 0; i < S_COUNT; ++i) {
      out.history[k][i].assign(devices_[k].history[i].begin(), devices_[k].history[i].end());
    }
  }
  return out;
}

std::string LiveModel::render(const Snapshot& s) {
  json events = json::array();
  for (const auto& e : s.events) events.push_back(json::parse(e, nullptr, false));
  json plots = json::object();
  for (std::size_t k = 0; k < s.history.size(); ++k) {
    if (!s.seen[k]) continue;
    json series = json::object();
    for (std::size_t i = 0; i < S_COUNT; ++i) {
      if (!s.history[k][i].empty()) series[series_name(i)] = columns_json(s.history[k][i]);
    }
    plots[k == 0 ? "left" : "right"] = std::move(series);
  }
  return json{{"t", "snapshot"},
              {"column_s", s.column_s},
              {"window_s", s.window_s},
              {"events", std::move(events)},
              {"plots", std::move(plots)}}
      .dump(-1, ' ', false, json::error_handler_t::replace);
}

}  // namespace talus::dashboard
