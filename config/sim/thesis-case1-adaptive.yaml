# Table 6.1 case 1 as one run: 80 kg, 1 s stride, q = 1, thesis plant, Appendix C step and start.
#   talus-sim --config config/sim/thesis-case1-adaptive.yaml --out /tmp/case1.csv
plant: thesis
weight_kg: 80
stride_s: 1.0
cycles: 3
start_at_rest: false              # Appendix C: all states 0

law: adaptive
control_period_s: 1.0e-5
reference:
  source: sim-truth               # the simulated gait phase (Appendix C)
  printed_derivatives: true       # Appendix C reference derivatives (d/dphi, see docs/controllers.md)
adaptive:                         # Appendix C gains and observer (thesis_params) otherwise
  q: 1
  blend_time_s: 0.0
  force_fault_n: 1.0e9            # the thesis start asks for ~35 kN for a few ms; no actuator limit in App. C
