#include "talus/safety/state_machine.hpp"

#include <cstdarg>
#include <cstdio>
#include <cstring>

#include "talus/safety/names.hpp"
#include "talus/safety/policy.hpp"

namespace talus::safety {
namespace {

template <std::size_t N>
void put(std::array<char, N>& dst, const char* fmt, ...) __attribute__((format(printf, 2, 3)));
template <std::size_t N>
void put(std::array<char, N>& dst, const char* fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(dst.data(), N, fmt, ap);
  va_end(ap);
}

bool latched_state(msg::SafetyState s) { return s == msg::SAFETY_STATE_TRIPPED || s == msg::SAFETY_STATE_ESTOPPED; }

Transition make(msg::SafetyState from, msg::SafetyState to, const Trip& cause) {
  Transition t;
  t.happened = true;
  t.from = from;
  t.to = to;
  t.cause = cause;
  return t;
}

// Entering a latched state from DISARMED: what holds already is not a cause.
void note_preexisting(MachineState& m, const ConditionList& active, const Trip& cause) {
  m.preexisting.clear();
  if (m.state != msg::SAFETY_STATE_DISARMED && m.state != msg::SAFETY_STATE_BOOT) return;
  for (const auto& c : active) {
    if (!(c.reason == cause.reason && c.device_id == cause.device_id)) m.preexisting.add(c);
  }
}

void forget_cleared_preexisting(MachineState& m, const ConditionList& active) {
  ConditionList keep;
  for (const auto& p : m.preexisting) {
    if (active.contains(p.reason, p.device_id)) keep.add(p);
  }
  m.preexisting = keep;
}

// ESTOPPED keeps what was latched before (a trip followed by an e-stop shows both), cause first.
void latch_estop(MachineState& m, const Trip& cause) {
  LatchedList next;
  next.add(cause);
  if (latched_state(m.state)) {
    for (const auto& t : m.latched) next.add(t);
  }
  m.latched = next;
  m.state = msg::SAFETY_STATE_ESTOPPED;
}

// A decision that leaves the state as it is: refused, or accepted with nothing to do.
Decision unchanged(const MachineState& m, bool accepted, const char* fmt, va_list ap)
    __attribute__((format(printf, 3, 0)));
Decision unchanged(const MachineState& m, bool accepted, const char* fmt, va_list ap) {
  Decision d;
  d.accepted = accepted;
  d.resulting = m.state;
  std::vsnprintf(d.reason.data(), d.reason.size(), fmt, ap);
  return d;
}

Decision refuse(const MachineState& m, const char* fmt, ...) __attribute__((format(printf, 2, 3)));
Decision refuse(const MachineState& m, const char* fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  const Decision d = unchanged(m, false, fmt, ap);
  va_end(ap);
  return d;
}

Decision accept_noop(const MachineState& m, const char* fmt, ...) __attribute__((format(printf, 2, 3)));
Decision accept_noop(const MachineState& m, const char* fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  const Decision d = unchanged(m, true, fmt, ap);
  va_end(ap);
  return d;
}

Decision accept_to(const MachineState& m, msg::SafetyState to, const OperatorInput& in, bool permissive,
                   const Trip& cause, const char* what) {
  Decision d;
  d.accepted = true;
  d.resulting = to;
  d.permissive = permissive;
  d.transition = make(m.state, to, cause);
  put(d.transition.operator_id, "%s", in.operator_id);
  if (in.reason[0]) put(d.transition.reason, "%s by %s: %s", what, in.operator_id, in.reason);
  else put(d.transition.reason, "%s by %s", what, in.operator_id);
  std::memcpy(d.reason.data(), d.transition.reason.data(), d.reason.size());
  return d;
}

// A request older than the limit (or from a clock far ahead) must not arm or reset.
bool too_old(const OperatorInput& in, int64_t now_real_ns, int64_t max_age_ns, double* age_s) {
  const int64_t age = now_real_ns - in.publish_time_ns;
  *age_s = static_cast<double>(age) * 1e-9;
  return age > max_age_ns || age < -max_age_ns;
}

}  // namespace

Transition StateMachine::start(MachineState& m, const Restored& r, int64_t real_ns) {
  const msg::SafetyState from = m.state;
  Transition t;
  if (latched_state(r.state) && !r.latched.empty()) {
    m.state = r.state;
    m.latched = r.latched;
    t = make(from, m.state, r.latched[0]);
    put(t.reason, "restored from the event log: %s latched (%s)", state_name(r.state),
        reason_name(r.latched[0].reason));
  } else {
    m.state = msg::SAFETY_STATE_DISARMED;
    m.latched.clear();
    Trip none;
    none.time_ns = real_ns;
    t = make(from, m.state, none);
    put(t.reason, "supervisor started");
  }
  return t;
}

bool StateMachine::on_conditions(MachineState& m, const ConditionList& active, Transition& t) {
  if (m.state == msg::SAFETY_STATE_BOOT) return false;
  forget_cleared_preexisting(m, active);
  for (const auto& c : active) {
    const bool estop = is_estop_reason(c.reason);
    if (estop && m.state != msg::SAFETY_STATE_ESTOPPED) {
      t = make(m.state, msg::SAFETY_STATE_ESTOPPED, c);
      put(t.reason, "%s", c.detail.data());
      note_preexisting(m, active, c);
      latch_estop(m, c);
      return true;
    }
    if (m.state == msg::SAFETY_STATE_ARMED) {
      t = make(m.state, msg::SAFETY_STATE_TRIPPED, c);
      put(t.reason, "%s", c.detail.data());
      m.state = msg::SAFETY_STATE_TRIPPED;
      m.latched.clear();
      m.latched.add(c);
      m.preexisting.clear();
      return true;
    }
    if (latched_state(m.state) && !m.latched.contains(c.reason, c.device_id) &&
        !m.preexisting.contains(c.reason, c.device_id) && m.latched.size() < LatchedList::kCapacity) {
      t = make(m.state, m.state, c);
      t.latched_only = true;
      put(t.reason, "also: %s", c.detail.data());
      m.latched.add(c);
      return true;
    }
    // DISARMED (or a cause already latched): nothing moves, the condition only blocks arming.
  }
  return false;
}

Decision StateMachine::decide(const MachineState& m, const OperatorInput& in, const Permission& prearm,
                              const Permission& clear, int64_t now_real_ns, int64_t max_age_ns) {
  const char* state = state_name(m.state);
  const Trip none;
  // An e-stop is never refused, whoever asks and however late it arrives.
  if (in.command == msg::OPERATOR_ESTOP) {
    const Trip cause = make_trip(msg::TRIP_OPERATOR_ESTOP, msg::DEVICE_LEFT, 0.0, 0.0, now_real_ns, 0,
                                 "operator e-stop by %.30s: %.50s", in.operator_id[0] ? in.operator_id : "unknown",
                                 in.reason[0] ? in.reason : "no reason given");
    if (m.state != msg::SAFETY_STATE_ESTOPPED) {
      return accept_to(m, msg::SAFETY_STATE_ESTOPPED, in, false, cause, "e-stop");
    }
    if (!m.latched.find(msg::TRIP_OPERATOR_ESTOP)) {
      Decision d = accept_to(m, msg::SAFETY_STATE_ESTOPPED, in, false, cause, "e-stop");
      d.transition.latched_only = true;
      return d;
    }
    return accept_noop(m, "already ESTOPPED");
  }
  if (in.operator_id[0] == '\0')
    return refuse(m, "%s refused: operator identity (operator_id) is required", command_name(in.command));
  if (m.state == msg::SAFETY_STATE_BOOT)
    return refuse(m, "%s refused: supervisor still starting", command_name(in.command));

  double age_s = 0;
  switch (in.command) {
    case msg::OPERATOR_ARM:
      if (m.state == msg::SAFETY_STATE_ARMED) return accept_noop(m, "already ARMED (by %s)", m.armed_by.data());
      if (latched_state(m.state)) {
        return refuse(m, "arm refused: %s latched (%.60s); reset first", state,
                      m.latched.empty() ? "" : m.latched[0].detail.data());
      }
      if (too_old(in, now_real_ns, max_age_ns, &age_s)) {
        return refuse(m, "arm refused: request is %.1f s old (limit %.1f s)", age_s, max_age_ns * 1e-9);
      }
      if (!prearm.ok) return refuse(m, "arm refused: pre-arm: %.100s", prearm.why_not);
      return accept_to(m, msg::SAFETY_STATE_ARMED, in, true, none, "armed");
    case msg::OPERATOR_DISARM:
      if (m.state == msg::SAFETY_STATE_ARMED)
        return accept_to(m, msg::SAFETY_STATE_DISARMED, in, false, none, "disarmed");
      return accept_noop(m, "already not armed (%s)", state);
    case msg::OPERATOR_RESET:
      if (m.state == msg::SAFETY_STATE_ARMED) return refuse(m, "reset refused: nothing to reset while ARMED");
      if (m.state == msg::SAFETY_STATE_DISARMED) return accept_noop(m, "nothing latched (DISARMED)");
      if (too_old(in, now_real_ns, max_age_ns, &age_s)) {
        return refuse(m, "reset refused: request is %.1f s old (limit %.1f s)", age_s, max_age_ns * 1e-9);
      }
      if (!clear.ok) return refuse(m, "reset refused: %.110s", clear.why_not);
      return accept_to(m, msg::SAFETY_STATE_DISARMED, in, true, none, "reset");
    case msg::OPERATOR_SELECT_LAW:
      if (m.state == msg::SAFETY_STATE_ARMED) return refuse(m, "law selection refused while ARMED; disarm first");
      return accept_noop(m, "no objection while %s (talus-controller selects the law)", state);
    case msg::OPERATOR_ESTOP:
      break;  // handled above
  }
  return refuse(m, "unknown command");
}

void StateMachine::commit(MachineState& m, const Decision& d, int64_t real_ns, const ConditionList& active) {
  if (!d.accepted || !d.transition.happened) return;
  const auto& t = d.transition;
  if (t.latched_only) {
    if (m.latched.size() < LatchedList::kCapacity) m.latched.add(t.cause);
    return;
  }
  switch (t.to) {
    case msg::SAFETY_STATE_ESTOPPED:
      note_preexisting(m, active, t.cause);
      latch_estop(m, t.cause);
      break;
    case msg::SAFETY_STATE_ARMED:
      m.state = msg::SAFETY_STATE_ARMED;
      std::memcpy(m.armed_by.data(), t.operator_id.data(), m.armed_by.size());
      m.armed_time_ns = real_ns;
      break;
    case msg::SAFETY_STATE_DISARMED:
      m.state = msg::SAFETY_STATE_DISARMED;
      m.latched.clear();
      m.preexisting.clear();
      break;
    default:
      m.state = t.to;
      break;
  }
}

}  // namespace talus::safety
