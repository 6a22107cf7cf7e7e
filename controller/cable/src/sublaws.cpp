#include "talus/cable_law/sublaws.hpp"

#include <algorithm>
#include <cmath>

namespace talus::cable_law {
namespace {
constexpr double kPi = 3.14159265358979323846;
}

double signum(double x, double eps) {
  if (eps > 0.0) return std::clamp(x / eps, -1.0, 1.0);
  return static_cast<double>((x > 0.0) - (x < 0.0));
}

AngleTrajectory raised_cosine_bump(double a, double delay, double duration, double t) {
  AngleTrajectory b;
  const double u = t - delay;
  if (!(duration > 0.0) || u <= 0.0 || u >= duration) return b;
  const double w = 2.0 * kPi / duration;
  b.q_rad = 0.5 * a * (1.0 - std::cos(w * u));
  b.qd_radps = 0.5 * a * w * std::sin(w * u);
  b.qdd_radps2 = 0.5 * a * w * w * std::cos(w * u);
  return b;
}

AngleTrajectory perturbation_reference(const PerturbationParams& p, const AngleTrajectory& h, double t, double offset) {
  const AngleTrajectory b = raised_cosine_bump(p.bump_amplitude_rad, p.bump_delay_s, p.bump_duration_s, t);
  AngleTrajectory d{h.q_rad + b.q_rad, h.qd_radps + b.qd_radps, h.qdd_radps2 + b.qdd_radps2};
  if (p.onset_blend_s > 0.0 && t >= 0.0 && t < p.onset_blend_s) {
    const double w = kPi / p.onset_blend_s;  // weight 1 -> 0, zero slope at both ends
    d.q_rad += offset * 0.5 * (1.0 + std::cos(w * t));
    d.qd_radps += -offset * 0.5 * w * std::sin(w * t);
    d.qdd_radps2 += -offset * 0.5 * w * w * std::cos(w * t);
  }
  return d;
}

PerturbationTerms perturbation_control(const PerturbationParams& p, const AngleTrajectory& d, double q, double qd) {
  PerturbationTerms t;
  t.e_rad = d.q_rad - q;  // eq. 7
  t.edot_radps = d.qd_radps - qd;
  t.r_radps = t.edot_radps + p.alpha_per_s * t.e_rad;  // eq. 8
  t.z_norm = std::hypot(t.e_rad, t.r_radps);           // z = [e r]^T
  t.rho = p.rho0 + p.rho1 * t.z_norm;                  // rho(|z|), positive non-decreasing
  t.u_e_a = p.k1_as_per_rad * t.r_radps + p.k2_a * signum(t.r_radps, p.boundary_layer_radps) +
            p.k3 * t.rho * t.rho * t.r_radps;  // eq. 15
  return t;
}

AdmittanceState admittance_step(const TensioningParams& p, const AdmittanceState& s, double td, double tm, double dt) {
  const double jd = p.admittance_inertia, bd = p.admittance_damping, kd = p.admittance_stiffness;
  // Eq. 19 drives theta_d with sat(T_m - T_d) for a motor whose positive direction releases the
  // cable; Talus's theta_m winds the cable in, so the same model reads sat(T_d - T_m).
  const double u = std::clamp(td - tm, -p.admittance_saturation_n, p.admittance_saturation_n);
  const double a = 0.5 * dt;
  AdmittanceState n;
  n.omega_radps =
      (s.omega_radps + a * (2.0 * u - bd * s.omega_radps - 2.0 * kd * s.theta_rad - a * kd * s.omega_radps) / jd) /
      (1.0 + a * bd / jd + a * a * kd / jd);
  n.theta_rad = s.theta_rad + a * (s.omega_radps + n.omega_radps);
  n.accel_radps2 = (u - bd * n.omega_radps - kd * n.theta_rad) / jd;
  return n;
}

TensioningTerms tensioning_control(const TensioningParams& p, double th_d, double th_d_dot, double th_m,
                                   double th_m_dot) {
  TensioningTerms t;
  t.eta_rad = th_d - th_m;  // eq. 17
  t.etadot_radps = th_d_dot - th_m_dot;
  t.nu_radps = t.etadot_radps + p.alpha_m_per_s * t.eta_rad;  // eq. 18
  t.psi_norm = std::hypot(t.eta_rad, t.nu_radps);             // psi_m = [eta nu]^T
  t.u_m_a = p.k4_as_per_rad * t.nu_radps +
            (p.k5_a + p.k6_a_per_rad * t.psi_norm) * signum(t.nu_radps, p.boundary_layer_radps);  // eq. 23
  return t;
}

double transmission_ratio(const ActuatorParams& a) { return a.gear_ratio * a.ankle_lever_m / a.spool_radius_m; }

double ankle_effectiveness_nm_per_a(const ActuatorParams& a) {
  return a.torque_constant_nm_per_a * a.gear_efficiency * transmission_ratio(a);
}

double holding_current_a(const ActuatorParams& a, double tension_n) {
  return tension_n * a.spool_radius_m / (a.gear_ratio * a.torque_constant_nm_per_a);
}

}  // namespace talus::cable_law
