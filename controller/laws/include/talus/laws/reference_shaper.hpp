#pragma once
// Reference shaping: the heel reference reshaped to what the actuator can follow (issue 18 item 3).
//
// The gait reference asks the heel to rise 38 mm in ~0.15 s at push-off. At the nut that needs
// more speed than the RE 40 reaches against its back-EMF at 24 V and more acceleration than
// 5 A gives the ~168 kg reflected mass, so either law saturates there whatever its gains. The
// shaper turns the reference r(t) into r_s(t), the closest reference within
//     |dr_s/dt| <= v_max   (back-EMF: (U_bus - R I_max) / k_t rad/s at the motor, times lead / 2 pi)
//     |d2r_s/dt2| <= a_max (force: 2 pi eta k_t I_max / lead over m1 + the reflected mass)
// each times a margin (the rest of the force holds the spring, the wearer and friction). Limits
// are derived from the actuator's parameters (reference_shaper_limits), never typed in.
//
// Two stages, both fixed state, allocation-free, time passed in:
//  1. a rate- and acceleration-limited tracker of the previewed reference r(t + preview) with
//     its derivatives as feed-forward:
//         v_c = sat_vmax(dr + w/2 (r - y)),  d2y = sat_amax(d2r + 2 w (v_c - dy))
//     unsaturated the error obeys e'' + 2 w e' + w^2 e = 0 (critically damped, exact when
//     r is feasible); saturated y moves as fast as the actuator can;
//  2. a critically damped second-order low-pass (w_f^2 / (s + w_f)^2) of y, which gives r_s
//     with the four time derivatives the backstepping law needs (eq. 4.13-4.21 differentiate
//     z_ref four times); its derivatives up to the 2nd never exceed the tracker's (non-negative
//     impulse response), its group delay 2 / w_f is what the preview cancels.
// r_s - r is the part of the reference the nut cannot follow within the limits: a lower bound for a
// heel rigid on the nut. The real heel sits on a spring and the wearer pulls it along their gait, so
// it can beat that bound (docs/controllers-adaptive.md, "Reference shaping").
#include "talus/laws/sea_law.hpp"

namespace talus::laws {

// What bounds the nut's motion (SI). From controller.yaml's actuator / model and the drive's
// bus voltage and the motor's terminal resistance (config/plant/sim-sea.yaml, datasheet).
struct ActuatorEnvelope {  // all zero until filled from config: no typed-in numbers
  double bus_voltage_v = 0.0;
  double terminal_resistance_ohm = 0.0;
  double torque_constant_nm_per_a = 0.0;  // = back-EMF constant [V s/rad]
  double lead_m = 0.0;
  double efficiency = 0.0;
  double current_limit_a = 0.0;
  double moving_mass_kg = 0.0;  // m1 + reflected mass (the law's design m1)
  bool complete() const noexcept {
    return bus_voltage_v > 0 && terminal_resistance_ohm > 0 && torque_constant_nm_per_a > 0 && lead_m > 0 &&
           efficiency > 0 && current_limit_a > 0 && moving_mass_kg > 0;
  }
};

struct ReferenceShaperLimits {
  double speed_mps = 0.0;   // nut speed at full current and full voltage (U = R I_max + k_t w)
  double accel_mps2 = 0.0;  // full force over the moving mass
  double force_n = 0.0;     // full force
};
// The physical envelope (margins not applied).
ReferenceShaperLimits reference_shaper_limits(const ActuatorEnvelope& a) noexcept;

struct ReferenceShaperParams {
  bool enabled = false;
  double speed_margin = 0.8;      // fraction of the back-EMF speed limit the reference may use
  double force_margin = 0.5;      // fraction of the force limit spent on accelerating the nut
  double bandwidth_radps = 60.0;  // w: tracker (double pole at -w)
  double smoothing_radps = 80.0;  // w_f: low-pass (double pole at -w_f)
  double preview_s = -1.0;        // look-ahead of the reference; < 0: 2 / w_f (the low-pass delay)
  ActuatorEnvelope actuator{};    // filled from config (controller_config.cpp), not typed in
  // Limits applied: force_margin * accel, and speed_margin * the back-EMF speed at force_margin * I_max.
  double max_speed_mps() const noexcept;
  double max_accel_mps2() const noexcept;
  double preview() const noexcept { return preview_s >= 0.0 ? preview_s : 2.0 / smoothing_radps; }
};

struct ReferenceShaperState {
  bool started = false;
  double y = 0.0, dy = 0.0, d2y = 0.0;  // tracker
  double f = 0.0, df = 0.0;             // low-pass
  bool limited = false;                 // a limit was active this tick
};

void reference_shaper_reset(ReferenceShaperState& s) noexcept;
// One control period: `previewed` = r(t + preview()) with its derivatives; returns r_s(t). The first
// call after a reset starts at rest on `previewed` (speed and acceleration within the limits).
HeelReference reference_shaper_step(const ReferenceShaperParams& p, ReferenceShaperState& s,
                                    const HeelReference& previewed, double dt_s) noexcept;

}  // namespace talus::laws
