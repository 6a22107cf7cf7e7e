#include "talus/laws/reference_shaper.hpp"

#include <algorithm>
#include <cmath>

namespace talus::laws {

ReferenceShaperLimits reference_shaper_limits(const ActuatorEnvelope& a) noexcept {
  constexpr double kTwoPi = 6.283185307179586;
  ReferenceShaperLimits l;
  // Motor speed where the drive's voltage is used up at full current: U = R I + k_t w (eq. 3.1's
  // motor); the nut moves lead / 2 pi per radian.
  const double w_max =
      std::max(0.0, a.bus_voltage_v - a.terminal_resistance_ohm * a.current_limit_a) / a.torque_constant_nm_per_a;
  l.speed_mps = w_max * a.lead_m / kTwoPi;
  // eq. 3.1: F = 2 pi eta k_t I / lead.
  l.force_n = kTwoPi * a.efficiency * a.torque_constant_nm_per_a * a.current_limit_a / a.lead_m;
  l.accel_mps2 = l.force_n / a.moving_mass_kg;
  return l;
}

double ReferenceShaperParams::max_speed_mps() const noexcept {
  // The back-EMF speed while the drive delivers the current the acceleration budget takes.
  ActuatorEnvelope a = actuator;
  a.current_limit_a *= force_margin;
  return speed_margin * reference_shaper_limits(a).speed_mps;
}
double ReferenceShaperParams::max_accel_mps2() const noexcept {
  return force_margin * reference_shaper_limits(actuator).accel_mps2;
}

void reference_shaper_reset(ReferenceShaperState& s) noexcept { s = ReferenceShaperState{}; }

HeelReference reference_shaper_step(const ReferenceShaperParams& p, ReferenceShaperState& s, const HeelReference& r,
                                    double dt_s) noexcept {
  const double vmax = p.max_speed_mps(), amax = p.max_accel_mps2();
  if (!s.started) {
    s.started = true;
    s.y = s.f = r.z_m;
    s.dy = s.df = std::clamp(r.dz_mps, -vmax, vmax);
    s.d2y = 0.0;
  }
  // Tracker: velocity command from the position error with the reference's speed as feed-forward,
  // acceleration from the velocity error with the reference's acceleration as feed-forward.
  const double w = p.bandwidth_radps;
  const double v_raw = r.dz_mps + 0.5 * w * (r.z_m - s.y);
  const double v_c = std::clamp(v_raw, -vmax, vmax);
  const double a_raw = r.d2z_mps2 + 2.0 * w * (v_c - s.dy);
  double a = std::clamp(a_raw, -amax, amax);
  // Never past the speed limit (the feed-forward alone could push dy over it).
  if (s.dy + a * dt_s > vmax) a = (vmax - s.dy) / dt_s;
  if (s.dy + a * dt_s < -vmax) a = (-vmax - s.dy) / dt_s;
  s.limited = v_c != v_raw || a != a_raw;
  s.d2y = a;
  const double dy_next = s.dy + a * dt_s;
  const double y_next = s.y + 0.5 * (s.dy + dy_next) * dt_s;  // exact for constant a over the period
  // Low-pass w_f^2 / (s + w_f)^2 of y: f'' = w_f^2 (y - f) - 2 w_f f'; its derivatives follow
  // by differentiating that equation with y', y'' from the tracker.
  const double wf = p.smoothing_radps, wf2 = wf * wf;
  HeelReference o;
  o.z_m = s.f;
  o.dz_mps = s.df;
  o.d2z_mps2 = wf2 * (s.y - s.f) - 2.0 * wf * s.df;
  o.d3z_mps3 = wf2 * (s.dy - s.df) - 2.0 * wf * o.d2z_mps2;
  o.d4z_mps4 = wf2 * (s.d2y - o.d2z_mps2) - 2.0 * wf * o.d3z_mps3;
  // Advance the low-pass (semi-implicit Euler; w_f dt << 1) and the tracker.
  s.df += o.d2z_mps2 * dt_s;
  s.f += s.df * dt_s;
  s.y = y_next;
  s.dy = dy_next;
  return o;
}

}  // namespace talus::laws
