#pragma once
// One orthosis's control law as the process sees it: SensorSample in, current command and
// ControllerState out. Two implementations: the series-elastic laws (adaptive backstepping or
// PID with gait reference and force->current) and the switched cable-driven law.
#include <limits>
#include <memory>
#include <string>

#include "controller_config.hpp"
#include "talus/contracts.hpp"
#include "talus/laws/sea_law.hpp"

namespace talus::controller {

struct LawOutput {
  double current_a = 0.0;  // after saturation
  double force_n = 0.0;    // series-elastic: actuator force the current stands for
  double torque_nm = 0.0;  // cable: motor torque the current stands for
  bool saturated = false;
  bool fault = false;
  std::string fault_reason;
  laws::HeelReference reference{};  // series-elastic: the heel reference the law tracked (shaped, if shaping is on)
  laws::HeelReference target{};     // series-elastic: the gait reference before shaping
};

// The current the law may command this step [A], lo <= hi (rate limit and arming ramp,
// DeviceController); the law treats it like its saturation.
struct CurrentWindow {
  double lo_a = 0.0, hi_a = 0.0;
};

class DeviceLaw {
 public:
  virtual ~DeviceLaw() = default;
  virtual msg::ControlLaw id() const = 0;
  // Arming: estimates cleared, start-up blend restarts from the measured state.
  virtual void reset() = 0;
  // Every sample, armed or not: keeps the reference (gait phase, stride estimate) and the
  // estimators that need no force current, and fills the state. Returns the command, within
  // `window`, when `enabled`, else zero.
  virtual LawOutput step(const msg::SensorSample& s, bool enabled, const CurrentWindow& window,
                         msg::ControllerState& state) = 0;
  // The law's own current limit [A] (the arming ramp grows to it).
  virtual double current_limit_a() const = 0;
  // The stride phase the reference gives a detected strike: reference.phase_at_detection, or what
  // reference.calibrate_phase learned (NaN: the law's reference has no strikes).
  virtual double phase_at_detection() const { return std::numeric_limits<double>::quiet_NaN(); }
};

std::unique_ptr<DeviceLaw> make_device_law(const ControllerConfig& cfg, msg::ControlLaw law);

// The answer to one sample (DeviceController), shared by talus-controller and talus-sim --rig.
struct Answer {
  LawOutput out;  // zero unless enabled and not faulted
  msg::ControlMode mode = msg::MODE_ZERO_OUTPUT;
  bool newly_faulted = false;  // the law faulted on this sample
};

// The ActuatorCommand (number `seq`) and the rest of the ControllerState answering `s`.
void fill_answer(msg::DeviceId device, const msg::SensorSample& s, uint64_t seq, msg::ControlLaw law, const Answer& a,
                 const std::string& fault_reason, int64_t publish_time_ns, msg::ActuatorCommand& c,
                 msg::ControllerState& st);

}  // namespace talus::controller
