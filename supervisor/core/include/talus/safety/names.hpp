#pragma once
// Names of the contract enums as they appear in logs, the event log, the CLI and docs/safety.md
// (the enumerator without its prefix: "ARMED", "ANKLE_ANGLE", "ARM", "bridge").
#include <optional>
#include <string>

#include "talus/msg/Heartbeat.hpp"
#include "talus/msg/OperatorRequest.hpp"
#include "talus/msg/SafetyStatus.hpp"

namespace talus::safety {

const char* state_name(msg::SafetyState s);
const char* reason_name(msg::TripReason r);
const char* command_name(msg::OperatorCommand c);
const char* role_name(msg::ProcessRole r);  // "bridge", "controller", ...
const char* device_label(msg::DeviceId d);  // "left" | "right"

std::optional<msg::SafetyState> parse_state(const std::string& s);
std::optional<msg::TripReason> parse_reason(const std::string& s);
std::optional<msg::OperatorCommand> parse_command(const std::string& s);
std::optional<msg::ProcessRole> parse_role(const std::string& s);

}  // namespace talus::safety
