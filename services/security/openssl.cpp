#include "openssl.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "talus/child_process.hpp"

namespace talus::security {
namespace {

std::string find_openssl() {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/bin:/bin");
  for (std::string d; std::getline(dirs, d, ':');) {
    std::string f = (d.empty() ? "." : d) + "/openssl";
    if (::access(f.c_str(), X_OK) == 0) return f;
  }
  throw std::runtime_error("openssl not found on PATH (Debian package openssl)");
}

}  // namespace

RunResult openssl(const std::vector<std::string>& args) {
  static const std::string exe = find_openssl();
  std::vector<std::string> argv{exe};
  argv.insert(argv.end(), args.begin(), args.end());
  ChildProcess p(argv);
  const int rc = p.wait(std::chrono::seconds(60));
  return {rc, p.output()};
}

std::string openssl_or_throw(const std::string& what, const std::vector<std::string>& args) {
  RunResult r = openssl(args);
  if (r.rc != 0) {
    std::string cmd = "openssl";
    for (const auto& a : args) cmd += " " + a;
    throw std::runtime_error(what + " failed (" + cmd + "):\n" + r.output);
  }
  return r.output;
}

}  // namespace talus::security
