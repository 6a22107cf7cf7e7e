# Stride plan (docs/controllers.md, "The stride plan"): the realistic orthosis with a 58 kg wearer
# (config/plant/sim-sea.yaml) at a 1.4925 s stride, on 80 % of the actuator's current and back-EMF
# limits. Written by: talus sim --write-plan FILE --weight 58 --stride 1.4925373 --plan-fill 0.8 --plan-harmonics 16
# Regenerate it when the plant, the wearer model or the laws' model change.
stride_plan:
  weight_kg: 58                    # the subject it was made for [kg]
  period_s: 1.49253731             # the stride it was made for [s]
  limit_fill: 0.8                  # share of the current and back-EMF limits it uses
  rms_vs_reference_m: 0.00145454245 # its heel against the reference [m]
  # delta(phi) = c0 + sum_j a_j cos(2 pi j phi) + b_j sin(2 pi j phi) [m], and a_4 d along the plan [m/s^2]
  heel_offset_m: [0.000102964537, -0.000210677641, 6.80433448e-05, 0.000330279036, -0.000146940937, -0.000627376743, 0.000123515399, 0.000866989495, 0.000113418048, -0.000759301432, -0.00063413466, 0.000377302132, 0.000834396472, 0.000317688672, -0.000636275989, -0.000410906249, 0.000227130935, 0.000323778628, 0.000316560904, -4.65956571e-05, -0.000162489914, -0.000151898701, 0.000139474282, -6.37288031e-05, 7.17272413e-05, -9.44571887e-06, -3.29956399e-05, -6.66326711e-05, -4.04189988e-05, -6.20769789e-05, -1.59230851e-05, 1.33119639e-06, 2.13564119e-05]
  heel_force_mps2: [2.58071432, 117.798384, -13.4920305, 66.3891451, 95.7649994, -11.5993743, 104.38527, -62.4789333, 1.70732015, 36.01599, 27.9427693, -47.2709664, 29.4672086, -12.549989, 12.8337149, -18.9672144, -6.17580405, -13.6885349, 5.39408255, -5.175661, -3.11835981, -9.61833226, -0.678373274, -0.533683415, -4.35008795, -4.87365276, 4.11646934, -2.10348062, -0.315791137, -3.96626665, 0.0300607435, -4.78827704, 0.924352499]
