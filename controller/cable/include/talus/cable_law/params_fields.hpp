#pragma once
// Every field of SwitchedCableParams with its dotted YAML path (config/controller/switched-cable.yaml),
// for config loaders and tests: forEachField(params, visitor) calls visitor(path, field&) once per
// leaf, field& being double or bool.
#include "talus/cable_law/params.hpp"

namespace talus::cable_law {

template <class P, class V>  // P = SwitchedCableParams or const SwitchedCableParams
void forEachField(P& p, V&& v) {
  v("switching.heel_on_v", p.switching.heel_on_v);
  v("switching.heel_off_v", p.switching.heel_off_v);
  v("switching.toe_on_v", p.switching.toe_on_v);
  v("switching.toe_off_v", p.switching.toe_off_v);
  v("phase.initial_stride_period_s", p.phase.initial_stride_period_s);
  v("phase.min_stride_period_s", p.phase.min_stride_period_s);
  v("phase.max_stride_period_s", p.phase.max_stride_period_s);
  v("phase.period_smoothing", p.phase.period_smoothing);
  v("phase.rescale_at_toe_load", p.phase.rescale_at_toe_load);
  v("phase.initial_toe_load_phase", p.phase.initial_toe_load_phase);
  auto& e = p.perturbation;
  v("perturbation.alpha_per_s", e.alpha_per_s);
  v("perturbation.k1_as_per_rad", e.k1_as_per_rad);
  v("perturbation.k2_a", e.k2_a);
  v("perturbation.k3", e.k3);
  v("perturbation.rho0", e.rho0);
  v("perturbation.rho1", e.rho1);
  v("perturbation.boundary_layer_radps", e.boundary_layer_radps);
  v("perturbation.bump_amplitude_rad", e.bump_amplitude_rad);
  v("perturbation.bump_delay_s", e.bump_delay_s);
  v("perturbation.bump_duration_s", e.bump_duration_s);
  v("perturbation.onset_blend_s", e.onset_blend_s);
  v("perturbation.floor_at_pretension", e.floor_at_pretension);
  v("perturbation.slack_guard_n", e.slack_guard_n);
  v("perturbation.xi_d_nm", e.xi_d_nm);
  v("perturbation.effectiveness_lower_nm_per_a", e.effectiveness_lower_nm_per_a);
  v("perturbation.inertia_upper_kgm2", e.inertia_upper_kgm2);
  v("perturbation.inertia_lower_kgm2", e.inertia_lower_kgm2);
  auto& t = p.tensioning;
  v("tensioning.desired_tension_n", t.desired_tension_n);
  v("tensioning.tension_ramp_s", t.tension_ramp_s);
  v("tensioning.admittance_inertia", t.admittance_inertia);
  v("tensioning.admittance_damping", t.admittance_damping);
  v("tensioning.admittance_stiffness", t.admittance_stiffness);
  v("tensioning.admittance_saturation_n", t.admittance_saturation_n);
  v("tensioning.ankle_feedforward", t.ankle_feedforward);
  v("tensioning.alpha_m_per_s", t.alpha_m_per_s);
  v("tensioning.k4_as_per_rad", t.k4_as_per_rad);
  v("tensioning.k5_a", t.k5_a);
  v("tensioning.k6_a_per_rad", t.k6_a_per_rad);
  v("tensioning.boundary_layer_radps", t.boundary_layer_radps);
  v("tensioning.slack_threshold_n", t.slack_threshold_n);
  v("tensioning.take_up_radps", t.take_up_radps);
  v("tensioning.rho1", t.rho1);
  v("tensioning.rho2", t.rho2);
  v("tensioning.effectiveness_lower_nm_per_a", t.effectiveness_lower_nm_per_a);
  v("tensioning.motor_inertia_upper_kgm2", t.motor_inertia_upper_kgm2);
  v("tensioning.motor_inertia_lower_kgm2", t.motor_inertia_lower_kgm2);
  v("swing.pretension_n", p.swing.pretension_n);
  v("swing.tension_ramp_s", p.swing.tension_ramp_s);
  v("swing.current_limit_a", p.swing.current_limit_a);
  v("actuator.torque_constant_nm_per_a", p.actuator.torque_constant_nm_per_a);
  v("actuator.gear_ratio", p.actuator.gear_ratio);
  v("actuator.gear_efficiency", p.actuator.gear_efficiency);
  v("actuator.spool_radius_m", p.actuator.spool_radius_m);
  v("actuator.ankle_lever_m", p.actuator.ankle_lever_m);
  v("actuator.current_limit_a", p.actuator.current_limit_a);
  v("safety.enabled", p.safety.enabled);
  v("safety.ankle_min_rad", p.safety.ankle_min_rad);
  v("safety.ankle_max_rad", p.safety.ankle_max_rad);
  v("control_period_s", p.control_period_s);
}

}  // namespace talus::cable_law
