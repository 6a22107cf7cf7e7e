#pragma once
// Switched kinematic and indirect force control of the cable-driven ankle orthosis
// (IFAC 2024, Rubino, Manchola, Duenas), one motor-current command per sample:
//   sigma_m = 1 (early stance):     admittance model eq. 19 + robust motor tracking eq. 23
//   sigma_p = 1 (mid-late stance):  robust ankle perturbation tracking eq. 15
//   neither (push-off, swing):      eq. 19 + 23 at a low pretension, capped current (Talus addition)
// The current is saturated at actuator.current_limit_a and reported with the torque it stands for.
// step() is pure over the explicit CableLawState and does not allocate.
#include <cstdint>

#include "talus/cable_law/params.hpp"
#include "talus/cable_law/sublaws.hpp"
#include "talus/cable_law/switching.hpp"

namespace talus::cable_law {

// Mirrors talus::msg::SubLaw (idl/ControllerState.idl).
enum class SubLaw : std::uint8_t { None = 0, Perturbation = 1, Tensioning = 2, Swing = 3 };
enum class Tracked : std::uint8_t { AnkleAngle = 1, CableTension = 2 };  // msg::TrackedVariable

struct CableLawInput {
  double time_s = 0.0;
  double ankle_angle_rad = 0.0;       // q (measured)
  double ankle_velocity_radps = 0.0;  // q' (computed by the bridge)
  double motor_angle_rad = 0.0;       // theta_m at the motor shaft
  double motor_velocity_radps = 0.0;
  double cable_tension_n = 0.0;  // T_m, load cell
  double heel_fsr_v = 0.0;       // x1
  double toe_fsr_v = 0.0;        // x2
};

struct PhaseEstimate {
  bool have_heel_strike = false;
  double last_heel_strike_s = 0.0;
  double stride_period_s = 1.1;  // smoothed period of completed strides
  double period_in_use_s = 1.1;  // period used for the phase of the current stride
  double phase = 0.0;            // [0, 1)
  double toe_load_phase = 0.12;  // learnt phase of the toe-loading landmark
  bool have_toe_this_stride = false;
  double toe_time_s = 0.0;
  std::uint32_t stride_count = 0;  // heel strikes seen
};

struct PerturbationState {
  double onset_time_s = 0.0;
  double onset_offset_rad = 0.0;  // q - q_h at sigma_p onset (blended out)
  AngleTrajectory desired{};      // q_d, q_d', q_d''
  PerturbationTerms terms{};
  double bump_rad = 0.0;        // q_d - q_h (perturbation actually requested)
  double prescribed_rad = 0.0;  // the raised-cosine bump alone (bump_rad without the onset blend)
  bool guard_active = false;    // slack guard: pretension follower in charge instead of eq. 15
};

struct TensioningState {
  double onset_time_s = 0.0;
  double tension_start_n = 0.0;
  double tension_desired_n = 0.0;  // T_d(t)
  AdmittanceState admittance{};    // eq. 19 state
  double theta_anchor_rad = 0.0;   // theta_m at sigma_m onset
  double q_anchor_rad = 0.0;       // q at sigma_m onset
  double take_up_rad = 0.0;        // slack wound in since onset (TensioningParams::take_up_radps)
  double theta_d_rad = 0.0;        // eq. 17 reference
  double theta_d_dot_radps = 0.0;
  TensioningTerms terms{};
};

struct CableLawState {
  SwitchingState switching{};
  PhaseEstimate phase{};
  PerturbationState perturbation{};
  TensioningState tensioning{};  // sigma_m sub-law
  TensioningState swing{};       // swing sub-law (same machinery, low tension)
  SubLaw active = SubLaw::Swing;
  Tracked tracked = Tracked::CableTension;
  double reference = 0.0;  // in the unit of `tracked`
  double measured = 0.0;
  double error = 0.0;              // reference - measured
  double healthy_angle_rad = 0.0;  // controller's estimate of the healthy trajectory
  bool slack = false;              // measured tension below tensioning.slack_threshold_n
  double current_unsaturated_a = 0.0;
  double current_a = 0.0;
  bool saturated = false;
  bool fault = false;  // latched software stop
  char fault_reason[96] = {};
  std::uint64_t steps = 0;
  bool restart = true;  // the next step starts the active sub-law afresh (onset)
};

struct CableLawOutput {
  double motor_current_a = 0.0;     // after saturation: the command
  double motor_torque_nm = 0.0;     // Kt i at the motor shaft
  double gearhead_torque_nm = 0.0;  // Kt i N eta at the spool
  double ankle_torque_nm = 0.0;     // B_e i = gearhead * r_a / r_m (quasi-static, eq. 2)
  bool saturated = false;
  SubLaw sublaw = SubLaw::Swing;
  bool fault = false;
};

CableLawState initial_state(const SwitchedCableParams& p);

// One control period. Pure in (params, state, input) -> (state, output); allocation-free.
CableLawOutput step(const SwitchedCableParams& p, CableLawState& s, const CableLawInput& in);

// Convenience owner of params + state.
class SwitchedCableLaw {
 public:
  explicit SwitchedCableLaw(const SwitchedCableParams& p) : p_(p), s_(initial_state(p)) {}
  CableLawOutput step(const CableLawInput& in) { return cable_law::step(p_, s_, in); }
  void reset() { s_ = initial_state(p_); }
  // On arming: what was learnt from the measurements alone (gait phase and stride period, the
  // switching signals) is kept; the fault latch is cleared and the active sub-law starts afresh
  // from the measured state at the next step, as at its own onset.
  void restart() {
    const PhaseEstimate phase = s_.phase;
    const SwitchingState switching = s_.switching;
    const SubLaw active = s_.active;
    s_ = initial_state(p_);
    s_.phase = phase;
    s_.switching = switching;
    s_.active = active;
  }
  const CableLawState& state() const { return s_; }
  const SwitchedCableParams& params() const { return p_; }

 private:
  SwitchedCableParams p_;
  CableLawState s_;
};

}  // namespace talus::cable_law
