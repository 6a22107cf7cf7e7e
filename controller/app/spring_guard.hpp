#pragma once
// The series spring kept inside what its potentiometer reads. The law sees the heel through the
// spring (heel = nut + deflection); wound past the sensor's range the deflection reads as its end
// stop, the measured heel is wrong by the difference, and the supervisor trips on a deflection
// it cannot know (or on the ankle angle computed from it). A law can be led there: with the heel
// on its range-of-motion stop, the stop's reaction is a disturbance to the law's model, and a
// law that cancels disturbances keeps winding the spring against it.
//
// So no current may wind the spring further once its deflection, were the nut to coast on with
// no force, would pass the guard:  x_coast = sqrt(x^2 + (M/k) xdot^2) while |x| grows, M the
// nut's mass with the reflected inertia (the heel held, as on its stop: the worst case), k the
// spring. The current that eases it is always allowed. Pure: the sample's values in, a window out.
#include "device_law.hpp"

namespace talus::controller {

struct SpringGuardParams {
  double guard_m = 0.0;  // 0 = off
  double nut_mass_kg = 0.0;
  double k_npm = 0.0;
};

// Where the nut coasting from deflection x [m] at rate xdot [m/s] stops winding the spring [m].
double coasting_deflection_m(double x_m, double xdot_mps, double nut_mass_kg, double k_npm);

// `w` with the side that winds the spring (deflection = heel - nut: negative current lowers the
// nut and winds a positive deflection) closed at 0 when the coasting deflection reaches the guard,
// within `w` (its slew limit holds: a current on the winding side eases as fast as w allows).
// `limited` says whether it narrowed w.
CurrentWindow spring_guard(const CurrentWindow& w, double x_m, double xdot_mps, const SpringGuardParams& p,
                           bool& limited);

}  // namespace talus::controller
