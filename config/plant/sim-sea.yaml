# Series-elastic orthosis simulator (talus_plant, hardware_bridge/sim): parameter presets.
#
# Keys mirror talus::sim::SeaSimParams 1:1 (hardware_bridge/sim/include/talus/sim/
# sea_params.hpp; the full key list is talus::sim::forEachField in sea_params_fields.hpp).
# tests/plant/test_sea_config.cpp checks that every key is here and that both presets equal
# seaThesisPreset() / seaRealisticPreset(). Units are in the key names (SI).
# Sources: "thesis" = Kirtas 2018 (seed 000), section or equation given; "datasheet" =
# the part's datasheet named in the comment; "estimate" = not published, reasoning in
# docs/backends/sim-sea.md.
#
#   thesis     thesis eq. 4.1-4.2 only, force input, ideal sensors (thesis Assumption 1).
#              Reproduces the Appendix C MATLAB plant. Controllers tuned here see no motor.
#   realistic  every fidelity layer on: RE 40 motor + NI 9505 current loop (bus-voltage
#              saturation, back-EMF), ball screw (eq. 3.1, 90 %) with reflected inertia,
#              friction, end stops, noisy quantised sensors with the ch. 5 estimators.
#              Input is the motor current command, like the real hardware. (f) the wearer:
#              the subject's ankle drives the foot along their gait by an impedance from the
#              gait-biomechanics literature (sources at the keys), the orthosis carries the
#              ground reaction only while the heel is loaded (thesis §8).

