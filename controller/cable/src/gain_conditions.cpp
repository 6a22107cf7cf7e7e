#include "talus/cable_law/gain_conditions.hpp"

#include <algorithm>
#include <cstdarg>
#include <cstdio>

namespace talus::cable_law {
namespace {

void fail(GainCheck& g, const char* fmt, ...) {
  char buf[320];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(buf, sizeof buf, fmt, args);
  va_end(args);
  g.ok = false;
  if (!g.message.empty()) g.message += '\n';
  g.message += buf;
}

void positive(GainCheck& g, const char* name, double v) {
  if (!(v > 0.0)) fail(g, "%s must be > 0 (is %g)", name, v);
}

}  // namespace

GainCheck check_gain_conditions(const SwitchedCableParams& p) {
  GainCheck g;
  const auto& pe = p.perturbation;
  const auto& te = p.tensioning;
  const auto& sw = p.switching;
  const auto& ac = p.actuator;

  // Structural requirements.
  positive(g, "control_period_s", p.control_period_s);
  positive(g, "actuator.torque_constant_nm_per_a", ac.torque_constant_nm_per_a);
  positive(g, "actuator.gear_ratio", ac.gear_ratio);
  positive(g, "actuator.spool_radius_m", ac.spool_radius_m);
  positive(g, "actuator.ankle_lever_m", ac.ankle_lever_m);
  positive(g, "actuator.current_limit_a", ac.current_limit_a);
  if (!(ac.gear_efficiency > 0.0 && ac.gear_efficiency <= 1.0))
    fail(g, "actuator.gear_efficiency must be in (0, 1] (is %g)", ac.gear_efficiency);
  if (!(sw.heel_off_v <= sw.heel_on_v))
    fail(g, "eq. 4-6 hysteresis: switching.heel_off_v (%g V) must be <= heel_on_v (%g V)", sw.heel_off_v, sw.heel_on_v);
  if (!(sw.toe_off_v <= sw.toe_on_v))
    fail(g, "eq. 4-6 hysteresis: switching.toe_off_v (%g V) must be <= toe_on_v (%g V)", sw.toe_off_v, sw.toe_on_v);
  if (!(p.phase.min_stride_period_s > 0.0 && p.phase.min_stride_period_s < p.phase.max_stride_period_s &&
        p.phase.initial_stride_period_s > 0.0))
    fail(g, "phase: need 0 < min_stride_period_s < max_stride_period_s and initial_stride_period_s > 0");
  if (!(p.phase.initial_toe_load_phase > 0.0 && p.phase.initial_toe_load_phase < 1.0) ||
      !(p.phase.period_smoothing > 0.0 && p.phase.period_smoothing <= 1.0))
    fail(g, "phase: need 0 < initial_toe_load_phase < 1 and 0 < period_smoothing <= 1");
  if (pe.boundary_layer_radps < 0.0)
    fail(g, "perturbation.boundary_layer_radps must be >= 0 (is %g)", pe.boundary_layer_radps);
  if (te.boundary_layer_radps < 0.0)
    fail(g, "tensioning.boundary_layer_radps must be >= 0 (is %g)", te.boundary_layer_radps);
  positive(g, "perturbation.bump_duration_s", pe.bump_duration_s);
  if (pe.bump_delay_s < 0.0 || pe.onset_blend_s < 0.0)
    fail(g, "perturbation.bump_delay_s and onset_blend_s must be >= 0");
  if (te.tension_ramp_s < 0.0) fail(g, "tensioning.tension_ramp_s must be >= 0 (is %g)", te.tension_ramp_s);
  if (te.desired_tension_n < 0.0)
    fail(g, "tensioning.desired_tension_n must be >= 0 (is %g): a cable only pulls", te.desired_tension_n);
  if (p.swing.pretension_n < 0.0 || p.swing.tension_ramp_s < 0.0 || !(p.swing.current_limit_a > 0.0))
    fail(g, "swing: pretension_n and tension_ramp_s must be >= 0, current_limit_a > 0 (are %g, %g, %g)",
         p.swing.pretension_n, p.swing.tension_ramp_s, p.swing.current_limit_a);
  if (p.safety.enabled && !(p.safety.ankle_min_rad < p.safety.ankle_max_rad))
    fail(g, "safety: ankle_min_rad (%g) must be < ankle_max_rad (%g)", p.safety.ankle_min_rad, p.safety.ankle_max_rad);

  // Theorem 1, eq. 26: k2 >= xi_d / c_e and delta = min{alpha, k1 c_e} > 1 / (2 k3 c_e).
  positive(g, "Theorem 1: perturbation.alpha_per_s (alpha)", pe.alpha_per_s);
  positive(g, "Theorem 1: perturbation.k1_as_per_rad (k1)", pe.k1_as_per_rad);
  positive(g, "Theorem 1: perturbation.k2_a (k2)", pe.k2_a);
  positive(g, "Theorem 1: perturbation.k3 (k3)", pe.k3);
  positive(g, "Theorem 1: perturbation.effectiveness_lower_nm_per_a (c_e)", pe.effectiveness_lower_nm_per_a);
  positive(g, "Theorem 1: perturbation.rho0 (rho must be positive)", pe.rho0);
  if (pe.rho1 < 0.0) fail(g, "Theorem 1: perturbation.rho1 must be >= 0 (rho non-decreasing), is %g", pe.rho1);
  if (pe.xi_d_nm < 0.0) fail(g, "Theorem 1: perturbation.xi_d_nm must be >= 0 (is %g)", pe.xi_d_nm);
  const double ce = pe.effectiveness_lower_nm_per_a;
  if (ce > 0.0 && pe.k3 > 0.0 && pe.alpha_per_s > 0.0 && pe.k1_as_per_rad > 0.0) {
    const double need_k2 = pe.xi_d_nm / ce;
    if (!(pe.k2_a >= need_k2))
      fail(g, "Theorem 1 (eq. 26): k2 >= xi_d / c_e violated: k2 = %g A < %g / %g = %g A", pe.k2_a, pe.xi_d_nm, ce,
           need_k2);
    g.theorem1_delta = std::min(pe.alpha_per_s, pe.k1_as_per_rad * ce);
    const double need_delta = 1.0 / (2.0 * pe.k3 * ce);
    g.theorem1_margin = g.theorem1_delta - need_delta;
    if (!(g.theorem1_delta > need_delta))
      fail(g,
           "Theorem 1 (eq. 26): delta = min{alpha, k1 c_e} > 1 / (2 k3 c_e) violated: "
           "delta = min{%g, %g * %g} = %g <= 1 / (2 * %g * %g) = %g",
           pe.alpha_per_s, pe.k1_as_per_rad, ce, g.theorem1_delta, pe.k3, ce, need_delta);
    const double lambda2 = std::max(0.5, 0.5 * pe.inertia_upper_kgm2);
    g.theorem1_rate_per_s = g.theorem1_delta / (4.0 * lambda2);
  }
  if (!(pe.inertia_lower_kgm2 > 0.0 && pe.inertia_lower_kgm2 <= pe.inertia_upper_kgm2))
    fail(g, "Theorem 1: need 0 < inertia_lower_kgm2 (%g) <= inertia_upper_kgm2 (%g)", pe.inertia_lower_kgm2,
         pe.inertia_upper_kgm2);

  // Eq. 19: J_d, B_d, K_d > 0 make the admittance passive; beta_1 > 0.
  positive(g, "eq. 19: tensioning.admittance_inertia (J_d)", te.admittance_inertia);
  positive(g, "eq. 19: tensioning.admittance_damping (B_d)", te.admittance_damping);
  positive(g, "eq. 19: tensioning.admittance_stiffness (K_d)", te.admittance_stiffness);
  positive(g, "eq. 19: tensioning.admittance_saturation_n (beta_1)", te.admittance_saturation_n);

  // Theorem 2, eq. 34: k5 >= rho1 / c_e, k6 >= rho2 / c_e (k4, alpha_m > 0).
  positive(g, "Theorem 2: tensioning.alpha_m_per_s (alpha_m)", te.alpha_m_per_s);
  positive(g, "Theorem 2: tensioning.k4_as_per_rad (k4)", te.k4_as_per_rad);
  positive(g, "Theorem 2: tensioning.k5_a (k5)", te.k5_a);
  positive(g, "Theorem 2: tensioning.k6_a_per_rad (k6)", te.k6_a_per_rad);
  positive(g, "Theorem 2: tensioning.effectiveness_lower_nm_per_a (c_e)", te.effectiveness_lower_nm_per_a);
  if (te.rho1 < 0.0 || te.rho2 < 0.0) fail(g, "Theorem 2: rho1 and rho2 must be >= 0 (are %g, %g)", te.rho1, te.rho2);
  const double cm = te.effectiveness_lower_nm_per_a;
  if (cm > 0.0) {
    const double need_k5 = te.rho1 / cm;
    const double need_k6 = te.rho2 / cm;
    if (!(te.k5_a >= need_k5))
      fail(g, "Theorem 2 (eq. 34): k5 >= rho1 / c_e violated: k5 = %g A < %g / %g = %g A", te.k5_a, te.rho1, cm,
           need_k5);
    if (!(te.k6_a_per_rad >= need_k6))
      fail(g, "Theorem 2 (eq. 34): k6 >= rho2 / c_e violated: k6 = %g < %g / %g = %g", te.k6_a_per_rad, te.rho2, cm,
           need_k6);
    g.theorem2_delta_m = std::min(te.alpha_m_per_s, te.k4_as_per_rad * cm);
    const double lambda4 = std::max(0.5, 0.5 * te.motor_inertia_upper_kgm2);
    g.theorem2_rate_per_s = g.theorem2_delta_m / (2.0 * lambda4);
  }
  if (!(te.motor_inertia_lower_kgm2 > 0.0 && te.motor_inertia_lower_kgm2 <= te.motor_inertia_upper_kgm2))
    fail(g, "Theorem 2: need 0 < motor_inertia_lower_kgm2 (%g) <= motor_inertia_upper_kgm2 (%g)",
         te.motor_inertia_lower_kgm2, te.motor_inertia_upper_kgm2);
  return g;
}

}  // namespace talus::cable_law
