#include "talus/safety/names.hpp"

#include "talus/enum_names.hpp"

// The tables themselves are generated from idl/ (talus/enum_names.hpp); these keep the names
// the supervisor, its CLIs and docs/safety.md use.
namespace talus::safety {
namespace {

template <typename E>
std::optional<E> parse(const std::string& s) {
  E e{};
  if (parse_short_name(s, e)) return e;
  return std::nullopt;
}

}  // namespace

const char* state_name(msg::SafetyState s) { return short_name(s); }
const char* reason_name(msg::TripReason r) { return short_name(r); }
const char* command_name(msg::OperatorCommand c) { return short_name(c); }
const char* role_name(msg::ProcessRole r) { return lower_name(r); }
const char* device_label(msg::DeviceId d) { return lower_name(d); }

std::optional<msg::SafetyState> parse_state(const std::string& s) { return parse<msg::SafetyState>(s); }
std::optional<msg::TripReason> parse_reason(const std::string& s) { return parse<msg::TripReason>(s); }
std::optional<msg::OperatorCommand> parse_command(const std::string& s) { return parse<msg::OperatorCommand>(s); }
std::optional<msg::ProcessRole> parse_role(const std::string& s) { return parse<msg::ProcessRole>(s); }

}  // namespace talus::safety