thesis:
  plant:
    transmission_mass_kg: 0.5        # m1, thesis §5 (weighed) and §6.1
    heel_mass_kg: 0.5                # m2, thesis §5 (weighed) and §6.1
    spring_stiffness_n_per_m: 26000.0  # k, thesis §3.1 eq. 3.3 and §6.1
    gravity_mps2: 9.81               # g, thesis Appendix C line 11
    input_mode: force                # force | current; thesis designs for F (eq. 4.1)
    internal_rate_hz: 100000.0       # RK4 substep rate; thesis Appendix C dt = 1e-5 s
    layers:
      motor: false                   # (a) RE 40 + drive current loop + back-EMF + rotor inertia
      screw: false                   # (b) ball-screw efficiency (eq. 3.1) + screw inertia
      friction: false                # (c) viscous + tanh-smoothed Coulomb friction
      end_stops: false               # (d) ankle range of motion and nut travel stops
      wearer: false                  # (f) the subject's own ankle drives the foot (section wearer below)
    motor:                           # Maxon RE 40 150 W 24 V (148877), thesis §3.1 + Fig. A.1
      terminal_resistance_ohm: 0.317    # datasheet
      terminal_inductance_h: 0.0000823  # datasheet: 0.0823 mH
      torque_constant_nm_per_a: 0.0302  # datasheet: 30.2 mNm/A (= back-EMF V*s/rad)
      rotor_inertia_kgm2: 0.0000134     # datasheet: 134 g*cm^2
      no_load_current_a: 0.137          # datasheet: 137 mA
      max_speed_radps: 1256.6           # datasheet: 12000 rpm max permissible
    drive:                           # NI 9505 servo drive (thesis ch. 5)
      bus_voltage_v: 24.0               # thesis ch. 5: 24 V supply for the NI 9505
      current_limit_a: 5.0              # thesis ch. 5: that supply delivers 5 A
      current_loop_bandwidth_hz: 1000.0 # estimate; PI by pole-zero cancellation
    screw:                           # CPC SFK 08x02 (thesis §3.1, Fig. A.2)
      lead_m: 0.002                     # thesis §3.1
      efficiency: 0.9                   # thesis §3.1, eq. 3.1 (forward drive)
      backdrive_efficiency: 0.889       # from lead angle 4.55 deg and eta = 0.9
      screw_inertia_kgm2: 0.00000047    # estimate: steel 8 mm x 0.15 m
      coupling_inertia_kgm2: 0.000005   # estimate: SJCB30C-RD aluminium 30 mm coupling
    friction:
      motor_coulomb_nm: 0.00414         # datasheet-derived: kt * no-load current
      motor_viscous_nm_per_radps: 0.0   # lumped into the Coulomb term
      transmission_coulomb_n: 2.0       # estimate: nut + 2 LMEK 8 UU bushings
      transmission_viscous_n_per_mps: 10.0  # estimate
      heel_coulomb_n: 1.0               # estimate: ankle bearings, ball joint
      heel_viscous_n_per_mps: 2.0       # estimate
      coulomb_smoothing_mps: 0.0002     # tanh(v / v_s) width, numerical choice
    end_stops:
      heel_min_m: -0.0207               # thesis §3.2: +15 deg dorsiflexion, L = 0.08 m
      heel_max_m: 0.0338                # thesis §3.2: -25 deg plantarflexion, L = 0.08 m
      transmission_min_m: -0.06         # estimate: screw travel not published
      transmission_max_m: 0.06          # estimate
      stiffness_n_per_m: 1000000.0      # estimate: metal stop with pad
      damping_n_s_per_m: 500.0          # estimate: restitution 0.40 on the heel
  sensors:
    noise: false                     # (e) Gaussian noise on the analogue channels
    quantization: false              # SI values from counts (true) or from truth (false)
    estimate_velocities: false       # ch. 5 estimators (true) or true velocities (false)
    encoder:                         # Maxon Encoder MR Type L 1024 CT (thesis Table 3.1)
      lines_per_rev: 1024.0
      edges_per_line: 4                 # quadrature x4 -> 4096 counts/rev
    pot_travel_m: 0.05               # Vishay LMF2D103W 50 mm (thesis Table 3.1, Fig. A.3)
    pot_supply_v: 5.0                # thesis ch. 5: 5 V from the NI 9381 AO
    pot_zero_offset_m: 0.025         # estimate: wiper mid-travel at zero deflection
    pot_adc:                         # NI 9381 analogue input (thesis ch. 5)
      bits: 12
      v_min_v: 0.0
      v_max_v: 5.0
      noise_rms_v: 0.002                # estimate
    fsr:                             # Interlink FSR 402 (thesis Table 3.1, ch. 5)
      measuring_resistor_ohm: 10000.0   # thesis ch. 5: 10 kOhm divider resistor
      supply_v: 5.0                     # thesis ch. 5: 5 V
      actuation_force_n: 0.1            # datasheet
      open_resistance_ohm: 10000000.0   # datasheet: non-actuated > 10 MOhm
    fsr_adc:                         # NI 9381 analogue input
      bits: 12
      v_min_v: 0.0
      v_max_v: 5.0
      noise_rms_v: 0.002                # estimate
    current_adc:                     # NI 9505 current feedback; amperes, all estimates
      bits: 12
      v_min_v: -10.0
      v_max_v: 10.0
      noise_rms_v: 0.02
    transmission_velocity:           # thesis ch. 5: tick-timed difference + mean filter
      window: 10                        # estimate: samples at the 1 kHz tick
      order: difference_then_mean
    deflection_velocity:             # thesis ch. 5: mean-filtered pot, then differentiated
      window: 10                        # estimate
      order: mean_then_difference
    seed: 1
  wearer:                          # (f) the subject walking in the orthosis (thesis §6.2 treadmill, §8); talus_world
    ankle:                           # sagittal ankle impedance per kg body mass along the stride (gait::ankle_impedance)
      heel_strike_stiffness_nm_per_rad_per_kg: 1.14   # J. Med. Devices 12(1) 011010 (2018): 1.14 at 7 % of stance
      stance_stiffness_nm_per_rad_per_kg: 5.43        # ibid.: 5.43 at 31 % of stance; Rouse et al. TNSRE 22(4) 2014: rises through stance
      swing_stiffness_nm_per_rad_per_kg: 0.3          # estimate: "low" in swing (Lee & Hogan TNSRE 23(5) 2015; Lee, Rouse, Krebs JTEHM 2016)
      heel_strike_damping_nms_per_rad_per_kg: 0.016   # J. Med. Devices 2018: minimum 0.016
      stance_damping_nms_per_rad_per_kg: 0.08         # ibid.: maximum 0.080 at 38 % of stance
      swing_damping_nms_per_rad_per_kg: 0.016         # estimate: low in swing (Lee & Hogan 2015)
    lever_m: 0.086                   # heel lever of the reference, App. C line 133 (K_heel = k_theta W / L^2)
    heel_contact_only: true          # thesis §8: the orthosis carries d(t) only while the heel is on the ground

