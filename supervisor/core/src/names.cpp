#include "talus/safety/names.hpp"

#include <array>
#include <utility>

namespace talus::safety {
namespace {

constexpr std::array<std::pair<msg::SafetyState, const char*>, 5> kStates{{
    {msg::SAFETY_STATE_BOOT, "BOOT"},
    {msg::SAFETY_STATE_DISARMED, "DISARMED"},
    {msg::SAFETY_STATE_ARMED, "ARMED"},
    {msg::SAFETY_STATE_TRIPPED, "TRIPPED"},
    {msg::SAFETY_STATE_ESTOPPED, "ESTOPPED"},
}};

constexpr std::array<std::pair<msg::TripReason, const char*>, 22> kReasons{{
    {msg::TRIP_NONE, "NONE"},
    {msg::TRIP_ANKLE_ANGLE, "ANKLE_ANGLE"},
    {msg::TRIP_ANKLE_VELOCITY, "ANKLE_VELOCITY"},
    {msg::TRIP_MOTOR_CURRENT_PEAK, "MOTOR_CURRENT_PEAK"},
    {msg::TRIP_MOTOR_CURRENT_THERMAL, "MOTOR_CURRENT_THERMAL"},
    {msg::TRIP_COMMANDED_CURRENT, "COMMANDED_CURRENT"},
    {msg::TRIP_SPRING_DEFLECTION, "SPRING_DEFLECTION"},
    {msg::TRIP_CABLE_TENSION, "CABLE_TENSION"},
    {msg::TRIP_TRANSMISSION_TRAVEL, "TRANSMISSION_TRAVEL"},
    {msg::TRIP_SAMPLE_STALE, "SAMPLE_STALE"},
    {msg::TRIP_COMMAND_STALE, "COMMAND_STALE"},
    {msg::TRIP_HEARTBEAT_LOST, "HEARTBEAT_LOST"},
    {msg::TRIP_LIVELINESS_LOST, "LIVELINESS_LOST"},
    {msg::TRIP_DEADLINE_MISSED, "DEADLINE_MISSED"},
    {msg::TRIP_STUCK_SENSOR, "STUCK_SENSOR"},
    {msg::TRIP_NON_FINITE, "NON_FINITE"},
    {msg::TRIP_CONTROLLER_FAULT, "CONTROLLER_FAULT"},
    {msg::TRIP_HARDWARE_ESTOP, "HARDWARE_ESTOP"},
    {msg::TRIP_OPERATOR_ESTOP, "OPERATOR_ESTOP"},
    {msg::TRIP_SUPERVISOR_LOST, "SUPERVISOR_LOST"},
    {msg::TRIP_RECORDER_FAULT, "RECORDER_FAULT"},
    {msg::TRIP_DUPLICATE_PUBLISHER, "DUPLICATE_PUBLISHER"},
}};

constexpr std::array<std::pair<msg::OperatorCommand, const char*>, 5> kCommands{{
    {msg::OPERATOR_ARM, "ARM"},
    {msg::OPERATOR_DISARM, "DISARM"},
    {msg::OPERATOR_RESET, "RESET"},
    {msg::OPERATOR_ESTOP, "ESTOP"},
    {msg::OPERATOR_SELECT_LAW, "SELECT_LAW"},
}};

constexpr std::array<std::pair<msg::ProcessRole, const char*>, 6> kRoles{{
    {msg::ROLE_BRIDGE, "bridge"},
    {msg::ROLE_CONTROLLER, "controller"},
    {msg::ROLE_SUPERVISOR, "supervisor"},
    {msg::ROLE_RECORDER, "recorder"},
    {msg::ROLE_DASHBOARD, "dashboard"},
    {msg::ROLE_TOOL, "tool"},
}};

template <typename E, std::size_t N>
const char* name_of(const std::array<std::pair<E, const char*>, N>& table, E v) {
  for (const auto& [e, n] : table) {
    if (e == v) return n;
  }
  return "?";
}

template <typename E, std::size_t N>
std::optional<E> parse_of(const std::array<std::pair<E, const char*>, N>& table, const std::string& s) {
  for (const auto& [e, n] : table) {
    if (s == n) return e;
  }
  return std::nullopt;
}

}  // namespace

const char* state_name(msg::SafetyState s) { return name_of(kStates, s); }
const char* reason_name(msg::TripReason r) { return name_of(kReasons, r); }
const char* command_name(msg::OperatorCommand c) { return name_of(kCommands, c); }
const char* role_name(msg::ProcessRole r) { return name_of(kRoles, r); }
const char* device_label(msg::DeviceId d) { return d == msg::DEVICE_RIGHT ? "right" : "left"; }

std::optional<msg::SafetyState> parse_state(const std::string& s) { return parse_of(kStates, s); }
std::optional<msg::TripReason> parse_reason(const std::string& s) { return parse_of(kReasons, s); }
std::optional<msg::OperatorCommand> parse_command(const std::string& s) { return parse_of(kCommands, s); }
std::optional<msg::ProcessRole> parse_role(const std::string& s) { return parse_of(kRoles, s); }

}  // namespace talus::safety
