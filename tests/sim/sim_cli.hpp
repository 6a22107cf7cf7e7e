#pragma once
// Runs the built talus-sim with `args` (stderr dropped) and returns its exit code and stdout.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace talus::testing {

struct SimRun {
  int status;
  std::string out;
};

inline SimRun run_talus_sim(const std::string& args) {
  const std::string cmd = std::string(TALUS_BIN_DIR) + "/talus-sim " + args + " 2>/dev/null";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (p && std::fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int st = p ? pclose(p) : -1;
  return {st == -1 ? -1 : WEXITSTATUS(st), out};
}

}  // namespace talus::testing
