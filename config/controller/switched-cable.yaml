# Switched kinematic / indirect-force law for the cable-driven orthosis (talus_cable_law,
# controller/cable). IFAC 2024 (seed 002) eq. 4-24, Theorems 1-2.
#
# Keys mirror talus::cable_law::SwitchedCableParams 1:1 (controller/cable/include/talus/cable_law/
# params.hpp; key list: forEachField in params_fields.hpp). Values are the C++ defaults, tuned on
# config/plant/sim-cable.yaml; tests/cable/test_cable_config.cpp checks every key and value.
# check_gain_conditions() verifies Theorem 1 (eq. 26) and Theorem 2 (eq. 34) at start-up.
# Derivations, deviations from the paper and measured results: docs/controllers-cable.md.

switching:                              # eq. 4-6 on the FSR channel voltages, with hysteresis
  heel_on_v: 1.0                        # x_lower: heel contact at >= 1.0 V (~1.7 N with the sim FSR)
  heel_off_v: 0.7                       # released below 0.7 V (~1.0 N)
  toe_on_v: 2.6                         # x_upper: toe loaded above 2.6 V (~11 N) -> sigma_p
  toe_off_v: 2.2                        # unloaded at <= 2.2 V (~7 N)

phase:                                  # healthy-reference phase from heel strikes (talus_gait fit)
  initial_stride_period_s: 1.1
  min_stride_period_s: 0.6              # intervals outside are ignored
  max_stride_period_s: 2.5
  period_smoothing: 0.5
  rescale_at_toe_load: true             # re-estimate the stride period at the toe landmark
  initial_toe_load_phase: 0.12

perturbation:                           # eq. 7-16, u_e = k1 r + k2 sgn(r) + k3 rho^2(|z|) r
  alpha_per_s: 15.0                     # alpha (eq. 8)
  k1_as_per_rad: 1.5                    # k1 [A s/rad]
  k2_a: 8.6                             # k2 [A] >= xi_d / c_e = 8.57 (eq. 26)
  k3: 0.25                              # k3 [A s/rad]: delta = 2.1 > 1/(2 k3 c_e) = 1.43 (eq. 26)
  rho0: 1.0                             # rho(|z|) = rho0 + rho1 |z|
  rho1: 0.5
  boundary_layer_radps: 1.5             # sgn -> sat(r / 1.5 rad/s)
  bump_amplitude_rad: 0.0698            # q_d = q_h + 4 deg raised-cosine dorsiflexion bump
  bump_delay_s: 0.02                    # after sigma_p onset
  bump_duration_s: 0.2
  onset_blend_s: 0.06                   # fades q(t_on) - q_h(t_on) out (e(t_on) = 0)
  floor_at_pretension: true             # cable only pulls: i >= holding current of swing.pretension_n
  slack_guard_n: 8.0                    # tension below this -> pretension follower takes over
  xi_d_nm: 12.0                         # |N_d| bound (eq. 13); 11.9 N m measured in closed loop
  effectiveness_lower_nm_per_a: 1.40    # c_e of eq. 2 (nominal Kt N eta r_a / r_m = 1.57)
  inertia_upper_kgm2: 0.03              # J-bar, J-underbar (decay-rate report of eq. 25)
  inertia_lower_kgm2: 0.015

tensioning:                             # eq. 17-24: admittance (19) + u_m = k4 nu + (k5 + k6|psi|) sgn(nu)
  desired_tension_n: 40.0               # T_d
  tension_ramp_s: 0.03                  # T_d rises smoothly from the tension at heel strike
  admittance_inertia: 0.012             # J_d [N s^2/rad]  } J_d, B_d, K_d > 0: passive (eq. 19)
  admittance_damping: 0.6               # B_d [N s/rad]    }
  admittance_stiffness: 1.0             # K_d [N/rad]      }
  admittance_saturation_n: 40.0         # beta_1
  ankle_feedforward: true               # theta_d += N r_a / r_m (q - q_on): Talus addition, see docs
  alpha_m_per_s: 100.0                  # alpha_m (eq. 18)
  k4_as_per_rad: 0.03                   # k4 [A s/rad]
  k5_a: 4.0                             # k5 [A] >= rho1 / c_e = 3.89 (eq. 34)
  k6_a_per_rad: 0.01                    # k6 >= rho2 / c_e = 0.0097 (eq. 34)
  boundary_layer_radps: 30.0            # sgn -> sat(nu / 30 rad/s)
  slack_threshold_n: 2.0                # below this tension the cable is slack: wind it in (Talus, not IFAC 2024)
  take_up_radps: 150.0                  # at this motor speed: 0.25 m/s of cable (r_m 20 mm, 12:1); 60 left 11 of 50 arms slack for 2 strides (tests/arming)
  rho1: 0.14                            # declared chi_m bound (eq. 22); measured envelope is 2.6x
  rho2: 0.00035                         #   larger at heel-strike transients, see docs
  effectiveness_lower_nm_per_a: 0.036   # c_e of eq. 3: Kt 40.4 mN m/A - 10 %
  motor_inertia_upper_kgm2: 0.000025
  motor_inertia_lower_kgm2: 0.000015

swing:                                  # neither sigma: pretension follower (Talus addition)
  pretension_n: 10.0
  tension_ramp_s: 0.05
  current_limit_a: 5.0                  # <= 9.7 N m quasi-static ankle torque

actuator:                               # nominal numbers for current <-> torque and feedforward
  torque_constant_nm_per_a: 0.0404      # maxon EC 45 flat 70 W 24 V
  gear_ratio: 12.0
  gear_efficiency: 0.81
  spool_radius_m: 0.02
  ankle_lever_m: 0.08
  current_limit_a: 10.0                 # final saturation (drive peak 15 A)

safety:                                 # software stop on the ankle angle (paper Sec. 5), latched
  enabled: true
  ankle_min_rad: -0.4363                # -25 deg
  ankle_max_rad: 0.4363                 # +25 deg

control_period_s: 0.001
