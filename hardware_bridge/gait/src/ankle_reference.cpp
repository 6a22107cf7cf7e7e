#include "talus/gait/ankle_reference.hpp"

#include <cmath>

namespace talus::gait {
namespace {
constexpr double kDegToRad = M_PI / 180.0;
}

std::array<double, 5> ankle_angle_deg_phase_derivs(double phase) {
  std::array<double, 5> d{};
  for (const auto& term : kAnkleAngleFitDeg) {
    const double arg = term.frequency * phase + term.phase;
    const double s = std::sin(arg);
    const double c = std::cos(arg);
    const double w = term.frequency;
    const double a = term.amplitude;
    // d^n/dphi^n of a sin(w phi + c): a w^n sin(arg + n pi/2)
    d[0] += a * s;
    d[1] += a * w * c;
    d[2] -= a * w * w * s;
    d[3] -= a * w * w * w * c;
    d[4] += a * w * w * w * w * s;
  }
  return d;
}

double ankle_angle_deg(double phase) { return ankle_angle_deg_phase_derivs(phase)[0]; }

AnkleReference ankle_reference(double phase, double period_s) {
  const auto d = ankle_angle_deg_phase_derivs(phase);
  AnkleReference r;
  double scale = kDegToRad;
  const double inv_t = 1.0 / period_s;
  for (int n = 0; n < 5; ++n) {
    r.theta_rad[n] = d[n] * scale;
    scale *= inv_t;  // d phi / dt = 1/T within a stride of constant period
  }
  return r;
}

HeelReference heel_from_angle(const std::array<double, 5>& u, double lever_arm_m) {
  // z = -L sin u; Faa di Bruno up to 4th order.
  const double s = std::sin(u[0]);
  const double c = std::cos(u[0]);
  const double u1 = u[1], u2 = u[2], u3 = u[3], u4 = u[4];
  const double l = lever_arm_m;
  HeelReference h;
  h.z_m = -l * s;
  h.dz_mps = -l * c * u1;
  h.d2z_mps2 = -l * (c * u2 - s * u1 * u1);
  h.d3z_mps3 = -l * (c * u3 - 3.0 * s * u1 * u2 - c * u1 * u1 * u1);
  h.d4z_mps4 = -l * (c * u4 - 4.0 * s * u1 * u3 - 3.0 * s * u2 * u2 - 6.0 * c * u1 * u1 * u2 + s * u1 * u1 * u1 * u1);
  return h;
}

HeelReference heel_reference(double phase, double period_s, double lever_arm_m) {
  return heel_from_angle(ankle_reference(phase, period_s).theta_rad, lever_arm_m);
}

HeelReference heel_reference_thesis_printed(double phase) {
  const auto d = ankle_angle_deg_phase_derivs(phase);  // "theta_dot" etc. of the code: d/dphi
  const double th = d[0], t1 = d[1], t2 = d[2], t3 = d[3], t4 = d[4];
  const double k = kDegToRad;
  const double s = std::sin(th * k);
  const double c = std::cos(th * k);
  HeelReference h;
  h.z_m = -0.086 * s;                                                                           // line 133
  h.dz_mps = -0.086 * k * t1 * c;                                                               // line 134
  h.d2z_mps2 = -0.086 * k * (t2 * c - t1 * t1 * s * k);                                         // line 135
  h.d3z_mps3 = -0.086 * k * (t3 * c - t2 * t1 * (M_PI / 60.0) * s - k * k * t1 * t1 * t1 * c);  // 136
  h.d4z_mps4 = -0.00150098 * t4 * c - 0.0000785913 * t2 * t2 * s +                              // lines 138-140
               7.98009e-9 * t1 * t1 * t1 * t1 * s - 0.000104788 * t3 * t1 * s - 2.74335e-6 * t1 * t1 * t2 * c;
  return h;
}

}  // namespace talus::gait
