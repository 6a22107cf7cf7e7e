#pragma once
// Every field of CablePlantParams with its dotted YAML path (config/plant/sim-cable.yaml), for
// config loaders and tests: for_each_field(params, visitor) calls visitor(path, field&) once per leaf,
// field& being double, bool, int, std::size_t or sim::VelocityOrder (YAML spellings
// difference_then_mean | mean_then_difference, see talus/sim/sea_params_fields.hpp parse()).
#include "talus/cable_plant/params.hpp"
#include "talus/sim/sea_params_fields.hpp"

namespace talus::cable_plant {

template <class P, class V>  // P = CablePlantParams or const CablePlantParams
void for_each_field(P& p, V&& v) {
  v("ankle.inertia_kgm2", p.ankle.inertia_kgm2);
  v("ankle.passive_k1_nm_per_rad", p.ankle.passive_k1_nm_per_rad);
  v("ankle.passive_k2_per_rad", p.ankle.passive_k2_per_rad);
  v("ankle.passive_k3_rad", p.ankle.passive_k3_rad);
  v("ankle.damping_b1_nm", p.ankle.damping_b1_nm);
  v("ankle.damping_b2_s_per_rad", p.ankle.damping_b2_s_per_rad);
  v("ankle.damping_b3_nms_per_rad", p.ankle.damping_b3_nms_per_rad);
  v("ankle.mass_kg", p.ankle.mass_kg);
  v("ankle.com_distance_m", p.ankle.com_distance_m);
  v("ankle.gravity_mps2", p.ankle.gravity_mps2);
  v("ankle.gravity_zero_angle_rad", p.ankle.gravity_zero_angle_rad);
  v("human.enabled", p.human.enabled);
  v("human.stiffness_stance_nm_per_rad", p.human.stiffness_stance_nm_per_rad);
  v("human.damping_stance_nms_per_rad", p.human.damping_stance_nms_per_rad);
  v("human.stiffness_swing_nm_per_rad", p.human.stiffness_swing_nm_per_rad);
  v("human.damping_swing_nms_per_rad", p.human.damping_swing_nms_per_rad);
  v("human.torque_limit_nm", p.human.torque_limit_nm);
  v("human.feedforward", p.human.feedforward);
  v("cable.stiffness_n_per_m", p.cable.stiffness_n_per_m);
  v("cable.damping_ns_per_m", p.cable.damping_ns_per_m);
  v("cable.ankle_lever_m", p.cable.ankle_lever_m);
  v("cable.spool_radius_m", p.cable.spool_radius_m);
  v("cable.sheath_friction_coeff", p.cable.sheath_friction_coeff);
  v("cable.sheath_wrap_angle_rad", p.cable.sheath_wrap_angle_rad);
  v("cable.sheath_slip_velocity_mps", p.cable.sheath_slip_velocity_mps);
  v("motor.torque_constant_nm_per_a", p.motor.torque_constant_nm_per_a);
  v("motor.terminal_resistance_ohm", p.motor.terminal_resistance_ohm);
  v("motor.rotor_inertia_kgm2", p.motor.rotor_inertia_kgm2);
  v("motor.gear_inertia_kgm2", p.motor.gear_inertia_kgm2);
  v("motor.gear_ratio", p.motor.gear_ratio);
  v("motor.gear_efficiency", p.motor.gear_efficiency);
  v("motor.viscous_damping_nms_per_rad", p.motor.viscous_damping_nms_per_rad);
  v("motor.coulomb_friction_nm", p.motor.coulomb_friction_nm);
  v("motor.friction_velocity_radps", p.motor.friction_velocity_radps);
  v("drive.supply_v", p.drive.supply_v);
  v("drive.peak_current_a", p.drive.peak_current_a);
  v("drive.current_time_constant_s", p.drive.current_time_constant_s);
  auto& s = p.sensors;
  v("sensors.ankle_encoder.lines_per_rev", s.ankle_encoder.lines_per_rev);
  v("sensors.ankle_encoder.edges_per_line", s.ankle_encoder.edges_per_line);
  v("sensors.motor_encoder.lines_per_rev", s.motor_encoder.lines_per_rev);
  v("sensors.motor_encoder.edges_per_line", s.motor_encoder.edges_per_line);
  v("sensors.ankle_velocity.window", s.ankle_velocity.window);
  v("sensors.ankle_velocity.order", s.ankle_velocity.order);
  v("sensors.motor_velocity.window", s.motor_velocity.window);
  v("sensors.motor_velocity.order", s.motor_velocity.order);
  v("sensors.load_cell_gain_v_per_n", s.load_cell_gain_v_per_n);
  v("sensors.load_cell_offset_v", s.load_cell_offset_v);
  v("sensors.load_cell_adc.bits", s.load_cell_adc.bits);
  v("sensors.load_cell_adc.v_min_v", s.load_cell_adc.v_min_v);
  v("sensors.load_cell_adc.v_max_v", s.load_cell_adc.v_max_v);
  v("sensors.load_cell_adc.noise_rms_v", s.load_cell_adc.noise_rms_v);
  v("sensors.fsr.measuring_resistor_ohm", s.fsr.measuring_resistor_ohm);
  v("sensors.fsr.supply_v", s.fsr.supply_v);
  v("sensors.fsr.actuation_force_n", s.fsr.actuation_force_n);
  v("sensors.fsr.open_resistance_ohm", s.fsr.open_resistance_ohm);
  v("sensors.fsr_adc.bits", s.fsr_adc.bits);
  v("sensors.fsr_adc.v_min_v", s.fsr_adc.v_min_v);
  v("sensors.fsr_adc.v_max_v", s.fsr_adc.v_max_v);
  v("sensors.fsr_adc.noise_rms_v", s.fsr_adc.noise_rms_v);
  v("sensors.heel_full_load_force_n", s.heel_full_load_force_n);
  v("sensors.toe_full_load_force_n", s.toe_full_load_force_n);
  v("sensors.current_monitor_v_per_a", s.current_monitor_v_per_a);
  v("sensors.current_adc.bits", s.current_adc.bits);
  v("sensors.current_adc.v_min_v", s.current_adc.v_min_v);
  v("sensors.current_adc.v_max_v", s.current_adc.v_max_v);
  v("sensors.current_adc.noise_rms_v", s.current_adc.noise_rms_v);
  v("disturbance.bias_nm", p.disturbance.bias_nm);
  v("disturbance.sine_amplitude_nm", p.disturbance.sine_amplitude_nm);
  v("disturbance.sine_frequency_hz", p.disturbance.sine_frequency_hz);
  v("disturbance.noise_rms_nm", p.disturbance.noise_rms_nm);
  v("disturbance.noise_bandwidth_hz", p.disturbance.noise_bandwidth_hz);
  v("tick_s", p.tick_s);
  v("internal_rate_hz", p.internal_rate_hz);
  v("initial_tension_n", p.initial_tension_n);
  v("sensor_noise", p.sensor_noise);
}

}  // namespace talus::cable_plant
