#pragma once
// A test's private copy of config/ and the edits the system tests make to it, one way for all:
// a cold winding model (the shipped fail-safe start needs ~9 s of cooling before the first arm:
// the supervisor's business, not a test's), liveness limits widened past a loaded CI host's
// hiccups, no stance disturbance in the simulated gait (it trips the 6 A peak), a free dashboard
// port (tests beside each other run dashboards), UDP only (no shared-memory transport).
// Every edit asserts that the text it replaces is there (a changed shipped file fails loudly);
// call them inside ASSERT_NO_FATAL_FAILURE.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace talus::testing {

inline std::string read_text(const std::string& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Replaces the first `a` in `text` by `b`; fails the test if `a` is not there.
inline void replace_in(std::string& text, const std::string& a, const std::string& b) {
  const auto pos = text.find(a);
  ASSERT_NE(pos, std::string::npos) << "not found: " << a;
  text.replace(pos, a.size(), b);
}

inline void replace_all(std::string& text, const std::string& a, const std::string& b) {
  for (std::size_t pos = 0; (pos = text.find(a, pos)) != std::string::npos; pos += b.size())
    text.replace(pos, a.size(), b);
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
  replace_all(text, a, b);
  std::ofstream(file) << text;
}

// config/ of the source tree copied to `dest` (which is replaced if it exists).
inline void copy_config(const std::string& dest) {
  namespace fs = std::filesystem;
  fs::remove_all(dest);
  fs::create_directories(fs::path(dest).parent_path());
  fs::copy(std::string(TALUS_SOURCE_DIR) + "/config", dest, fs::copy_options::recursive);
}

// safety.yaml's staleness, heartbeat and DDS-deadline limits for a test.
struct LivenessLimits {
  int stale_ms;                 // sample_stale_ms and command_stale_ms (shipped 100)
  int command_max_age_samples;  // shipped 100
  int heartbeat_timeout_ms;     // shipped 500
  int deadline_misses_max;      // dds_deadline_misses_max (shipped 100)
};
// Far past a loaded host's hiccups: tests about where processes run, who may write, what
// happens when a link goes (deploy, security, the cable rig).
constexpr LivenessLimits kWideLiveness{1000, 1000, 3000, 250};
// Still tight enough for the supervisor's own staleness and heartbeat tests to trip in seconds.
constexpr LivenessLimits kSupervisorTestLiveness{400, 400, 1500, 180};

// Every device kind's winding (series-elastic and cable sections of safety.yaml).
inline void cold_winding(const std::string& config_dir) {
  const std::string safety = config_dir + "/safety.yaml";
  ASSERT_NE(read_text(safety).find("    initial_fraction: 1.0"), std::string::npos) << safety;
  replace_all_in_file(safety, "    initial_fraction: 1.0", "    initial_fraction: 0.0");
}

inline void widen_liveness(const std::string& config_dir, const LivenessLimits& l) {
  const std::string safety = config_dir + "/safety.yaml";
  const std::string stale = std::to_string(l.stale_ms) + " ";
  ASSERT_NO_FATAL_FAILURE(replace_in_file(safety, "  sample_stale_ms: 100 ", "  sample_stale_ms: " + stale));
  ASSERT_NO_FATAL_FAILURE(replace_in_file(safety, "  command_stale_ms: 100 ", "  command_stale_ms: " + stale));
  ASSERT_NO_FATAL_FAILURE(
      replace_in_file(safety, "  command_max_age_samples: 100 ",
                      "  command_max_age_samples: " + std::to_string(l.command_max_age_samples) + " "));
  ASSERT_NO_FATAL_FAILURE(replace_in_file(safety, "  heartbeat_timeout_ms: 500 ",
                                          "  heartbeat_timeout_ms: " + std::to_string(l.heartbeat_timeout_ms) + " "));
  ASSERT_NO_FATAL_FAILURE(replace_in_file(safety, "  dds_deadline_misses_max: 100 ",
                                          "  dds_deadline_misses_max: " + std::to_string(l.deadline_misses_max) + " "));
}

inline void no_gait_disturbance(const std::string& config_dir) {
  replace_in_file(config_dir + "/bridge.yaml", "  disturbance: true", "  disturbance: false");
}

// The orthosis alone (the bench world): no wearer walking in it. The wearer's own gait reaches
// -20 deg in push-off, the tighter test ankle limits of the supervisor tests.
inline void orthosis_alone(const std::string& config_dir) {
  replace_in_file(config_dir + "/bridge.yaml", "    wearer: true ", "    wearer: false ");
}

inline void free_dashboard_port(const std::string& config_dir) {
  replace_in_file(config_dir + "/dashboard.yaml", "    port: 8080 ", "    port: 0 ");
}

inline void udp_only(const std::string& config_dir) {
  replace_in_file(config_dir + "/fastdds_profiles.xml", "          <transport_id>talus_shm</transport_id>\n", "");
}

// Lockstep without a supervisor: the bridge ticks only when answered and applies commands under
// its test-only armed stand-in, the controller does not wait for ARMED (LockstepEquivalence,
// the cable rig's 30 strides in lockstep).
inline void lockstep_without_supervisor(const std::string& config_dir) {
  ASSERT_NO_FATAL_FAILURE(replace_in_file(config_dir + "/bridge.yaml", "timing: realtime", "timing: lockstep"));
  ASSERT_NO_FATAL_FAILURE(
      replace_in_file(config_dir + "/bridge.yaml", "assume_armed_for_tests: false", "assume_armed_for_tests: true"));
  ASSERT_NO_FATAL_FAILURE(
      replace_in_file(config_dir + "/controller.yaml", "follow_supervisor: true", "follow_supervisor: false"));
}

// config/ copied to `dir`/config with a cold winding model, a free dashboard port and, when
// `wide`, liveness limits far past a loaded host's hiccups.
inline void make_test_config(const std::string& dir, bool wide) {
  ASSERT_NO_FATAL_FAILURE(copy_config(dir + "/config"));
  ASSERT_NO_FATAL_FAILURE(cold_winding(dir + "/config"));
  if (wide) {
    ASSERT_NO_FATAL_FAILURE(widen_liveness(dir + "/config", kWideLiveness));
  }
  ASSERT_NO_FATAL_FAILURE(free_dashboard_port(dir + "/config"));
}

}  // namespace talus::testing
