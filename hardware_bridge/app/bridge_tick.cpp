#include "bridge_tick.hpp"

namespace talus::bridge {

void stamp_sample(msg::SensorSample& s, msg::DeviceId device, uint64_t seq, const GateDecision& applied,
                  const OutputGate& gate, const Backend& backend, uint64_t overruns) {
  s.device_id(device);
  s.sequence_number(seq);
  s.applied_current_a(applied.current_a);
  s.applied_command_sequence_number(applied.command_sequence_number);
  s.output_gate(applied.gate);
  s.applied_current_clamped(applied.clamped);
  msg::BridgeCounters c = gate.counters();
  backend.add_counters(c);
  c.overruns(static_cast<uint32_t>(overruns));
  s.counters(c);
}

CommandInput command_input(const msg::ActuatorCommand& c, int64_t received_ns) {
  CommandInput in;
  in.present = true;
  in.device_id = c.device_id();
  in.sequence_number = c.sequence_number();
  in.answers_sample = c.sample_sequence_number();
  in.current_a = c.motor_current_a();
  in.mode = c.mode();
  in.received_ns = received_ns;
  return in;
}

}  // namespace talus::bridge
