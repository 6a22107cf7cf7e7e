#pragma once
// Helpers of the deployment tests: a private copy of config/ with liveness limits widened for a
// loaded CI host, manifests written per test, waiting on conditions, pids from launcher output.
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

namespace talus::testing {

inline std::string read_text(const std::string& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline void replace_in_file(const std::string& file, const std::string& a, const std::string& b) {
  std::string text = read_text(file);
  const auto pos = text.find(a);
  ASSERT_NE(pos, std::string::npos) << "not in " << file << ": " << a;
  text.replace(pos, a.size(), b);
  std::ofstream(file) << text;
}

inline void replace_all_in_file(const std::string& file, const std::string& a, const std::string& b) {
  std::string text = read_text(file);
  for (std::size_t pos = 0; (pos = text.find(a, pos)) != std::string::npos; pos += b.size()) text.replace(pos, a.size(), b);
  std::ofstream(file) << text;
}

// Staleness and heartbeat limits of a safety.yaml far past a loaded host's hiccups.
inline void widen_safety(const std::string& safety) {
  replace_in_file(safety, "    initial_fraction: 1.0", "    initial_fraction: 0.0");
  replace_in_file(safety, "  sample_stale_ms: 100 ", "  sample_stale_ms: 1000 ");
  replace_in_file(safety, "  command_stale_ms: 100 ", "  command_stale_ms: 1000 ");
  replace_in_file(safety, "  command_max_age_samples: 100 ", "  command_max_age_samples: 1000 ");
  replace_in_file(safety, "  heartbeat_timeout_ms: 500 ", "  heartbeat_timeout_ms: 3000 ");
  replace_in_file(safety, "  dds_deadline_misses_max: 100 ", "  dds_deadline_misses_max: 250 ");
}

// config/ copied to `dir`/config with a cold winding model and, when `wide`, staleness and
// heartbeat limits far past a loaded host's hiccups (these tests are about where processes run
// and what happens when a link goes, not about timing on a shared 2-core machine).
inline void make_test_config(const std::string& dir, bool wide) {
  namespace fs = std::filesystem;
  fs::remove_all(dir + "/config");
  fs::create_directories(dir);
  fs::copy(std::string(TALUS_SOURCE_DIR) + "/config", dir + "/config", fs::copy_options::recursive);
  const std::string safety = dir + "/config/safety.yaml";
  if (wide) {
    widen_safety(safety);
  } else {
    replace_in_file(safety, "    initial_fraction: 1.0", "    initial_fraction: 0.0");
  }
  replace_in_file(dir + "/config/dashboard.yaml", "    port: 8080 ", "    port: 0 ");
}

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
