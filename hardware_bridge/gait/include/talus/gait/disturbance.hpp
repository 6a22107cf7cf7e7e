#pragma once
// Ground-reaction / foot-weight disturbance d(t) acting upward on the heel mass m2 (thesis eq. 4.2).
//
// Source: Kirtas 2018 Sec. 4.1, Fig. 4.2 and Appendix C lines 46-50, 107-114:
//   stance, phi <= 0.6:  d = (grfconst * W / -0.086) * sum_{j=1..4} d_j sin(e_j phi + f_j)   [N]
//   swing,  phi >  0.6:  d = +10 N                                                         [N]
// where phi = (t - cycle*T)/T is the phase within the current stride, W the subject mass [kg]
// and the `cog` fit is the sagittal ankle moment per body mass [N m / kg] of Fig. 2.2
// (peak +1.08 N m/kg dorsiflexion at 49 %, -0.30 N m/kg at 6 %). Dividing by the 0.086 m lever
// turns it into a vertical force; the minus sign makes the stance load point downward
// (thesis: "large negative disturbance during stance"), about -1000 N at 80 kg.
// The swing value is +10 N exactly as printed (line 113); Fig. 4.2 calls it the foot weight.
#include <array>

#include "talus/gait/ankle_reference.hpp"

namespace talus::gait {

// Appendix C `cog`: {d_j [N m/kg], e_j [rad per unit phase], f_j [rad]}.
inline constexpr std::array<FourierTerm, 4> kAnkleMomentFitNmPerKg{{
    {0.466224305239823, 5.23598775598299, -0.041046266444951},
    {0.204665281262301, 20.943951023932, -2.72704287741529},
    {0.0801005769710066, 31.4159265358979, -2.02039314975654},
    {0.562893746515834, 10.471975511966, 2.89384616946423},
}};

struct GroundDisturbanceParams {
  double weight_kg = 80.0;       // subject mass W (Table 6.1: 80 or 60 kg)
  double grf_scale = 1.0;        // `grfconst`, Appendix C line 41
  double lever_arm_m = 0.086;    // Appendix C line 108
  double stance_fraction = 0.6;  // stance ends at 60 % of the stride (line 107)
  double swing_force_n = 10.0;   // line 113
};

// Ankle moment per body mass from the `cog` fit [N m / kg] (valid over the stance part of the stride).
double ankle_moment_nm_per_kg(double phase);

// d(phi) [N], phi in [0, 1).
double ground_disturbance_n(double phase, const GroundDisturbanceParams& p);

}  // namespace talus::gait
