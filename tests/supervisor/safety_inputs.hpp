#pragma once
// Healthy supervisor inputs for the unit tests of tests/supervisor (monitor_test.cpp,
// requests_test.cpp): parameters for one left device, valid samples, commands, heartbeats.
#include <cmath>
#include <cstdint>

#include "talus/safety/ankle.hpp"
#include "talus/safety/monitor.hpp"
#include "talus/safety/params.hpp"
#include "talus/safety/state_machine.hpp"

namespace talus::safety::test_inputs {

constexpr int64_t kMs = 1'000'000;
constexpr int64_t kReal = 1'800'000'000'000'000'000;

inline SupervisorParams params(msg::DeviceKind kind = msg::DEVICE_KIND_SERIES_ELASTIC) {
  SupervisorParams p;
  p.devices[0] = {true, kind};
  p.required = {{msg::ROLE_BRIDGE, "left"}, {msg::ROLE_CONTROLLER, "left"}};
  p.own_pid = 100;
  p.own_host = "here";
  p.series_elastic.thermal.initial_fraction = 0.0;  // cold motor unless a test says otherwise
  p.cable.thermal.initial_fraction = 0.0;
  return p;
}

// A healthy series-elastic sample: ankle at theta (heel at -L sin theta), everything valid.
inline msg::SensorSample sea_sample(uint64_t seq, double theta_rad = 0.0) {
  msg::SensorSample s;
  s.device_id(msg::DEVICE_LEFT);
  s.device_kind(msg::DEVICE_KIND_SERIES_ELASTIC);
  s.sequence_number(seq);
  s.hw_time_ns(static_cast<int64_t>(seq) * kMs);
  s.heel_position_m(-kHeelLeverM * std::sin(theta_rad));
  s.transmission_position_m(s.heel_position_m() - 0.001);
  s.spring_deflection_m(0.001 + 1e-9 * static_cast<double>(seq));  // a live reading changes
  s.motor_current_a(0.5);
  auto& v = s.valid();
  v.transmission(true);
  v.spring(true);
  v.motor_current(true);
  return s;
}

inline msg::SensorSample cable_sample(uint64_t seq) {
  msg::SensorSample s;
  s.device_id(msg::DEVICE_LEFT);
  s.device_kind(msg::DEVICE_KIND_CABLE);
  s.sequence_number(seq);
  s.hw_time_ns(static_cast<int64_t>(seq) * kMs);
  s.cable_tension_n(20.0 + 1e-6 * static_cast<double>(seq));
  s.motor_current_a(0.5);
  auto& v = s.valid();
  v.ankle(true);
  v.motor_angle(true);
  v.cable_tension(true);
  v.motor_current(true);
  return s;
}

inline msg::ActuatorCommand command(uint64_t answers, double current = 1.0) {
  msg::ActuatorCommand c;
  c.device_id(msg::DEVICE_LEFT);
  c.sequence_number(answers);
  c.sample_sequence_number(answers);
  c.mode(msg::MODE_TRACKING);
  c.motor_current_a(current);
  return c;
}

// An operator's ARM, as the request protocol hands it to Supervisor::decide.
inline OperatorInput arm_request(const char* operator_id = "alice") {
  OperatorInput in;
  in.command = msg::OPERATOR_ARM;
  in.operator_id = operator_id;
  in.publish_time_ns = kReal;
  return in;
}

inline HeartbeatInput hb(msg::ProcessRole role, const char* instance, bool healthy = true) {
  HeartbeatInput h;
  h.role = role;
  h.instance = instance;
  h.pid = 7;
  h.host = "here";
  h.healthy = healthy;
  h.status_text = healthy ? "ok" : "law diverged";
  h.loop_period_ns = 1'000'000;
  return h;
}

}  // namespace talus::safety::test_inputs
