#pragma once
// Every field of SwitchedCableParams with its dotted YAML path (config/controller/switched-cable.yaml),
// unit (in the key) and bounds, for config loaders and tests: for_each_field(params, visitor) calls
// visitor(path, field&, min, max) for numbers and visitor(path, field&) for the flags. The bounds
// only catch a nonsensical file (wrong sign, a unit mixed up); the stability conditions of the
// gains are check_gain_conditions' (IFAC 2024 Theorems 1-2).
#include "talus/cable_law/params.hpp"

namespace talus::cable_law {

template <class P, class V>  // P = SwitchedCableParams or const SwitchedCableParams
void for_each_field(P& p, V&& v) {
  v("switching.heel_on_v", p.switching.heel_on_v, 0.0, 10.0);
  v("switching.heel_off_v", p.switching.heel_off_v, 0.0, 10.0);
  v("switching.toe_on_v", p.switching.toe_on_v, 0.0, 10.0);
  v("switching.toe_off_v", p.switching.toe_off_v, 0.0, 10.0);
  v("phase.initial_stride_period_s", p.phase.initial_stride_period_s, 0.1, 5.0);
  v("phase.min_stride_period_s", p.phase.min_stride_period_s, 0.1, 5.0);
  v("phase.max_stride_period_s", p.phase.max_stride_period_s, 0.1, 5.0);
  v("phase.period_smoothing", p.phase.period_smoothing, 0.0, 1.0);
  v("phase.rescale_at_toe_load", p.phase.rescale_at_toe_load);
  v("phase.initial_toe_load_phase", p.phase.initial_toe_load_phase, 0.0, 1.0);
  auto& e = p.perturbation;
  v("perturbation.alpha_per_s", e.alpha_per_s, 0.0, 1e4);
  v("perturbation.k1_as_per_rad", e.k1_as_per_rad, 0.0, 1e3);
  v("perturbation.k2_a", e.k2_a, 0.0, 100.0);
  v("perturbation.k3", e.k3, 0.0, 1e3);
  v("perturbation.rho0", e.rho0, 0.0, 1e3);
  v("perturbation.rho1", e.rho1, 0.0, 1e3);
  v("perturbation.boundary_layer_radps", e.boundary_layer_radps, 0.0, 1e4);
  v("perturbation.bump_amplitude_rad", e.bump_amplitude_rad, -0.5, 0.5);
  v("perturbation.bump_delay_s", e.bump_delay_s, 0.0, 5.0);
  v("perturbation.bump_duration_s", e.bump_duration_s, 0.0, 5.0);
  v("perturbation.onset_blend_s", e.onset_blend_s, 0.0, 5.0);
  v("perturbation.floor_at_pretension", e.floor_at_pretension);
  v("perturbation.slack_guard_n", e.slack_guard_n, 0.0, 1e3);
  v("perturbation.xi_d_nm", e.xi_d_nm, 0.0, 1e3);
  v("perturbation.effectiveness_lower_nm_per_a", e.effectiveness_lower_nm_per_a, 0.0, 100.0);
  v("perturbation.inertia_upper_kgm2", e.inertia_upper_kgm2, 0.0, 10.0);
  v("perturbation.inertia_lower_kgm2", e.inertia_lower_kgm2, 0.0, 10.0);
  auto& t = p.tensioning;
  v("tensioning.desired_tension_n", t.desired_tension_n, 0.0, 1e4);
  v("tensioning.tension_ramp_s", t.tension_ramp_s, 0.0, 5.0);
  v("tensioning.admittance_inertia", t.admittance_inertia, 0.0, 1e6);
  v("tensioning.admittance_damping", t.admittance_damping, 0.0, 1e6);
  v("tensioning.admittance_stiffness", t.admittance_stiffness, 0.0, 1e6);
  v("tensioning.admittance_saturation_n", t.admittance_saturation_n, 0.0, 1e4);
  v("tensioning.ankle_feedforward", t.ankle_feedforward);
  v("tensioning.alpha_m_per_s", t.alpha_m_per_s, 0.0, 1e5);
  v("tensioning.k4_as_per_rad", t.k4_as_per_rad, 0.0, 1e3);
  v("tensioning.k5_a", t.k5_a, 0.0, 100.0);
  v("tensioning.k6_a_per_rad", t.k6_a_per_rad, 0.0, 100.0);
  v("tensioning.boundary_layer_radps", t.boundary_layer_radps, 0.0, 1e4);
  v("tensioning.slack_threshold_n", t.slack_threshold_n, 0.0, 1e3);
  v("tensioning.take_up_radps", t.take_up_radps, 0.0, 1e4);
  v("tensioning.rho1", t.rho1, 0.0, 1e3);
  v("tensioning.rho2", t.rho2, 0.0, 1e3);
  v("tensioning.effectiveness_lower_nm_per_a", t.effectiveness_lower_nm_per_a, 0.0, 100.0);
  v("tensioning.motor_inertia_upper_kgm2", t.motor_inertia_upper_kgm2, 0.0, 1.0);
  v("tensioning.motor_inertia_lower_kgm2", t.motor_inertia_lower_kgm2, 0.0, 1.0);
  v("swing.pretension_n", p.swing.pretension_n, 0.0, 1e3);
  v("swing.tension_ramp_s", p.swing.tension_ramp_s, 0.0, 5.0);
  v("swing.current_limit_a", p.swing.current_limit_a, 0.0, 100.0);
  v("actuator.torque_constant_nm_per_a", p.actuator.torque_constant_nm_per_a, 0.0001, 10.0);
  v("actuator.gear_ratio", p.actuator.gear_ratio, 1.0, 1e3);
  v("actuator.gear_efficiency", p.actuator.gear_efficiency, 0.1, 1.0);
  v("actuator.spool_radius_m", p.actuator.spool_radius_m, 0.0001, 1.0);
  v("actuator.ankle_lever_m", p.actuator.ankle_lever_m, 0.001, 1.0);
  v("actuator.current_limit_a", p.actuator.current_limit_a, 0.01, 100.0);
  v("safety.enabled", p.safety.enabled);
  v("safety.ankle_min_rad", p.safety.ankle_min_rad, -3.2, 3.2);
  v("safety.ankle_max_rad", p.safety.ankle_max_rad, -3.2, 3.2);
  v("control_period_s", p.control_period_s, 1e-05, 0.1);
}

}  // namespace talus::cable_law
