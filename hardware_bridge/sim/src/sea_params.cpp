#include "talus/sim/sea_params.hpp"

#include <algorithm>
#include <cmath>

namespace talus::sim {

SeaSimParams sea_thesis_preset() {
  SeaSimParams p;  // struct defaults are the thesis values with every layer off
  p.plant.input_mode = SeaInputMode::Force;
  p.plant.layers = SeaLayers{};
  p.sensors.noise = false;
  p.sensors.quantization = false;
  p.sensors.estimate_velocities = false;
  return p;
}

SeaSimParams sea_realistic_preset() {
  SeaSimParams p;
  p.plant.input_mode = SeaInputMode::Current;
  p.plant.layers = SeaLayers{true, true, true, true, true};
  p.sensors.noise = true;
  p.sensors.quantization = true;
  p.sensors.estimate_velocities = true;
  return p;
}

const char* validate(const SeaPlantParams& p) {
  if (!(p.transmission_mass_kg > 0.0)) return "transmission_mass_kg must be > 0";
  if (!(p.heel_mass_kg > 0.0)) return "heel_mass_kg must be > 0";
  if (!(p.spring_stiffness_n_per_m >= 0.0)) return "spring_stiffness_n_per_m must be >= 0";
  if (p.integrator == SeaIntegrator::AppendixCEuler) {
    if (p.input_mode != SeaInputMode::Force || p.layers.motor || p.layers.screw || p.layers.friction ||
        p.layers.end_stops) {
      return "integrator AppendixCEuler integrates eq. 4.1-4.2 only: force input, every layer off";
    }
    return "";
  }
  // Below 10 kHz the stiff terms (end stops, tanh friction, current loop) lose RK4 stability.
  if (!(p.internal_rate_hz >= 10.0e3)) return "internal_rate_hz must be >= 10 kHz";
  if (!(p.screw.lead_m > 0.0)) return "screw.lead_m must be > 0";
  if (!(p.screw.efficiency > 0.0 && p.screw.efficiency <= 1.0)) return "screw.efficiency must be in (0, 1]";
  if (!(p.screw.backdrive_efficiency > 0.0 && p.screw.backdrive_efficiency <= 1.0)) {
    return "screw.backdrive_efficiency must be in (0, 1]";
  }
  if (!(p.friction.coulomb_smoothing_mps > 0.0)) return "friction.coulomb_smoothing_mps must be > 0";
  if (p.layers.motor) {
    if (!(p.motor.terminal_resistance_ohm > 0.0)) return "motor.terminal_resistance_ohm must be > 0";
    if (!(p.motor.terminal_inductance_h > 0.0)) return "motor.terminal_inductance_h must be > 0";
    if (!(p.motor.torque_constant_nm_per_a > 0.0)) return "motor.torque_constant_nm_per_a must be > 0";
    if (!(p.drive.bus_voltage_v > 0.0)) return "drive.bus_voltage_v must be > 0";
    if (!(p.drive.current_limit_a > 0.0)) return "drive.current_limit_a must be > 0";
    if (!(p.drive.current_loop_bandwidth_hz > 0.0 && p.drive.current_loop_bandwidth_hz <= 0.1 * p.internal_rate_hz)) {
      return "drive.current_loop_bandwidth_hz must be in (0, internal_rate_hz / 10]";
    }
  }
  if (p.layers.end_stops) {
    if (!(p.end_stops.heel_min_m < p.end_stops.heel_max_m)) return "end_stops: heel_min_m >= heel_max_m";
    if (!(p.end_stops.transmission_min_m < p.end_stops.transmission_max_m)) {
      return "end_stops: transmission_min_m >= transmission_max_m";
    }
    if (!(p.end_stops.stiffness_n_per_m > 0.0)) return "end_stops.stiffness_n_per_m must be > 0";
  }
  // RK4 is stable for |h*lambda| < 2.78 on the real axis; keep the stiffest linearised
  // friction / contact term below 1.5 so a lab cannot configure a silently blowing-up plant.
  const double h = 1.0 / p.internal_rate_hz;
  double m1 = p.transmission_mass_kg;
  if (p.layers.motor || p.layers.screw) {
    double j = 0.0;
    if (p.layers.motor) j += p.motor.rotor_inertia_kgm2;
    if (p.layers.screw) j += p.screw.screw_inertia_kgm2 + p.screw.coupling_inertia_kgm2;
    const double n = 2.0 * 3.141592653589793 / p.screw.lead_m;
    m1 += j * n * n * std::min(p.screw.efficiency, p.screw.backdrive_efficiency);
  }
  if (p.layers.friction) {
    const auto& f = p.friction;
    const double vs = f.coulomb_smoothing_mps;
    const double l1 = (f.transmission_coulomb_n / vs + f.transmission_viscous_n_per_mps) / m1;
    const double l2 = (f.heel_coulomb_n / vs + f.heel_viscous_n_per_mps) / p.heel_mass_kg;
    if (h * std::max(l1, l2) > 1.5) {
      return "friction too stiff for internal_rate_hz: raise it or friction.coulomb_smoothing_mps";
    }
  }
  if (p.layers.end_stops) {
    const double mmin = std::min(m1, p.heel_mass_kg);
    const double w = std::sqrt(p.end_stops.stiffness_n_per_m / mmin);
    if (h * std::max(w, p.end_stops.damping_n_s_per_m / mmin) > 1.5) {
      return "end stops too stiff for internal_rate_hz: raise it or lower end_stops stiffness/damping";
    }
  }
  return "";
}

}  // namespace talus::sim
