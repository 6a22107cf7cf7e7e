#pragma once
// config/safety.yaml, validated before anything starts (exit code 2 with file:line:key).
#include <string>

#include "talus/config.hpp"
#include "talus/loop.hpp"
#include "talus/origin.hpp"
#include "talus/realtime.hpp"
#include "talus/safety/params.hpp"
#include "talus/system_config.hpp"

namespace talus::supervisor {

struct SafetyConfig {
  std::string file;
  safety::SupervisorParams params;
  double tick_hz = 200.0;       // periodic evaluation and SafetyStatus publication
  std::string event_log;        // absolute path (relative paths resolve against the file's folder)
  RealtimeSettings realtime{};  // applied where permitted (the verdict is on the reaction path)
  // After an unclean end of the previous run, join DDS only once its participant has expired.
  int64_t restart_delay_ns = 3'500'000'000;
  // Where ARM, RESET and SELECT_LAW requests may come from (ESTOP and DISARM: anywhere).
  OriginPolicy operator_origins = parse_origin_policy({"this-host"});
};

// Reads and validates `file` against the devices of `sys`. Throws config::ConfigError.
SafetyConfig load_safety_config(const std::string& file, const SystemConfig& sys);
SafetyConfig load_safety_config_string(const std::string& text, const std::string& name, const SystemConfig& sys);

}  // namespace talus::supervisor