realistic:
  plant:
    transmission_mass_kg: 0.5
    heel_mass_kg: 0.5
    spring_stiffness_n_per_m: 26000.0
    gravity_mps2: 9.81
    input_mode: current              # what the NI 9505 takes
    internal_rate_hz: 100000.0
    layers:
      motor: true
      screw: true
      friction: true
      end_stops: true
      wearer: true
    motor:
      terminal_resistance_ohm: 0.317
      terminal_inductance_h: 0.0000823
      torque_constant_nm_per_a: 0.0302
      rotor_inertia_kgm2: 0.0000134
      no_load_current_a: 0.137
      max_speed_radps: 1256.6
    drive:
      bus_voltage_v: 24.0
      current_limit_a: 5.0
      current_loop_bandwidth_hz: 1000.0
    screw:
      lead_m: 0.002
      efficiency: 0.9
      backdrive_efficiency: 0.889
      screw_inertia_kgm2: 0.00000047
      coupling_inertia_kgm2: 0.000005
    friction:
      motor_coulomb_nm: 0.00414
      motor_viscous_nm_per_radps: 0.0
      transmission_coulomb_n: 2.0
      transmission_viscous_n_per_mps: 10.0
      heel_coulomb_n: 1.0
      heel_viscous_n_per_mps: 2.0
      coulomb_smoothing_mps: 0.0002
    end_stops:
      heel_min_m: -0.0207
      heel_max_m: 0.0338
      transmission_min_m: -0.06
      transmission_max_m: 0.06
      stiffness_n_per_m: 1000000.0
      damping_n_s_per_m: 500.0
  sensors:
    noise: true
    quantization: true
    estimate_velocities: true
    encoder:
      lines_per_rev: 1024.0
      edges_per_line: 4
    pot_travel_m: 0.05
    pot_supply_v: 5.0
    pot_zero_offset_m: 0.025
    pot_adc:
      bits: 12
      v_min_v: 0.0
      v_max_v: 5.0
      noise_rms_v: 0.002
    fsr:
      measuring_resistor_ohm: 10000.0
      supply_v: 5.0
      actuation_force_n: 0.1
      open_resistance_ohm: 10000000.0
    fsr_adc:
      bits: 12
      v_min_v: 0.0
      v_max_v: 5.0
      noise_rms_v: 0.002
    current_adc:
      bits: 12
      v_min_v: -10.0
      v_max_v: 10.0
      noise_rms_v: 0.02
    transmission_velocity:
      window: 10
      order: difference_then_mean
    deflection_velocity:
      window: 10
      order: mean_then_difference
    seed: 1
  wearer:
    ankle:
      heel_strike_stiffness_nm_per_rad_per_kg: 1.14
      stance_stiffness_nm_per_rad_per_kg: 5.43
      swing_stiffness_nm_per_rad_per_kg: 0.3
      heel_strike_damping_nms_per_rad_per_kg: 0.016
      stance_damping_nms_per_rad_per_kg: 0.08
      swing_damping_nms_per_rad_per_kg: 0.016
    lever_m: 0.086
    heel_contact_only: true
