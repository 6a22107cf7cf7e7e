#include "talus/cable_law/switched_cable_law.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "talus/gait/ankle_reference.hpp"

namespace talus::cable_law {
namespace {

double smooth_step(double x) {  // 0 -> 1, zero slope at both ends
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  return 0.5 - 0.5 * std::cos(3.14159265358979323846 * x);
}

bool finite_input(const CableLawInput& in) {
  return std::isfinite(in.time_s) && std::isfinite(in.ankle_angle_rad) && std::isfinite(in.ankle_velocity_radps) &&
         std::isfinite(in.motor_angle_rad) && std::isfinite(in.motor_velocity_radps) &&
         std::isfinite(in.cable_tension_n) && std::isfinite(in.heel_fsr_v) && std::isfinite(in.toe_fsr_v);
}

void update_phase(const PhaseEstimatorParams& p, PhaseEstimate& ph, bool heel_strike, bool toe_landmark, double t) {
  if (heel_strike) {
    if (ph.have_heel_strike) {
      const double measured = t - ph.last_heel_strike_s;
      if (measured >= p.min_stride_period_s && measured <= p.max_stride_period_s) {
        ph.stride_period_s += p.period_smoothing * (measured - ph.stride_period_s);
        if (ph.have_toe_this_stride) {
          const double toe_phase = (ph.toe_time_s - ph.last_heel_strike_s) / measured;
          ph.toe_load_phase += p.period_smoothing * (toe_phase - ph.toe_load_phase);
        }
      }
    }
    ph.have_heel_strike = true;
    ph.last_heel_strike_s = t;
    ph.have_toe_this_stride = false;
    ph.period_in_use_s = ph.stride_period_s;
    ++ph.stride_count;
  }
  if (toe_landmark && ph.have_heel_strike && !ph.have_toe_this_stride) {
    ph.have_toe_this_stride = true;
    ph.toe_time_s = t;
    if (p.rescale_at_toe_load && ph.toe_load_phase > 0.0) {
      const double estimate = (t - ph.last_heel_strike_s) / ph.toe_load_phase;
      if (estimate >= p.min_stride_period_s && estimate <= p.max_stride_period_s) ph.period_in_use_s = estimate;
    }
  }
  ph.phase = ph.have_heel_strike ? std::clamp((t - ph.last_heel_strike_s) / ph.period_in_use_s, 0.0, 0.999999) : 0.0;
}

// Eq. 17-23 for one period: (re-)anchor on entry, smooth T_d(t), admittance (eq. 19), theta_d with the
// optional ankle kinematic feedforward, robust motor tracking (eq. 23). Returns u_m [A].
double run_tensioning(const SwitchedCableParams& p, TensioningState& ts, bool entering, double target_n, double ramp_s,
                      const CableLawInput& in) {
  const auto& tp = p.tensioning;
  const double t = in.time_s;
  if (entering) {
    ts.onset_time_s = t;
    ts.tension_start_n = std::max(0.0, in.cable_tension_n);
    ts.admittance = AdmittanceState{};
    ts.theta_anchor_rad = in.motor_angle_rad;
    ts.q_anchor_rad = in.ankle_angle_rad;
    ts.take_up_rad = 0.0;
  }
  if (in.cable_tension_n < tp.slack_threshold_n) ts.take_up_rad += tp.take_up_radps * p.control_period_s;
  // Smooth, bounded T_d(t) (eq. 19 asks for it): ramp from the tension found at activation.
  const double ramp = ramp_s > 0.0 ? smooth_step((t - ts.onset_time_s) / ramp_s) : 1.0;
  ts.tension_desired_n = ts.tension_start_n + ramp * (target_n - ts.tension_start_n);
  ts.admittance = admittance_step(tp, ts.admittance, ts.tension_desired_n, in.cable_tension_n, p.control_period_s);
  const double n = tp.ankle_feedforward ? transmission_ratio(p.actuator) : 0.0;
  const bool taking_up = in.cable_tension_n < tp.slack_threshold_n && tp.take_up_radps > 0.0;
  ts.theta_d_rad =
      ts.theta_anchor_rad + ts.take_up_rad + ts.admittance.theta_rad + n * (in.ankle_angle_rad - ts.q_anchor_rad);
  ts.theta_d_dot_radps = ts.admittance.omega_radps + n * in.ankle_velocity_radps + (taking_up ? tp.take_up_radps : 0.0);
  ts.terms = tensioning_control(tp, ts.theta_d_rad, ts.theta_d_dot_radps, in.motor_angle_rad,
                                in.motor_velocity_radps);  // eq. 23
  return ts.terms.u_m_a;
}

CableLawOutput finish(const SwitchedCableParams& p, CableLawState& s, double i_cmd) {
  const auto& a = p.actuator;
  s.current_unsaturated_a = i_cmd;
  s.current_a = std::clamp(i_cmd, -a.current_limit_a, a.current_limit_a);
  s.saturated = std::abs(i_cmd) > a.current_limit_a;
  CableLawOutput o;
  o.motor_current_a = s.current_a;
  o.motor_torque_nm = a.torque_constant_nm_per_a * s.current_a;
  o.gearhead_torque_nm = o.motor_torque_nm * a.gear_ratio * a.gear_efficiency;
  o.ankle_torque_nm = o.gearhead_torque_nm * a.ankle_lever_m / a.spool_radius_m;
  o.saturated = s.saturated;
  o.sublaw = s.active;
  o.fault = s.fault;
  return o;
}

}  // namespace

CableLawState initial_state(const SwitchedCableParams& p) {
  CableLawState s;
  s.phase.stride_period_s = p.phase.initial_stride_period_s;
  s.phase.period_in_use_s = p.phase.initial_stride_period_s;
  s.phase.toe_load_phase = p.phase.initial_toe_load_phase;
  s.active = SubLaw::Swing;
  s.tracked = Tracked::CableTension;
  return s;
}

CableLawOutput step(const SwitchedCableParams& p, CableLawState& s, const CableLawInput& in) {
  ++s.steps;
  if (!s.fault && !finite_input(in)) {
    s.fault = true;
    std::snprintf(s.fault_reason, sizeof s.fault_reason, "non-finite sensor input");
  }
  if (!s.fault && p.safety.enabled &&
      (in.ankle_angle_rad < p.safety.ankle_min_rad || in.ankle_angle_rad > p.safety.ankle_max_rad)) {
    s.fault = true;  // IFAC 2024 Sec. 5: software stop on the ankle angle
    std::snprintf(s.fault_reason, sizeof s.fault_reason, "ankle angle %.3f rad outside [%.3f, %.3f]",
                  in.ankle_angle_rad, p.safety.ankle_min_rad, p.safety.ankle_max_rad);
  }
  if (s.fault) {
    s.active = SubLaw::None;
    return finish(p, s, 0.0);
  }

  const double t = in.time_s;
  const bool restart = s.restart;
  s.restart = false;
  const SwitchingState prev = s.switching;
  s.switching = update_switching(p.switching, prev, in.heel_fsr_v, in.toe_fsr_v);  // eq. 4-6
  update_phase(p.phase, s.phase, s.switching.heel_strike, s.switching.sigma_p && !prev.sigma_p, t);

  const auto ref = gait::ankle_reference(s.phase.phase, s.phase.period_in_use_s);
  const AngleTrajectory healthy{ref.theta_rad[0], ref.theta_rad[1], ref.theta_rad[2]};
  s.healthy_angle_rad = healthy.q_rad;
  s.slack = in.cable_tension_n < p.tensioning.slack_threshold_n;

  const SubLaw previous = s.active;
  double i_cmd = 0.0;
  if (s.switching.sigma_p) {
    auto& ps = s.perturbation;
    if (!prev.sigma_p || restart) {
      ps.onset_time_s = t;
      ps.onset_offset_rad = in.ankle_angle_rad - healthy.q_rad;
    }
    ps.desired = perturbation_reference(p.perturbation, healthy, t - ps.onset_time_s, ps.onset_offset_rad);
    ps.bump_rad = ps.desired.q_rad - healthy.q_rad;
    ps.prescribed_rad = raised_cosine_bump(p.perturbation.bump_amplitude_rad, p.perturbation.bump_delay_s,
                                           p.perturbation.bump_duration_s, t - ps.onset_time_s)
                            .q_rad;
    ps.terms = perturbation_control(p.perturbation, ps.desired, in.ankle_angle_rad, in.ankle_velocity_radps);  // eq. 15
    i_cmd = ps.terms.u_e_a;
    const auto& pp = p.perturbation;
    if (pp.floor_at_pretension) i_cmd = std::max(i_cmd, holding_current_a(p.actuator, p.swing.pretension_n));
    if (pp.slack_guard_n > 0.0) {
      if (!prev.sigma_p || restart) ps.guard_active = false;  // a new mid-late stance starts with eq. 15
      const bool engage = !ps.guard_active && in.cable_tension_n < pp.slack_guard_n;
      if (engage || ps.guard_active) {
        const double i_follow = std::clamp(run_tensioning(p, s.swing, engage, p.swing.pretension_n, 0.0, in),
                                           -p.swing.current_limit_a, p.swing.current_limit_a);
        ps.guard_active = !(in.cable_tension_n >= p.swing.pretension_n && i_cmd >= i_follow);
        if (ps.guard_active) i_cmd = i_follow;
      }
    }
    s.active = SubLaw::Perturbation;
    s.tracked = Tracked::AnkleAngle;
    s.reference = ps.desired.q_rad;
    s.measured = in.ankle_angle_rad;
    s.error = ps.terms.e_rad;
  } else if (s.switching.sigma_m) {
    i_cmd = run_tensioning(p, s.tensioning, !prev.sigma_m || restart, p.tensioning.desired_tension_n,
                           p.tensioning.tension_ramp_s, in);
    s.active = SubLaw::Tensioning;
    s.tracked = Tracked::CableTension;
    s.reference = s.tensioning.tension_desired_n;
    s.measured = in.cable_tension_n;
    s.error = s.reference - in.cable_tension_n;
  } else {
    const bool entering = previous != SubLaw::Swing || restart;
    i_cmd = run_tensioning(p, s.swing, entering, p.swing.pretension_n, p.swing.tension_ramp_s, in);
    i_cmd = std::clamp(i_cmd, -p.swing.current_limit_a, p.swing.current_limit_a);
    s.active = SubLaw::Swing;
    s.tracked = Tracked::CableTension;
    s.reference = s.swing.tension_desired_n;
    s.measured = in.cable_tension_n;
    s.error = s.reference - in.cable_tension_n;
  }
  return finish(p, s, i_cmd);
}

}  // namespace talus::cable_law
