# Table 6.1 case 3 with the two-loop PID (Sec. 4.4 / Appendix C form): 80 kg, 0.7 s stride.
plant: thesis
weight_kg: 80
stride_s: 0.7
cycles: 3

law: pid
control_period_s: 1.0e-5
reference:
  source: sim-truth
  printed_derivatives: true
pid:
  form: appendix_c        # appendix_c | consistent
  integral: appendix_c    # appendix_c (one-step-ahead error, as printed) | integrator
