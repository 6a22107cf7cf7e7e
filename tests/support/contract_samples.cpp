#include "contract_samples.hpp"

#include <string>

namespace talus::testing {
namespace {
// Distinct, non-round values: a swapped or truncated field shows up as a mismatch.
double v(uint64_t n, int field) { return static_cast<double>(n) * 1.0009765625 + field * 0.123456789 + 0.5; }
int64_t t(uint64_t n, int field) { return static_cast<int64_t>(1'700'000'000'000'000'000LL + n * 1000 + field); }
std::string s(const char* tag, uint64_t n) { return std::string(tag) + "-" + std::to_string(n) + "-\xc3\xa9"; }

msg::Trip trip(uint64_t n, int k) {
  msg::Trip tr;
  tr.reason(static_cast<msg::TripReason>(1 + (n + k) % 20));
  tr.device_id(msg::DEVICE_RIGHT);
  tr.value(v(n, 100 + k));
  tr.limit(v(n, 101 + k));
  tr.time_ns(t(n, 102 + k));
  tr.sample_sequence_number(n * 7 + k);
  tr.detail(s("trip", n + k));
  return tr;
}
}  // namespace

void fill(msg::SensorSample& m, uint64_t n) {
  m.device_id(msg::DEVICE_RIGHT);
  m.device_kind(msg::DEVICE_KIND_CABLE);
  m.sequence_number(n);
  m.hw_time_ns(t(n, 1));
  m.publish_time_ns(t(n, 2));
  m.transmission_position_m(v(n, 3));
  m.transmission_velocity_mps(v(n, 4));
  m.heel_position_m(v(n, 5));
  m.heel_velocity_mps(v(n, 6));
  m.spring_deflection_m(v(n, 7));
  m.motor_current_a(v(n, 8));
  m.arch_fsr_v(v(n, 9));
  m.ankle_angle_rad(v(n, 10));
  m.ankle_velocity_radps(v(n, 11));
  m.motor_angle_rad(v(n, 12));
  m.motor_velocity_radps(v(n, 13));
  m.cable_tension_n(v(n, 14));
  m.heel_fsr_v(v(n, 15));
  m.toe_fsr_v(v(n, 16));
  auto& r = m.raw();
  r.motor_encoder_counts(static_cast<int32_t>(-1000 - n));
  r.spring_pot_adc(static_cast<uint16_t>(4000 - n % 100));
  r.arch_fsr_adc(static_cast<uint16_t>(17 + n % 100));
  r.motor_current_adc(static_cast<int16_t>(-300 - n % 100));
  r.ankle_encoder_counts(static_cast<int32_t>(n * 3 + 1));
  r.load_cell_adc(static_cast<int32_t>(-(n * 5) - 2));
  r.heel_fsr_adc(static_cast<uint16_t>(18 + n % 100));
  r.toe_fsr_adc(static_cast<uint16_t>(19 + n % 100));
  m.hw_estop_active(true);
  m.applied_current_a(v(n, 17));
  m.applied_command_sequence_number(n + 5);
  m.output_gate(msg::GATE_SUPERVISOR_STALE);
  m.applied_current_clamped(true);
  auto& c = m.counters();
  c.commands_applied(static_cast<uint32_t>(n + 1));
  c.commands_rejected(static_cast<uint32_t>(n + 2));
  c.commands_clamped(static_cast<uint32_t>(n + 3));
  c.commands_late(static_cast<uint32_t>(n + 4));
  c.watchdog_zeroed_ticks(static_cast<uint32_t>(n + 5));
  c.frames_corrupt(static_cast<uint32_t>(n + 6));
  c.frames_late(static_cast<uint32_t>(n + 7));
  c.frames_duplicate(static_cast<uint32_t>(n + 8));
  c.frames_missing(static_cast<uint32_t>(n + 9));
  c.overruns(static_cast<uint32_t>(n + 10));
  c.status_foreign(static_cast<uint32_t>(n + 11));
  c.commands_foreign(static_cast<uint32_t>(n + 12));
  c.conflict_zeroed_ticks(static_cast<uint32_t>(n + 13));
  c.answers_late(static_cast<uint32_t>(n + 14));
  auto& ok = m.valid();
  ok.transmission(true);
  ok.spring(false);
  ok.motor_current(true);
  ok.arch_fsr(true);
  ok.ankle(false);
  ok.motor_angle(true);
  ok.cable_tension(true);
  ok.heel_fsr(false);
  ok.toe_fsr(true);
  auto& tr = m.truth();
  tr.present(true);
  tr.heel_position_m(v(n, 20));
  tr.heel_velocity_mps(v(n, 21));
  tr.transmission_position_m(v(n, 22));
  tr.ankle_angle_rad(v(n, 23));
  tr.cable_tension_n(v(n, 24));
  tr.disturbance_n(v(n, 25));
  tr.gait_phase(v(n, 26));
  tr.stride_period_s(v(n, 27));
}

void fill(msg::ActuatorCommand& m, uint64_t n) {
  m.device_id(msg::DEVICE_RIGHT);
  m.sequence_number(n);
  m.sample_sequence_number(n + 11);
  m.sample_hw_time_ns(t(n, 1));
  m.publish_time_ns(t(n, 2));
  m.law(msg::LAW_SWITCHED_CABLE);
  m.mode(msg::MODE_STEP_RESPONSE);
  m.motor_current_a(v(n, 3));
  m.force_n(v(n, 4));
  m.torque_nm(v(n, 5));
  m.saturated(true);
  m.compute_time_ns(t(n, 6));
}

void fill(msg::ControllerState& m, uint64_t n) {
  m.device_id(msg::DEVICE_RIGHT);
  m.sequence_number(n);
  m.sample_sequence_number(n + 13);
  m.publish_time_ns(t(n, 1));
  m.law(msg::LAW_PID);
  m.mode(msg::MODE_TRACKING);
  m.tracked(msg::TRACKED_CABLE_TENSION_N);
  m.reference(v(n, 2));
  m.measured(v(n, 3));
  m.error(v(n, 4));
  m.gait_phase(v(n, 5));
  m.stride_period_s(v(n, 6));
  m.stride_count(static_cast<uint32_t>(n + 3));
  m.active_sublaw(msg::SUBLAW_TENSIONING);
  m.healthy_reference(v(n, 10));
  m.perturbation_prescribed(v(n, 11));
  m.cable_slack(true);
  m.disturbance_estimate(v(n, 7));
  m.adaptive_estimates().clear();
  for (int k = 0; k < 7; ++k) m.adaptive_estimates().push_back(v(n, 30 + k));
  m.force_command_n(v(n, 8));
  m.current_command_a(v(n, 9));
  m.current_saturated(true);
  m.reference_blending(true);
  m.fault_reason(s("fault", n));
}

void fill(msg::SafetyStatus& m, uint64_t n) {
  m.sequence_number(n);
  m.publish_time_ns(t(n, 1));
  m.state(msg::SAFETY_STATE_TRIPPED);
  m.motion_permitted(true);  // deliberately inconsistent: the transport must not "fix" data
  m.prearm_ok(true);
  m.active_trips().clear();
  m.latched_trips().clear();
  for (int k = 0; k < 3; ++k) m.active_trips().push_back(trip(n, k));
  for (int k = 0; k < 16; ++k) m.latched_trips().push_back(trip(n, 10 + k));  // full bound
  auto& l = m.limits();
  l.ankle_angle_min_rad(v(n, 2));
  l.ankle_angle_max_rad(v(n, 3));
  l.ankle_angle_warn_band_rad(v(n, 4));
  l.ankle_velocity_max_radps(v(n, 5));
  l.motor_current_peak_a(v(n, 6));
  l.motor_current_continuous_a(v(n, 7));
  l.commanded_current_max_a(v(n, 8));
  l.spring_deflection_max_m(v(n, 9));
  l.cable_tension_max_n(v(n, 10));
  l.transmission_min_m(v(n, 11));
  l.transmission_max_m(v(n, 12));
  l.sample_stale_s(v(n, 13));
  l.command_stale_s(v(n, 14));
  l.heartbeat_timeout_s(v(n, 15));
  m.evaluated_sample_sequence_number({n + 21, n + 22});
  m.armed_by(s("operator", n));
  m.state_reason(std::string(127, 'r'));  // full bound
}

void fill(msg::SafetyEvent& m, uint64_t n) {
  m.sequence_number(n);
  m.time_ns(t(n, 1));
  m.from_state(msg::SAFETY_STATE_ARMED);
  m.to_state(msg::SAFETY_STATE_ESTOPPED);
  m.cause(trip(n, 5));
  m.operator_id(s("op", n));
  m.reason(s("why", n));
}

void fill(msg::OperatorRequest& m, uint64_t n) {
  m.request_id(n);
  m.publish_time_ns(t(n, 1));
  m.command(msg::OPERATOR_SELECT_LAW);
  m.law(msg::LAW_ADAPTIVE_BACKSTEPPING);
  m.device_id(msg::DEVICE_RIGHT);
  m.operator_id(s("alice", n));
  m.origin(s("cli@host", n));
  m.reason(s("because", n));
}

void fill(msg::OperatorResponse& m, uint64_t n) {
  m.request_id(n);
  m.origin(s("dashboard@host", n));
  m.publish_time_ns(t(n, 1));
  m.command(msg::OPERATOR_RESET);
  m.accepted(true);
  m.resulting_state(msg::SAFETY_STATE_DISARMED);
  m.reason(s("ok", n));
}

void fill(msg::Heartbeat& m, uint64_t n) {
  m.role(msg::ROLE_SUPERVISOR);
  m.instance(s("main", n));
  m.pid(static_cast<uint32_t>(40000 + n));
  m.host(s("host", n));
  m.counter(n);
  m.publish_time_ns(t(n, 1));
  m.healthy(true);
  m.status_text(s("fine", n));
  auto& l = m.loop();
  l.period_ns(t(n, 2));
  l.cycles(n * 3);
  l.overruns(n * 5);
  l.jitter_p50_ns(t(n, 3));
  l.jitter_p99_ns(t(n, 4));
  l.jitter_max_ns(t(n, 5));
  l.latency_p50_ns(t(n, 6));
  l.latency_p99_ns(t(n, 7));
  l.latency_max_ns(t(n, 8));
}

uint64_t index_of(const msg::SensorSample& m) { return m.sequence_number(); }
uint64_t index_of(const msg::ActuatorCommand& m) { return m.sequence_number(); }
uint64_t index_of(const msg::ControllerState& m) { return m.sequence_number(); }
uint64_t index_of(const msg::SafetyStatus& m) { return m.sequence_number(); }
uint64_t index_of(const msg::SafetyEvent& m) { return m.sequence_number(); }
uint64_t index_of(const msg::OperatorRequest& m) { return m.request_id(); }
uint64_t index_of(const msg::OperatorResponse& m) { return m.request_id(); }
uint64_t index_of(const msg::Heartbeat& m) { return m.counter(); }

}  // namespace talus::testing
