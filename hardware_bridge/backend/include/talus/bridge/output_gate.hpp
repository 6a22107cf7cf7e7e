#pragma once
// The bridge's own safety layer, independent of the supervisor: decides, every tick, the
// current actually sent to the drive. Zero unless every condition holds:
//   - the hardware e-stop input is released,
//   - the newest SafetyStatus is ARMED and younger than supervisor_timeout (dead-man: a
//     supervisor that dies or freezes turns the motor off by itself),
//   - a valid command arrived within the watchdog and answers a recent sample,
//   - the command is finite, for this device, and plausible (|I| <= reject_above),
//   - exactly one SafetyStatus writer and one command writer are matched, and each sample
//     comes from that sole writer (without DDS Security any peer can write these topics: a
//     second writer is a conflict that zeroes the output, a sample from another is ignored).
// A plausible command above the hardware's absolute limit is clamped to it and counted.
// Pure logic on explicit inputs (times in ns, CLOCK_MONOTONIC), so it is tested exhaustively.
#include <cstdint>

#include "talus/contracts.hpp"
#include "talus/writer_id.hpp"

namespace talus::bridge {

struct GateParams {
  int64_t command_watchdog_ns = 5'000'000;     // no valid command for this long -> zero
  uint64_t max_command_age_samples = 3;        // command must answer one of the last N samples
  int64_t supervisor_timeout_ns = 50'000'000;  // newest SafetyStatus older than this -> zero
  double hardware_current_limit_a = 5.0;       // drive/hardware absolute limit [A]
  double reject_above_a = 15.0;                // |I| above this is implausible -> rejected
  bool assume_armed_for_tests = false;         // TEST ONLY: stands in for an ARMED supervisor
};

struct CommandInput {
  bool present = false;
  msg::DeviceId device_id = msg::DEVICE_LEFT;
  uint64_t sequence_number = 0;
  uint64_t answers_sample = 0;
  double current_a = 0.0;
  msg::ControlMode mode = msg::MODE_ZERO_OUTPUT;
  int64_t received_ns = 0;
  SampleSource source = SampleSource::Sole;  // classify_source() of its writer
};

struct StatusInput {
  bool present = false;
  msg::SafetyState state = msg::SAFETY_STATE_BOOT;
  int64_t received_ns = 0;
  SampleSource source = SampleSource::Sole;
};

struct GateDecision {
  double current_a = 0.0;
  msg::OutputGate gate = msg::GATE_NO_COMMAND;
  bool clamped = false;
  uint64_t command_sequence_number = 0;
};

class OutputGate {
 public:
  OutputGate(msg::DeviceId device, const GateParams& p);

  // A command arrived. Validates it at once (rejected ones never replace the last good one
  // but are remembered as the newest, so a controller that starts sending NaN is zeroed).
  void on_command(const CommandInput& c);
  // A status is believed only from the sole matched supervisor; any other is counted.
  void on_status(const StatusInput& s);
  // How many writers are matched on the status and command topics now; more than one on
  // either zeroes the output until one is left (fed every tick, before decide()).
  void on_writers(int32_t status_writers, int32_t command_writers) {
    status_writers_ = status_writers;
    command_writers_ = command_writers;
  }

  // Output for the interval starting now, after sample `latest_sample` was published.
  GateDecision decide(int64_t now_ns, uint64_t latest_sample, bool hw_estop);

  const msg::BridgeCounters& counters() const { return counters_; }
  msg::BridgeCounters& counters() { return counters_; }
  const GateParams& params() const { return p_; }

 private:
  msg::DeviceId device_;
  GateParams p_;
  CommandInput last_good_;
  bool newest_rejected_ = false;
  StatusInput status_;
  int32_t status_writers_ = 0, command_writers_ = 0;
  msg::BridgeCounters counters_;
};

// Throws std::invalid_argument naming the bad parameter.
void validate(const GateParams& p);

}  // namespace talus::bridge
