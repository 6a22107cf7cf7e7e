#include "talus/safety/requests.hpp"

#include <cstdio>

#include "talus/safety/names.hpp"

namespace talus::safety {
namespace {

bool write(Supervisor& sup, EventSink& log, RequestHost& host, const RequestRecord& r) {
  const bool ok = log.write(r);
  sup.on_log_result(ok, ok ? "" : log.error(), host.monotonic_ns());
  return ok;
}

bool write_request(Supervisor& sup, EventSink& log, RequestHost& host, const OperatorInput& in, bool accepted,
                   const char* response) {
  RequestRecord r;
  r.kind = RequestRecord::Kind::Request;
  r.time_ns = host.realtime_ns();
  r.state = &sup.machine();
  r.request = &in;
  r.accepted = accepted;
  r.response = response;
  return write(sup, log, host, r);
}

bool write_transition(Supervisor& sup, EventSink& log, RequestHost& host, const OperatorInput& in, const Transition& t,
                      const MachineState& state) {
  RequestRecord r;
  r.kind = RequestRecord::Kind::Transition;
  r.time_ns = host.realtime_ns();
  r.state = &state;
  r.request = &in;
  r.transition = &t;
  return write(sup, log, host, r);
}

RequestResult result(const Supervisor& sup, bool accepted, const char* fmt, const char* a, const char* b = "") {
  RequestResult out;
  out.accepted = accepted;
  out.resulting = sup.state();
  std::snprintf(out.reason.data(), out.reason.size(), fmt, a, b);
  return out;
}

}  // namespace

RequestResult refuse_request(Supervisor& sup, const OperatorInput& in, const char* why, EventSink& log,
                             RequestHost& host) {
  write_request(sup, log, host, in, false, why);
  return result(sup, false, "%s", why);
}

RequestResult handle_request(Supervisor& sup, const OperatorInput& in, EventSink& log, RequestHost& host) {
  host.evaluate(false);  // decide on the freshest conditions
  const Decision d = sup.decide(in, host.monotonic_ns(), host.realtime_ns());
  const char* reason = d.reason.data();

  if (!d.accepted || !d.transition.happened) {
    if (!write_request(sup, log, host, in, d.accepted, reason)) {
      host.evaluate(true);
      if (d.accepted) return result(sup, true, "%s (event log write failed: %s)", reason, log.error());
    }
    return result(sup, d.accepted, "%s", reason);
  }

  if (d.permissive) {
    // Durable first: the record states the result it will have once committed.
    MachineState after = sup.machine();
    StateMachine::commit(after, d, host.realtime_ns(), sup.conditions());
    if (!write_transition(sup, log, host, in, d.transition, after)) {
      host.evaluate(true);
      return result(sup, false, "%s refused: event log write failed: %s", command_name(in.command), log.error());
    }
    // The fsync may have taken long (a busy disk): take what arrived meanwhile and decide
    // again on it, so the permission rests on the freshest data.
    host.take_inputs();
    const Decision again = sup.decide(in, host.monotonic_ns(), host.realtime_ns());
    if (!again.accepted || !again.transition.happened || again.transition.to != d.transition.to) {
      char why[192];
      std::snprintf(why, sizeof(why), "withdrawn after logging: %s", again.reason.data());
      write_request(sup, log, host, in, false, why);
      return result(sup, false, "%s", why);
    }
    sup.commit(again, host.realtime_ns());
    host.announce(again.transition);
    host.evaluate(true);
    host.publish_event(again.transition);
    return result(sup, true, "%s", reason);
  }

  // Restrictive (disarm, e-stop): in force at once, then recorded.
  sup.commit(d, host.realtime_ns());
  host.publish_status();
  host.announce(d.transition);
  RequestResult out = write_transition(sup, log, host, in, d.transition, sup.machine())
                          ? result(sup, true, "%s", reason)
                          : result(sup, true, "%s (event log write failed: %s)", reason, log.error());
  host.publish_event(d.transition);
  host.evaluate(true);
  out.resulting = sup.state();
  return out;
}

}  // namespace talus::safety
