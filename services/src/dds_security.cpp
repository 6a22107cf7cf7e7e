#include "talus/dds_security.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include "talus/config.hpp"
#include "talus/security_policy.hpp"

namespace talus::security {
namespace {

using config::ConfigError;

void require_readable(const std::string& file, const std::string& what) {
  if (::access(file.c_str(), R_OK) != 0) {
    throw ConfigError("DDS security: " + what + " " + file +
                      " is missing or unreadable (create it with ./talus security init DIR, " +
                      "check with ./talus security check DIR)");
  }
}

}  // namespace

std::string resolve_identity(const SecurityConfig& sec, const std::string& participant_name) {
  if (!sec.identity.empty()) return sec.identity;
  std::string id = identity_for_participant(participant_name);
  if (id.empty() && sec.enabled) {
    throw ConfigError(
        "DDS security is on but '" + participant_name +
        "' has no identity of its own; run it with TALUS_SECURITY_IDENTITY=<identity> (docs/security.md)");
  }
  return id;
}

void apply(eprosima::fastdds::dds::DomainParticipantQos& qos, const SecurityConfig& sec, const std::string& identity) {
  const Files f = files_of(sec.dir, identity);
  require_readable(f.identity_ca, "identity CA certificate");
  require_readable(f.permissions_ca, "permissions CA certificate");
  require_readable(f.governance, "signed governance");
  require_readable(f.certificate, "certificate of identity '" + identity + "'");
  require_readable(f.private_key, "private key of identity '" + identity + "'");
  require_readable(f.permissions, "signed permissions of identity '" + identity + "'");
  struct stat st {};
  if (::stat(f.private_key.c_str(), &st) == 0 && (st.st_mode & 077) != 0) {
    throw ConfigError("DDS security: private key " + f.private_key + " is readable by group or others (mode " +
                      std::to_string((st.st_mode >> 6) & 7) + std::to_string((st.st_mode >> 3) & 7) +
                      std::to_string(st.st_mode & 7) + "); chmod 600 it");
  }
  auto& props = qos.properties().properties();
  auto set = [&props](const std::string& k, const std::string& v) { props.emplace_back(k, v); };
  set("dds.sec.auth.plugin", "builtin.PKI-DH");
  set("dds.sec.auth.builtin.PKI-DH.identity_ca", "file://" + f.identity_ca);
  set("dds.sec.auth.builtin.PKI-DH.identity_certificate", "file://" + f.certificate);
  set("dds.sec.auth.builtin.PKI-DH.private_key", "file://" + f.private_key);
  set("dds.sec.access.plugin", "builtin.Access-Permissions");
  set("dds.sec.access.builtin.Access-Permissions.permissions_ca", "file://" + f.permissions_ca);
  set("dds.sec.access.builtin.Access-Permissions.governance", "file://" + f.governance);
  set("dds.sec.access.builtin.Access-Permissions.permissions", "file://" + f.permissions);
  set("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

}  // namespace talus::security
