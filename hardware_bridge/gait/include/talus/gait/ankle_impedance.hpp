#pragma once
// The human ankle's sagittal mechanical impedance along the stride, per kg of body mass, for the
// wearer layer of the simulated orthosis (not in the thesis: thesis §6.2 had a person walking in
// the prototype; §8: the wearer's muscles provide part of the ankle moment).
//
// Sources (gait-biomechanics literature; values per kg of body mass, dorsi-/plantarflexion):
//  * Stance: "Estimation of the Two Degrees-of-Freedom Time-Varying Impedance of the Human Ankle",
//    J. Med. Devices 12(1) 011010 (2018): stiffness low at heel strike (1.14 N m/rad/kg at 7 % of
//    stance), rising to 5.43 N m/rad/kg at 31 % of stance, falling at push-off; damping
//    0.016 ... 0.080 N m s/rad/kg. Rouse et al., IEEE TNSRE 22(4) 2014, the same rise from
//    loading response to terminal stance.
//  * Swing and the stance/swing transitions: Lee & Hogan, "Time-varying ankle mechanical impedance
//    during human locomotion", IEEE TNSRE 23(5) 755 (2015); Lee, Rouse & Krebs, "Summary of human
//    ankle mechanical impedance during walking", IEEE J. Transl. Eng. Health Med. 4 (2016):
//    stiffness and damping drop before toe-off and stay low through swing. The swing values here
//    are an estimate of that "low" (order of the relaxed ankle, Lee et al., J. Biomech. 44 (2011)).
// Knots are placed in stride phase with stance = 60 % of the stride (as the foot loads), and the
// schedule is piecewise linear between them and 1-periodic.
namespace talus::gait {

struct AnkleImpedanceParams {
  double heel_strike_stiffness_nm_per_rad_per_kg = 1.14;  // 7 % of stance (J. Med. Devices 2018)
  double stance_stiffness_nm_per_rad_per_kg = 5.43;       // peak, 31 % of stance (ibid.)
  double swing_stiffness_nm_per_rad_per_kg = 0.30;        // estimate: "low" in swing (Lee & Hogan 2015)
  double heel_strike_damping_nms_per_rad_per_kg = 0.016;  // minimum (J. Med. Devices 2018)
  double stance_damping_nms_per_rad_per_kg = 0.080;       // maximum, 38 % of stance (ibid.)
  double swing_damping_nms_per_rad_per_kg = 0.016;        // estimate: low in swing (Lee & Hogan 2015)
};

struct AnkleImpedance {
  double stiffness_nm_per_rad_per_kg = 0.0;
  double damping_nms_per_rad_per_kg = 0.0;
};

// At stride phase `phase` (wrapped into [0, 1)).
AnkleImpedance ankle_impedance(double phase, const AnkleImpedanceParams& p = {});

}  // namespace talus::gait
