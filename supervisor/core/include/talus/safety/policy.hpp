#pragma once
// The safety policy as one table, as PX4's failsafe framework keeps its actions in one place:
// for every trip reason, in rank order (first = most fundamental: reported first, and the cause
// when several hold at once), the state it latches, what a RESET needs to clear it, and which
// layers enforce it. The monitor ranks and clears by it, the state machine latches by it, and
// docs/safety.md's conditions table is checked against it (tests/supervisor/policy_test.cpp).
#include <array>
#include <cstddef>

#include "talus/msg/SafetyStatus.hpp"

namespace talus::safety {

enum class Latches : unsigned char { Tripped, Estopped };

enum class Clears : unsigned char {
  AtReset,           // the reset itself is the operator's decision
  ConditionGone,     // the system-wide condition no longer holds (heartbeats, liveliness)
  LogWritable,       // a later event-log write succeeds (the reset's own record is the probe)
  FreshSampleShows,  // a fresh sample of the device on which the condition no longer holds
};

struct ReasonPolicy {
  msg::TripReason reason;
  Latches latches;
  Clears clears;
  const char* layers;  // S supervisor, B bridge OutputGate, as docs/safety.md's "layer" column
};

inline constexpr std::array<ReasonPolicy, 21> kSafetyPolicy{{
    {msg::TRIP_HARDWARE_ESTOP, Latches::Estopped, Clears::FreshSampleShows, "B+S"},
    {msg::TRIP_OPERATOR_ESTOP, Latches::Estopped, Clears::AtReset, "S"},
    {msg::TRIP_SUPERVISOR_LOST, Latches::Estopped, Clears::AtReset, "B (dead-man) + S (latched on restart)"},
    {msg::TRIP_NON_FINITE, Latches::Tripped, Clears::FreshSampleShows, "B (commands) + S"},
    {msg::TRIP_DUPLICATE_PUBLISHER, Latches::Tripped, Clears::FreshSampleShows, "S"},
    {msg::TRIP_SAMPLE_STALE, Latches::Tripped, Clears::FreshSampleShows, "S"},
    {msg::TRIP_ANKLE_ANGLE, Latches::Tripped, Clears::FreshSampleShows, "S"},
    {msg::TRIP_ANKLE_VELOCITY, Latches::Tripped, Clears::FreshSampleShows, "S"},
    {msg::TRIP_SPRING_DEFLECTION, Latches::Tripped, Clears::FreshSampleShows, "S"},
    {msg::TRIP_CABLE_TENSION, Latches::Tripped, Clears::FreshSampleShows, "S"},
    {msg::TRIP_TRANSMISSION_TRAVEL, Latches::Tripped, Clears::FreshSampleShows, "S"},
    {msg::TRIP_MOTOR_CURRENT_PEAK, Latches::Tripped, Clears::FreshSampleShows, "S (the bridge clamps commands, B)"},
    {msg::TRIP_MOTOR_CURRENT_THERMAL, Latches::Tripped, Clears::FreshSampleShows, "S"},
    {msg::TRIP_COMMANDED_CURRENT, Latches::Tripped, Clears::FreshSampleShows, "B (clamps at the hardware limit) + S"},
    {msg::TRIP_CONTROLLER_FAULT, Latches::Tripped, Clears::FreshSampleShows, "B (zeroes MODE_FAULT/ZERO) + S"},
    {msg::TRIP_COMMAND_STALE, Latches::Tripped, Clears::FreshSampleShows, "B+S"},
    {msg::TRIP_STUCK_SENSOR, Latches::Tripped, Clears::FreshSampleShows, "S"},
    {msg::TRIP_HEARTBEAT_LOST, Latches::Tripped, Clears::ConditionGone, "S"},
    {msg::TRIP_LIVELINESS_LOST, Latches::Tripped, Clears::ConditionGone, "S"},
    {msg::TRIP_DEADLINE_MISSED, Latches::Tripped, Clears::FreshSampleShows, "S"},
    {msg::TRIP_RECORDER_FAULT, Latches::Tripped, Clears::LogWritable, "S"},
}};

// Rank = position in the table; TRIP_NONE (and anything unknown) ranks after every reason.
constexpr int reason_rank(msg::TripReason r) {
  for (std::size_t i = 0; i < kSafetyPolicy.size(); ++i) {
    if (kSafetyPolicy[i].reason == r) return static_cast<int>(i);
  }
  return static_cast<int>(kSafetyPolicy.size());
}

constexpr const ReasonPolicy* policy_of(msg::TripReason r) {
  const int i = reason_rank(r);
  return i < static_cast<int>(kSafetyPolicy.size()) ? &kSafetyPolicy[static_cast<std::size_t>(i)] : nullptr;
}

// Trips that make the state ESTOPPED instead of TRIPPED.
constexpr bool is_estop_reason(msg::TripReason r) {
  const ReasonPolicy* p = policy_of(r);
  return p != nullptr && p->latches == Latches::Estopped;
}

namespace detail {
constexpr bool every_reason_once() {
  for (int r = static_cast<int>(msg::TRIP_NONE) + 1; r <= static_cast<int>(msg::TRIP_DUPLICATE_PUBLISHER); ++r) {
    int n = 0;
    for (const auto& p : kSafetyPolicy) n += p.reason == static_cast<msg::TripReason>(r);
    if (n != 1) return false;
  }
  return true;
}
}  // namespace detail
static_assert(detail::every_reason_once(), "every TripReason of idl/SafetyStatus.idl has exactly one row");
static_assert(reason_rank(msg::TRIP_SAMPLE_STALE) < reason_rank(msg::TRIP_COMMAND_STALE),
              "a dead bridge is reported as such, not as the stale commands it causes");

}  // namespace talus::safety
