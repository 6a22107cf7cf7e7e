# talus-controller: the control law of one orthosis, run as soon as each SensorSample arrives.
device: left                      # a device of config/talus.yaml
law: adaptive                     # series-elastic devices: adaptive (thesis 4.3) | pid (thesis 4.4)
cable_law: switched-cable         # cable devices (talus.yaml / the rig says which): switched-cable (IFAC 2024, switched_cable: below)
control_period_s: 0.001           # nominal sample period of the bridge (1 kHz)
follow_supervisor: true           # zero output unless SafetyStatus is ARMED. false = TEST ONLY.

realtime:                         # the thread answering every sample (policy: bridge.yaml realtime)
  sched_fifo: auto                # auto | true | false, as bridge.yaml
  priority: 75                    # between the bridge's tick (80) and the supervisor (70)
  middleware_priority: 65         # its DDS threads
  cpu: -1
  lock_memory: false

reference:
  source: fsr                     # fsr: heel strike from the arch FSR, stride estimate (thesis 6.2)
                                  # sim-truth: simulated gait phase from the sample (offline comparisons only)
                                  # step: a position step (reference.step: base_m, amplitude_m, step_time_s; bench tests)
                                  # every key with units and bounds: controller/laws params_fields.hpp (the same in talus-sim's run files)
  initial_period_s: 1.0           # stride period guess until two heel strikes were seen
  arch_fsr_full_load_n: 40.0      # FSR force counted as full arch load
  strike_on_load: 0.30            # normalised load for contact, with hysteresis
  strike_off_load: 0.15
  stride_smoothing: 0.3           # period estimate <- + 0.3 (last interval - estimate); thesis Fig. B.7: 1 (the last interval).
                                  # With +-10 % strides the mean predicts the next better (Table 7.3 cv 0.05: -18 % both laws, docs)
  phase_at_detection: 0.0         # where in the wearer's stride the arch FSR fires; with calibrate_phase, where learning starts
  calibrate_phase: true           # learn it per subject from the heel and the spring (docs/controllers-adaptive.md,
                                  # "Learned phase at detection"): Table 7.3 -35 % adaptive, -30 % PID (the demo walks that subject).
                                  # It assumes a wearer: on a bench without one (the orthosis alone), set false
  calibration_rate: 0.5           # of one stride's measured lead, applied at its end (0.2 / 0.3 / 1: measured in the doc);
                                  # the first stride's lead is taken whole
  calibration_min_phase: 0.0      # the arch loads after the heel strike
  calibration_max_phase: 0.15     # and by foot flat
  # The subject's stride plan (docs/controllers.md, "The stride plan"): the heel moved early where the reference asks
  # more speed or force than the actuator has, and the wearer's force along it as the adaptive phase model's prior.
  # Made before the trial for the subject's weight and stride: ./talus sim --write-plan plans/NAME.yaml --weight KG
  # --stride S. "" = none (both laws on the reference itself). This one: the default subject (bridge.yaml).
  # plans/subject-2-headroom.yaml: the same subject on 78 % of the limits, for a law that should stay out of saturation
  # (adaptive <= 5 % of the stride once settled, 1.5 mm against 1.2; docs/controllers.md, "Where the laws saturate");
  # use it with adaptive.phase_model_harmonics: 16, so that the plan's heel force resolves the heel strike.
  plan_file: plans/subject-2.yaml
  plan_period_tolerance: 0.1      # the plan applies while the stride period is within 10 % of the plan's
  plan_settled_phase: 0.005       # and the learned phase at detection moved less than this at its last update
  plan_fade_s: 0.5                # faded in and out (C4 blend) over this
  plan_pid_heel_force: false      # true: the PID feeds the plan's heel force forward too, as the adaptive law's prior (not the
                                  # thesis's PID, which has no model of the load; it then tracks as well as the adaptive law, doc)
  shaping:                        # the reference reshaped to what the actuator can follow (docs/controllers-adaptive.md, "Reference shaping")
    enabled: false                # true: both laws track the shaped reference (ControllerState still reports the error against the
                                  # original). Off: it meets <= 5 % saturation (PID) but the heel then tracks the original reference
                                  # worse (the spring and the wearer let the heel go faster than the nut), measured in the doc
    motor_file: plant/sim-sea.yaml  # the drive's bus voltage and the motor's resistance (datasheet); kt, lead, eta, current limit: actuator:
    motor_preset: realistic
    speed_margin: 1.0             # of the back-EMF nut speed (U_bus - R force_margin I_max) / kt * lead / 2 pi
    force_margin: 1.0             # of the 5 A force, for accelerating m1 + the reflected mass (smaller margins: the bound grows, table in the doc)
    bandwidth_radps: 60           # tracker: double pole
    smoothing_radps: 80           # low-pass: double pole (the law differentiates the reference 4 times)
    preview_s: -1                 # look-ahead; -1: 2 / smoothing_radps, the low-pass delay

model:                            # plant model of thesis eq. 4.1-4.2 the laws are designed on
  m1_kg: 0.5                      # transmission mass (thesis 6.1): nut + coupling, has weight
  # Realistic plant at 1 kHz (docs/controllers.md sec. 7): the RE 40 rotor + coupling + screw
  # reflect eta*J*(2 pi/p)^2 = 0.9 * 1.887e-5 kg m^2 * (2 pi/2 mm)^2 = 167.6 kg to the nut (as seen
  # from the force command, eq. 3.1). The laws add it to m1; it has no weight (device_law.cpp).
  reflected_mass_kg: 167.6        # thesis: 0
  m2_kg: 0.5                      # heel mass
  k_npm: 26000                    # series spring (thesis 3.1)

