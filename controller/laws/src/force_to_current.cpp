#include "talus/laws/force_to_current.hpp"

#include <algorithm>
#include <cmath>

namespace talus::laws {

double screw_torque_nm(double force_n, double lead_m, double efficiency) {
  return force_n * lead_m / (2.0 * M_PI * efficiency);  // eq. 3.1
}

CurrentCommand force_to_current(double force_n, const ForceToCurrentParams& p, double v1_mps) noexcept {
  return force_to_current(force_n, p, v1_mps, -p.current_limit_a, p.current_limit_a);
}

CurrentCommand force_to_current(double force_n, const ForceToCurrentParams& p, double v1_mps, double lo_a,
                                double hi_a) noexcept {
  const bool backdriven = p.power_aware && force_n * v1_mps < 0.0;
  // Back-driven: T = F p eta' / (2 pi), i.e. eq. 3.1 with 1/eta'.
  const double eta = backdriven ? 1.0 / p.backdrive_efficiency : p.efficiency;
  const double amps_per_newton = p.lead_m / (2.0 * M_PI * eta) / p.torque_constant_nm_per_a;
  CurrentCommand c;
  c.current_unsat_a = force_n * amps_per_newton;
  c.current_a = std::clamp(c.current_unsat_a, std::max(lo_a, -p.current_limit_a), std::min(hi_a, p.current_limit_a));
  c.saturated = c.current_a != c.current_unsat_a;
  // Unsaturated, the drive applies the force asked for (exactly, not through a round trip).
  c.force_applied_n = c.saturated ? c.current_a / amps_per_newton : force_n;
  return c;
}

double force_limit_n(const ForceToCurrentParams& p) {
  return p.current_limit_a * p.torque_constant_nm_per_a * 2.0 * M_PI * p.efficiency / p.lead_m;
}

}  // namespace talus::laws
