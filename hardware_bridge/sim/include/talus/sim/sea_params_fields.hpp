#pragma once
// Every field of SeaSimParams with its dotted YAML path, for config loaders and tests:
//   for_each_field(params, visitor) calls visitor(path, field&) once per leaf field, where
//   path is e.g. "plant.motor.terminal_resistance_ohm" (the key path in
//   config/plant/sim-sea.yaml below the preset name) and field& is double, bool, int,
//   std::size_t, std::uint64_t, SeaInputMode or VelocityOrder.
// Enum spellings in YAML: input_mode force | current; order difference_then_mean |
// mean_then_difference (see to_string / parse below).

#include <cstring>

#include "talus/sim/sea_params.hpp"

namespace talus::sim {

inline const char* to_string(SeaInputMode m) { return m == SeaInputMode::Force ? "force" : "current"; }
inline const char* to_string(VelocityOrder o) {
  return o == VelocityOrder::DifferenceThenMean ? "difference_then_mean" : "mean_then_difference";
}
inline bool parse(const char* s, SeaInputMode& out) {
  if (std::strcmp(s, "force") == 0) return out = SeaInputMode::Force, true;
  if (std::strcmp(s, "current") == 0) return out = SeaInputMode::Current, true;
  return false;
}
inline bool parse(const char* s, VelocityOrder& out) {
  if (std::strcmp(s, "difference_then_mean") == 0) return out = VelocityOrder::DifferenceThenMean, true;
  if (std::strcmp(s, "mean_then_difference") == 0) return out = VelocityOrder::MeanThenDifference, true;
  return false;
}

template <class P, class V>  // P = SeaSimParams or const SeaSimParams
void for_each_field(P& p, V&& v) {
  auto& pl = p.plant;
  v("plant.transmission_mass_kg", pl.transmission_mass_kg);
  v("plant.heel_mass_kg", pl.heel_mass_kg);
  v("plant.spring_stiffness_n_per_m", pl.spring_stiffness_n_per_m);
  v("plant.gravity_mps2", pl.gravity_mps2);
  v("plant.input_mode", pl.input_mode);
  v("plant.internal_rate_hz", pl.internal_rate_hz);
  v("plant.layers.motor", pl.layers.motor);
  v("plant.layers.screw", pl.layers.screw);
  v("plant.layers.friction", pl.layers.friction);
  v("plant.layers.end_stops", pl.layers.end_stops);
  v("plant.layers.wearer", pl.layers.wearer);
  v("plant.motor.terminal_resistance_ohm", pl.motor.terminal_resistance_ohm);
  v("plant.motor.terminal_inductance_h", pl.motor.terminal_inductance_h);
  v("plant.motor.torque_constant_nm_per_a", pl.motor.torque_constant_nm_per_a);
  v("plant.motor.rotor_inertia_kgm2", pl.motor.rotor_inertia_kgm2);
  v("plant.motor.no_load_current_a", pl.motor.no_load_current_a);
  v("plant.motor.max_speed_radps", pl.motor.max_speed_radps);
  v("plant.drive.bus_voltage_v", pl.drive.bus_voltage_v);
  v("plant.drive.current_limit_a", pl.drive.current_limit_a);
  v("plant.drive.current_loop_bandwidth_hz", pl.drive.current_loop_bandwidth_hz);
  v("plant.screw.lead_m", pl.screw.lead_m);
  v("plant.screw.efficiency", pl.screw.efficiency);
  v("plant.screw.backdrive_efficiency", pl.screw.backdrive_efficiency);
  v("plant.screw.screw_inertia_kgm2", pl.screw.screw_inertia_kgm2);
  v("plant.screw.coupling_inertia_kgm2", pl.screw.coupling_inertia_kgm2);
  v("plant.friction.motor_coulomb_nm", pl.friction.motor_coulomb_nm);
  v("plant.friction.motor_viscous_nm_per_radps", pl.friction.motor_viscous_nm_per_radps);
  v("plant.friction.transmission_coulomb_n", pl.friction.transmission_coulomb_n);
  v("plant.friction.transmission_viscous_n_per_mps", pl.friction.transmission_viscous_n_per_mps);
  v("plant.friction.heel_coulomb_n", pl.friction.heel_coulomb_n);
  v("plant.friction.heel_viscous_n_per_mps", pl.friction.heel_viscous_n_per_mps);
  v("plant.friction.coulomb_smoothing_mps", pl.friction.coulomb_smoothing_mps);
  v("plant.end_stops.heel_min_m", pl.end_stops.heel_min_m);
  v("plant.end_stops.heel_max_m", pl.end_stops.heel_max_m);
  v("plant.end_stops.transmission_min_m", pl.end_stops.transmission_min_m);
  v("plant.end_stops.transmission_max_m", pl.end_stops.transmission_max_m);
  v("plant.end_stops.stiffness_n_per_m", pl.end_stops.stiffness_n_per_m);
  v("plant.end_stops.damping_n_s_per_m", pl.end_stops.damping_n_s_per_m);

  auto& s = p.sensors;
  v("sensors.noise", s.noise);
  v("sensors.quantization", s.quantization);
  v("sensors.estimate_velocities", s.estimate_velocities);
  v("sensors.encoder.lines_per_rev", s.encoder.lines_per_rev);
  v("sensors.encoder.edges_per_line", s.encoder.edges_per_line);
  v("sensors.pot_travel_m", s.pot_travel_m);
  v("sensors.pot_supply_v", s.pot_supply_v);
  v("sensors.pot_zero_offset_m", s.pot_zero_offset_m);
  v("sensors.pot_adc.bits", s.pot_adc.bits);
  v("sensors.pot_adc.v_min_v", s.pot_adc.v_min_v);
  v("sensors.pot_adc.v_max_v", s.pot_adc.v_max_v);
  v("sensors.pot_adc.noise_rms_v", s.pot_adc.noise_rms_v);
  v("sensors.fsr.measuring_resistor_ohm", s.fsr.measuring_resistor_ohm);
  v("sensors.fsr.supply_v", s.fsr.supply_v);
  v("sensors.fsr.actuation_force_n", s.fsr.actuation_force_n);
  v("sensors.fsr.open_resistance_ohm", s.fsr.open_resistance_ohm);
  v("sensors.fsr_adc.bits", s.fsr_adc.bits);
  v("sensors.fsr_adc.v_min_v", s.fsr_adc.v_min_v);
  v("sensors.fsr_adc.v_max_v", s.fsr_adc.v_max_v);
  v("sensors.fsr_adc.noise_rms_v", s.fsr_adc.noise_rms_v);
  v("sensors.current_adc.bits", s.current_adc.bits);
  v("sensors.current_adc.v_min_v", s.current_adc.v_min_v);
  v("sensors.current_adc.v_max_v", s.current_adc.v_max_v);
  v("sensors.current_adc.noise_rms_v", s.current_adc.noise_rms_v);
  v("sensors.transmission_velocity.window", s.transmission_velocity.window);
  v("sensors.transmission_velocity.order", s.transmission_velocity.order);
  v("sensors.deflection_velocity.window", s.deflection_velocity.window);
  v("sensors.deflection_velocity.order", s.deflection_velocity.order);
  v("sensors.seed", s.seed);

  auto& w = p.wearer;
  v("wearer.ankle.heel_strike_stiffness_nm_per_rad_per_kg", w.ankle.heel_strike_stiffness_nm_per_rad_per_kg);
  v("wearer.ankle.stance_stiffness_nm_per_rad_per_kg", w.ankle.stance_stiffness_nm_per_rad_per_kg);
  v("wearer.ankle.swing_stiffness_nm_per_rad_per_kg", w.ankle.swing_stiffness_nm_per_rad_per_kg);
  v("wearer.ankle.heel_strike_damping_nms_per_rad_per_kg", w.ankle.heel_strike_damping_nms_per_rad_per_kg);
  v("wearer.ankle.stance_damping_nms_per_rad_per_kg", w.ankle.stance_damping_nms_per_rad_per_kg);
  v("wearer.ankle.swing_damping_nms_per_rad_per_kg", w.ankle.swing_damping_nms_per_rad_per_kg);
  v("wearer.lever_m", w.lever_m);
  v("wearer.heel_contact_only", w.heel_contact_only);
}

}  // namespace talus::sim
