#include "talus/cable_law/switching.hpp"

namespace talus::cable_law {

SwitchingState update_switching(const SwitchingParams& p, const SwitchingState& prev, double heel_v, double toe_v) {
  SwitchingState s = prev;
  // Schmitt triggers: the "on" comparison is the paper's (>= x_lower, > x_upper), the "off" one
  // uses the lower hysteresis threshold.
  s.heel_contact = prev.heel_contact ? !(heel_v < p.heel_off_v) : (heel_v >= p.heel_on_v);
  s.toe_loaded = prev.toe_loaded ? (toe_v > p.toe_off_v) : (toe_v > p.toe_on_v);
  s.sigma_p = s.heel_contact && s.toe_loaded;   // eq. 5
  s.sigma_m = s.heel_contact && !s.toe_loaded;  // eq. 6
  s.heel_strike = s.heel_contact && !prev.heel_contact;
  return s;
}

}  // namespace talus::cable_law
