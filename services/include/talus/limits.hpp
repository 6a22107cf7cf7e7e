#pragma once
// One source for every current limit (issue 13 item 5). Each layer enforces its own limit, in
// its own file: the controller saturates its command, the supervisor trips on a command or a
// measured current beyond its limits, the bridge clamps to the hardware's, the drive cannot give
// more than its rating. At start-up the bridge, the controller and the supervisor each read all
// of them, per device kind of the rig, and refuse to start (exit code 2) when they contradict:
//
//   controller saturation <= supervisor commanded-current limit <= bridge hardware clamp
//                         <= drive rating (plant file),   bridge clamp <= supervisor peak current
//
// The message names both files, lines and keys. check_current_limits is pure (values and where
// they came from in, messages out); read_current_limits reads only the keys it needs.
#include <string>
#include <vector>

#include "talus/contracts.hpp"
#include "talus/system_config.hpp"

namespace talus::limits {

// One limit [A] and where it is written ("file:line:col: key"); `where` empty = not configured
// (a file absent, or the layer has no such limit, e.g. no plant file for a real drive).
struct Limit {
  double value_a = 0.0;
  std::string where;
  bool known() const { return !where.empty(); }
};

// The current limits of one device kind, one per layer.
struct CurrentLimits {
  msg::DeviceKind kind = msg::DEVICE_KIND_SERIES_ELASTIC;
  Limit controller;       // the law's final saturation (controller.yaml / the cable law's params_file)
  Limit supervisor;       // |commanded current| beyond this trips (safety.yaml <kind>.commanded_current_max_a)
  Limit supervisor_peak;  // |measured current| beyond this trips (safety.yaml <kind>.motor_current_peak_a)
  Limit bridge;           // the bridge clamps to this (bridge.yaml safety.<kind>.hardware_current_limit_a)
  Limit drive;            // the drive's rating (the simulated plant's file)
};

// Every contradiction, one message each naming both places; empty when consistent. Pure.
std::vector<std::string> check_current_limits(const CurrentLimits& l);

// The series spring's deflection [m]. The controller's spring guard must be below what the
// supervisor knows its potentiometer reads: past that the deflection is unknown (the supervisor
// trips), so a guard at or beyond it guards nothing.
struct Length {
  double value_m = 0.0;
  std::string where;
  bool known() const { return !where.empty(); }
};
struct SpringLimits {
  Length guard;         // controller.yaml output.spring_guard_m (0 = off)
  Length sensor_range;  // safety.yaml series_elastic.spring_sensor_range_m
};
std::vector<std::string> check_spring_limits(const SpringLimits& l);

// The process files of a rig (absolute or relative to the working directory).
struct LimitFiles {
  std::string bridge;      // bridge.yaml (its sim_sea / sim_cable plant_file: the drive rating)
  std::string controller;  // controller.yaml (its switched_cable.params_file: the cable law's limit)
  std::string safety;      // safety.yaml
};
LimitFiles default_limit_files(const std::string& config_dir);

// Reads the limits of `kind` from the files. A missing file or key leaves that limit unknown
// (its own process reports the missing key); a malformed value is a ConfigError.
CurrentLimits read_current_limits(const LimitFiles& files, msg::DeviceKind kind);

SpringLimits read_spring_limits(const LimitFiles& files);

// For every device kind of the rig (and `also`, a process's own device kind when a flag changed
// it): throws config::ConfigError listing every contradiction of the current limits and, for the
// series-elastic device, of the spring's. What the three processes call.
void enforce_current_limits(const LimitFiles& files, const SystemConfig& sys,
                            const std::vector<msg::DeviceKind>& also = {});

const char* kind_key(msg::DeviceKind kind);  // "series_elastic" | "cable" (the YAML section names)

}  // namespace talus::limits
