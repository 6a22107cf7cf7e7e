#pragma once
// Parameters of the series-elastic orthosis simulation (Kirtas 2018 thesis prototype).
// Field names are mirrored 1:1 by config/plant/sim-sea.yaml. Every value has a source in
// its comment; "estimate" marks values the thesis and datasheets do not give (see
// docs/backends/sim-sea.md for the reasoning).

#include <cstdint>

#include "talus/gait/ankle_impedance.hpp"
#include "talus/sim/sensors.hpp"

namespace talus::sim {

// What the plant's input means. The thesis designs and simulates with the force F of
// eq. 4.1; real hardware takes a motor current command (thesis ch. 5: the RT side
// "calculate[s] the required motor current").
enum class SeaInputMode {
  Force,    // SeaInput::force_cmd_n is used
  Current,  // SeaInput::current_cmd_a is used
};

// Fidelity layers on top of thesis eq. 4.1-4.2. All false in the `thesis` preset.
enum class SeaIntegrator {
  Rk4,             // RK4 at internal_rate_hz (the plant model of this library)
  AppendixCEuler,  // thesis Appendix C lines 213-229: eq. 4.1-4.2 by semi-implicit Euler at the step
                   // given to step(), force input and no fidelity layer (reproducing the thesis only)
};

struct SeaLayers {
  bool motor = false;      // (a) RE 40 + drive current loop + back-EMF + rotor inertia
  bool screw = false;      // (b) ball-screw efficiency (eq. 3.1) + screw/coupling inertia
  bool friction = false;   // (c) viscous + smoothed Coulomb friction
  bool end_stops = false;  // (d) ankle range-of-motion and nut travel stops
  // (f) the wearer: the subject's own ankle drives the foot along their gait (SeaWearerParams).
  // Read by talus_world (the composition with the gait), not by SeaPlant.
  bool wearer = false;
};

// Maxon RE 40, 40 mm, graphite brushes, 150 W, 24 V winding (order no. 148877), catalogue
// 2017/18 values as quoted by the thesis (§3.1: nominal torque 0.17 Nm, stall torque
// 2.28 Nm, nominal speed 6930 rpm; Appendix A Fig. A.1). Self-consistency: stall torque
// kt*U/R = 0.0302*24/0.317 = 2.29 Nm; mechanical time constant R*J/kt^2 = 4.66 ms
// (catalogue 4.67 ms); speed constant 317 rpm/V -> Ke = 60/(2*pi*317) = 0.0301 V*s/rad = kt.
struct MotorParams {
  double terminal_resistance_ohm = 0.317;    // datasheet line 10
  double terminal_inductance_h = 0.0823e-3;  // datasheet line 11: 0.0823 mH
  double torque_constant_nm_per_a = 0.0302;  // datasheet line 12: 30.2 mNm/A (= Ke in SI)
  double rotor_inertia_kgm2 = 134.0e-7;      // datasheet line 16: 134 g*cm^2
  double no_load_current_a = 0.137;          // datasheet line 3: 137 mA (-> friction)
  double max_speed_radps = 1256.6;           // datasheet: max permissible speed 12000 rpm
};

// NI 9505 brushed DC servo drive with an FPGA PI current loop (thesis ch. 5). The PWM is
// modelled by its average voltage: its carrier (tens of kHz) is far above the mechanics.
struct DriveParams {
  double bus_voltage_v = 24.0;                // thesis ch. 5: 24 V, 5 A supply for the NI 9505
  double current_limit_a = 5.0;               // thesis ch. 5: the NI 9505 supply is 24 V / 5 A
  double current_loop_bandwidth_hz = 1000.0;  // estimate (not in thesis), PI tuned by
                                              // pole-zero cancellation: Kp = L*wc, Ki = R*wc
};

// CPC SFK 08x02 ball screw (thesis §3.1, Appendix A Fig. A.2).
struct ScrewParams {
  double lead_m = 0.002;     // thesis §3.1: 2 mm lead
  double efficiency = 0.90;  // thesis §3.1: 90 %, forward drive (eq. 3.1)
  // Back-driving (load drives motor): eta' = tan(a - rho)/tan(a) with lead angle
  // a = atan(p/(pi*d)) = 4.55 deg (d = 8 mm) and rho from eta = tan(a)/tan(a + rho) = 0.90
  // -> rho = 0.50 deg, eta' = 0.889 (standard ball-screw relation, cf. THK/NSK catalogues).
  double backdrive_efficiency = 0.889;
  // Steel shaft 8 mm x 0.15 m (length estimate): pi/32*rho*L*d^4 = 4.7e-7 kg*m^2.
  double screw_inertia_kgm2 = 4.7e-7;
  // Coupling SJCB30C-RD (Table 3.1), 30 mm aluminium: estimate 5e-6 kg*m^2 (solid Al
  // cylinder 30 x 35 mm is 7.5e-6; minus bores and jaw gaps).
  double coupling_inertia_kgm2 = 5.0e-6;
};

// Friction, all "estimate" except the motor term (datasheet no-load current).
struct FrictionParams {
  // Motor brush/bearing friction: kt * I0 = 0.0302 * 0.137 = 4.14 mNm, lumped as Coulomb.
  double motor_coulomb_nm = 4.14e-3;
  double motor_viscous_nm_per_radps = 0.0;       // lumped into the Coulomb term above
  double transmission_coulomb_n = 2.0;           // estimate: nut + 2 LMEK 8 UU linear bushings
  double transmission_viscous_n_per_mps = 10.0;  // estimate: grease drag
  double heel_coulomb_n = 1.0;                   // estimate: 623 / SMF 63 bearings, ball joint
  double heel_viscous_n_per_mps = 2.0;           // estimate
  // Coulomb terms are F_c * tanh(v / v_s) so RK4 sees a smooth right-hand side; below
  // |v| ~ v_s the friction acts as viscous damping of slope F_c / v_s. There is no true
  // stiction: a load below the Coulomb level creeps at ~v_s * atanh(load / F_c) instead of
  // sticking. Smaller v_s creeps less but is stiffer; validate() checks RK4 stability.
  double coulomb_smoothing_mps = 2.0e-4;
};

// Travel limits, stiff one-sided spring-damper contact: F = max(0, k*pen + c*d(pen)/dt).
struct EndStopParams {
  // Ankle ROM -25 deg ... +15 deg (thesis §3.2) through the lever L = 0.08 m (thesis §3.1,
  // §6.1) with z_h = -L*sin(theta) (Appendix C line 133): +15 deg -> -0.0207 m,
  // -25 deg -> +0.0338 m.
  double heel_min_m = -0.0207;
  double heel_max_m = 0.0338;
  // Ball-screw nut travel: estimate (screw length not stated) = heel range + spring room.
  double transmission_min_m = -0.060;
  double transmission_max_m = 0.060;
  double stiffness_n_per_m = 1.0e6;  // estimate: Al/steel stop with pad compliance
  double damping_n_s_per_m = 500.0;  // estimate: restitution 0.40 on the 0.5 kg heel
};

struct SeaPlantParams {
  double transmission_mass_kg = 0.5;         // m1, thesis §5 (measured) and §6.1
  double heel_mass_kg = 0.5;                 // m2, thesis §5 (measured) and §6.1
  double spring_stiffness_n_per_m = 26.0e3;  // k, thesis §3.1 (eq. 3.3) and §6.1
  double gravity_mps2 = 9.81;                // g, thesis Appendix C line 11
  SeaInputMode input_mode = SeaInputMode::Force;
  double internal_rate_hz = 100.0e3;  // RK4 rate; thesis Appendix C uses dt = 1e-5 s
  SeaIntegrator integrator = SeaIntegrator::Rk4;
  SeaLayers layers{};
  MotorParams motor{};
  DriveParams drive{};
  ScrewParams screw{};
  FrictionParams friction{};
  EndStopParams end_stops{};
};

// Sensor chain of the prototype (thesis §3.2 and ch. 5).
struct SeaSensorParams {
  bool noise = false;                 // (e) Gaussian noise on every analogue channel
  bool quantization = false;          // SI outputs from counts (true) or from truth (false)
  bool estimate_velocities = false;   // ch. 5 estimators (true) or true velocities (false)
  QuadratureEncoderParams encoder{};  // 1024 CT x4 on the motor shaft
  // Vishay LMF2D103W, 50 mm, 10 kOhm (Table 3.1, Fig. A.3), fed with 5 V (thesis §5).
  double pot_travel_m = 0.050;
  double pot_supply_v = 5.0;
  double pot_zero_offset_m = 0.025;         // wiper at zero spring deflection: estimate (mid travel)
  AdcParams pot_adc{12, 0.0, 5.0, 2.0e-3};  // NI 9381 AI; noise 2 mV rms: estimate
  Fsr402Params fsr{};
  AdcParams fsr_adc{12, 0.0, 5.0, 2.0e-3};  // NI 9381 AI; noise: estimate
  // NI 9505 current feedback: range/bits/noise are estimates (amperes used as "volts").
  AdcParams current_adc{12, -10.0, 10.0, 0.02};
  VelocityEstimatorParams transmission_velocity{10, VelocityOrder::DifferenceThenMean};
  VelocityEstimatorParams deflection_velocity{10, VelocityOrder::MeanThenDifference};
  std::uint64_t seed = 1;
};

// (f) The wearer (not in the thesis model; thesis §6.2: the prototype worn by a person walking on a
// treadmill; §8: "the heel is in contact with the ground for a little portion of the gait cycle").
// With the layer on, talus_world adds to the heel force of eq. 4.2:
//   * the subject's ankle as an impedance towards their healthy trajectory z_u(phase) (the gait
//     reference of the true phase): K (z_u - z_h) + B (dz_u - dz_h), with the joint impedance of
//     gait::ankle_impedance (literature, per kg) mapped to the heel by z = -L sin(theta):
//     K = k_theta * W / L^2, B = b_theta * W / L^2;
//   * of the ground-reaction disturbance d(t) (eq. 4.2, App. C `cog`), only the part the orthosis
//     carries while the heel is on the ground: d(t) * heel_load(phase) (foot_loads' heel window)
//     when heel_contact_only; the wearer's muscles carry the rest of the ankle moment, and hold
//     their own foot in swing (the App. C swing value is not applied).
struct SeaWearerParams {
  gait::AnkleImpedanceParams ankle{};  // literature values, sources in ankle_impedance.hpp
  double lever_m = 0.086;              // heel lever of the reference (App. C line 133)
  bool heel_contact_only = true;       // thesis §8
};

struct SeaSimParams {
  SeaPlantParams plant{};
  SeaSensorParams sensors{};
  SeaWearerParams wearer{};
};

// Presets (see config/plant/sim-sea.yaml):
//   thesis:    eq. 4.1-4.2 only, force input, ideal sensors - reproduces Appendix C.
//   realistic: all layers on (the wearer included), current input, noisy quantised sensors with
//              ch. 5 filters.
SeaSimParams sea_thesis_preset();
SeaSimParams sea_realistic_preset();

// Empty string if the parameters are usable, else a description of the first problem
// (non-positive masses/lead/rates, efficiencies outside (0, 1], internal rate < 10 kHz,
// friction/end-stop stiffness too high for the RK4 substep...).
// SeaPlant's constructor throws std::invalid_argument with this text.
const char* validate(const SeaPlantParams& p);

}  // namespace talus::sim
