#include "talus/gait/ankle_impedance.hpp"

#include <cmath>

namespace talus::gait {
namespace {

// Piecewise-linear, 1-periodic: knots (phase, value) with phases ascending in [0, 1).
template <int N>
double periodic_linear(double phase, const double (&ph)[N], const double (&v)[N]) {
  phase -= std::floor(phase);
  for (int i = 0; i < N; ++i) {
    const int j = (i + 1) % N;
    const double a = ph[i];
    const double b = j == 0 ? ph[0] + 1.0 : ph[j];
    double x = phase;
    if (x < a) x += 1.0;
    if (x >= a && x < b) return v[i] + (v[j] - v[i]) * (x - a) / (b - a);
  }
  return v[0];
}

}  // namespace

AnkleImpedance ankle_impedance(double phase, const AnkleImpedanceParams& p) {
  // Stance = 0.6 of the stride: 7 % of stance = 0.042, 31 % = 0.186, 38 % = 0.228; push-off
  // (stiffness and damping falling before toe-off) from 0.45 to toe-off at 0.60; swing to 0.97;
  // back up to the heel-strike value at initial contact.
  const double k_ph[] = {0.042, 0.186, 0.45, 0.60, 0.97};
  const double k_v[] = {p.heel_strike_stiffness_nm_per_rad_per_kg, p.stance_stiffness_nm_per_rad_per_kg,
                        p.stance_stiffness_nm_per_rad_per_kg, p.swing_stiffness_nm_per_rad_per_kg,
                        p.swing_stiffness_nm_per_rad_per_kg};
  const double b_ph[] = {0.042, 0.228, 0.45, 0.60, 0.97};
  const double b_v[] = {p.heel_strike_damping_nms_per_rad_per_kg, p.stance_damping_nms_per_rad_per_kg,
                        p.stance_damping_nms_per_rad_per_kg, p.swing_damping_nms_per_rad_per_kg,
                        p.swing_damping_nms_per_rad_per_kg};
  return {periodic_linear(phase, k_ph, k_v), periodic_linear(phase, b_ph, b_v)};
}

}  // namespace talus::gait
