#pragma once
// Parameters of the simulated cable-driven ankle-foot orthosis (IFAC 2024, Rubino, Manchola,
// Duenas: eq. 1-3 and Sec. 5 "Apparatus"). The paper publishes no numbers, so every default is a
// literature value or a reasoned assumption; docs/backends/sim-cable.md lists the source of each,
// config/plant/sim-cable.yaml mirrors these fields 1:1.
//
// Sign conventions (match idl/SensorSample.idl):
//   q        ankle angle, dorsiflexion positive, 0 = foot perpendicular to the shank.
//   theta_m  motor shaft angle, positive = winding the cable in (tightening).
//   stretch  s = r_m * theta_m / N - r_a * q   (0 = just taut at theta_m = 0, q = 0).
//   The cable pulls the foot into dorsiflexion (tau = +r_a * T), so it can only pull.
#include <cstdint>

#include "talus/sim/sensors.hpp"

namespace talus::cable_plant {

// IFAC 2024 eq. 1: J q'' + f(q, q') + G(q) + d = tau.
struct AnkleParams {
  // Foot + orthosis foot part about the ankle axis (Winter 2009 anthropometry for a 75 kg subject
  // gives ~0.017 kg m^2 for the foot; ~0.5 kg of foot plate ~0.08 m from the axis adds ~0.004).
  double inertia_kgm2 = 0.022;
  // Passive elasticity in the paper's form K1 exp(-K2 p)(p - K3), evaluated in the paper's
  // plantarflexion-positive angle p = -q (where K1, K2, K3 > 0 hold). Least-squares fit to the
  // Riener & Edrich (1999) double-exponential ankle moment at 20 deg knee flexion over
  // q = -25..15 deg (RMS residual 0.09 N m). In Talus coordinates: f_el(q) = K1 exp(K2 q)(q + K3).
  double passive_k1_nm_per_rad = 16.97;
  double passive_k2_per_rad = 3.00;
  double passive_k3_rad = 0.233;  // relaxed rest angle: 13.3 deg plantarflexion
  // Damping f_d = B1 tanh(B2 q') + B3 q' (paper eq. 1 prints "-B1 tanh(-B2 q') + B3 q''"; the
  // q'' is a typo, viscous damping multiplies q'). Assumed, order of the intrinsic ankle
  // viscosity reported for relaxed ankles (~0.03-0.1 N m s/rad).
  double damping_b1_nm = 0.15;
  double damping_b2_s_per_rad = 20.0;
  double damping_b3_nms_per_rad = 0.08;
  // Gravity G = m g l sin(q - q_g0) (paper prints "m g sin(q)": l is missing). q_g0 is the angle at
  // which the centre of mass hangs straight below the axis; the paper's form is q_g0 = 0. For an
  // upright shank with the foot's COM anterior to the ankle (Talus convention) q_g0 = -pi/2,
  // i.e. G = m g l cos(q).
  double mass_kg = 1.6;          // foot 1.09 kg (0.0145 x 75 kg, Winter 2009) + ~0.5 kg plate
  double com_distance_m = 0.07;  // ankle axis -> lumped COM (Winter 2009 foot COM location)
  double gravity_mps2 = 9.81;
  double gravity_zero_angle_rad = -1.5707963267948966;
};

// "Virtual human": an ankle impedance tracking the healthy trajectory with a bounded torque
// (enters eq. 1 as part of d). Impedance blends stance/swing with the normalised foot load.
struct HumanParams {
  bool enabled = true;
  // Rouse et al. 2014 (stance ankle impedance, 1.5-6.5 N m/rad/kg): low end x 75 kg.
  double stiffness_stance_nm_per_rad = 112.0;
  double damping_stance_nms_per_rad = 2.0;  // Rouse et al. 2014: ~0.03 N m s/rad/kg x 75 kg
  // Swing: ankle impedance is an order of magnitude lower (Lee & Hogan 2016); assumed.
  double stiffness_swing_nm_per_rad = 20.0;
  double damping_swing_nms_per_rad = 0.5;
  // Peak biological ankle moment ~1.6 N m/kg (Winter 2009) x 75 kg, rounded up.
  double torque_limit_nm = 150.0;
  // Inverse-dynamics feedforward J q_h'' + f(q_h, q_h') + G(q_h): without orthosis torque the ankle
  // follows the healthy trajectory exactly.
  bool feedforward = true;
};

// Bowden cable between the motor spool and the orthosis lever.
struct CableParams {
  // Effective transmission stiffness: steel inner wire alone is >100 kN/m per metre, but sheath
  // compression, end fittings and cuff compliance bring measured Bowden transmissions to tens of
  // kN/m; 20 kN/m chosen.
  double stiffness_n_per_m = 20000.0;
  double damping_ns_per_m = 20.0;  // ~5 % of critical against the foot+motor reduced mass
  double ankle_lever_m = 0.08;     // r_a: cable moment arm at the ankle (thesis lever 0.08 m)
  double spool_radius_m = 0.02;    // r_m: motor-side spool (assumed)
  // Sheath friction, capstan law T_motor = T_ankle exp(mu beta tanh(v / v_s)), v = cable speed at
  // the motor (positive = pulled in). PTFE-lined sheaths: mu ~0.1; beta = total bend angle.
  double sheath_friction_coeff = 0.10;
  double sheath_wrap_angle_rad = 1.5707963267948966;
  double sheath_slip_velocity_mps = 0.005;  // tanh regularisation of the sliding direction
};

// Maxon EC 45 flat 70 W, 24 V (catalog: Kt 40.4 mN m/A, R 0.573 Ohm, rotor 181 g cm^2,
// no-load 5600 rpm / 270 mA) with a 2-stage planetary gearhead (GP 42 C class, 12:1, 81 %).
// IFAC 2024 eq. 3: J_m theta'' + b_m theta' + d_m = B_e u_m.
struct MotorParams {
  double torque_constant_nm_per_a = 0.0404;
  double terminal_resistance_ohm = 0.573;
  double rotor_inertia_kgm2 = 181.0e-7;
  double gear_inertia_kgm2 = 15.0e-7;  // gearhead + spool, referred to the motor (assumed)
  double gear_ratio = 12.0;
  double gear_efficiency = 0.81;  // applied when the motor drives the cable
  // No-load current 270 mA at 5600 rpm -> 10.9 mN m of friction, split into Coulomb + viscous.
  double viscous_damping_nms_per_rad = 1.0e-5;
  double coulomb_friction_nm = 0.005;
  double friction_velocity_radps = 1.0;  // tanh regularisation
};

// Servo drive in current mode (maxon ESCON 50/5 class), 24 V supply.
struct DriveParams {
  double supply_v = 24.0;
  double peak_current_a = 15.0;             // drive peak current
  double current_time_constant_s = 2.0e-4;  // closed current loop, first order; <= 0: ideal
};

struct SensorParams {
  // Ankle: US Digital E5 optical encoder, 2500 CPR (x4 = 10000 counts/rev).
  sim::QuadratureEncoderParams ankle_encoder{2500.0, 4};
  // Motor: maxon 1024 CPT incremental encoder (x4 = 4096 counts/rev).
  sim::QuadratureEncoderParams motor_encoder{1024.0, 4};
  // "measured and computed" velocities: difference + mean filter (window in ticks). Short windows
  // (1.5 ms / 0.5 ms group delay): the tensioning law feeds the ankle velocity forward x48.
  sim::VelocityEstimatorParams ankle_velocity{4, sim::VelocityOrder::DifferenceThenMean};
  sim::VelocityEstimatorParams motor_velocity{2, sim::VelocityOrder::DifferenceThenMean};
  // Inline load cell (Omega, 100 lbf = 445 N) + amplifier scaled to 10 V at full scale, read by a
  // 16-bit +-10 V data-acquisition input (Quanser Q8-USB class).
  double load_cell_gain_v_per_n = 10.0 / 445.0;
  double load_cell_offset_v = 0.0;
  sim::AdcParams load_cell_adc{16, -10.0, 10.0, 0.0045};  // ~0.2 N rms noise
  // Heel and toe force sensors (paper: FlexiForce A401) modelled with the FSR divider of
  // talus/sim/sensors.hpp; a 1 kOhm measuring resistor spreads the 1-60 N range over 0.7-3.7 V.
  sim::Fsr402Params fsr{1000.0, 5.0, 0.1, 10.0e6};
  sim::AdcParams fsr_adc{16, -10.0, 10.0, 0.002};
  double heel_full_load_force_n = 60.0;  // force on the sensing area at normalised load 1
  double toe_full_load_force_n = 60.0;
  // Drive current monitor: +-10 V for +-15 A into the same DAQ.
  double current_monitor_v_per_a = 10.0 / 15.0;
  sim::AdcParams current_adc{16, -10.0, 10.0, 0.005};
};

// Additive exogenous ankle disturbance d(t) of eq. 1 (left-hand side sign), beyond the human.
struct DisturbanceParams {
  double bias_nm = 0.0;
  double sine_amplitude_nm = 0.0;
  double sine_frequency_hz = 1.0;
  double noise_rms_nm = 0.0;  // first-order low-pass Gaussian noise, ZOH per tick
  double noise_bandwidth_hz = 5.0;
};

struct CablePlantParams {
  AnkleParams ankle;
  HumanParams human;
  CableParams cable;
  MotorParams motor;
  DriveParams drive;
  SensorParams sensors;
  DisturbanceParams disturbance;
  double tick_s = 0.001;              // command/measurement period (1 kHz bridge tick)
  double internal_rate_hz = 10000.0;  // RK4 rate, >= 10 kHz, rounded to a multiple of the tick
  double initial_tension_n = 5.0;     // reset() winds the motor to this pretension
  bool sensor_noise = true;           // false: quantisation only
};

}  // namespace talus::cable_plant
