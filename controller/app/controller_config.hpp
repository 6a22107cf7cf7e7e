#pragma once
// config/controller.yaml, validated before anything starts.
#include <string>

#include "talus/adaptive/backstepping_law.hpp"
#include "talus/cable_law/params.hpp"
#include "talus/laws/force_to_current.hpp"
#include "talus/laws/gait_reference.hpp"
#include "talus/laws/two_loop_pid.hpp"
#include "talus/system_config.hpp"

namespace talus::controller {

enum class ReferenceSource {
  Fsr,       // heel strike from the arch FSR + stride estimate (thesis Sec. 6.2): works on hardware
  SimTruth,  // simulated gait phase carried in SensorSample.truth: offline comparisons only
};

// Every law's current command, after the law (device_controller.hpp).
struct OutputLimits {
  double slew_a_per_s = 5000.0;  // |dI/dt| at most
  double arming_ramp_s = 0.1;    // after arming, |I| <= limit * t / ramp
};

struct ControllerConfig {
  std::string file;
  DeviceConfig device;
  msg::ControlLaw law = msg::LAW_ADAPTIVE_BACKSTEPPING;
  bool follow_supervisor = true;     // false: TEST ONLY, run without an ARMED status
  double control_period_s = 1e-3;
  ReferenceSource reference = ReferenceSource::Fsr;
  laws::GaitReferenceParams gait_reference{};
  double arch_fsr_full_load_n = 40.0;
  laws::ForceToCurrentParams actuator{};
  OutputLimits output{};
  double law_reflected_mass_kg = 0.0;  // model.reflected_mass_kg: added to m1 in the laws, has no weight
  adaptive::AdaptiveLawParams adaptive{};
  laws::TwoLoopPidParams pid{};
  cable_law::SwitchedCableParams switched_cable{};
};

ControllerConfig load_controller_config(const std::string& file, const SystemConfig& sys, const std::string& device_override,
                                        const std::string& law_override);

msg::ControlLaw parse_law(const std::string& name);
const char* law_name(msg::ControlLaw law);

}  // namespace talus::controller
