#pragma once
// Runs the openssl command-line tool (no shell: arguments are passed as they are).
#include <string>
#include <vector>

namespace talus::security {

struct RunResult {
  int rc;
  std::string output;  // stdout + stderr
};

// `openssl <args...>`; throws std::runtime_error if openssl is not on PATH.
RunResult openssl(const std::vector<std::string>& args);
// As openssl(), but a non-zero exit throws with the command and its output (`what` names the step).
std::string openssl_or_throw(const std::string& what, const std::vector<std::string>& args);

}  // namespace talus::security
