# Stride plan (docs/controllers.md, "The stride plan"): the realistic orthosis with a 58 kg wearer
# (config/plant/sim-sea.yaml) at a 1.4925 s stride, on 78 % of the actuator's current and back-EMF
# limits. Written by: talus sim --write-plan FILE --weight 58 --stride 1.4925373 --plan-fill 0.78 --plan-harmonics 16
# Regenerate it when the plant, the wearer model or the laws' model change.
stride_plan:
  weight_kg: 58                    # the subject it was made for [kg]
  period_s: 1.49253731             # the stride it was made for [s]
  limit_fill: 0.78                 # share of the current and back-EMF limits it uses
  rms_vs_reference_m: 0.00152290376 # its heel against the reference [m]
  # delta(phi) = c0 + sum_j a_j cos(2 pi j phi) + b_j sin(2 pi j phi) [m], and a_4 d along the plan [m/s^2]
  heel_offset_m: [0.000109996695, -0.00022530894, 7.56384576e-05, 0.000355839305, -0.000163220731, -0.000677182524, 0.000141562858, 0.00093264582, 0.0001055911, -0.000810909752, -0.000655028401, 0.000405574412, 0.000856075652, 0.00033069148, -0.000636559751, -0.00041732797, 0.000218077855, 0.00032378566, 0.000338554584, -4.98771564e-05, -0.000154446242, -0.000149506592, 0.000130020336, -7.44738588e-05, 7.51775593e-05, -1.28181996e-05, -2.94414535e-05, -5.55572154e-05, -4.04246694e-05, -7.03521951e-05, -1.76735493e-05, -3.14726118e-06, 2.36068244e-05]
  heel_force_mps2: [1.6705877, 119.583579, -13.509382, 64.3742435, 95.7208174, -9.0859923, 103.970422, -64.8430327, 2.76764256, 38.2226644, 26.912082, -49.0022796, 31.036837, -12.3601798, 11.6197205, -18.9162407, -5.45998705, -14.4597657, 4.6546188, -4.52944313, -3.65251496, -9.47569901, -0.0483429267, -0.579303023, -4.87104515, -4.54133254, 4.39641045, -2.62288216, 0.0271040722, -3.82424028, -0.508432165, -4.68799196, 1.04535445]
