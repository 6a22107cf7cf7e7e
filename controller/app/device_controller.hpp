#pragma once
// One device's law as motion is enabled and withdrawn, shared by talus-controller,
// talus-sim --rig and the tests, so all of them arm the same way:
//   - every sample reaches the law, enabled or not (reference, gait phase, estimators that
//     need no force keep following the plant), and the answer is zero unless enabled;
//   - enabling (arming) restarts the law from the measured state and clears a latched fault;
//   - a law fault latches zero output (MODE_FAULT) until the next enabling;
//   - the current command never steps: |dI/dt| <= output.slew_a_per_s, and after enabling its
//     limit ramps from 0 to the law's own over output.arming_ramp_s;
//   - series-elastic: no current winds the spring once it would coast past output.spring_guard_m
//     (spring_guard.hpp), within the slew limit.
// Pure: no DDS, no clock (time is the samples' count times the control period).
#include <memory>
#include <string>

#include "controller_config.hpp"
#include "device_law.hpp"
#include "spring_guard.hpp"

namespace talus::controller {

class DeviceController {
 public:
  DeviceController(const ControllerConfig& cfg, msg::ControlLaw law);

  // The answer to `s`. `st` gets the law's state; fill_answer() completes command and state.
  Answer answer(const msg::SensorSample& s, bool enabled, msg::ControllerState& st);

  // A different law (only while disabled: the caller checks), starting fresh.
  void select(msg::ControlLaw law);
  msg::ControlLaw law() const { return law_->id(); }
  double phase_at_detection() const { return law_->phase_at_detection(); }
  bool faulted() const { return faulted_; }
  const std::string& fault_reason() const { return fault_reason_; }
  // The window the next enabled step may command in [A] (tests, logs).
  CurrentWindow window() const;
  // Samples on which the spring guard closed a side of the window since construction.
  uint64_t spring_guard_ticks() const { return guarded_ticks_; }

 private:
  const ControllerConfig& cfg_;
  std::unique_ptr<DeviceLaw> law_;
  bool enabled_ = false, faulted_ = false;
  std::string fault_reason_;
  uint64_t enabled_steps_ = 0;   // samples answered since enabling
  double last_current_a_ = 0.0;  // the previous answer's current (0 while disabled)
  SpringGuardParams guard_{};    // off for the cable device
  uint64_t guarded_ticks_ = 0;
};

}  // namespace talus::controller
