#pragma once
// Who may publish and subscribe what under DDS Security (docs/security.md), and where each
// identity's files live. No DDS here: talus-security writes the signed documents from this,
// bus::Participant finds its files from it.
#include <string>
#include <vector>

#include "talus/system_config.hpp"

namespace talus::security {

// One identity: a certificate subject CN=<name> and its grant.
struct Grant {
  std::string identity;              // bridge-left, controller-left, supervisor, recorder, dashboard, operator
  std::vector<std::string> publish;  // topic names, exactly (topics.cpp)
  std::vector<std::string> subscribe;
};

// Every identity of a rig with `devices`, each with exactly the topics its process uses.
std::vector<Grant> grants(const std::vector<DeviceConfig>& devices);

// The identity of a process from its participant name ("talus-bridge-left" -> "bridge-left",
// "talus-arm" -> "operator"); empty when the process has none (tests, talus-replay): it
// then needs TALUS_SECURITY_IDENTITY to run secured.
std::string identity_for_participant(const std::string& participant_name);

// The files of `identity` under `dir` (the layout talus-security init writes).
struct Files {
  std::string identity_ca;     // <dir>/identity_ca.pem
  std::string permissions_ca;  // <dir>/permissions_ca.pem
  std::string governance;      // <dir>/governance.p7s
  std::string certificate;     // <dir>/<identity>/cert.pem
  std::string private_key;     // <dir>/<identity>/key.pem (mode 0600)
  std::string permissions;     // <dir>/<identity>/permissions.p7s
};
Files files_of(const std::string& dir, const std::string& identity);

// The certificate subject of `identity` as openssl -nameopt RFC2253 prints it (permissions
// grants name it so).
std::string subject_of(const std::string& identity);
// The same for openssl req -subj.
std::string subj_arg_of(const std::string& identity);

}  // namespace talus::security
