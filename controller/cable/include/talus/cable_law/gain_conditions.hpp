#pragma once
// Start-up check of the sufficient gain conditions of IFAC 2024 Theorem 1 (eq. 26) and Theorem 2
// (eq. 34), plus the structural requirements the proofs take for granted (positive gains, passive
// admittance model eq. 19, ordered hysteresis thresholds, usable actuator numbers).
// The bounds xi_d, rho1, rho2 and the effectiveness lower bounds c_e are design declarations in
// the parameters (the paper calls them "known constants"); see docs/controllers-cable.md for how
// the defaults were obtained.
#include <string>

#include "talus/cable_law/params.hpp"

namespace talus::cable_law {

struct GainCheck {
  bool ok = true;
  std::string message;  // empty when ok; else one line per violated condition
  // Informative numbers (valid when the respective inputs are positive):
  double theorem1_delta = 0.0;       // delta = min{alpha, k1 c_e}                    (eq. 26)
  double theorem1_margin = 0.0;      // delta - 1 / (2 k3 c_e)  (> 0 required)
  double theorem1_rate_per_s = 0.0;  // delta / (4 lambda_2): exponent of eq. 25
  double theorem2_delta_m = 0.0;     // delta_m = min{alpha_m, k4 c_e}               (eq. 39)
  double theorem2_rate_per_s = 0.0;  // delta_m / (2 lambda_4): exponent of eq. 33
};

// Allocates (builds the message); call at start-up, not in the control loop.
GainCheck check_gain_conditions(const SwitchedCableParams& p);

}  // namespace talus::cable_law
