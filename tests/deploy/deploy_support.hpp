#pragma once
// Helpers of the deployment tests: manifests written per test, waiting on conditions, pids from
// launcher output (the private copy of config/: tests/support/test_config.hpp).
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>

#include "child_process.hpp"
#include "test_config.hpp"  // make_test_config, replace_in_file, read_text

namespace talus::testing {

inline bool wait_until(const std::function<bool()>& f, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (f()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return f();
}

// The pid talus-launch printed for `name` ("started NAME (pid N)"), the newest one; -1 if none.
inline pid_t started_pid(const std::string& launcher_output, const std::string& name) {
  pid_t pid = -1;
  std::istringstream lines(launcher_output);
  const std::string key = "talus-launch: started " + name + " (pid ";
  for (std::string l; std::getline(lines, l);) {
    const auto p = l.find(key);
    if (p != std::string::npos) pid = static_cast<pid_t>(std::stol(l.substr(p + key.size())));
  }
  return pid;
}

inline std::string tail_of(const std::string& s, std::size_t n = 6000) {
  return s.size() <= n ? s : "[...]" + s.substr(s.size() - n);
}

}  // namespace talus::testing
