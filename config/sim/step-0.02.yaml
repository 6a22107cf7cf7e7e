# Table 7.2 single step: 0.02 m position step, thesis plant, no disturbance (fixed to a table).
plant: thesis
start_at_rest: true
duration_s: 1.0

law: pid
control_period_s: 1.0e-5
reference:
  source: step
  step: {amplitude_m: 0.02, step_time_s: 0.2, base_m: 0.0}
