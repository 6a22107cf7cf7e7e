#pragma once
// DDS Security for one participant (docs/security.md): the Fast DDS built-in plugins
// PKI-DH (authentication), Access-Permissions (access control), AES-GCM-GMAC (crypto).
#include <string>

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include "talus/system_config.hpp"

namespace talus::security {

// The identity this participant runs as: sec.identity if set, else derived from its name.
// Throws config::ConfigError when security is on and there is none.
std::string resolve_identity(const SecurityConfig& sec, const std::string& participant_name);

// Sets the plugin properties on `qos` for `identity` under sec.dir. Every file must exist and
// be readable, the private key must not be readable by group or others; otherwise a
// config::ConfigError names the file. The key's content is never read or logged here.
void apply(eprosima::fastdds::dds::DomainParticipantQos& qos, const SecurityConfig& sec, const std::string& identity);

}  // namespace talus::security
