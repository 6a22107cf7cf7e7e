# Treadmill-like run on the realistic plant (RE 40 + drive current loop + back-EMF + screw +
# friction + end stops + quantised noisy sensors): 58 kg subject (Sec. 6.2 subject 2), 0.8 Hz,
# heel strike from the arch FSR and stride period from the last two strikes (Sec. 6.2).
# World and run keys, then the law sections of config/controller.yaml (docs/controllers.md sec. 6).
plant: realistic
weight_kg: 58
stride_s: 1.25
cycles: 30
warmup_strides: 2
start_at_rest: true
seed: 7
arch_fsr_peak_n: 40
# Optional: the wearer's own ankle pulling towards the healthy trajectory (not in the thesis).
# wearer: {stiffness_npm: 20000, damping_nspm: 200}

law: adaptive
control_period_s: 1.0e-4  # 10 kHz control loop
reference:
  source: fsr
  strike_on_load: 0.3
  strike_off_load: 0.15
  strike_debounce_s: 0.01
  initial_period_s: 1.0
  arch_fsr_full_load_n: 40
actuator:
  current_limit_a: 5.0
adaptive:                 # thesis gains (App. C) otherwise
  blend_time_s: 0.2
  # The thesis model (m1 = 0.5 kg) does not know the ~183 kg reflected rotor inertia: the law
  # saturates the 5 A drive and asks for far more than talus_adaptive's 20 kN sanity limit; lift it to watch.
  force_fault_n: 1.0e12
