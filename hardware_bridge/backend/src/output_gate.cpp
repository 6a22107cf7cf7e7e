#include "talus/bridge/output_gate.hpp"

#include <cmath>
#include <stdexcept>

namespace talus::bridge {

void validate(const GateParams& p) {
  if (p.command_watchdog_ns <= 0) throw std::invalid_argument("command_watchdog must be positive");
  if (p.supervisor_timeout_ns <= 0) throw std::invalid_argument("supervisor_timeout must be positive");
  if (p.max_command_age_samples < 1) throw std::invalid_argument("max_command_age_samples must be >= 1");
  if (!(p.hardware_current_limit_a > 0)) throw std::invalid_argument("hardware_current_limit_a must be positive");
  if (!(p.reject_above_a >= p.hardware_current_limit_a)) {
    throw std::invalid_argument("reject_above_a must be >= hardware_current_limit_a");
  }
}

OutputGate::OutputGate(msg::DeviceId device, const GateParams& p) : device_(device), p_(p) { validate(p); }

void OutputGate::on_status(const StatusInput& s) {
  if (s.source != SampleSource::Sole) {
    counters_.status_foreign(counters_.status_foreign() + 1);
    return;
  }
  status_ = s;
}

void OutputGate::on_command(const CommandInput& c) {
  if (c.source != SampleSource::Sole) {
    counters_.commands_foreign(counters_.commands_foreign() + 1);
    return;
  }
  const bool ok = c.device_id == device_ && std::isfinite(c.current_a) && std::fabs(c.current_a) <= p_.reject_above_a;
  if (!ok) {
    counters_.commands_rejected(counters_.commands_rejected() + 1);
    newest_rejected_ = true;
    return;
  }
  newest_rejected_ = false;
  last_good_ = c;
}

GateDecision OutputGate::decide(int64_t now_ns, uint64_t latest_sample, bool hw_estop) {
  GateDecision d;
  auto zero = [&](msg::OutputGate why) {
    d.current_a = 0.0;
    d.gate = why;
    return d;
  };
  // Ranked: the most fundamental reason is reported when several hold.
  auto conflict = [&](msg::OutputGate why) {
    counters_.conflict_zeroed_ticks(counters_.conflict_zeroed_ticks() + 1);
    return zero(why);
  };
  if (hw_estop) return zero(msg::GATE_HARDWARE_ESTOP);
  if (status_writers_ > 1) return conflict(msg::GATE_SUPERVISOR_CONFLICT);
  if (!p_.assume_armed_for_tests) {
    if (!status_.present || now_ns - status_.received_ns > p_.supervisor_timeout_ns) {
      return zero(msg::GATE_SUPERVISOR_STALE);
    }
    if (status_.state != msg::SAFETY_STATE_ARMED) return zero(msg::GATE_NOT_ARMED);
  }
  if (command_writers_ > 1) return conflict(msg::GATE_COMMAND_CONFLICT);
  if (newest_rejected_) return zero(msg::GATE_COMMAND_REJECTED);
  if (!last_good_.present) return zero(msg::GATE_NO_COMMAND);
  if (now_ns - last_good_.received_ns > p_.command_watchdog_ns) {
    counters_.watchdog_zeroed_ticks(counters_.watchdog_zeroed_ticks() + 1);
    return zero(msg::GATE_COMMAND_STALE);
  }
  if (last_good_.answers_sample + p_.max_command_age_samples <= latest_sample ||
      last_good_.answers_sample > latest_sample) {
    counters_.commands_late(counters_.commands_late() + 1);
    return zero(msg::GATE_COMMAND_STALE);
  }
  if (last_good_.mode == msg::MODE_ZERO_OUTPUT || last_good_.mode == msg::MODE_FAULT) {
    return zero(msg::GATE_CONTROLLER_ZERO);
  }
  d.gate = msg::GATE_OPEN;
  d.command_sequence_number = last_good_.sequence_number;
  d.current_a = last_good_.current_a;
  if (std::fabs(d.current_a) > p_.hardware_current_limit_a) {
    d.current_a = std::copysign(p_.hardware_current_limit_a, d.current_a);
    d.clamped = true;
    counters_.commands_clamped(counters_.commands_clamped() + 1);
  }
  counters_.commands_applied(counters_.commands_applied() + 1);
  return d;
}

}  // namespace talus::bridge
