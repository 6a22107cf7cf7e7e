// JSON of the contract samples, built field by field through the generated accessors from
// tests/support/contract_samples.cpp (not through any Talus decoder): the expected values for
// the independent node check and for talus_trialfile's own CDR decoder.
// 64-bit integers are strings (JSON numbers lose precision past 2^53), enums their numbers.
#include "expected_json.hpp"

namespace talus::testing {
using nlohmann::json;
namespace {

std::string s64(int64_t v) { return std::to_string(v); }
std::string u64(uint64_t v) { return std::to_string(v); }
template <typename E>
int e(E v) {
  return static_cast<int>(v);
}

json trip(const msg::Trip& t) {
  return {{"reason", e(t.reason())},
          {"device_id", e(t.device_id())},
          {"value", t.value()},
          {"limit", t.limit()},
          {"time_ns", s64(t.time_ns())},
          {"sample_sequence_number", u64(t.sample_sequence_number())},
          {"detail", t.detail().to_string()}};
}

}  // namespace

json to_json(const msg::SensorSample& m) {
  const auto& r = m.raw();
  const auto& c = m.counters();
  const auto& v = m.valid();
  const auto& t = m.truth();
  return {
      {"device_id", e(m.device_id())},
      {"device_kind", e(m.device_kind())},
      {"sequence_number", u64(m.sequence_number())},
      {"hw_time_ns", s64(m.hw_time_ns())},
      {"publish_time_ns", s64(m.publish_time_ns())},
      {"transmission_position_m", m.transmission_position_m()},
      {"transmission_velocity_mps", m.transmission_velocity_mps()},
      {"heel_position_m", m.heel_position_m()},
      {"heel_velocity_mps", m.heel_velocity_mps()},
      {"spring_deflection_m", m.spring_deflection_m()},
      {"motor_current_a", m.motor_current_a()},
      {"arch_fsr_v", m.arch_fsr_v()},
      {"ankle_angle_rad", m.ankle_angle_rad()},
      {"ankle_velocity_radps", m.ankle_velocity_radps()},
      {"motor_angle_rad", m.motor_angle_rad()},
      {"motor_velocity_radps", m.motor_velocity_radps()},
      {"cable_tension_n", m.cable_tension_n()},
      {"heel_fsr_v", m.heel_fsr_v()},
      {"toe_fsr_v", m.toe_fsr_v()},
      {"raw",
       {{"motor_encoder_counts", r.motor_encoder_counts()},
        {"spring_pot_adc", r.spring_pot_adc()},
        {"arch_fsr_adc", r.arch_fsr_adc()},
        {"motor_current_adc", r.motor_current_adc()},
        {"ankle_encoder_counts", r.ankle_encoder_counts()},
        {"load_cell_adc", r.load_cell_adc()},
        {"heel_fsr_adc", r.heel_fsr_adc()},
        {"toe_fsr_adc", r.toe_fsr_adc()}}},
      {"hw_estop_active", m.hw_estop_active()},
      {"applied_current_a", m.applied_current_a()},
      {"applied_command_sequence_number", u64(m.applied_command_sequence_number())},
      {"output_gate", e(m.output_gate())},
      {"applied_current_clamped", m.applied_current_clamped()},
      {"counters",
       {{"commands_applied", c.commands_applied()},
        {"commands_rejected", c.commands_rejected()},
        {"commands_clamped", c.commands_clamped()},
        {"commands_late", c.commands_late()},
        {"watchdog_zeroed_ticks", c.watchdog_zeroed_ticks()},
        {"frames_corrupt", c.frames_corrupt()},
        {"frames_late", c.frames_late()},
        {"frames_duplicate", c.frames_duplicate()},
        {"frames_missing", c.frames_missing()},
        {"overruns", c.overruns()},
        {"status_foreign", c.status_foreign()},
        {"commands_foreign", c.commands_foreign()},
        {"conflict_zeroed_ticks", c.conflict_zeroed_ticks()},
        {"answers_late", c.answers_late()}}},
      {"valid",
       {{"transmission", v.transmission()},
        {"spring", v.spring()},
        {"motor_current", v.motor_current()},
        {"arch_fsr", v.arch_fsr()},
        {"ankle", v.ankle()},
        {"motor_angle", v.motor_angle()},
        {"cable_tension", v.cable_tension()},
        {"heel_fsr", v.heel_fsr()},
        {"toe_fsr", v.toe_fsr()}}},
      {"truth",
       {{"present", t.present()},
        {"heel_position_m", t.heel_position_m()},
        {"heel_velocity_mps", t.heel_velocity_mps()},
        {"transmission_position_m", t.transmission_position_m()},
        {"ankle_angle_rad", t.ankle_angle_rad()},
        {"cable_tension_n", t.cable_tension_n()},
        {"disturbance_n", t.disturbance_n()},
        {"gait_phase", t.gait_phase()},
        {"stride_period_s", t.stride_period_s()}}},
  };
}

json to_json(const msg::ActuatorCommand& m) {
  return {{"device_id", e(m.device_id())},
          {"sequence_number", u64(m.sequence_number())},
          {"sample_sequence_number", u64(m.sample_sequence_number())},
          {"sample_hw_time_ns", s64(m.sample_hw_time_ns())},
          {"publish_time_ns", s64(m.publish_time_ns())},
          {"law", e(m.law())},
          {"mode", e(m.mode())},
          {"motor_current_a", m.motor_current_a()},
          {"force_n", m.force_n()},
          {"torque_nm", m.torque_nm()},
          {"saturated", m.saturated()},
          {"compute_time_ns", s64(m.compute_time_ns())}};
}

json to_json(const msg::ControllerState& m) {
  json est = json::array();
  for (double d : m.adaptive_estimates()) est.push_back(d);
  return {{"device_id", e(m.device_id())},
          {"sequence_number", u64(m.sequence_number())},
          {"sample_sequence_number", u64(m.sample_sequence_number())},
          {"publish_time_ns", s64(m.publish_time_ns())},
          {"law", e(m.law())},
          {"mode", e(m.mode())},
          {"tracked", e(m.tracked())},
          {"reference", m.reference()},
          {"measured", m.measured()},
          {"error", m.error()},
          {"gait_phase", m.gait_phase()},
          {"stride_period_s", m.stride_period_s()},
          {"stride_count", m.stride_count()},
          {"active_sublaw", e(m.active_sublaw())},
          {"healthy_reference", m.healthy_reference()},
          {"perturbation_prescribed", m.perturbation_prescribed()},
          {"cable_slack", m.cable_slack()},
          {"disturbance_estimate", m.disturbance_estimate()},
          {"adaptive_estimates", est},
          {"force_command_n", m.force_command_n()},
          {"current_command_a", m.current_command_a()},
          {"current_saturated", m.current_saturated()},
          {"reference_blending", m.reference_blending()},
          {"fault_reason", m.fault_reason().to_string()}};
}

json to_json(const msg::SafetyStatus& m) {
  json active = json::array(), latched = json::array();
  for (const auto& t : m.active_trips()) active.push_back(trip(t));
  for (const auto& t : m.latched_trips()) latched.push_back(trip(t));
  const auto& l = m.limits();
  return {{"sequence_number", u64(m.sequence_number())},
          {"publish_time_ns", s64(m.publish_time_ns())},
          {"state", e(m.state())},
          {"motion_permitted", m.motion_permitted()},
          {"prearm_ok", m.prearm_ok()},
          {"active_trips", active},
          {"latched_trips", latched},
          {"limits",
           {{"ankle_angle_min_rad", l.ankle_angle_min_rad()},
            {"ankle_angle_max_rad", l.ankle_angle_max_rad()},
            {"ankle_angle_warn_band_rad", l.ankle_angle_warn_band_rad()},
            {"ankle_velocity_max_radps", l.ankle_velocity_max_radps()},
            {"motor_current_peak_a", l.motor_current_peak_a()},
            {"motor_current_continuous_a", l.motor_current_continuous_a()},
            {"commanded_current_max_a", l.commanded_current_max_a()},
            {"spring_deflection_max_m", l.spring_deflection_max_m()},
            {"cable_tension_max_n", l.cable_tension_max_n()},
            {"transmission_min_m", l.transmission_min_m()},
            {"transmission_max_m", l.transmission_max_m()},
            {"sample_stale_s", l.sample_stale_s()},
            {"command_stale_s", l.command_stale_s()},
            {"heartbeat_timeout_s", l.heartbeat_timeout_s()}}},
          {"evaluated_sample_sequence_number",
           {u64(m.evaluated_sample_sequence_number()[0]), u64(m.evaluated_sample_sequence_number()[1])}},
          {"armed_by", m.armed_by().to_string()},
          {"state_reason", m.state_reason().to_string()}};
}

json to_json(const msg::SafetyEvent& m) {
  return {{"sequence_number", u64(m.sequence_number())},
          {"time_ns", s64(m.time_ns())},
          {"from_state", e(m.from_state())},
          {"to_state", e(m.to_state())},
          {"cause", trip(m.cause())},
          {"operator_id", m.operator_id().to_string()},
          {"reason", m.reason().to_string()}};
}

json to_json(const msg::OperatorRequest& m) {
  return {{"request_id", u64(m.request_id())}, {"publish_time_ns", s64(m.publish_time_ns())},
          {"command", e(m.command())},         {"law", e(m.law())},
          {"device_id", e(m.device_id())},     {"operator_id", m.operator_id().to_string()},
          {"origin", m.origin().to_string()},  {"reason", m.reason().to_string()}};
}

json to_json(const msg::OperatorResponse& m) {
  return {{"request_id", u64(m.request_id())},
          {"origin", m.origin().to_string()},
          {"publish_time_ns", s64(m.publish_time_ns())},
          {"command", e(m.command())},
          {"accepted", m.accepted()},
          {"resulting_state", e(m.resulting_state())},
          {"reason", m.reason().to_string()}};
}

json to_json(const msg::Heartbeat& m) {
  const auto& l = m.loop();
  return {{"role", e(m.role())},
          {"instance", m.instance().to_string()},
          {"pid", m.pid()},
          {"host", m.host().to_string()},
          {"counter", u64(m.counter())},
          {"publish_time_ns", s64(m.publish_time_ns())},
          {"healthy", m.healthy()},
          {"status_text", m.status_text().to_string()},
          {"loop",
           {{"period_ns", s64(l.period_ns())},
            {"cycles", u64(l.cycles())},
            {"overruns", u64(l.overruns())},
            {"jitter_p50_ns", s64(l.jitter_p50_ns())},
            {"jitter_p99_ns", s64(l.jitter_p99_ns())},
            {"jitter_max_ns", s64(l.jitter_max_ns())},
            {"latency_p50_ns", s64(l.latency_p50_ns())},
            {"latency_p99_ns", s64(l.latency_p99_ns())},
            {"latency_max_ns", s64(l.latency_max_ns())}}}};
}

json expected_json(const std::string& type_name, uint64_t n) {
  auto one = [n](auto m) {
    fill(m, n);
    return to_json(m);
  };
  if (type_name == "talus::msg::SensorSample") return one(msg::SensorSample{});
  if (type_name == "talus::msg::ActuatorCommand") return one(msg::ActuatorCommand{});
  if (type_name == "talus::msg::ControllerState") return one(msg::ControllerState{});
  if (type_name == "talus::msg::SafetyStatus") return one(msg::SafetyStatus{});
  if (type_name == "talus::msg::SafetyEvent") return one(msg::SafetyEvent{});
  if (type_name == "talus::msg::OperatorRequest") return one(msg::OperatorRequest{});
  if (type_name == "talus::msg::OperatorResponse") return one(msg::OperatorResponse{});
  if (type_name == "talus::msg::Heartbeat") return one(msg::Heartbeat{});
  return nullptr;
}

const std::vector<std::string>& contract_type_names() {
  static const std::vector<std::string> names = {"talus::msg::SensorSample",     "talus::msg::ActuatorCommand",
                                                 "talus::msg::ControllerState",  "talus::msg::SafetyStatus",
                                                 "talus::msg::SafetyEvent",      "talus::msg::OperatorRequest",
                                                 "talus::msg::OperatorResponse", "talus::msg::Heartbeat"};
  return names;
}

}  // namespace talus::testing
