#pragma once
// Operator requests (ARM, DISARM, RESET, ESTOP, SELECT_LAW): "log, then decide, then commit".
//
//   permissive (to ARMED, out of a latched state): the record stating the state it will have is
//     made durable first; a log that fails refuses the request and nothing is committed. The
//     write may have taken long, so the inputs that arrived meanwhile are taken and the request
//     decided again; only the same verdict is committed, else it is withdrawn (and logged).
//   restrictive (DISARM, ESTOP): committed and published at once, then logged; a failed write is
//     said in the answer, the request stays in force.
//   refused, or nothing to change: logged, then answered.
//
// Pure: the event log is an abstract sink (write a record -> ok / failed), and what the process
// does around a request (clocks, evaluating and publishing, taking inputs) is a host interface,
// so the protocol is unit-tested without processes (tests/supervisor/requests_test.cpp). The
// process (supervisor/app/node.cpp) implements both over its JSON-lines EventLog and DDS.
#include <array>
#include <cstdint>

#include "talus/safety/supervisor.hpp"

namespace talus::safety {

// One event-log record a request produces.
struct RequestRecord {
  enum class Kind { Request, Transition };
  Kind kind = Kind::Request;
  int64_t time_ns = 0;                  // CLOCK_REALTIME when written
  const MachineState* state = nullptr;  // the state the record states (for a permissive
                                        // transition: the one it will have once committed)
  const OperatorInput* request = nullptr;
  bool accepted = false;                   // Kind::Request: the answer
  const char* response = "";               // Kind::Request: its reason
  const Transition* transition = nullptr;  // Kind::Transition
};

class EventSink {
 public:
  virtual ~EventSink() = default;
  // Appends `r` durably (fsync); false if that failed, error() says why.
  virtual bool write(const RequestRecord& r) = 0;
  virtual const char* error() const = 0;
};

class RequestHost {
 public:
  virtual ~RequestHost() = default;
  virtual int64_t monotonic_ns() = 0;
  virtual int64_t realtime_ns() = 0;
  // Re-evaluates the conditions, applies and records the automatic transitions, publishes the
  // status when `publish` or a transition happened.
  virtual void evaluate(bool publish) = 0;
  // Takes the inputs that arrived meanwhile (samples, commands, heartbeats, DDS counters).
  virtual void take_inputs() = 0;
  virtual void publish_status() = 0;
  // A committed transition: said on the console, then published as a SafetyEvent.
  virtual void announce(const Transition& t) = 0;
  virtual void publish_event(const Transition& t) = 0;
};

struct RequestResult {
  bool accepted = false;
  msg::SafetyState resulting = msg::SAFETY_STATE_BOOT;
  std::array<char, 256> reason{};
};

// Decides `in` on the freshest conditions and commits it as above. Every record's outcome is
// reported to the supervisor (Supervisor::on_log_result: a failure is the RECORDER_FAULT condition).
RequestResult handle_request(Supervisor& sup, const OperatorInput& in, EventSink& log, RequestHost& host);
// A request refused before it is decided (its origin is not allowed): logged, then answered.
RequestResult refuse_request(Supervisor& sup, const OperatorInput& in, const char* why, EventSink& log,
                             RequestHost& host);

}  // namespace talus::safety
