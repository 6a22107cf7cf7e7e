#pragma once
// The hardware interface of the bridge (cf. ros2_control's SystemInterface): a backend turns
// one tick of the device into a SensorSample and applies a current command until the next.
// Simulated backends integrate the plant over the tick; the UDP backend exchanges frames with
// an FPGA/microcontroller; the replay backend reads a recorded trial.
#include <cstdint>
#include <memory>
#include <string>

#include "talus/contracts.hpp"

namespace talus::bridge {

struct ActuatorFrame {
  double current_a = 0.0;  // motor current command [A], already through the OutputGate
  bool enable = false;     // drive enable; false whenever current_a is forced to zero by a gate
};

enum class Pacing {
  Bridge,  // the bridge's periodic loop sets the tick (simulators, replay)
  Device   // the device streams at its own rate; read() blocks until the next frame (udp)
};

class Backend {
 public:
  virtual ~Backend() = default;
  virtual std::string name() const = 0;
  virtual msg::DeviceKind device_kind() const = 0;
  virtual Pacing pacing() const { return Pacing::Bridge; }

  // Produces the sample of the next tick: for simulators, integrates the plant over one period
  // with the command last written (zero-order hold) and samples the sensors. Fills the
  // measurement, raw counts, validity, hw_estop_active, hw_time_ns and (simulators) truth;
  // the bridge fills ids, sequence numbers, publish time and the applied-output fields.
  // Returns false when the backend has ended (replay file exhausted) or lost the device
  // (timeout); `error()` says why.
  virtual bool read(msg::SensorSample& out) = 0;

  // Command for the interval starting now. Must be cheap and never block.
  virtual void write(const ActuatorFrame& frame) = 0;

  // Called when the bridge stops: leave the actuator de-energised.
  virtual void safe_stop() { write(ActuatorFrame{}); }

  virtual std::string error() const { return {}; }
  // Backend-specific counters (frames lost, corrupt, ...) folded into SensorSample.counters.
  virtual void add_counters(msg::BridgeCounters&) const {}
};

}  // namespace talus::bridge
