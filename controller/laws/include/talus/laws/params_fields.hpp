#pragma once
// Every field of the talus_laws parameter structs that a configuration sets, with its YAML key
// (sections of config/controller.yaml and of talus-sim's run files), unit (in the key) and
// bounds: for_each_field(params, v) calls v(key, field&, min, max) for numbers (lists: each
// element) and v(key, field&) for the rest. The model the PID is designed on comes from the
// controller's `model:` section when the law is built.
#include <cstring>
#include <type_traits>

#include "talus/laws/force_to_current.hpp"
#include "talus/laws/gait_reference.hpp"
#include "talus/laws/step_reference.hpp"
#include "talus/laws/two_loop_pid.hpp"

namespace talus::laws {

inline const char* to_string(PidForm f) { return f == PidForm::kAppendixC ? "appendix_c" : "consistent"; }
inline bool parse(const char* s, PidForm& out) {
  if (std::strcmp(s, "appendix_c") == 0) return out = PidForm::kAppendixC, true;
  if (std::strcmp(s, "consistent") == 0) return out = PidForm::kConsistent, true;
  return false;
}
inline const char* to_string(IntegralSource i) { return i == IntegralSource::kAppendixC ? "appendix_c" : "integrator"; }
inline bool parse(const char* s, IntegralSource& out) {
  if (std::strcmp(s, "appendix_c") == 0) return out = IntegralSource::kAppendixC, true;
  if (std::strcmp(s, "integrator") == 0) return out = IntegralSource::kIntegrator, true;
  return false;
}
inline bool parse(const char* s, LateStrikePolicy& out) {
  if (std::strcmp(s, "hold") == 0) return out = LateStrikePolicy::kHold, true;
  if (std::strcmp(s, "wrap") == 0) return out = LateStrikePolicy::kWrap, true;
  return false;
}

// `pid:` (thesis Sec. 4.4, eq. 4.26; docs/controllers.md sec. 3).
template <class P, class V>  // P = TwoLoopPidParams or const TwoLoopPidParams
std::enable_if_t<std::is_same_v<std::remove_const_t<P>, TwoLoopPidParams>> for_each_field(P& p, V&& v) {
  v("form", p.form);                                                              // appendix_c | consistent
  v("integral", p.integral);                                                      // appendix_c | integrator
  v("outer_poles_radps", p.outer_poles_radps, -1e6, -1e-6);                       // eig(A + B K)
  v("outer_damping_ratio", p.outer_damping_ratio, 0.0, 100.0);                    // > 0: outer poles from (wn, zeta)
  v("outer_natural_frequency_radps", p.outer_natural_frequency_radps, 0.0, 1e6);  // 0 = sqrt(k/m2)
  v("inner_poles_radps", p.inner_poles_radps, -1e6, -1e-6);                       // eig of the inner loop
  v("k_i_outer", p.k_i_outer, 0.0, 1e9);                                          // K_I
  v("k_i_inner", p.k_i_inner, 0.0, 1e9);                                          // K_I2
  v("ki_extra_outer", p.ki_extra_outer, 0.0, 1e9);                                // genuine integrator on e1 [1/s^3]
  v("ki_extra_inner", p.ki_extra_inner, 0.0, 1e9);                                // genuine integrator on e2 [1/s]
  v("integrator_start_hold_s", p.integrator_start_hold_s, 0.0, 10.0);             // integrators held after arming
}

// `actuator:` (force -> current, thesis eq. 3.1).
template <class P, class V>  // P = ForceToCurrentParams or const ForceToCurrentParams
std::enable_if_t<std::is_same_v<std::remove_const_t<P>, ForceToCurrentParams>> for_each_field(P& p, V&& v) {
  v("lead_m", p.lead_m, 1e-4, 0.1);
  v("efficiency", p.efficiency, 0.1, 1.0);
  v("torque_constant_nm_per_a", p.torque_constant_nm_per_a, 1e-4, 10.0);
  v("current_limit_a", p.current_limit_a, 0.01, 100.0);
  v("power_aware", p.power_aware);
  v("backdrive_efficiency", p.backdrive_efficiency, 0.1, 1.0);
}

// The FSR-synchronised reference, keys of the `reference:` section (thesis Sec. 6.2).
template <class P, class V>  // P = GaitReferenceParams or const GaitReferenceParams
std::enable_if_t<std::is_same_v<std::remove_const_t<P>, GaitReferenceParams>> for_each_field(P& p, V&& v) {
  v("initial_period_s", p.stride.initial_period_s, 0.3, 3.0);  // stride guess until two heel strikes
  v("min_period_s", p.stride.min_period_s, 0.1, 5.0);          // measured strides outside are rejected
  v("max_period_s", p.stride.max_period_s, 0.1, 5.0);
  v("stride_smoothing", p.stride.smoothing, 0.0, 1.0);     // 1 = last interval (Fig. B.7)
  v("strike_on_load", p.strike.on_threshold, 0.01, 1.0);   // normalised arch load for contact
  v("strike_off_load", p.strike.off_threshold, 0.0, 1.0);  // hysteresis
  v("strike_debounce_s", p.strike.debounce_s, 0.0, 1.0);
  v("strike_refractory_s", p.strike.min_stride_s, 0.0, 5.0);  // strikes closer than this are rejected
  v("phase_at_detection", p.phase_at_detection, 0.0, 1.0);
  v("lever_arm_m", p.lever_arm_m, 0.01, 1.0);  // z_h = -L sin(theta), Appendix C line 133
  v("late_strike", p.late);                    // hold | wrap
  v("late_tolerance", p.late_tolerance, 0.0, 10.0);
  v("blend_s", p.blend_s, 0.0, 1.0);  // C4 blend of each switch (0 = thesis)
  // Learned phase at detection (gait_reference.hpp PhaseCalibrationParams); starts at phase_at_detection.
  v("calibrate_phase", p.calibration.enabled);
  v("calibration_rate", p.calibration.rate, 0.0, 1.0);
  v("calibration_min_phase", p.calibration.min_phase, 0.0, 0.5);
  v("calibration_max_phase", p.calibration.max_phase, 0.0, 0.5);
  v("calibration_min_usable_fraction", p.calibration.min_usable_fraction, 0.0, 1.0);
  v("calibration_spring_to_wearer_stiffness", p.calibration.spring_to_wearer_stiffness, 0.0, 10.0);
}

// The position step of Table 7.2, keys of `reference.step`.
template <class P, class V>  // P = StepReferenceParams or const StepReferenceParams
std::enable_if_t<std::is_same_v<std::remove_const_t<P>, StepReferenceParams>> for_each_field(P& p, V&& v) {
  v("base_m", p.base_m, -0.1, 0.1);
  v("amplitude_m", p.amplitude_m, -0.1, 0.1);
  v("step_time_s", p.step_time_s, 0.0, 100.0);
}

}  // namespace talus::laws
