# Stride-to-stride variability: 40 strides around 1.0 s (cv 5 %, seeded), FSR-synchronised
# reference on the thesis plant, PID with the derivation-consistent form and a small true integrator.
plant: thesis
weight_kg: 70
stride_variation: {mean_s: 1.0, cv: 0.05, count: 40}
seed: 3
cycles: 40
warmup_strides: 2
start_at_rest: true

law: pid
control_period_s: 1.0e-4
reference:
  source: fsr
pid:
  form: consistent
  ki_extra_outer: 20000
