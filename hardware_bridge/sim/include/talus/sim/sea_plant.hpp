#pragma once
// Series-elastic ankle-foot orthosis plant (Kirtas 2018 thesis), pure C++, no allocation in
// step(), fully deterministic.
//
// Core, thesis eq. 4.1-4.2 (z positive upwards, z_t = x1 transmission/nut, z_h = x2 heel):
//   m1 * x1'' = -m1*g - k*(x1 - x2) + F        (4.1)  F: actuator force on the nut
//   m2 * x2'' = -m2*g + k*(x1 - x2) + d        (4.2)  d: disturbance on the heel, + upwards
// Layers (SeaLayers) add, on the transmission side, the RE 40 motor behind the drive's PI
// current loop with bus-voltage saturation and back-EMF, the ball screw (eq. 3.1 efficiency
// + reflected inertia), friction, and end stops. See docs/backends/sim-sea.md.
//
// Sign conventions used everywhere in talus::sim:
//   spring_deflection_m = x2 - x1  (compression positive; heel = x1 + deflection, which is
//                                   what the potentiometer + encoder reconstruct)
//   spring_force_n      = k*(x1 - x2) = -k*deflection (force the spring exerts on the heel,
//                                   + upwards; static hanging heel: +m2*g)
//   motor_angle_rad     = 2*pi*x1/lead (rigid screw; nut up = positive motor rotation)

#include <array>
#include <cstddef>

#include "talus/sim/sea_params.hpp"

namespace talus::sim {

// Integrated state. Work/energy accumulators are integrated by the same RK4 so the energy
// balance is exact up to the integrator's own truncation error.
struct SeaState {
  double x1_m = 0.0;                 // z_t, transmission (nut) position
  double v1_mps = 0.0;               // z_t'
  double x2_m = 0.0;                 // z_h, heel position
  double v2_mps = 0.0;               // z_h'
  double current_a = 0.0;            // motor armature current (motor layer)
  double current_integral_as = 0.0;  // drive PI integrator state, integral of i_err
  double work_input_j = 0.0;         // energy supplied by the actuator input (see truth)
  double work_disturbance_j = 0.0;   // integral of d * v2
  double energy_dissipated_j = 0.0;  // friction, winding, screw and stop losses
  double time_s = 0.0;
};

// Held constant (zero-order hold) over one step() call.
struct SeaInput {
  double force_cmd_n = 0.0;    // F of eq. 4.1, used when input_mode == Force
  double current_cmd_a = 0.0;  // motor current command, used when input_mode == Current
  double disturbance_n = 0.0;  // d of eq. 4.2 (ground reaction / foot weight), + upwards
};

// Everything a test, logger or the sensor models may want to know, in SI units.
struct SeaTruth {
  double time_s = 0.0;
  double x1_m = 0.0, v1_mps = 0.0, a1_mps2 = 0.0;
  double x2_m = 0.0, v2_mps = 0.0, a2_mps2 = 0.0;
  double spring_deflection_m = 0.0;  // x2 - x1 (compression +)
  double spring_force_n = 0.0;       // k*(x1 - x2), on the heel, + upwards
  double actuator_force_n = 0.0;     // force the transmission delivers to the nut (F)
  double motor_angle_rad = 0.0;
  double motor_speed_radps = 0.0;
  bool motor_overspeed = false;  // |w| above the datasheet's max permissible speed
  double motor_torque_nm = 0.0;  // electromagnetic torque kt*i
  double motor_current_a = 0.0;
  double current_ref_a = 0.0;    // after the drive's current limit
  double motor_voltage_v = 0.0;  // drive output (after +-V_bus saturation)
  bool voltage_saturated = false;
  double heel_stop_force_n = 0.0;          // + upwards on the heel
  double transmission_stop_force_n = 0.0;  // + upwards on the nut
  double disturbance_n = 0.0;
  // Energy terms [J]. Potential energies referenced to x = 0, i = 0.
  double kinetic_energy_j = 0.0;    // m1, m2 and reflected rotor/screw/coupling inertia
  double spring_energy_j = 0.0;     // k/2*(x1 - x2)^2
  double gravity_energy_j = 0.0;    // (m1*x1 + m2*x2)*g
  double stop_energy_j = 0.0;       // stored in end-stop contact springs
  double magnetic_energy_j = 0.0;   // L/2*i^2
  double work_input_j = 0.0;        // force mode, no motor: int F*v1; current mode, no
                                    // motor: int kt*i*w; motor layer: int V*i (bus)
  double work_disturbance_j = 0.0;  // int d*v2
  double energy_dissipated_j = 0.0;
  // Stored - initial stored - inputs + dissipated: stays at 0 up to integration error.
  double energy_balance_error_j = 0.0;
};

class SeaPlant {
 public:
  explicit SeaPlant(const SeaPlantParams& params, const SeaState& initial = {});

  // Advances the plant by dt_s holding `in` constant. dt_s is split into
  // N = max(1, round(dt_s * internal_rate_hz)) RK4 substeps of dt_s/N (integrator
  // AppendixCEuler: one semi-implicit Euler step of dt_s). Allocation-free.
  void step(const SeaInput& in, double dt_s);

  void reset(const SeaState& s);
  const SeaState& state() const { return state_; }
  const SeaTruth& truth() const { return truth_; }
  const SeaPlantParams& params() const { return p_; }

  // Reflected mass of motor rotor + screw + coupling at the nut, J*(2*pi/lead)^2 [kg]
  // (0 for inertias whose layer is off).
  double reflected_mass_kg() const { return j_total_ * n_ * n_; }
  // Rest state with the nut at x1 and the heel hanging on the spring: x2 = x1 - m2*g/k.
  SeaState hanging_rest_state(double x1_m) const;

 private:
  static constexpr std::size_t kN = 9;  // x1 v1 x2 v2 i z W_in W_d E_diss
  using Vec = std::array<double, kN>;
  struct Eval;  // full evaluation of the right-hand side at one point

  void derivative(const Vec& y, const SeaInput& in, Eval& out) const;
  void update_truth(const SeaInput& in);
  void step_appendix_c(const SeaInput& in, double dt_s);
  static Vec pack(const SeaState& s);
  static void unpack(const Vec& y, SeaState& s);
  double stored_energy(const Vec& y) const;

  SeaPlantParams p_;
  SeaState state_;
  SeaTruth truth_;
  double n_;           // 2*pi/lead [rad/m]
  double j_total_;     // motor-side inertia with the active layers [kg*m^2]
  double kp_v_per_a_;  // PI current loop gains
  double ki_v_per_as_;
  double initial_stored_j_ = 0.0;
};

}  // namespace talus::sim
