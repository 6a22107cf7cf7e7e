#include "talus/safety/device_watch.hpp"

#include <algorithm>

namespace talus::safety {

bool is_device_condition(msg::TripReason r) {
  switch (r) {
    case msg::TRIP_NON_FINITE:
    case msg::TRIP_ANKLE_ANGLE:
    case msg::TRIP_ANKLE_VELOCITY:
    case msg::TRIP_SPRING_DEFLECTION:
    case msg::TRIP_CABLE_TENSION:
    case msg::TRIP_TRANSMISSION_TRAVEL:
    case msg::TRIP_MOTOR_CURRENT_PEAK:
    case msg::TRIP_MOTOR_CURRENT_THERMAL:
    case msg::TRIP_COMMANDED_CURRENT:
    case msg::TRIP_CONTROLLER_FAULT:
    case msg::TRIP_STUCK_SENSOR:
      return true;
    default:
      return false;
  }
}

DeviceWatch::DeviceWatch(const SupervisorParams& p, msg::DeviceId device) : mon_(p), device_(device) {}

const Trip* DeviceWatch::tick(const msg::SensorSample& s, const msg::ActuatorCommand& c, int64_t now_ns, bool armed) {
  mon_.on_sample(device_, s, now_ns);
  mon_.on_command(device_, c, now_ns);
  mon_.evaluate(now_ns, now_ns, conditions_, warnings_);
  if (armed) {
    const double theta = mon_.ankle_angle_rad(device_);
    max_ankle_rad_ = std::max(max_ankle_rad_, theta);
    min_ankle_rad_ = std::min(min_ankle_rad_, theta);
  }
  for (const auto& t : conditions_) {  // ranked: the first is the cause
    if (t.device_id != device_ || !is_device_condition(t.reason)) continue;
    ++ticks_tripped_;
    if (!tripped_) {
      tripped_ = true;
      first_ = t;
      first_armed_ = armed;
    }
    return &t;
  }
  return nullptr;
}

}  // namespace talus::safety
