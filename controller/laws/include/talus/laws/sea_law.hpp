#pragma once
// Common interface of the series-elastic (SEA) control laws: thesis eq. 4.1-4.2 plant, force input.
//
// A law is a plain, allocation-free step function over explicit state:
//
//     SeaLawOutput step(const Params&, const Gains&/Design&, State&, const SeaLawInput&) noexcept;
//
// (the two-loop PID in two_loop_pid.hpp, the adaptive backstepping law in talus_adaptive).
// Coordinates are those of eq. 4.1-4.2: x1 = z_t (transmission/nut), x2 = z_h (heel), vertical,
// upwards positive, spring relaxed at x1 == x2. The output is the force F on the transmission
// mass [N] of eq. 4.1; turning it into a motor current is force_to_current.hpp's job.
#include "talus/gait/ankle_reference.hpp"

namespace talus::laws {

// Model the law is designed on (thesis Sec. 6.1; m1, m2 measured in ch. 5; k from eq. 3.3).
struct SeaModel {
  double m1_kg = 0.5;     // transmission mass
  double m2_kg = 0.5;     // heel (lumped foot) mass
  double k_npm = 26.0e3;  // series spring
  double g_mps2 = 9.81;
};

// Thesis Assumption 1: positions and velocities of both masses are measured.
struct SeaMeasurement {
  double x1_m = 0.0;    // z_t
  double v1_mps = 0.0;  // dz_t/dt
  double x2_m = 0.0;    // z_h
  double v2_mps = 0.0;  // dz_h/dt
};

// Heel reference with time derivatives up to 4th order (fields z_m, dz_mps, d2z_mps2, d3z_mps3,
// d4z_mps4), produced by talus_gait / GaitReferenceGenerator.
using HeelReference = gait::HeelReference;

// What the actuator did with the previous command (for anti-windup). Default: unsaturated.
struct ActuatorFeedback {
  bool saturated = false;        // previous command was clipped (current or force limit)
  double applied_force_n = 0.0;  // force equivalent of the clipped command
};

// A force on the heel known in advance, as eq. 4.2 has it: a_4 d [m/s^2] (d / m_2) and its first
// two time derivatives. The PID feeds it forward when given one (the thesis's PID has none).
struct KnownHeelForce {
  double f_mps2 = 0.0, df_mps3 = 0.0, d2f_mps4 = 0.0;
};

struct SeaLawInput {
  SeaMeasurement meas;
  HeelReference ref;
  double dt_s = 1e-5;         // control period (thesis Appendix C: 1e-5 s)
  ActuatorFeedback actuator;  // about the previous tick
  KnownHeelForce known{};     // 0: nothing known (the thesis)
};

struct SeaLawOutput {
  double force_n = 0.0;       // F of eq. 4.1, before any actuator saturation
  double heel_error_m = 0.0;  // e_1 = z_h - z_href (eq. 4.13)
};

}  // namespace talus::laws
