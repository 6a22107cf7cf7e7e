#pragma once
// talus-sim --rig: the rig's own software stepped in one process, without DDS. The bridge's
// backend, built from bridge.yaml, and the controller's law, built from controller.yaml,
// exchange the very SensorSample / ActuatorCommand values the processes exchange over DDS,
// through the bridge's OutputGate, one tick at a time. A lockstep run of talus-bridge and
// talus-controller with the same files integrates the same trajectory (tests/integration).
#include <cstdint>
#include <string>
#include <vector>

namespace talus::simrun {

struct RigOptions {
  std::string config_dir;         // talus.yaml, bridge.yaml, controller.yaml
  std::string bridge_config;      // "" = <config_dir>/bridge.yaml
  std::string controller_config;  // "" = <config_dir>/controller.yaml
  std::string device;             // "" = the files' device
  std::string backend;            // "" = bridge.yaml's (sim-sea | sim-cable | replay)
  std::string law;                // "" = controller.yaml's
  std::string safety_config;      // "" = <config_dir>/safety.yaml: the supervisor's limits checked every tick
  // The supervisor's verdict over simulated time: DISARMED before the first arming, ARMED from
  // each time in arm_at_s, DISARMED again from each in disarm_at_s ({} = armed from the start).
  std::vector<double> arm_at_s;
  std::vector<double> disarm_at_s;
  uint64_t ticks = 0;        // run length in bridge ticks (0: from duration_s)
  double duration_s = 10.0;  // simulated seconds when ticks == 0
  std::string mcap_path;     // "" = no recording; else the trial as talus-record writes it
  std::string csv_path;      // "" = none; one row per tick (truth, measurement, command)
  bool progress = true;
  bool as_json = false;
};

// Returns the process exit code (0 ok, 2 law fault or backend end before the run length). A limit
// the supervisor would have tripped on is reported (text and --json "trips"), not an error.
int run_rig(const RigOptions& o);

}  // namespace talus::simrun
