#include "talus/laws/two_loop_pid.hpp"

#include <algorithm>
#include <cmath>

namespace talus::laws {

TwoLoopPidGains design_two_loop_pid(const TwoLoopPidParams& p) {
  TwoLoopPidGains g;
  g.a1 = 1.0 / p.model.m1_kg;
  g.a2 = p.model.k_npm / p.model.m1_kg;
  g.a3 = p.model.k_npm / p.model.m2_kg;
  // MATLAB place(A,B,{l1,l2}) for A = [0 1; -a3 0], B = [0;1] returns P with
  // det(sI - A + BP) = s^2 + P2 s + (a3 + P1) = (s - l1)(s - l2). K = -P (Appendix B).
  const double l1 = p.outer_poles_radps[0], l2 = p.outer_poles_radps[1];
  g.k1 = g.a3 - l1 * l2;
  g.k2 = l1 + l2;
  if (p.outer_damping_ratio > 0.0) {
    const double wn = p.outer_natural_frequency_radps > 0.0 ? p.outer_natural_frequency_radps : std::sqrt(g.a3);
    g.k1 = g.a3 - wn * wn;
    g.k2 = -2.0 * p.outer_damping_ratio * wn;
  }
  // Inner double integrator A_z2 = [0 1; 0 0]: P = [l1 l2, -(l1+l2)], K2 = -P.
  const double m1 = p.inner_poles_radps[0], m2 = p.inner_poles_radps[1];
  g.kp2_1 = -m1 * m2;
  g.kp2_2 = m1 + m2;
  if (p.form == PidForm::kAppendixC) {
    g.c_force = g.a1 / g.a3;  // `(1/a_3*a_1_PID)` in MATLAB precedence (line 204)
    g.s_k = -1.0;             // `-K_p_PID*(...)` as printed
  } else {
    g.c_force = 1.0 / (g.a3 * g.a1);  // a3 z_t'' = a3 (-g - a2 (z_t - z_h)) + a3 a1 F
    g.s_k = +1.0;
  }
  return g;
}

SeaLawOutput two_loop_pid_step(const TwoLoopPidParams& p, const TwoLoopPidGains& g, TwoLoopPidState& s,
                               const SeaLawInput& in) noexcept {
  const auto& m = in.meas;
  const auto& r = in.ref;
  const double a3 = g.a3, grav = p.model.g_mps2;
  const double dt = in.dt_s;
  const bool appendix_c_integral = p.integral == IntegralSource::kAppendixC;

  // Outer error, eq. 4.13-4.14.
  const double e = m.x2_m - r.z_m;
  const double de = m.v2_mps - r.dz_mps;

  // "Integral" channels: Appendix C's one-step-ahead error, and/or genuine integrators.
  const double ki1_int = (appendix_c_integral ? 0.0 : p.k_i_outer) + p.ki_extra_outer;
  const double ki2_int = (appendix_c_integral ? 0.0 : p.k_i_inner) + p.ki_extra_inner;
  const double ki1_total = p.k_i_outer + p.ki_extra_outer;  // gain whose derivative is fed forward
  const double p1 = appendix_c_integral ? p.k_i_outer * (e + de * dt) : 0.0;
  const double j1 = ki1_int * s.int_e1_ms;
  const double i1 = p1 + j1;  // K_I * eI1 of the printed code

  // Virtual control (a3 z_t)_desired, eq. 4.16 with PID terms (line 200). A known heel force f
  // (eq. 4.2: z_h'' = a3 (z_t - z_h) - g + f) is what the spring need not carry: -f here and its
  // derivatives below, so that zero error gives F = (m1 + m2)(g + r2) - m2 f + m1 m2 / k (r4 - f2),
  // r2, r4, f2 the second and fourth derivatives of r and the second of f.
  const auto& kf = in.known;
  const double v1 = a3 * r.z_m + grav + r.d2z_mps2 - kf.f_mps2 + g.k1 * e + g.k2 * de - i1;
  const double e2 = a3 * m.x1_m - v1;

  // xdot = (A+BK)x - B*i1   (nominal, d = 0, e2 = 0)
  const double ac21 = -a3 + g.k1, ac22 = g.k2;
  const double xd1 = de;
  const double xd2 = ac21 * e + ac22 * de - i1;
  // First and second time derivative of the "integral" channel i1, as fed forward.
  // Appendix C (printed): every K_I term is differentiated as an integral, d/dt i1 = K_I e1.
  // Consistent: the one-step-ahead term is proportional (d/dt = K_I de1, d2/dt2 = K_I dde1 with the
  // nominal dde1 = xd2); only genuine integrators differentiate to K e1.
  double di1, d2i1;
  if (p.form == PidForm::kAppendixC) {
    di1 = ki1_total * e;
    d2i1 = ki1_total * de;
  } else {
    const double kp_channel = appendix_c_integral ? p.k_i_outer : 0.0;
    di1 = kp_channel * de + ki1_int * e;
    d2i1 = kp_channel * xd2 + ki1_int * de;
  }
  const double de2 = a3 * m.v1_mps - a3 * r.dz_mps - r.d3z_mps3 - (g.k1 * xd1 + g.k2 * xd2) + di1 + kf.df_mps3;

  // xddot = (A+BK) xdot - B d(i1)/dt  (line 204, parenthesis restored)
  const double xdd1 = xd2;
  const double xdd2 = ac21 * xd1 + ac22 * xd2 - di1;
  const double kxdd = g.k1 * xdd1 + g.k2 * xdd2;

  const double p2 = appendix_c_integral ? p.k_i_inner * (e2 + de2 * dt) : 0.0;
  const double j2 = ki2_int * s.int_e2;

  const double inner = a3 * (g.a2 * (m.x1_m - m.x2_m) + grav + r.d2z_mps2) + r.d4z_mps4 - kf.d2f_mps4 + g.s_k * kxdd -
                       d2i1 + g.kp2_1 * e2 + g.kp2_2 * de2 - p2 - j2;
  SeaLawOutput out;
  out.force_n = g.c_force * inner;
  out.heel_error_m = e;

  // Integrators (forward Euler) with conditional-integration anti-windup: a positive integrand
  // drives F negative through both channels, so hold it while the actuator is clipped on the
  // side the integrand pushes towards.
  const auto pushes_deeper = [&](double integrand) {
    if (!in.actuator.saturated) return false;
    return (in.actuator.applied_force_n < 0.0 && integrand > 0.0) ||
           (in.actuator.applied_force_n > 0.0 && integrand < 0.0);
  };
  s.frozen = false;
  s.since_reset_s += dt;
  const bool starting = s.since_reset_s <= p.integrator_start_hold_s;
  if (ki1_int != 0.0) {
    if (starting || pushes_deeper(e)) {
      s.frozen = true;
    } else {
      s.int_e1_ms = std::clamp(s.int_e1_ms + e * dt, -p.int_e1_limit_ms, p.int_e1_limit_ms);
    }
  }
  if (ki2_int != 0.0) {
    if (starting || pushes_deeper(e2)) {
      s.frozen = true;
    } else {
      s.int_e2 = std::clamp(s.int_e2 + e2 * dt, -p.int_e2_limit, p.int_e2_limit);
    }
  }
  return out;
}

}  // namespace talus::laws
