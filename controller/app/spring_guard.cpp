#include "spring_guard.hpp"

#include <algorithm>
#include <cmath>

namespace talus::controller {

double coasting_deflection_m(double x_m, double xdot_mps, double nut_mass_kg, double k_npm) {
  if (x_m * xdot_mps <= 0.0) return std::fabs(x_m);  // easing (or at rest): it winds no further
  return std::sqrt(x_m * x_m + nut_mass_kg / k_npm * xdot_mps * xdot_mps);
}

CurrentWindow spring_guard(const CurrentWindow& w, double x_m, double xdot_mps, const SpringGuardParams& p,
                           bool& limited) {
  limited = false;
  if (!(p.guard_m > 0.0) || !std::isfinite(x_m) || !std::isfinite(xdot_mps)) return w;
  if (coasting_deflection_m(x_m, xdot_mps, p.nut_mass_kg, p.k_npm) < p.guard_m) return w;
  // Within the window: where its slew limit keeps the current on the winding side, it eases
  // towards zero as fast as the window allows.
  CurrentWindow g = w;
  if (x_m > 0.0) {
    g.lo_a = std::min(std::max(w.lo_a, 0.0), w.hi_a);  // no negative current: it lowers the nut, winds x > 0
  } else if (x_m < 0.0) {
    g.hi_a = std::max(std::min(w.hi_a, 0.0), w.lo_a);  // no positive current: it raises the nut, winds x < 0
  }
  limited = g.lo_a != w.lo_a || g.hi_a != w.hi_a;
  return g;
}

}  // namespace talus::controller