actuator:                         # force -> current (thesis eq. 3.1)
  lead_m: 0.002                   # CPC SFK 08x02 ball screw
  efficiency: 0.90
  torque_constant_nm_per_a: 0.0302  # Maxon RE 40 148877
  current_limit_a: 5.0            # commanded current saturates here (reported in ControllerState)

output:                           # every law's current command, after the law (device_controller.hpp)
  slew_a_per_s: 5000              # |dI/dt| at most: steady tracking on sim-sea needs up to 3.5 A per 1 ms tick
  arming_ramp_s: 0.1              # after arming |I| <= limit * t / ramp: the current never steps at arming
  spring_guard_m: 0.020           # no current winds the spring once it would coast past 20 mm (its potentiometer reads 25)

# Gains for the realistic plant at the 1 kHz control period (docs/controllers.md sec. 7,
# "Realistic plant at 1 kHz"; checked by tests/sim/test_realistic_1khz.cpp). The thesis values
# (ideal 2-mass model, dt = 1e-5 s) are in the comments; to switch back set the commented values,
# remove x_damping_ratio / outer_damping_ratio / theta_prior_period_s and set reflected_mass_kg: 0.
adaptive:
  q: 1                            # disturbance frequencies (1..3)
  # eig(A + B K): the heel-on-spring mode sqrt(k/m2) = 228 rad/s kept, damped 3 % (K = [0, -13.7]).
  # Real poles make the ~168 kg nut cancel that 36 Hz mode: tens of kN, fault.
  x_damping_ratio: 0.03           # thesis: x_poles_radps: [-850.9, -850.5]
  ke2: 15                         # thesis 1800
  ke3: 15                         # thesis 3800
  observer_poles_radps: [-22.0, -19.0, -20.0]  # thesis (App. C) [-220.2, -190.4, -190.7]
  theta_prior_period_s: 1.0       # theta_hat(0) for a 1 s stride: d_hat from the first tick. thesis: 0
  gamma: 1.0e-11                  # thesis 1.0e-11; safe here with the anti-windup below (without it >= 3e-11 drifts into a fault)
  theta_bound_relative: 1         # projection of theta_hat onto a box around theta_hat(0) (docs/controllers-adaptive.md). thesis: 0
  freeze_on_saturation: true      # theta_hat held while the actuator saturates: no learning of the saturation as a disturbance. thesis: false
  # Phase-indexed disturbance model (docs/controllers-adaptive.md, "Phase-harmonic disturbance model"): the stride-periodic
  # heel force as a Fourier series in the gait phase, learned stride by stride from the observer. thesis: harmonics 0 (off)
  phase_model_harmonics: 8        # Fourier terms J (0 = off); 4: Table 7.3 worse than 8, 12 / 16 no better (16 with plans/*-headroom.yaml)
  phase_model_learning_rate: 0.1  # of the per-stride correction (0.3 and more drift over 14 strides without leakage)
  phase_model_forgetting: 0.1     # leakage per stride: psi <- (1 - sigma) psi + rate * correction (0: slow drift measured)
  phase_model_max_saturated_fraction: 0.35  # anti-windup: strides saturated longer than this are not learned from (the demo's 1 Hz world: 54 %)
  # phase = time since the detected strike / the law's own mean stride period, held past 1 until the strike (false: the
  # reference's phase, which wraps before a longer stride's strike). Table 7.3 --stride-cv 0.05: 4.47/4.26/4.21 mm against
  # 5.14/4.55/4.45 with false; constant stride 3.67/3.49/3.46 against 3.64/3.46/3.43
  phase_model_strike_phase: true
  # A stride after which the learned phase at detection moved by more than this is not learned from (it ran mistimed).
  phase_model_max_phase_at_strike_change: 0.005
  phase_model_period_smoothing: 0.3  # of that mean period per strike (1 = the last stride: cv 0.05 4.62/4.33/4.27 mm)
  blend_time_s: 0.2               # start-up blend from the measured state (no force spike)
  # |F| the law may ask for before it is a fault. With ~168 kg reflected at the nut the law asks
  # for tens of kN whenever the plant is far from its reference (arming while the unpowered nut
  # falls at 0.2 m/s: up to 38.9 kN over 90 random arms, tests/arming); the actuator saturates at
  # 427 N either way. 200 kN only catches a blow-up. thesis / library default: 2.0e4
  force_fault_n: 2.0e5

pid:                              # thesis 4.4 / Appendix C
  form: consistent                # prefactor m1/a3 (the printed a1/a3 is wrong once m1 is real). thesis: appendix_c
  integral: integrator            # K_I, K_I2 are genuine integrators (anti-windup). thesis: appendix_c
  outer_damping_ratio: 0.03       # as the adaptive x poles. thesis: outer_poles_radps: [-201.2, -201.1]
  inner_poles_radps: [-20.0, -21.0]  # thesis [-1200.2, -1200.1]
  k_i_outer: 3.0e5                # [1/s^3] on the integral of e1. thesis 284800 (one-step-ahead e1, a P term)
  k_i_inner: 0                    # thesis 282400
  integrator_start_hold_s: 0.3    # integrators held this long after arming (the start transient is not a steady error). thesis: 0

switched_cable:                   # IFAC 2024 law for cable devices; gains checked against Theorems 1-2 at start
  params_file: controller/switched-cable.yaml
