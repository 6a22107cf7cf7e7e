#pragma once
// Healthy reference ankle angle and the vertical heel position derived from it.
//
// Source: Kirtas 2018, Appendix C (lines 52-59, 115-140) and Fig. 6.1.
// The fit is theta(phi) = sum_i a_i sin(b_i phi + c_i), phi = t / T_stride in [0, 1),
// with theta in DEGREES: Appendix C line 133 evaluates z_h_ref = -0.086 sin(theta*pi/180),
// and the fitted extremes (-7.6 deg at 7 %, +13.7 deg at 45 %, -19.9 deg at 63 %) are the
// plantar/dorsiflexion angles of thesis Sec. 2.1 / Fig. 2.1 in degrees.
// b_i are 2*pi*n (n = 1,2,3,4,6,5,7,9), so the fit is 1-periodic in phi.
//
// Everything returned by this header is SI (rad, m, seconds) except the *_deg helpers.
#include <array>

namespace talus::gait {

// The 8-term fit as printed in Appendix C (`co`): {a_i [deg], b_i [rad per unit phase], c_i [rad]}.
struct FourierTerm {
  double amplitude;
  double frequency;
  double phase;
};
inline constexpr std::array<FourierTerm, 8> kAnkleAngleFitDeg{{
    {8.35192408763076, 6.28318530717959, -0.287282399914107},
    {8.15947721476656, 12.5663706143592, 2.91530027740664},
    {3.82634954075085, 18.8495559215388, -1.49949814168228},
    {2.34204670280517, 25.1327412287183, 1.9092269958901},
    {1.32196583064575, 37.6991118430775, 0.965047071329041},
    {0.774592158255016, 31.4159265358979, -2.60032358777215},
    {0.799762580698992, 43.9822971502571, 2.05028627526183},
    {0.51354382900698, 56.5486677646163, 1.3545651986108},
}};

// Lever arm heel <-> ankle used to turn the angle into a vertical heel position
// (Appendix C line 133 uses 0.086 m; the text's L = 0.08 m is the actuator moment arm).
inline constexpr double kHeelLeverArmM = 0.086;

// theta and its derivatives with respect to PHASE phi (not time): d^n theta / d phi^n, n = 0..4, in deg.
std::array<double, 5> ankle_angle_deg_phase_derivs(double phase);

// Ankle angle [deg] at phase phi (for plots / tests).
double ankle_angle_deg(double phase);

// Ankle angle and its TIME derivatives for a stride of constant period T:
// d^n theta/dt^n = (d^n theta/d phi^n) / T^n. Units rad, rad/s, ..., rad/s^4.
struct AnkleReference {
  std::array<double, 5> theta_rad;  // [0]=theta, [1]=theta', ... [4]=theta''''
};
AnkleReference ankle_reference(double phase, double period_s);

// Vertical heel reference z_h_ref = -L sin(theta) and its analytic time derivatives
// (chain rule, thesis Appendix C lines 133-140 derived correctly; see heel_reference_thesis_printed).
struct HeelReference {
  double z_m = 0.0;       // z_h_ref
  double dz_mps = 0.0;    // dz/dt
  double d2z_mps2 = 0.0;  // d2z/dt2
  double d3z_mps3 = 0.0;  // d3z/dt3
  double d4z_mps4 = 0.0;  // d4z/dt4
};
HeelReference heel_reference(double phase, double period_s, double lever_arm_m = kHeelLeverArmM);

// z = -L sin(theta) with theta and its time derivatives given (for any angle trajectory).
HeelReference heel_from_angle(const std::array<double, 5>& theta_rad, double lever_arm_m);

// Appendix C lines 115-140 reproduced verbatim, for reproduction studies only:
//  * derivatives are taken with respect to phi = t/T, not t (missing 1/T^n; exact only for T = 1 s);
//  * line 138's 4th derivative has the signs of its four correction terms flipped
//    (the printed constants 7.859e-5, 7.980e-9, 1.048e-4, 2.743e-6 are right in magnitude).
// Do not use for control; heel_reference() is the correct form.
HeelReference heel_reference_thesis_printed(double phase);

}  // namespace talus::gait
