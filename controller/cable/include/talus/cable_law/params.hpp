#pragma once
// Parameters of the switched kinematic / indirect-force law for the cable-driven ankle orthosis
// (IFAC 2024, Rubino, Manchola, Duenas: eq. 4-24, Theorems 1-2). Defaults are tuned on
// talus_cable_plant's defaults (docs/controllers-cable.md); config/controller/switched-cable.yaml
// mirrors these fields 1:1.
//
// Conventions: q dorsiflexion positive; theta_m motor shaft angle, positive = winding the cable in
// (more tension). A positive current pulls the cable (eq. 2: tau = B_e u_e with B_e > 0).

namespace talus::cable_law {

// IFAC 2024 eq. 4-6 with hysteresis. Thresholds on the FSR channel voltages [V] (a larger voltage =
// more load). Heel "contact" (x1 >= x_lower) switches on at heel_on_v and off below heel_off_v;
// toe "loaded" (x2 > x_upper) switches on above toe_on_v and off at or below toe_off_v.
struct SwitchingParams {
  // Forces quoted for the simulated FSR divider (talus_cable_plant defaults, 1 kOhm, 5 V).
  double heel_on_v = 1.0;   // x_lower: ~1.7 N on the heel sensor (3 % of full heel load)
  double heel_off_v = 0.7;  // ~1.0 N
  double toe_on_v = 2.6;    // x_upper: ~11 N (19 % of full toe load) -> mid-late stance
  double toe_off_v = 2.2;   // ~7 N
};

// Gait-phase estimate for the healthy reference: heel strikes are rising edges of heel contact.
struct PhaseEstimatorParams {
  double initial_stride_period_s = 1.1;  // used until two heel strikes have been seen
  double min_stride_period_s = 0.6;      // intervals outside are ignored (missed/double steps)
  double max_stride_period_s = 2.5;
  double period_smoothing = 0.5;  // T <- T + w (T_measured - T)
  // Second landmark: the toe-loading event (sigma_p onset) happens at a learnt fraction of the
  // stride; after it, the current stride's period is re-estimated as (t_toe - t_hs) / phase_toe so
  // stride-to-stride period changes do not shift the reference in mid-late stance.
  bool rescale_at_toe_load = true;
  double initial_toe_load_phase = 0.12;  // learnt from then on (same smoothing)
};

// IFAC 2024 eq. 7-16: robust ankle perturbation law u_e = k1 r + k2 sgn(r) + k3 rho^2(|z|) r (eq. 15),
// active while sigma_p = 1 (mid-late stance).
struct PerturbationParams {
  double alpha_per_s = 15.0;   // alpha, eq. 8
  double k1_as_per_rad = 1.5;  // k1 [A per rad/s]
  double k2_a = 8.6;           // k2 [A], sliding-mode term (>= xi_d / c_e)
  double k3 = 0.25;            // k3 [A s/rad] (rho is dimensionless here)
  double rho0 = 1.0;           // rho(|z|) = rho0 + rho1 |z|, positive non-decreasing
  double rho1 = 0.5;
  double boundary_layer_radps = 1.5;  // sgn(r) -> sat(r / eps); 0 = discontinuous signum
  // Desired trajectory q_d = healthy(phase) + raised-cosine dorsiflexion bump (+ onset blend).
  double bump_amplitude_rad = 0.0698;  // 4 deg
  double bump_delay_s = 0.02;          // after sigma_p turns on
  double bump_duration_s = 0.20;
  double onset_blend_s = 0.06;  // fade the initial q - q_h offset out (continuity of q_d)
  // A cable only pulls. floor_at_pretension: never command less than the current that statically
  // holds the swing pretension; slack guard: if the tension still falls below slack_guard_n (the ankle
  // outruns the motor), the pretension follower (swing machinery) takes over until the tension is
  // back above the swing pretension and eq. 15 asks for more than the follower.
  bool floor_at_pretension = true;
  double slack_guard_n = 8.0;  // <= 0 disables the guard
  // Theorem 1 (eq. 26) design bounds.
  double xi_d_nm = 12.0;                       // |N_d| <= xi_d (eq. 13); 11.9 N m measured on the sim
  double effectiveness_lower_nm_per_a = 1.40;  // c_e <= B_e of eq. 2 (nominal 1.57 N m/A, -11 %)
  double inertia_upper_kgm2 = 0.03;            // J-bar (only for the decay-rate report)
  double inertia_lower_kgm2 = 0.015;           // J-underbar
};

// IFAC 2024 eq. 17-24: admittance model (eq. 19) + robust motor tracking u_m (eq. 23), active while
// sigma_m = 1 (early stance).
struct TensioningParams {
  double desired_tension_n = 40.0;        // T_d target
  double tension_ramp_s = 0.03;           // T_d rises smoothly from the tension at activation
  double admittance_inertia = 0.012;      // J_d [N s^2/rad]
  double admittance_damping = 0.6;        // B_d [N s/rad]
  double admittance_stiffness = 1.0;      // K_d [N/rad]
  double admittance_saturation_n = 40.0;  // beta_1 [N]
  bool ankle_feedforward = true;          // theta_d += N r_a / r_m (q - q_at_activation); see docs
  double alpha_m_per_s = 100.0;           // alpha_m, eq. 18
  double k4_as_per_rad = 0.03;            // k4 [A per rad/s]
  double k5_a = 4.0;                      // k5 [A] (>= rho1 / c_e)
  double k6_a_per_rad = 0.01;             // k6 [A per unit |psi_m|] (>= rho2 / c_e)
  double boundary_layer_radps = 30.0;     // sgn(nu) -> sat(nu / eps); 0 = discontinuous signum
  // Slack take-up (Talus; the paper's cable starts taut): while the tension is below
  // slack_threshold_n the motor reference winds in at take_up_radps, so a cable let out while the
  // motor was unpowered (disarmed) is reeled in instead of staying slack. 0 = off.
  double slack_threshold_n = 2.0;
  double take_up_radps = 150.0;  // motor shaft [rad/s]: 0.25 m/s of cable (r_m 20 mm, 12:1)
  // Theorem 2 (eq. 34) design bounds.
  double rho1 = 0.14;  // |chi_m| <= rho1 + rho2 |psi_m| (eq. 22), declared; see docs
  double rho2 = 0.00035;
  double effectiveness_lower_nm_per_a = 0.036;  // c_e <= B_e of eq. 3 (Kt = 40.4 mN m/A, -10 %)
  double motor_inertia_upper_kgm2 = 2.5e-5;
  double motor_inertia_lower_kgm2 = 1.5e-5;
};

// Neither sigma_p nor sigma_m (heel off -> toe off -> swing, and before the first heel strike):
// keep a low pretension so the cable never goes slack and the foot is free to move. The
// tensioning machinery (eq. 19 admittance + eq. 23 motor tracking, re-anchored at swing onset) runs
// with a low desired tension and a hard current cap.
struct SwingParams {
  double pretension_n = 10.0;    // desired tension in swing
  double tension_ramp_s = 0.05;  // from the tension at swing onset to pretension_n
  double current_limit_a = 5.0;  // |i| cap in swing (<= 9.7 N m quasi-static ankle torque)
};

// Nominal actuator numbers used to convert current <-> torque and for feedforward.
struct ActuatorParams {
  double torque_constant_nm_per_a = 0.0404;  // maxon EC 45 flat 70 W, 24 V
  double gear_ratio = 12.0;
  double gear_efficiency = 0.81;
  double spool_radius_m = 0.02;   // r_m
  double ankle_lever_m = 0.08;    // r_a
  double current_limit_a = 10.0;  // final saturation (drive peak 15 A)
};

// Software stop conditions (IFAC 2024 Sec. 5): outside the ankle range the law latches a fault and
// commands 0 A.
struct SafetyParams {
  bool enabled = true;
  double ankle_min_rad = -0.4363;  // -25 deg
  double ankle_max_rad = 0.4363;   // +25 deg
};

struct SwitchedCableParams {
  SwitchingParams switching;
  PhaseEstimatorParams phase;
  PerturbationParams perturbation;
  TensioningParams tensioning;
  SwingParams swing;
  ActuatorParams actuator;
  SafetyParams safety;
  double control_period_s = 0.001;
};

}  // namespace talus::cable_law
