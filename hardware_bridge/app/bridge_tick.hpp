#pragma once
// The two steps of a bridge tick around the controller's answer, shared by talus-bridge and
// talus-sim --rig so the offline rig runs exactly what the process runs.
#include <cstdint>

#include "talus/bridge/backend.hpp"
#include "talus/bridge/output_gate.hpp"

namespace talus::bridge {

// What the bridge adds to the backend's sample k before publishing it: ids, the output
// applied over the interval the sample ends (`applied`), and the counters.
void stamp_sample(msg::SensorSample& s, msg::DeviceId device, uint64_t seq, const GateDecision& applied,
                  const OutputGate& gate, const Backend& backend, uint64_t overruns);

// An ActuatorCommand as the OutputGate sees it.
CommandInput command_input(const msg::ActuatorCommand& c, int64_t received_ns);

}  // namespace talus::bridge
