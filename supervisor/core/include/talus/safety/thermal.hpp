#pragma once
// I^2 t thermal model of the motor winding, normalised to the nominal current.
//
// The winding is one thermal capacity with time constant tau (data sheet: "thermal time
// constant winding"); its temperature rise is proportional to I^2. Normalised so that x = 1 is
// the steady rise at the nominal (max. continuous) current I_N:
//     tau dx/dt = (I / I_N)^2 - x
// integrated exactly for a current held over dt:  x' = a x + (1 - a) (I/I_N)^2, a = exp(-dt/tau).
// This is the I^2 t current limitation maxon drives apply with the same two data-sheet values.
// It is conservative while heating (the real housing, tau ~ 1120 s for the RE 40, heats much
// more slowly than the single winding node) and optimistic while cooling (the housing stays hot),
// hence the start-up value 1.0 and the re-arm hysteresis (params.hpp).
// The equivalent continuous current I_N sqrt(x) is what trips report, in amperes.
#include "talus/safety/params.hpp"

namespace talus::safety {

class WindingThermalModel {
 public:
  explicit WindingThermalModel(const MotorThermalParams& p = {});
  void reset(double fraction) { x_ = fraction; }
  // Current `current_a` [A] held for `dt_s` [s] (dt <= 0 is ignored).
  void step(double current_a, double dt_s);
  double load_fraction() const { return x_; }
  double equivalent_current_a() const;
  double continuous_limit_a() const;  // I_N sqrt(trip_fraction)
  bool over_limit() const { return x_ > p_.trip_fraction; }
  bool cool_enough_to_arm() const { return x_ < p_.rearm_fraction; }
  const MotorThermalParams& params() const { return p_; }

 private:
  MotorThermalParams p_;
  double x_;
};

}  // namespace talus::safety
