#pragma once
// The supervisor's checks of one device, offline: its own Monitor over safety.yaml's limits, fed
// every sample and command at the caller's (simulated) time. Offline (talus-sim --rig, the arming
// tests) there are no processes and no network, so the conditions about them (heartbeats,
// liveliness, stale or late data, deadlines, publishers, the event log, e-stops) are not counted:
// only what the device's motion and the law's commands can violate. The first trip is kept, as
// the supervisor would latch it.
#include <cmath>
#include <cstdint>

#include "talus/safety/monitor.hpp"

namespace talus::safety {

// The reasons a device's motion or its law's commands can give (not processes, transport, e-stops).
bool is_device_condition(msg::TripReason r);

class DeviceWatch {
 public:
  DeviceWatch(const SupervisorParams& p, msg::DeviceId device);

  // One tick; the highest-ranked device condition now, or nullptr.
  const Trip* tick(const msg::SensorSample& s, const msg::ActuatorCommand& c, int64_t now_ns, bool armed);

  bool tripped() const { return tripped_; }
  const Trip& first() const { return first_; }  // valid when tripped()
  bool first_armed() const { return first_armed_; }
  uint64_t ticks_tripped() const { return ticks_tripped_; }
  // The ankle angle the supervisor computes, extremes over the armed ticks [rad] (min > max: none).
  double min_ankle_armed_rad() const { return min_ankle_rad_; }
  double max_ankle_armed_rad() const { return max_ankle_rad_; }

 private:
  Monitor mon_;
  msg::DeviceId device_;
  ConditionList conditions_, warnings_;
  bool tripped_ = false, first_armed_ = false;
  Trip first_{};
  uint64_t ticks_tripped_ = 0;
  double max_ankle_rad_ = -INFINITY, min_ankle_rad_ = INFINITY;
};

}  // namespace talus::safety
