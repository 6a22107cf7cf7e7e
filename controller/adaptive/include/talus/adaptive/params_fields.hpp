#pragma once
// Every field of AdaptiveLawParams that a configuration sets, with its YAML key (the `adaptive:`
// section of config/controller.yaml and of talus-sim's run files), unit (in the key) and bounds:
// for_each_field(params, v) calls v(key, field&, min, max) for numbers (lists: each element) and
// v(key, field&) for the rest. The plant model and the control period are not here: they come
// from the controller's `model:` and `control_period_s` when the law is built; warm starts and
// the estimator fault factors are for tests and studies.
#include <cstring>
#include <type_traits>

#include "talus/adaptive/backstepping_law.hpp"

namespace talus::adaptive {

inline const char* to_string(ObserverForm f) { return f == ObserverForm::Modal ? "modal" : "companion"; }
inline bool parse(const char* s, ObserverForm& out) {
  if (std::strcmp(s, "modal") == 0) return out = ObserverForm::Modal, true;
  if (std::strcmp(s, "companion") == 0) return out = ObserverForm::Companion, true;
  return false;
}

template <class P, class V>  // P = AdaptiveLawParams or const AdaptiveLawParams
std::enable_if_t<std::is_same_v<std::remove_const_t<P>, AdaptiveLawParams>> for_each_field(P& p, V&& v) {
  v("q", p.observer.q, 1, kMaxQ);       // disturbance frequencies (thesis Assumption 2)
  v("observer_form", p.observer.form);  // modal | companion (Appendix C lines 12-15)
  v("observer_poles_radps", p.observer.poles_radps, -1e6,
    -1e-6);                                                   // eig(G), 2q+1 values; [] = default_observer_poles(q)
  v("x_poles_radps", p.gains.x_poles_radps, -1e6, -1e-6);     // eig(A + B K), eq. 4.16
  v("x_damping_ratio", p.gains.x_damping_ratio, 0.0, 100.0);  // > 0: eig(A + B K) from (wn, zeta) instead
  v("x_natural_frequency_radps", p.gains.x_natural_frequency_radps, 0.0, 1e6);  // 0 = sqrt(k/m2)
  v("lyapunov_q", p.gains.lyapunov_q, 1e-9, 1e9);                               // (A+BK)^T P + P (A+BK) = -q I
  v("ke2", p.gains.ke2, 0.0, 1e9);                                              // K_e2 [1/s], eq. 4.21
  v("ke3", p.gains.ke3, 0.0, 1e9);                                              // K_e3 [1/s]
  v("gamma", p.gains.gamma, 0.0, 1e6);                                          // adaptation gain, eq. 4.22 (0 = off)
  v("rho2", p.gains.rho2, 0.0, 1e6);                                            // nonlinear damping
  v("rho3", p.gains.rho3, 0.0, 1e6);
  v("theta_bound_relative", p.gains.theta_bound_relative, 0.0,
    1e6);                                                   // projection box half-width / |theta_nominal| (0 = none)
  v("freeze_on_saturation", p.gains.freeze_on_saturation);  // anti-windup: hold theta_hat while saturated
  // Phase-indexed disturbance model (PhaseDisturbanceModel): Fourier terms J (0 = off), per-stride rate, box.
  v("phase_model_harmonics", p.phase_model.harmonics, 0, kMaxPhaseHarmonics);
  v("phase_model_learning_rate", p.phase_model.learning_rate, 1e-6, 1.0);
  v("phase_model_bound_mps2", p.phase_model.bound_mps2, 1e-6, 1e9);
  v("phase_model_forgetting", p.phase_model.forgetting, 0.0, 1.0);
  v("phase_model_max_saturated_fraction", p.phase_model.max_saturated_fraction, 0.0, 1.0);  // anti-windup
  v("phase_model_strike_phase", p.phase_model.strike_phase);  // phase = time since the strike / own period
  v("phase_model_period_smoothing", p.phase_model.period_smoothing, 1e-6, 1.0);  // of that period, per strike
  v("phase_model_max_phase_at_strike_change", p.phase_model.max_phase_at_strike_change, 0.0, 1.0);  // per stride
  v("blend_time_s", p.blend_time_s, 0.0, 10.0);                  // start-up blend (0 = thesis start)
  v("theta_prior_period_s", p.theta_prior_period_s, 0.0, 10.0);  // theta_hat(0) for this stride (0 = none)
  v("force_fault_n", p.force_fault_n, 1.0, 1e15);                // |F| fault limit
}

}  // namespace talus::adaptive
