#pragma once
// The DDS Security XML documents (OMG DDS Security 1.1, 9.4.1) generated from the topic list:
// governance (one per lab) and permissions (one per identity). Signing is openssl's job.
#include <string>
#include <vector>

#include "talus/security_policy.hpp"
#include "talus/topics.hpp"

namespace talus::security {

// Discovery and liveliness encrypted, no unauthenticated participants, join and topic access
// control on; every Talus topic's data encrypted and its submessages signed (the 1 kHz
// topics: sensor_sample, actuator_command, controller_state, safety/status, and the rest
// alike); any other topic access-controlled too.
std::string governance_xml(const std::vector<topics::TopicInfo>& topics);

// One grant for `g`, valid [not_before, not_after] (UTC, "YYYY-MM-DDTHH:MM:SS"), on every
// domain; default DENY.
std::string permissions_xml(const Grant& g, const std::string& not_before, const std::string& not_after);

// "YYYY-MM-DDTHH:MM:SS" of now + `days` (UTC).
std::string utc_stamp(double days_from_now);

}  // namespace talus::security
