#pragma once
// config/bridge.yaml, validated before anything starts.
#include <memory>
#include <string>

#include "talus/bridge/backend.hpp"
#include "talus/bridge/output_gate.hpp"
#include "talus/bridge/replay_backend.hpp"
#include "talus/bridge/sim_cable_backend.hpp"
#include "talus/bridge/sim_sea_backend.hpp"
#include "talus/bridge/udp_backend.hpp"
#include "talus/config.hpp"
#include "talus/loop.hpp"
#include "talus/realtime.hpp"
#include "talus/system_config.hpp"

namespace talus::bridge {

struct BridgeConfig {
  std::string file;
  DeviceConfig device;
  std::string backend;            // sim-sea | sim-cable | replay | udp (bridge.yaml `simulated`: by the device kind)
  int64_t period_ns = 1'000'000;  // 1 kHz
  bool lockstep = false;
  int64_t lockstep_timeout_ns = 1'000'000'000;
  bool lockstep_wait_supervisor = true;     // lockstep: also wait for the verdict on each sample
  int64_t lockstep_resend_ns = 20'000'000;  // lockstep: publish the sample again after this long unanswered
  int64_t command_wait_ns = 500'000;        // realtime: wait this long after publishing for the answer
  int64_t max_catch_up_ticks = 50;  // realtime: ticks missed by a late wake-up run back to back up to this far behind
  RealtimeSettings realtime{};
  // Before it publishes anything, the bridge listens this long for the heartbeat of another
  // bridge of its device (on any host) and refuses to start if there is one; 0: no check.
  int64_t duplicate_check_ns = 1'000'000'000;
  GateParams gate{};
  SimSeaOptions sim_sea{};
  SimCableOptions sim_cable{};
  UdpOptions udp{};
  ReplayOptions replay{};
};

// Reads `file`; `backend_override` / `device_override` (from flags) win when not empty.
BridgeConfig load_bridge_config(const std::string& file, const SystemConfig& sys, const std::string& device_override,
                                const std::string& backend_override);

std::unique_ptr<Backend> make_backend(const BridgeConfig& cfg);

}  // namespace talus::bridge
